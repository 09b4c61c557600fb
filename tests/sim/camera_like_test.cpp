// The camera a frame was taken with, through the C ABI: measured from a simulated frame it is
// the simulator's camera (grasp_measure_camera), a simulated camera made like it stands where
// it stood (grasp_sim_camera_like), and datasets and models record the camera they were made
// for (grasp_dataset_*_camera, grasp_ctx_training_camera).
#include <grasp/grasp.h>
#include <grasp/sim.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace {

std::string last_error() { return grasp_error_message(); }

constexpr double kDeg = M_PI / 180;

struct Ctx {
  grasp_ctx* p = nullptr;
  Ctx() { EXPECT_EQ(grasp_ctx_create(&p, GRASP_API_VERSION, nullptr), GRASP_OK); }
  ~Ctx() { grasp_ctx_destroy(p); }
};

// A RealSense-like camera (the captures of data/: 616 px, 0.30 m over the table, 28° down)
// looking at an object at (0.6, 0).
grasp_sim_camera realsense_like() {
  grasp_sim_camera c = GRASP_SIM_CAMERA_INIT;
  c.fx = 616.37;
  c.fy = 616.20;
  c.cx = 310.26;
  c.cy = 236.60;
  c.baseline = 0.05;
  c.min_depth = 0.1;
  const double eye[3] = {0.6 - 0.47, 0.03, 0.30}, target[3] = {0.6, 0.0, 0.05};
  EXPECT_EQ(grasp_sim_camera_look_at(&c, eye, target), GRASP_OK) << last_error();
  return c;
}

double pitch_of(const grasp_sim_camera& c) { return std::asin(-c.pose[10]); }  // optical z · base z

struct Rendered {
  std::vector<float> xyz;
  std::vector<uint8_t> rgb;
  grasp_frame frame = GRASP_FRAME_INIT;
};

Rendered render(const grasp_sim_camera& camera, const char* object, uint64_t seed) {
  grasp_sim_object* o = nullptr;
  EXPECT_EQ(grasp_sim_object_create_builtin(&o, object), GRASP_OK) << last_error();
  grasp_sim_scene* s = nullptr;
  EXPECT_EQ(grasp_sim_scene_create(&s, nullptr), GRASP_OK) << last_error();
  EXPECT_EQ(grasp_sim_scene_set_camera(s, &camera), GRASP_OK) << last_error();
  EXPECT_EQ(grasp_sim_scene_set_object(s, o, 0.6, 0.0, 0.3), GRASP_OK) << last_error();
  Rendered r;
  r.xyz.resize(size_t(camera.width) * camera.height * 3);
  r.rgb.resize(size_t(camera.width) * camera.height * 3);
  grasp_sim_image img = GRASP_SIM_IMAGE_INIT;
  img.width = camera.width;
  img.height = camera.height;
  img.xyz = r.xyz.data();
  img.rgb = r.rgb.data();
  grasp_sim_noise noise = GRASP_SIM_NOISE_INIT;
  EXPECT_EQ(grasp_sim_render(s, &noise, seed, &img, &r.frame), GRASP_OK) << last_error();
  grasp_sim_scene_destroy(s);
  grasp_sim_object_destroy(o);
  return r;
}

}  // namespace

TEST(CameraGeometry, MeasuredFromASimulatedFrameIsTheSimulatorsCamera) {
  const grasp_sim_camera truth = realsense_like();
  for (const char* object : {"mug", "coffee_can", "box"}) {
    const Rendered r = render(truth, object, 5);
    Ctx ctx;
    grasp_camera_geometry g;
    ASSERT_EQ(grasp_camera_geometry_init(&g, sizeof g), GRASP_OK);
    ASSERT_EQ(grasp_measure_camera(ctx.p, &r.frame, nullptr, &g), GRASP_OK) << object << ": " << last_error();
    EXPECT_NEAR(g.fx, truth.fx, 0.01 * truth.fx) << object;
    EXPECT_NEAR(g.fy, truth.fy, 0.01 * truth.fy) << object;
    EXPECT_NEAR(g.cx, truth.cx, 0.01 * truth.fx) << object;
    EXPECT_NEAR(g.cy, truth.cy, 0.01 * truth.fy) << object;
    EXPECT_NEAR(g.height_above_table, truth.pose[11], 0.01) << object;
    EXPECT_NEAR(g.pitch, pitch_of(truth), 1 * kDeg) << object;
    EXPECT_NEAR(g.roll, 0, 1 * kDeg) << object;
    for (int i : {3, 7, 11}) EXPECT_NEAR(g.camera_pose[i], truth.pose[i], 0.01) << object;
    std::printf("%-10s fx %.2f fy %.2f cx %.2f cy %.2f rms %.3f px height %.4f m pitch %.2f deg (true %.2f) roll %.2f deg\n",
                object, g.fx, g.fy, g.cx, g.cy, g.reprojection_rms, g.height_above_table, g.pitch / kDeg,
                pitch_of(truth) / kDeg, g.roll / kDeg);

    // A simulated camera made like the measurement stands where the true one stood, to the
    // offset of the visible surface's mean from the object's axis (the box's front face is
    // 7 cm from its axis).
    grasp_sim_camera like = GRASP_SIM_CAMERA_INIT;
    ASSERT_EQ(grasp_sim_camera_like(&g, nullptr, nullptr, &like), GRASP_OK) << last_error();
    EXPECT_EQ(like.width, 640u);
    EXPECT_NEAR(like.fx, g.fx, 1e-9);
    EXPECT_NEAR(like.pose[11], truth.pose[11], 0.01) << object;
    EXPECT_NEAR(pitch_of(like), pitch_of(truth), 1 * kDeg) << object;
    EXPECT_NEAR(std::hypot(like.pose[3] - truth.pose[3], like.pose[7] - truth.pose[7]), 0, 0.09) << object;
    EXPECT_EQ(like.baseline, 0.12);  // kept from the input (GRASP_SIM_CAMERA_INIT's)
    EXPECT_LT(like.min_depth, g.min_depth);
    EXPECT_GT(like.max_depth, g.max_depth);
  }
}

