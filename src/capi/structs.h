// Versioned public structs: the size of each one's first version (the smallest struct_size the
// library accepts) and static_asserts that freeze their layouts. A field may only be appended;
// appending one adds an assert here and leaves the first-version size alone.
#pragma once

#include <cstddef>

#include "capi/capi.h"
#include "core/frame.h"
#include "grasp/eval.h"
#include "grasp/sim.h"

namespace grasp::capi {

template <>
constexpr size_t first_version_size<grasp_frame>() { return offsetof(grasp_frame, rgb_stride) + sizeof(size_t); }
template <>
constexpr size_t first_version_size<grasp_ctx_options>() {
  return offsetof(grasp_ctx_options, log_user_data) + sizeof(void*);
}
template <>
constexpr size_t first_version_size<grasp_demonstration>() {
  return offsetof(grasp_demonstration, object_mean) + 3 * sizeof(double);
}
template <>
constexpr size_t first_version_size<grasp_preprocess_options>() {
  return offsetof(grasp_preprocess_options, cluster_gap) + sizeof(uint32_t);
}
template <>
constexpr size_t first_version_size<grasp_preprocess_result>() {
  return offsetof(grasp_preprocess_result, working_from_frame) + 16 * sizeof(double);
}
template <>
constexpr size_t first_version_size<grasp_train_options>() {
  return offsetof(grasp_train_options, rotation_method) + sizeof(uint32_t);
}
template <>
constexpr size_t first_version_size<grasp_model_info>() { return offsetof(grasp_model_info, class_probabilities); }
template <>
constexpr size_t first_version_size<grasp_cv_result>() { return sizeof(grasp_cv_result); }
template <>
constexpr size_t first_version_size<grasp_orient_options>() {
  return offsetof(grasp_orient_options, reserved0) + sizeof(uint32_t);
}
template <>
constexpr size_t first_version_size<grasp_orient_result>() {
  return offsetof(grasp_orient_result, demonstrated_position) + 3 * sizeof(double);
}

// API minor 6.
template <>
constexpr size_t first_version_size<grasp_camera_geometry>() { return sizeof(grasp_camera_geometry); }
// API minor 17.
template <>
constexpr size_t first_version_size<grasp_fit_result>() { return sizeof(grasp_fit_result); }
static_assert(sizeof(grasp_fit_result) == 80, "grasp_fit_result's layout is part of the ABI");

// A validated view of a caller's frame (versioned struct, sizes, strides, pointers).
inline FrameRef frame_view(const grasp_frame* frame) {
  const grasp_frame defaults = GRASP_FRAME_INIT;
  const grasp_frame f = read_versioned(frame, defaults, "frame");
  return FrameRef(f.width, f.height, static_cast<Coords>(f.coords), f.xyz, f.xyz_stride, f.rgb,
                   f.rgb_stride);
}

template <>
constexpr size_t first_version_size<grasp_camera_info>() {
  return offsetof(grasp_camera_info, driver_path) + sizeof(const char*);
}
template <>
constexpr size_t first_version_size<grasp_driver_options>() { return sizeof(grasp_driver_options); }
template <>
constexpr size_t first_version_size<grasp_arm_info>() {
  return offsetof(grasp_arm_info, driver_path) + sizeof(const char*);
}

// sim.h (API minor 1).
template <>
constexpr size_t first_version_size<grasp_sim_builtin_info>() {
  return offsetof(grasp_sim_builtin_info, symmetry) + sizeof(uint32_t);
}
template <>
constexpr size_t first_version_size<grasp_sim_camera>() { return offsetof(grasp_sim_camera, max_depth) + sizeof(double); }
template <>
constexpr size_t first_version_size<grasp_sim_scene_options>() {
  return offsetof(grasp_sim_scene_options, arm) + sizeof(void*);
}
template <>
constexpr size_t first_version_size<grasp_sim_noise>() { return offsetof(grasp_sim_noise, occlusion) + sizeof(uint32_t); }
template <>
constexpr size_t first_version_size<grasp_sim_image>() {
  return offsetof(grasp_sim_image, depth_stride) + sizeof(size_t);
}
template <>
constexpr size_t first_version_size<grasp_sim_hand>() {
  return offsetof(grasp_sim_hand, contact_tolerance) + sizeof(double);
}
template <>
constexpr size_t first_version_size<grasp_sim_grasp_result>() {
  return offsetof(grasp_sim_grasp_result, message) + 256;
}
template <>
constexpr size_t first_version_size<grasp_sim_teacher_options>() {
  return offsetof(grasp_sim_teacher_options, hand) + sizeof(void*);
}
template <>
constexpr size_t first_version_size<grasp_sim_dataset_options>() {
  return offsetof(grasp_sim_dataset_options, progress_user_data) + sizeof(void*);
}

// eval.h (API minor 12).
template <>
constexpr size_t first_version_size<grasp_eval_runner_options>() {
  return offsetof(grasp_eval_runner_options, judge_user_data) + sizeof(void*);
}

}  // namespace grasp::capi

