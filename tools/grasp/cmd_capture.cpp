// grasp orient, grasp segment, grasp plugin check: working on one capture from a camera
// driver (the camera_files driver for --cloud and --capture).
#include <cmath>
#include <cstdio>
#include <vector>

#include "camera_rig.h"
#include "cli.h"

int grasp_plugin_check_main(int argc, char** argv);

namespace cli {

namespace {

// p_g in the frame's coordinates: --frame base (default) or camera.
void grasp_point_in_frame(const Args& a, grasp_camera* cam, const grasp_frame& f, double p[3]) {
  parse_point(a.require("--point"), p);
  const std::string frame = a.get("--frame", f.coords == GRASP_COORDS_BASE ? "base" : "camera");
  grasp_camera_info info = GRASP_CAMERA_INFO_INIT;
  check(grasp_camera_describe(cam, &info), "camera describe");
  if (frame == "camera") {
    if (f.coords == GRASP_COORDS_BASE) {  // the frame is in base coordinates: move p there
      const double q[3] = {p[0], p[1], p[2]};
      for (int r = 0; r < 3; ++r)
        p[r] = info.extrinsics[4 * r] * q[0] + info.extrinsics[4 * r + 1] * q[1] + info.extrinsics[4 * r + 2] * q[2] +
               info.extrinsics[4 * r + 3];
    }
  } else if (frame == "base") {
    if (f.coords != GRASP_COORDS_BASE)
      throw UsageError("--frame base needs a camera that knows its extrinsics (this capture is in the camera "
                       "frame; give --extrinsics, or the point with --frame camera)");
  } else {
    throw UsageError("--frame is base or camera");
  }
}

nlohmann::json preprocess_json(const grasp_preprocess_result& r) {
  return {{"measured", r.measured},
          {"removed_table", r.removed_table},
          {"removed_isolation", r.removed_isolation},
          {"removed_outliers", r.removed_outliers},
          {"kept", r.kept},
          {"table_plane", {r.table_plane[0], r.table_plane[1], r.table_plane[2], r.table_plane[3]}},
          {"object_mean", {r.object_mean[0], r.object_mean[1], r.object_mean[2]}},
          {"bbox", {r.bbox[0], r.bbox[1], r.bbox[2], r.bbox[3]}},
          {"truncated", r.truncated != 0},
          {"border_fraction", r.border_fraction},
          {"working_from_frame", std::vector<double>(r.working_from_frame, r.working_from_frame + 16)}};
}


// One line on stderr when the object touches the image border (grasp.h: what to do about it).
void warn_if_truncated(uint32_t truncated, double border_fraction) {
  if (truncated)
    std::fprintf(stderr, "grasp: warning: the object touches the image border (%.0f%% of its box's outline): "
                         "it may be cut, and the result describes the part in view; re-capture with the "
                         "whole object in view\n", border_fraction * 100);
}

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

}  // namespace

int cmd_segment(int argc, char** argv) {
  const Args a(argc, argv, 2, {"--json", "--isolate"},
               with(kCameraFlags, {"--point", "--frame", "--out", "--seed", "--concavity-angle"}));
  const grasp_preprocess_options options = preprocess_options(a);
  auto cam = open_camera(a);
  grasp_frame f = GRASP_FRAME_INIT;
  check(grasp_camera_capture(cam.get(), &f), "capture");
  double p[3];
  const bool has_point = a.has("--point");
  if (has_point) grasp_point_in_frame(a, cam.get(), f, p);
  Ctx ctx = make_context(uint64_t(a.integer("--seed", 1)));
  grasp_preprocess_result r = {};
  r.struct_size = sizeof r;
  std::vector<uint8_t> mask(size_t(f.width) * f.height);
  check(grasp_preprocess(ctx.get(), &f, has_point ? p : nullptr, &options, &r, mask.data()), "preprocessing");
  if (a.has("--out")) check(grasp_frame_write_pcd(&f, mask.data(), a.get("--out").c_str()), "cannot write " + a.get("--out"));
  nlohmann::json j = preprocess_json(r);
  j["frame"] = f.coords == GRASP_COORDS_BASE ? "base" : "camera";
  warn_if_truncated(r.truncated, r.border_fraction);
  if (a.has("--json")) {
    print_json(j);
  } else {
    std::printf("%ux%u frame (%s coordinates), %u points measured\n", f.width, f.height,
                f.coords == GRASP_COORDS_BASE ? "base" : "camera", r.measured);
    std::printf("table: %.4f x %+.4f y %+.4f z %+.4f = 0, %u points removed (with everything below it)\n",
                r.table_plane[0], r.table_plane[1], r.table_plane[2], r.table_plane[3], r.removed_table);
    std::printf("isolation: %u points of other objects removed\noutliers: %u points removed (IQR rule)\n",
                r.removed_isolation, r.removed_outliers);
    std::printf("object: %u points, mean (%.3f, %.3f, %.3f) m, pixels %u..%u × %u..%u\n", r.kept, r.object_mean[0],
                r.object_mean[1], r.object_mean[2], r.bbox[0], r.bbox[2], r.bbox[1], r.bbox[3]);
  }
  return kExitOk;
}

int cmd_orient(int argc, char** argv) {
  const Args a(argc, argv, 2, {"--json", "--isolate"},
               with(kCameraFlags, {"--model", "--point", "--frame", "--arm", "--arm-config", "--seed", "--hand-aperture",
                                   "--hand-friction", "--min-probability"}));
  const std::string model = a.require("--model");
  grasp_orient_options o = GRASP_ORIENT_OPTIONS_INIT;
  o.min_class_probability = min_probability_option(a);
  if (a.has("--hand-friction") && !a.has("--hand-aperture")) throw UsageError("--hand-friction needs --hand-aperture");
  o.hand_aperture = a.number("--hand-aperture", 0.0);
  o.hand_friction = a.number("--hand-friction", 0.0);
  if (a.has("--hand-aperture") && !(o.hand_aperture > 0 && o.hand_aperture < 10))
    throw UsageError("--hand-aperture is the hand's opening in metres, in (0, 10)");
  if (!(o.hand_friction >= 0 && o.hand_friction < 100)) throw UsageError("--hand-friction is a μ in [0, 100)");
  double checked_point[3];
  parse_point(a.require("--point"), checked_point);  // usage errors before any work
  Ctx ctx = make_context(uint64_t(a.integer("--seed", 1)));
  check(grasp_model_load(ctx.get(), model.c_str()), "cannot load " + model);
  auto cam = open_camera(a);
  grasp_frame f = GRASP_FRAME_INIT;
  check(grasp_camera_capture(cam.get(), &f), "capture");
  double p[3];
  grasp_point_in_frame(a, cam.get(), f, p);
  Arm arm;
  if (a.has("--arm")) {
    grasp_arm* h = nullptr;
    const grasp_driver_options drivers = driver_options(a);
    check(grasp_arm_open_v2(a.get("--arm").c_str(), config_argument(a, "--arm-config").c_str(), &drivers, &h),
          "cannot open arm " + a.get("--arm"));
    arm.reset(h);
    o.arm = h;
  }
  grasp_orient_result r = {};
  r.struct_size = sizeof r;
  check(grasp_orient(ctx.get(), &f, p, &o, &r), "orienting");
  std::vector<double> pose(r.pose, r.pose + 16), q(r.q, r.q + r.dof);
  warn_if_truncated(r.truncated, r.border_fraction);
  // A capture taken from far elsewhere than the training camera: one line (the views the
  // model learned from look unlike it; the result may be wrong).
  grasp_camera_geometry trained, capture;
  check(grasp_camera_geometry_init(&trained, sizeof trained), "camera geometry");
  check(grasp_camera_geometry_init(&capture, sizeof capture), "camera geometry");
  check(grasp_ctx_training_camera(ctx.get(), &trained), "training camera");
  std::string camera_note;
  if (trained.source != GRASP_CAMERA_SOURCE_NONE && grasp_measure_camera(ctx.get(), &f, p, &capture) == GRASP_OK)
    camera_note = camera_mismatch(trained, capture);
  if (!camera_note.empty())
    std::fprintf(stderr, "grasp: warning: the capture's camera is unlike the training camera: %s; "
                         "train for this rig (grasp simulate --camera-like CAPTURE)\n", camera_note.c_str());
  if (a.has("--json")) {
    nlohmann::json j = {{"class", r.class_name},
                        {"class_id", r.class_id},
                        {"confidence", r.confidence},
                        {"class_probability", r.class_probability},
                        {"alpha_g", r.alpha_g},
                        {"alpha_t", r.alpha_t},
                        {"demonstration", r.demonstration},
                        {"pose", pose},
                        {"frame", f.coords == GRASP_COORDS_BASE ? "base" : "camera"},
                        {"truncated", r.truncated != 0},
                        {"border_fraction", r.border_fraction},
                        {"camera", camera_json(capture)},
                        {"camera_mismatch", camera_note.empty() ? nlohmann::json(nullptr) : nlohmann::json(camera_note)},
                        {"timing_ns", {{"preprocess", r.ns_preprocess}, {"classify", r.ns_classify},
                                       {"rotation", r.ns_rotation}, {"approach", r.ns_approach},
                                       {"ik", r.ns_ik}, {"total", r.ns_total}}}};
    if (arm) {
      j["ik_status"] = grasp_status_name(r.ik_status);
      j["q"] = q;
    }
    if (o.hand_aperture > 0)
      j["fit"] = {{"fits", r.fits != 0}, {"tried", r.fit_tried}, {"width", r.fit_width}, {"shift", r.fit_shift},
                  {"yaw_deg", r.fit_yaw * 180 / M_PI}};
    print_json(j);
  } else {
    std::printf("class %s (probability %.2f, vote share %.2f), rotation α = %.1f°\n", r.class_name, r.class_probability,
                r.confidence, r.alpha_g * 180 / M_PI);
    std::printf("approach: demonstration %u of the view at %.0f° (rotated by %+.1f°)\n", r.demonstration,
                r.view_alpha * 180 / M_PI, r.alpha_t * 180 / M_PI);
    if (o.hand_aperture > 0) {
      if (r.fits && r.fit_yaw != 0)
        std::printf("fit check: the hand fits with the demonstration turned %+.0f° about the vertical "
                    "(%.1f cm between the plates, shifted %+.1f cm; %u tried)\n",
                    r.fit_yaw * 180 / M_PI, r.fit_width * 100, r.fit_shift * 100, r.fit_tried);
      else if (r.fits)
        std::printf("fit check: the hand fits (%.1f cm between the plates, shifted %+.1f cm; %u tried)\n",
                    r.fit_width * 100, r.fit_shift * 100, r.fit_tried);
      else
        std::printf("fit check: none of the %u tried fits (nearest demonstrations, then turned); "
                    "the nearest is returned\n", r.fit_tried);
    }
    std::printf("hand pose T (%s frame):\n", f.coords == GRASP_COORDS_BASE ? "base" : "camera");
    for (int i = 0; i < 4; ++i)
      std::printf("  %9.5f %9.5f %9.5f %9.5f\n", pose[size_t(4 * i)], pose[size_t(4 * i + 1)], pose[size_t(4 * i + 2)],
                  pose[size_t(4 * i + 3)]);
    if (arm) {
      if (r.ik_status == GRASP_OK) {
        std::printf("joints:");
        for (double x : q) std::printf(" %.4f", x);
        std::printf(" rad\n");
      } else {
        std::printf("joints: unreachable within the arm's limits\n");
      }
    }
    std::printf("time: %.3f ms (preprocess %.3f, classify %.3f, rotation %.3f, approach %.3f, IK %.3f)\n",
                r.ns_total / 1e6, r.ns_preprocess / 1e6, r.ns_classify / 1e6, r.ns_rotation / 1e6,
                r.ns_approach / 1e6, r.ns_ik / 1e6);
  }
  return kExitOk;
}

int cmd_plugin(int argc, char** argv) {
  if (argc < 3 || std::string(argv[2]) != "check") throw UsageError("the plugin command is `grasp plugin check FILE.so`");
  // argv[2] ("check") becomes the program name of the checker.
  return grasp_plugin_check_main(argc - 2, argv + 2);
}

}  // namespace cli