TEST(CameraGeometry, FramesThatAreNoSingleCameraAreRefused) {
  Ctx ctx;
  const Rendered r = render(realsense_like(), "mug", 2);
  grasp_camera_geometry g;
  ASSERT_EQ(grasp_camera_geometry_init(&g, sizeof g), GRASP_OK);
  // Points moved to other pixels: no projection maps them to where they are.
  std::vector<float> scrambled = r.xyz;
  const size_t n = scrambled.size() / 3;
  for (size_t i = 0; i < n; i += 2) {
    const size_t j = (i * 7919 + 13) % n;
    for (int k = 0; k < 3; ++k) std::swap(scrambled[3 * i + size_t(k)], scrambled[3 * j + size_t(k)]);
  }
  grasp_frame f = r.frame;
  f.xyz = scrambled.data();
  EXPECT_EQ(grasp_measure_camera(ctx.p, &f, nullptr, &g), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(last_error().find("do not fit"), std::string::npos) << last_error();
  EXPECT_EQ(g.source, uint32_t(GRASP_CAMERA_SOURCE_NONE));  // untouched
  // Too few points.
  std::vector<float> sparse(r.xyz.size(), NAN);
  for (size_t i = 0; i < 50; ++i)
    for (int k = 0; k < 3; ++k) sparse[3 * (i * 997) + size_t(k)] = r.xyz[3 * (i * 997) + size_t(k)];
  f.xyz = sparse.data();
  EXPECT_EQ(grasp_measure_camera(ctx.p, &f, nullptr, &g), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(last_error().find("at least 100"), std::string::npos) << last_error();
  EXPECT_EQ(grasp_measure_camera(nullptr, &r.frame, nullptr, &g), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_measure_camera(ctx.p, &r.frame, nullptr, nullptr), GRASP_E_INVALID_ARGUMENT);
  // A camera like an unknown one.
  grasp_sim_camera like = GRASP_SIM_CAMERA_INIT;
  EXPECT_EQ(grasp_sim_camera_like(&g, nullptr, nullptr, &like), GRASP_E_INVALID_ARGUMENT);
}

TEST(CameraGeometry, DatasetsAndModelsRecordTheirCamera) {
  grasp_sim_object* mug = nullptr;
  grasp_sim_object* can = nullptr;
  ASSERT_EQ(grasp_sim_object_create_builtin(&mug, "mug"), GRASP_OK);
  ASSERT_EQ(grasp_sim_object_create_builtin(&can, "coffee_can"), GRASP_OK);
  const grasp_sim_object* objects[2] = {mug, can};
  const grasp_sim_camera camera = realsense_like();
  grasp_sim_dataset_options o = GRASP_SIM_DATASET_OPTIONS_INIT;
  o.view_count = 6;
  o.demo_stride = 2;
  o.demo_scale = 0.05;
  o.camera = &camera;
  grasp_dataset* ds = nullptr;
  ASSERT_EQ(grasp_dataset_create(&ds), GRASP_OK);
  ASSERT_EQ(grasp_sim_generate_dataset(ds, objects, nullptr, 2, &o, nullptr, nullptr), GRASP_OK) << last_error();
  grasp_sim_object_destroy(mug);
  grasp_sim_object_destroy(can);

  grasp_camera_geometry given;
  ASSERT_EQ(grasp_camera_geometry_init(&given, sizeof given), GRASP_OK);
  ASSERT_EQ(grasp_dataset_get_camera(ds, &given), GRASP_OK) << last_error();
  EXPECT_EQ(given.source, uint32_t(GRASP_CAMERA_SOURCE_GIVEN));
  EXPECT_EQ(given.fx, camera.fx);
  EXPECT_NEAR(given.height_above_table, camera.pose[11], 1e-12);
  EXPECT_NEAR(given.pitch, pitch_of(camera), 1e-12);
  EXPECT_EQ(given.camera_pose[0], 1);  // a record keeps no frame-specific fields: identity
  EXPECT_EQ(given.camera_pose[3], 0);

  // Saved and loaded with the dataset.
  const std::string folder = ::testing::TempDir() + "/camera_like_dataset";
  ASSERT_EQ(grasp_dataset_save(ds, folder.c_str()), GRASP_OK) << last_error();
  grasp_dataset* loaded = nullptr;
  ASSERT_EQ(grasp_dataset_load(folder.c_str(), &loaded), GRASP_OK) << last_error();
  grasp_camera_geometry back;
  ASSERT_EQ(grasp_camera_geometry_init(&back, sizeof back), GRASP_OK);
  ASSERT_EQ(grasp_dataset_get_camera(loaded, &back), GRASP_OK);
  EXPECT_EQ(back.source, given.source);
  EXPECT_EQ(back.fx, given.fx);
  EXPECT_EQ(back.pitch, given.pitch);
  for (int i = 0; i < 16; ++i) EXPECT_EQ(back.camera_in_object[i], given.camera_in_object[i]) << i;

  // A model trained on it records it; one trained without it measures the views.
  Ctx ctx;
  ASSERT_EQ(grasp_train(ctx.p, loaded, nullptr, nullptr, nullptr), GRASP_OK) << last_error();
  grasp_camera_geometry trained;
  ASSERT_EQ(grasp_camera_geometry_init(&trained, sizeof trained), GRASP_OK);
  ASSERT_EQ(grasp_ctx_training_camera(ctx.p, &trained), GRASP_OK) << last_error();
  EXPECT_EQ(trained.source, uint32_t(GRASP_CAMERA_SOURCE_GIVEN));
  EXPECT_EQ(trained.fx, given.fx);
  ASSERT_EQ(grasp_dataset_set_camera(loaded, nullptr), GRASP_OK);
  Ctx measured_ctx;
  ASSERT_EQ(grasp_train(measured_ctx.p, loaded, nullptr, nullptr, nullptr), GRASP_OK) << last_error();
  grasp_camera_geometry measured;
  ASSERT_EQ(grasp_camera_geometry_init(&measured, sizeof measured), GRASP_OK);
  ASSERT_EQ(grasp_ctx_training_camera(measured_ctx.p, &measured), GRASP_OK);
  EXPECT_EQ(measured.source, uint32_t(GRASP_CAMERA_SOURCE_MEASURED));
  EXPECT_NEAR(measured.fx, camera.fx, 0.01 * camera.fx);
  EXPECT_NEAR(measured.height_above_table, given.height_above_table, 0.01);
  EXPECT_NEAR(measured.pitch, given.pitch, 1 * kDeg);
  // Model files keep it.
  const std::string path = ::testing::TempDir() + "/camera_like.grasp";
  ASSERT_EQ(grasp_model_save(measured_ctx.p, path.c_str()), GRASP_OK) << last_error();
  Ctx reloaded;
  ASSERT_EQ(grasp_model_load(reloaded.p, path.c_str()), GRASP_OK) << last_error();
  grasp_camera_geometry from_file;
  ASSERT_EQ(grasp_camera_geometry_init(&from_file, sizeof from_file), GRASP_OK);
  ASSERT_EQ(grasp_ctx_training_camera(reloaded.p, &from_file), GRASP_OK);
  EXPECT_EQ(from_file.source, measured.source);
  EXPECT_EQ(from_file.fx, measured.fx);
  EXPECT_EQ(from_file.pitch, measured.pitch);
  std::remove(path.c_str());

  // Bad records are refused and change nothing.
  grasp_camera_geometry bad = given;
  bad.source = 7;
  EXPECT_EQ(grasp_dataset_set_camera(loaded, &bad), GRASP_E_INVALID_ARGUMENT);
  bad = given;
  bad.fx = -1;
  EXPECT_EQ(grasp_dataset_set_camera(loaded, &bad), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(last_error().find("fx"), std::string::npos) << last_error();
  bad = given;
  bad.camera_in_object[0] = 2;  // not a rotation
  EXPECT_EQ(grasp_dataset_set_camera(loaded, &bad), GRASP_E_INVALID_ARGUMENT);
  ASSERT_EQ(grasp_dataset_get_camera(loaded, &back), GRASP_OK);
  EXPECT_EQ(back.source, uint32_t(GRASP_CAMERA_SOURCE_NONE));
  Ctx untrained;
  EXPECT_EQ(grasp_ctx_training_camera(untrained.p, &back), GRASP_E_NOT_TRAINED);
  grasp_dataset_destroy(loaded);
  grasp_dataset_destroy(ds);
}