// x86-64 / AArch64 LP64 layouts of API minor 1.
static_assert(offsetof(grasp_frame, struct_size) == 0);
static_assert(offsetof(grasp_frame, width) == 4);
static_assert(offsetof(grasp_frame, height) == 8);
static_assert(offsetof(grasp_frame, coords) == 12);
static_assert(offsetof(grasp_frame, xyz) == 16);
static_assert(offsetof(grasp_frame, xyz_stride) == 24);
static_assert(offsetof(grasp_frame, rgb) == 32);
static_assert(offsetof(grasp_frame, rgb_stride) == 40);
static_assert(sizeof(grasp_frame) == 48);

static_assert(offsetof(grasp_ctx_options, log_level) == 4);
static_assert(offsetof(grasp_ctx_options, seed) == 8);
static_assert(offsetof(grasp_ctx_options, log_fn) == 16);
static_assert(offsetof(grasp_ctx_options, log_user_data) == 24);
static_assert(sizeof(grasp_ctx_options) == 32);

static_assert(offsetof(grasp_demonstration, reference) == 4);
static_assert(offsetof(grasp_demonstration, class_name) == 8);
static_assert(offsetof(grasp_demonstration, alpha) == 16);
static_assert(offsetof(grasp_demonstration, pose) == 24);
static_assert(offsetof(grasp_demonstration, object_mean) == 152);
static_assert(sizeof(grasp_demonstration) == 176);

static_assert(offsetof(grasp_preprocess_options, table_tolerance) == 8);
static_assert(offsetof(grasp_preprocess_options, min_object_points) == 64);
static_assert(grasp::capi::first_version_size<grasp_preprocess_options>() == 72);
static_assert(offsetof(grasp_preprocess_options, min_object_height) == 72);  // API minor 5
static_assert(offsetof(grasp_preprocess_options, min_object_pixels) == 80);
static_assert(offsetof(grasp_preprocess_options, concavity_angle) == 88);  // API minor 15
static_assert(offsetof(grasp_preprocess_options, normal_radius) == 96);
static_assert(sizeof(grasp_preprocess_options) == 104);
static_assert(offsetof(grasp_preprocess_result, bbox) == 28);
static_assert(offsetof(grasp_preprocess_result, table_plane) == 48);
static_assert(offsetof(grasp_preprocess_result, working_from_frame) == 104);
static_assert(grasp::capi::first_version_size<grasp_preprocess_result>() == 232);
static_assert(offsetof(grasp_preprocess_result, truncated) == 232);  // API minor 5
static_assert(offsetof(grasp_preprocess_result, border_fraction) == 240);
static_assert(sizeof(grasp_preprocess_result) == 248);
static_assert(offsetof(grasp_train_options, preprocess) == 8);
static_assert(offsetof(grasp_train_options, svm_c) == 32);
static_assert(offsetof(grasp_train_options, normalize_moments) == 56);
static_assert(offsetof(grasp_train_options, skip_unusable_views) == 64);  // API minor 14
static_assert(offsetof(grasp_train_options, size_weight) == 72);          // API minor 15
static_assert(sizeof(grasp_train_options) == 80);
static_assert(offsetof(grasp_model_info, svm_c) == 32);
static_assert(offsetof(grasp_model_info, class_probabilities) == 64);  // API minor 7
static_assert(offsetof(grasp_model_info, skipped_views) == 72);        // API minor 14
static_assert(offsetof(grasp_model_info, concavity_angle) == 80);       // API minor 15
static_assert(offsetof(grasp_model_info, size_weight) == 88);
static_assert(sizeof(grasp_model_info) == 96);
static_assert(offsetof(grasp_orient_options, arm) == 8);
static_assert(offsetof(grasp_orient_options, ik_seed) == 16);
static_assert(offsetof(grasp_orient_options, paper_position) == 24);
static_assert(offsetof(grasp_orient_options, hand_aperture) == 32);  // API minor 3
static_assert(offsetof(grasp_orient_options, hand_friction) == 64);
static_assert(offsetof(grasp_orient_options, fit_candidates) == 72);
static_assert(offsetof(grasp_orient_options, min_class_probability) == 80);  // API minor 7
static_assert(sizeof(grasp_orient_options) == 88);
static_assert(grasp::capi::first_version_size<grasp_orient_options>() == 32);
static_assert(offsetof(grasp_orient_result, class_name) == 8);
static_assert(offsetof(grasp_orient_result, candidate_view) == 32);
static_assert(offsetof(grasp_orient_result, candidate_normal_angle) == 96);
static_assert(offsetof(grasp_orient_result, rotation_view) == 352);
static_assert(offsetof(grasp_orient_result, alpha_g) == 360);
static_assert(offsetof(grasp_orient_result, pose) == 512);
static_assert(offsetof(grasp_orient_result, ns_preprocess) == 648);
static_assert(offsetof(grasp_orient_result, ik_status) == 688);
static_assert(offsetof(grasp_orient_result, q) == 696);
static_assert(offsetof(grasp_orient_result, ns_ik) == 824);
static_assert(offsetof(grasp_orient_result, grasp_point) == 832);
static_assert(offsetof(grasp_orient_result, fit_tried) == 880);  // API minor 3
static_assert(offsetof(grasp_orient_result, fit_width) == 888);
static_assert(offsetof(grasp_orient_result, fit_shift) == 896);
static_assert(offsetof(grasp_orient_result, fit_yaw) == 904);  // API minor 4
static_assert(offsetof(grasp_orient_result, truncated) == 912);  // API minor 5
static_assert(offsetof(grasp_orient_result, border_fraction) == 920);
static_assert(offsetof(grasp_orient_result, class_probability) == 928);  // API minor 7
static_assert(offsetof(grasp_orient_result, most_probable_class) == 936);
static_assert(offsetof(grasp_orient_result, fit_depth) == 944);
static_assert(sizeof(grasp_orient_result) == 952);
static_assert(grasp::capi::first_version_size<grasp_orient_result>() == 880);
static_assert(offsetof(grasp_cv_result, svm_c) == 16);
static_assert(sizeof(grasp_cv_result) == 48);
static_assert(offsetof(grasp_camera_info, width) == 4);
static_assert(offsetof(grasp_camera_info, height) == 8);
static_assert(offsetof(grasp_camera_info, coords) == 12);
static_assert(offsetof(grasp_camera_info, has_intrinsics) == 16);
static_assert(offsetof(grasp_camera_info, has_extrinsics) == 20);
static_assert(offsetof(grasp_camera_info, fx) == 24);
static_assert(offsetof(grasp_camera_info, cy) == 48);
static_assert(offsetof(grasp_camera_info, extrinsics) == 56);
static_assert(offsetof(grasp_camera_info, driver_name) == 184);
static_assert(offsetof(grasp_camera_info, driver_version) == 192);
static_assert(offsetof(grasp_camera_info, driver_path) == 200);
static_assert(offsetof(grasp_camera_info, isolated) == 208);  // API minor 5
static_assert(sizeof(grasp_camera_info) == 216);
static_assert(sizeof(grasp_driver_options) == 24);

static_assert(offsetof(grasp_arm_info, dof) == 4);
static_assert(offsetof(grasp_arm_info, lower) == 8);
static_assert(offsetof(grasp_arm_info, upper) == 136);
static_assert(offsetof(grasp_arm_info, base) == 264);
static_assert(offsetof(grasp_arm_info, tool) == 392);
static_assert(offsetof(grasp_arm_info, driver_ik) == 520);
static_assert(offsetof(grasp_arm_info, can_set_teach_joints) == 524);
static_assert(offsetof(grasp_arm_info, driver_name) == 528);
static_assert(offsetof(grasp_arm_info, driver_version) == 536);
static_assert(offsetof(grasp_arm_info, driver_path) == 544);
static_assert(offsetof(grasp_arm_info, isolated) == 552);  // API minor 5
static_assert(sizeof(grasp_arm_info) == 560);
static_assert(GRASP_MAX_DOF == 16);
// sim.h layouts of API minor 1.
static_assert(offsetof(grasp_sim_builtin_info, set) == 4);
static_assert(offsetof(grasp_sim_builtin_info, name) == 8);
static_assert(offsetof(grasp_sim_builtin_info, similar_to) == 16);
static_assert(offsetof(grasp_sim_builtin_info, demos_per_view) == 24);
static_assert(offsetof(grasp_sim_builtin_info, symmetry) == 28);
static_assert(sizeof(grasp_sim_builtin_info) == 32);

static_assert(offsetof(grasp_sim_camera, width) == 4);
static_assert(offsetof(grasp_sim_camera, height) == 8);
static_assert(offsetof(grasp_sim_camera, reserved) == 12);
static_assert(offsetof(grasp_sim_camera, fx) == 16);
static_assert(offsetof(grasp_sim_camera, fy) == 24);
static_assert(offsetof(grasp_sim_camera, cx) == 32);
static_assert(offsetof(grasp_sim_camera, cy) == 40);
static_assert(offsetof(grasp_sim_camera, baseline) == 48);
static_assert(offsetof(grasp_sim_camera, pose) == 56);
static_assert(offsetof(grasp_sim_camera, min_depth) == 184);
static_assert(offsetof(grasp_sim_camera, max_depth) == 192);
static_assert(sizeof(grasp_sim_camera) == 200);

static_assert(offsetof(grasp_sim_scene_options, reserved) == 4);
static_assert(offsetof(grasp_sim_scene_options, table_height) == 8);
static_assert(offsetof(grasp_sim_scene_options, table_center) == 16);
static_assert(offsetof(grasp_sim_scene_options, table_size) == 32);
static_assert(offsetof(grasp_sim_scene_options, arm) == 48);
static_assert(sizeof(grasp_sim_scene_options) == 56);

static_assert(offsetof(grasp_sim_noise, enabled) == 4);
static_assert(offsetof(grasp_sim_noise, sigma_disparity) == 8);
static_assert(offsetof(grasp_sim_noise, grazing_start) == 16);
static_assert(offsetof(grasp_sim_noise, grazing_end) == 24);
static_assert(offsetof(grasp_sim_noise, dropout) == 32);
static_assert(offsetof(grasp_sim_noise, edge_threshold) == 40);
static_assert(offsetof(grasp_sim_noise, mixed_pixel) == 48);
static_assert(offsetof(grasp_sim_noise, speckle) == 56);
static_assert(offsetof(grasp_sim_noise, speckle_min) == 64);
static_assert(offsetof(grasp_sim_noise, speckle_max) == 72);
static_assert(offsetof(grasp_sim_noise, max_disparity) == 80);
static_assert(offsetof(grasp_sim_noise, window_border) == 88);
static_assert(offsetof(grasp_sim_noise, occlusion) == 92);
static_assert(offsetof(grasp_sim_noise, model) == 96);
static_assert(offsetof(grasp_sim_noise, reserved) == 100);
static_assert(offsetof(grasp_sim_noise, disparity_step) == 104);
static_assert(offsetof(grasp_sim_noise, depth_unit) == 112);
static_assert(offsetof(grasp_sim_noise, dark_dropout) == 120);
static_assert(offsetof(grasp_sim_noise, dark_threshold) == 128);
static_assert(sizeof(grasp_sim_noise) == 136);

static_assert(offsetof(grasp_sim_image, width) == 4);
static_assert(offsetof(grasp_sim_image, height) == 8);
static_assert(offsetof(grasp_sim_image, reserved) == 12);
static_assert(offsetof(grasp_sim_image, xyz) == 16);
static_assert(offsetof(grasp_sim_image, xyz_stride) == 24);
static_assert(offsetof(grasp_sim_image, rgb) == 32);
static_assert(offsetof(grasp_sim_image, rgb_stride) == 40);
static_assert(offsetof(grasp_sim_image, label) == 48);
static_assert(offsetof(grasp_sim_image, label_stride) == 56);
static_assert(offsetof(grasp_sim_image, depth) == 64);
static_assert(offsetof(grasp_sim_image, depth_stride) == 72);
static_assert(sizeof(grasp_sim_image) == 80);

static_assert(offsetof(grasp_sim_hand, reserved) == 4);
static_assert(offsetof(grasp_sim_hand, max_aperture) == 8);
static_assert(offsetof(grasp_sim_hand, min_width) == 16);
static_assert(offsetof(grasp_sim_hand, finger_length) == 24);
static_assert(offsetof(grasp_sim_hand, finger_width) == 32);
static_assert(offsetof(grasp_sim_hand, finger_thickness) == 40);
static_assert(offsetof(grasp_sim_hand, palm_width) == 48);
static_assert(offsetof(grasp_sim_hand, palm_depth) == 56);
static_assert(offsetof(grasp_sim_hand, approach_distance) == 64);
static_assert(offsetof(grasp_sim_hand, friction) == 72);
static_assert(offsetof(grasp_sim_hand, table_clearance) == 80);
static_assert(offsetof(grasp_sim_hand, contact_tolerance) == 88);
static_assert(offsetof(grasp_sim_hand, grip_force) == 96);
static_assert(sizeof(grasp_sim_hand) == 120);

static_assert(offsetof(grasp_sim_grasp_result, reason) == 4);
static_assert(offsetof(grasp_sim_grasp_result, width) == 8);
static_assert(offsetof(grasp_sim_grasp_result, contact) == 16);
static_assert(offsetof(grasp_sim_grasp_result, normal) == 64);
static_assert(offsetof(grasp_sim_grasp_result, normal_angle) == 112);
static_assert(offsetof(grasp_sim_grasp_result, message) == 128);
static_assert(offsetof(grasp_sim_grasp_result, mass) == 384);
static_assert(sizeof(grasp_sim_grasp_result) == 440);

static_assert(offsetof(grasp_sim_teacher_options, count) == 4);
static_assert(offsetof(grasp_sim_teacher_options, seed) == 8);
static_assert(offsetof(grasp_sim_teacher_options, max_attempts) == 16);
static_assert(offsetof(grasp_sim_teacher_options, reserved) == 20);
static_assert(offsetof(grasp_sim_teacher_options, max_heading) == 24);
static_assert(offsetof(grasp_sim_teacher_options, hand) == 32);
static_assert(offsetof(grasp_sim_teacher_options, cone_share) == 40);
static_assert(offsetof(grasp_sim_teacher_options, yaw_margin) == 48);
static_assert(offsetof(grasp_sim_teacher_options, demo_filter) == 56);
static_assert(offsetof(grasp_sim_teacher_options, demo_filter_user_data) == 64);
static_assert(offsetof(grasp_sim_teacher_options, demo_filter_certain_load) == 72);
static_assert(offsetof(grasp_sim_teacher_options, demo_filter_calls) == 80);
static_assert(offsetof(grasp_sim_teacher_options, reserved2) == 84);
static_assert(sizeof(grasp_sim_teacher_options) == 88);

static_assert(offsetof(grasp_sim_dataset_options, view_count) == 4);
static_assert(offsetof(grasp_sim_dataset_options, demo_stride) == 8);
static_assert(offsetof(grasp_sim_dataset_options, noisy) == 12);
static_assert(offsetof(grasp_sim_dataset_options, position) == 16);
static_assert(offsetof(grasp_sim_dataset_options, seed) == 32);
static_assert(offsetof(grasp_sim_dataset_options, demo_scale) == 40);
static_assert(offsetof(grasp_sim_dataset_options, noise) == 48);
static_assert(offsetof(grasp_sim_dataset_options, camera) == 56);
static_assert(offsetof(grasp_sim_dataset_options, scene) == 64);
static_assert(offsetof(grasp_sim_dataset_options, hand) == 72);
static_assert(offsetof(grasp_sim_dataset_options, progress) == 80);
static_assert(offsetof(grasp_sim_dataset_options, progress_user_data) == 88);
static_assert(offsetof(grasp_sim_dataset_options, threads) == 96);
static_assert(offsetof(grasp_sim_dataset_options, reserved) == 100);
static_assert(offsetof(grasp_sim_dataset_options, demo_filter) == 104);
static_assert(offsetof(grasp_sim_dataset_options, demo_filter_user_data) == 112);
static_assert(offsetof(grasp_sim_dataset_options, demo_filter_certain_load) == 120);
static_assert(offsetof(grasp_sim_dataset_options, demo_filter_calls) == 128);
static_assert(offsetof(grasp_sim_dataset_options, reserved2) == 132);
static_assert(sizeof(grasp_sim_dataset_options) == 136);
