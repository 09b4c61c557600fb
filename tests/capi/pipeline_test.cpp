// Training, orienting, preprocessing and model files through the C ABI alone.
// Scenes are height maps seen straight from above (orthographic): every pixel is a point of the
// table (z = 0) or of the top of an object footprint — enough geometry to train on.
#include <grasp/grasp.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "height_map_scenes.h"

namespace {

using namespace grasp_test;

std::string err() { return grasp_error_message(); }

}  // namespace

TEST(Pipeline, TrainOrientSaveLoad) {
  Ctx c;
  Ds d;
  ASSERT_EQ(fill(d.ds), GRASP_OK) << grasp_error_message();
  grasp_model_info info = {};
  info.struct_size = sizeof info;
  ASSERT_EQ(grasp_ctx_model_info(c.ctx, &info), GRASP_OK);
  EXPECT_EQ(info.trained, 0u);
  grasp_orient_result r = {};
  r.struct_size = sizeof r;
  Scene probe(kShapes[0], 1.0);
  const double gp[3] = {0.6, 0.0, 0.04};
  EXPECT_EQ(grasp_orient(c.ctx, &probe.frame, gp, nullptr, &r), GRASP_E_NOT_TRAINED);

  int calls = 0;
  auto progress = [](int stage, double fraction, void* user) {
    EXPECT_GE(stage, GRASP_STAGE_VIEWS);
    EXPECT_LE(stage, GRASP_STAGE_DEMONSTRATIONS);
    EXPECT_GE(fraction, 0.0);
    EXPECT_LE(fraction, 1.0);
    ++*static_cast<int*>(user);
    return 0;
  };
  ASSERT_EQ(grasp_train(c.ctx, d.ds, nullptr, progress, &calls), GRASP_OK) << err();
  EXPECT_GT(calls, 36);
  ASSERT_EQ(grasp_ctx_model_info(c.ctx, &info), GRASP_OK);
  EXPECT_EQ(info.trained, 1u);
  EXPECT_EQ(info.classes, 3u);
  EXPECT_EQ(info.views, 36u);
  EXPECT_EQ(info.demonstrations, 144u);
  EXPECT_EQ(info.grid_size, 50u);
  EXPECT_GE(info.cv_accuracy, 0.9);

  // Every shape at an off-grid rotation is recognised.
  for (const Shape& s : kShapes) {
    Scene scene(s, 0.4);
    const double p[3] = {0.6, 0.0, s.height};
    ASSERT_EQ(grasp_orient(c.ctx, &scene.frame, p, nullptr, &r), GRASP_OK) << err();
    EXPECT_STREQ(r.class_name, s.name);
    EXPECT_GT(r.confidence, 0.0);
    EXPECT_GT(r.kept_points, 100u);
    EXPECT_GE(r.candidate_count, 1u);
    EXPECT_LE(r.ns_preprocess, r.ns_total);
    EXPECT_DOUBLE_EQ(r.pose[3], r.demonstrated_position[0]);
    EXPECT_DOUBLE_EQ(r.grasp_point[2], p[2]);
    EXPECT_DOUBLE_EQ(r.pose[15], 1.0);
    // R_g is a rotation.
    double det = r.rotation[0] * (r.rotation[4] * r.rotation[8] - r.rotation[5] * r.rotation[7]) -
                 r.rotation[1] * (r.rotation[3] * r.rotation[8] - r.rotation[5] * r.rotation[6]) +
                 r.rotation[2] * (r.rotation[3] * r.rotation[7] - r.rotation[4] * r.rotation[6]);
    EXPECT_NEAR(det, 1.0, 1e-9);
  }

  const std::string path = testing::TempDir() + "/capi_pipeline.graspmodel";
  ASSERT_EQ(grasp_model_save(c.ctx, path.c_str()), GRASP_OK) << err();
  Ctx other;
  ASSERT_EQ(grasp_model_load(other.ctx, path.c_str()), GRASP_OK) << err();
  grasp_orient_result r2 = {};
  r2.struct_size = sizeof r2;
  Scene scene(kShapes[0], 2.0);
  ASSERT_EQ(grasp_orient(c.ctx, &scene.frame, gp, nullptr, &r), GRASP_OK);
  ASSERT_EQ(grasp_orient(other.ctx, &scene.frame, gp, nullptr, &r2), GRASP_OK);
  EXPECT_EQ(r.class_id, r2.class_id);
  EXPECT_EQ(r.alpha_g, r2.alpha_g);
  EXPECT_EQ(r.demonstration, r2.demonstration);
  EXPECT_EQ(0, std::memcmp(r.pose, r2.pose, sizeof r.pose));

  // A corrupted file is refused and the context keeps its model.
  {
    FILE* f = std::fopen(path.c_str(), "r+b");
    ASSERT_NE(f, nullptr);
    std::fseek(f, 100, SEEK_SET);
    std::fputc(0x55, f);
    std::fclose(f);
  }
  EXPECT_EQ(grasp_model_load(other.ctx, path.c_str()), GRASP_E_CORRUPT);
  EXPECT_NE(err().find("checksum"), std::string::npos) << err();
  EXPECT_EQ(grasp_orient(other.ctx, &scene.frame, gp, nullptr, &r2), GRASP_OK);
  EXPECT_EQ(grasp_model_load(other.ctx, (path + ".missing").c_str()), GRASP_E_IO);
  std::remove(path.c_str());

  const char* name = nullptr;
  ASSERT_EQ(grasp_ctx_class_name(c.ctx, 2, &name), GRASP_OK);
  EXPECT_STREQ(name, "drum");
  EXPECT_EQ(grasp_ctx_class_name(c.ctx, 3, &name), GRASP_E_INVALID_ARGUMENT);
}

// 8 threads orient on one trained context, each over the same mixed list of frames — valid
// scenes in base and sensor coordinates, a strided window, frames with NaN holes, and invalid
// ones (all NaN, a grasp point in the air, a bad stride) — and every call gives exactly what
// the sequential run gave: the same status, message and result. Run under TSan by test-tsan.
TEST(Pipeline, ConcurrentOrientOnOneContextMatchesSequential) {
  Ctx c;
  Ds d;
  ASSERT_EQ(fill(d.ds), GRASP_OK) << grasp_error_message();
  ASSERT_EQ(grasp_train(c.ctx, d.ds, nullptr, nullptr, nullptr), GRASP_OK) << err();
  struct Case {
    Scene scene;
    std::array<double, 3> point;
  };
  std::vector<Case> cases;
  for (int i = 0; i < 6; ++i) cases.push_back({Scene(kShapes[i % 3], 0.3 + i), {0.6, 0.0, kShapes[i % 3].height}});
  cases.push_back({Scene(kShapes[0], 1.0), {0.6, 0.0, 0.04}});
  cases.back().scene.frame.coords = GRASP_COORDS_SENSOR;
  cases.push_back({Scene(kShapes[1], 2.0), {0.6, 0.0, 0.12}});
  cases.back().scene.frame.width = kW - 20;  // a window: stride larger than a row
  cases.back().scene.frame.xyz_stride = size_t(kW) * 12;
  cases.push_back({Scene(kShapes[2], 0.7), {0.6, 0.0, 0.08}});
  for (size_t k = 0; k < cases.back().scene.xyz.size(); k += 33) cases.back().scene.xyz[k] = NAN;
  cases.push_back({Scene(kShapes[0], 0.0), {0.6, 0.0, 0.04}});
  std::fill(cases.back().scene.xyz.begin(), cases.back().scene.xyz.end(), NAN);  // nothing measured
  cases.push_back({Scene(kShapes[1], 0.0), {0.6, 0.0, 0.9}});                    // nothing near p_g
  cases.push_back({Scene(kShapes[2], 0.0), {0.6, 0.0, 0.08}});
  cases.back().scene.frame.xyz_stride = 8;  // smaller than a row
  cases.push_back({Scene(kShapes[0], 0.0), {NAN, 0.0, 0.0}});

  struct Outcome {
    int status;
    std::string message;
    grasp_orient_result result;
  };
  auto run = [&](const Case& k) {
    Outcome o{};
    o.result.struct_size = sizeof o.result;
    o.status = grasp_orient(c.ctx, &k.scene.frame, k.point.data(), nullptr, &o.result);
    if (o.status != GRASP_OK) o.message = grasp_error_message();
    return o;
  };
  auto same = [](const Outcome& x, const Outcome& y) {
    return x.status == y.status && x.message == y.message && x.result.class_id == y.result.class_id &&
           x.result.alpha_g == y.result.alpha_g && x.result.demonstration == y.result.demonstration &&
           x.result.kept_points == y.result.kept_points &&
           std::memcmp(x.result.pose, y.result.pose, sizeof x.result.pose) == 0;
  };
  std::vector<Outcome> expected;
  int failures = 0;
  for (const Case& k : cases) {
    expected.push_back(run(k));
    failures += expected.back().status != GRASP_OK;
  }
  ASSERT_EQ(failures, 4);  // the four invalid cases, and only those
  constexpr int kThreads = 8;
  std::vector<std::thread> threads;
  std::vector<int> mismatches(kThreads, 0);
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      for (int rep = 0; rep < 3; ++rep)
        for (size_t n = 0; n < cases.size(); ++n) {
          const size_t i = (n + size_t(t)) % cases.size();  // threads start at different cases
          if (!same(run(cases[i]), expected[i])) ++mismatches[size_t(t)];
        }
    });
  for (auto& th : threads) th.join();
  for (int m : mismatches) EXPECT_EQ(m, 0);
}

// Training one context while other threads orient on another, and saving a model while
// orienting on it (grasp.h: save may overlap orient calls): no interference.
TEST(Pipeline, TrainingOneContextWhileAnotherOrients) {
  Ctx busy, serving;
  Ds d;
  ASSERT_EQ(fill(d.ds), GRASP_OK) << grasp_error_message();
  grasp_train_options fast = GRASP_TRAIN_OPTIONS_INIT;
  fast.svm_select = 0;
  ASSERT_EQ(grasp_train(serving.ctx, d.ds, &fast, nullptr, nullptr), GRASP_OK) << err();
  Scene scene(kShapes[1], 0.9);
  const double gp[3] = {0.6, 0.0, 0.12};
  grasp_orient_result expected = {};
  expected.struct_size = sizeof expected;
  ASSERT_EQ(grasp_orient(serving.ctx, &scene.frame, gp, nullptr, &expected), GRASP_OK) << err();
  std::atomic<bool> training{true};
  std::atomic<int> mismatches{0}, calls{0};
  std::vector<std::thread> orienters;
  for (int t = 0; t < 3; ++t)
    orienters.emplace_back([&] {
      do {
        grasp_orient_result r = {};
        r.struct_size = sizeof r;
        if (grasp_orient(serving.ctx, &scene.frame, gp, nullptr, &r) != GRASP_OK || r.class_id != expected.class_id ||
            std::memcmp(r.pose, expected.pose, sizeof r.pose) != 0)
          ++mismatches;
        ++calls;
      } while (training.load());
    });
  const std::string path = testing::TempDir() + "/pipeline_concurrent_save.graspmodel";
  std::thread saver([&] {
    if (grasp_model_save(serving.ctx, path.c_str()) != GRASP_OK) ++mismatches;
  });
  const int rc = grasp_train(busy.ctx, d.ds, &fast, nullptr, nullptr);
  saver.join();
  training = false;
  for (auto& th : orienters) th.join();
  ASSERT_EQ(rc, GRASP_OK) << err();
  EXPECT_EQ(mismatches.load(), 0);
  EXPECT_GE(calls.load(), 3);
  // Both contexts hold the same model (same data, options and seed).
  grasp_orient_result r = {};
  r.struct_size = sizeof r;
  ASSERT_EQ(grasp_orient(busy.ctx, &scene.frame, gp, nullptr, &r), GRASP_OK) << err();
  EXPECT_EQ(0, std::memcmp(r.pose, expected.pose, sizeof r.pose));
  Ctx loaded;
  ASSERT_EQ(grasp_model_load(loaded.ctx, path.c_str()), GRASP_OK) << err();
  std::remove(path.c_str());
}

TEST(Pipeline, PreprocessReportsTheTableAndTheMask) {
  Ctx c;
  Scene scene(kShapes[1], 0.0);
  grasp_preprocess_result r = {};
  r.struct_size = sizeof r;
  std::vector<uint8_t> mask(kW * kH, 7);
  ASSERT_EQ(grasp_preprocess(c.ctx, &scene.frame, nullptr, nullptr, &r, mask.data()), GRASP_OK) << err();
  EXPECT_NEAR(r.table_plane[2], 1.0, 1e-9);
  EXPECT_NEAR(r.table_plane[3], 0.0, 1e-6);
  // A 6 × 6 cm tower at 2 mm per pixel: 30 × 30 top pixels (±1 row/column on the edges).
  EXPECT_NEAR(double(r.kept), 900.0, 70.0);
  EXPECT_EQ(r.measured, kW * kH);
  EXPECT_EQ(r.measured, r.removed_table + r.removed_isolation + r.removed_outliers + r.kept);
  size_t ones = 0;
  for (uint8_t m : mask) {
    ASSERT_TRUE(m == 0 || m == 1);
    ones += m;
  }
  EXPECT_EQ(ones, r.kept);
  EXPECT_NEAR(r.object_mean[0], 0.6, 0.003);
  EXPECT_NEAR(r.object_mean[2], 0.12, 1e-6);
  EXPECT_EQ(r.working_from_frame[0], 1.0);

  // Bad options and arguments.
  grasp_preprocess_options o;
  ASSERT_EQ(grasp_preprocess_options_init(&o, sizeof o), GRASP_OK);
  o.iqr_step = -1;
  EXPECT_EQ(grasp_preprocess(c.ctx, &scene.frame, nullptr, &o, &r, nullptr), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(err().find("iqr_step"), std::string::npos) << err();
  // The concavity cut (API minor 15): off by default, its options checked.
  ASSERT_EQ(grasp_preprocess_options_init(&o, sizeof o), GRASP_OK);
  EXPECT_EQ(o.concavity_angle, 0.0);
  EXPECT_EQ(o.normal_radius, 5u);
  o.concavity_angle = -0.1;
  EXPECT_EQ(grasp_preprocess(c.ctx, &scene.frame, nullptr, &o, &r, nullptr), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(err().find("concavity_angle must be in [0, π)"), std::string::npos) << err();
  o.concavity_angle = GRASP_CLUTTER_CONCAVITY_ANGLE;
  o.normal_radius = 0;
  EXPECT_EQ(grasp_preprocess(c.ctx, &scene.frame, nullptr, &o, &r, nullptr), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(err().find("normal_radius must be in 1..16"), std::string::npos) << err();
  // With the cut, a single box keeps what it keeps without (a convex object has no concave fold).
  o.normal_radius = 5;
  grasp_preprocess_result cut = {};
  cut.struct_size = sizeof cut;
  ASSERT_EQ(grasp_preprocess(c.ctx, &scene.frame, nullptr, &o, &cut, nullptr), GRASP_OK) << err();
  EXPECT_NEAR(double(cut.kept), double(r.kept), 0.03 * double(r.kept));
  // A caller built before API minor 15 passes the struct without the cut's fields: no cut.
  grasp_preprocess_options before = {};
  ASSERT_EQ(grasp_preprocess_options_init(&before, uint32_t(offsetof(grasp_preprocess_options, concavity_angle))),
            GRASP_OK);
  before.normal_radius = 0;  // beyond its struct_size: not read
  grasp_preprocess_result old = {};
  old.struct_size = sizeof old;
  ASSERT_EQ(grasp_preprocess(c.ctx, &scene.frame, nullptr, &before, &old, nullptr), GRASP_OK) << err();
  EXPECT_EQ(old.kept, r.kept);
  o.iqr_step = -1;
  EXPECT_EQ(grasp_preprocess(nullptr, &scene.frame, nullptr, nullptr, &r, nullptr), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_preprocess(c.ctx, nullptr, nullptr, nullptr, &r, nullptr), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_preprocess(c.ctx, &scene.frame, nullptr, nullptr, nullptr, nullptr), GRASP_E_INVALID_ARGUMENT);
  const double far_point[3] = {0.6, 0.0, 0.9};
  const uint32_t kept_before = r.kept;
  EXPECT_EQ(grasp_preprocess(c.ctx, &scene.frame, far_point, nullptr, &r, nullptr), GRASP_E_NO_OBJECT);
  EXPECT_EQ(r.kept, kept_before);  // untouched on error
  const double nan_point[3] = {NAN, 0, 0};
  EXPECT_EQ(grasp_preprocess(c.ctx, &scene.frame, nan_point, nullptr, &r, nullptr), GRASP_E_INVALID_ARGUMENT);
  // An all-NaN frame has no table.
  std::vector<float> nan(kW * kH * 3, NAN);
  grasp_frame empty = scene.frame;
  empty.xyz = nan.data();
  EXPECT_EQ(grasp_preprocess(c.ctx, &empty, nullptr, nullptr, &r, nullptr), GRASP_E_NO_OBJECT);
}

// What isolation finds near a grasp point on a bare table can be a sliver of noise: below the
// smallest object (points, height above the table, pixels each way) there is no object, a
// status the caller branches on — not a confident grasp of nothing.
TEST(Pipeline, ASliverIsNoObject) {
  Ctx c;
  ASSERT_EQ(train_fixed(c.ctx), GRASP_OK) << err();
  grasp_preprocess_result pr = {};
  pr.struct_size = sizeof pr;
  grasp_orient_result r = {};
  r.struct_size = sizeof r;
  // 1.5 cm high (above ε_T = 1 cm, so not table), 20 × 5 cm: lower than 2.5 cm.
  const Shape low = {"low", 0.20, 0.05, 0.015, false, false};
  Scene flat(low, 0.3);
  const double on_it[3] = {0.6, 0.0, 0.015};
  EXPECT_EQ(grasp_preprocess(c.ctx, &flat.frame, on_it, nullptr, &pr, nullptr), GRASP_E_NO_OBJECT);
  EXPECT_NE(err().find("too small to be one"), std::string::npos) << err();
  EXPECT_NE(err().find("0.015 m above the table"), std::string::npos) << err();
  EXPECT_EQ(grasp_orient(c.ctx, &flat.frame, on_it, nullptr, &r), GRASP_E_NO_OBJECT);
  EXPECT_EQ(r.class_name, nullptr);  // untouched
  // 5 cm high but 8 mm (4 pixels) wide.
  const Shape thin = {"thin", 0.10, 0.008, 0.05, false, false};
  Scene strip(thin, 0.0);
  const double on_strip[3] = {0.6, 0.0, 0.05};
  EXPECT_EQ(grasp_preprocess(c.ctx, &strip.frame, on_strip, nullptr, &pr, nullptr), GRASP_E_NO_OBJECT);
  EXPECT_NE(err().find("pixel box"), std::string::npos) << err();
  // The limits are options: lowered, both are objects.
  grasp_preprocess_options o;
  ASSERT_EQ(grasp_preprocess_options_init(&o, sizeof o), GRASP_OK);
  EXPECT_EQ(o.min_object_height, 0.025);
  EXPECT_EQ(o.min_object_pixels, 8u);
  o.min_object_height = 0.01;
  ASSERT_EQ(grasp_preprocess(c.ctx, &flat.frame, on_it, &o, &pr, nullptr), GRASP_OK) << err();
  o.min_object_pixels = 3;
  ASSERT_EQ(grasp_preprocess(c.ctx, &strip.frame, on_strip, &o, &pr, nullptr), GRASP_OK) << err();
  // An API minor 4 options struct (72 bytes) gets the defaults for the limits it does not know.
  grasp_preprocess_options minor4 = o;
  minor4.struct_size = 72;
  EXPECT_EQ(grasp_preprocess(c.ctx, &flat.frame, on_it, &minor4, &pr, nullptr), GRASP_E_NO_OBJECT);
  o.min_object_pixels = 0;
  EXPECT_EQ(grasp_preprocess(c.ctx, &flat.frame, on_it, &o, &pr, nullptr), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(err().find("min_object_pixels"), std::string::npos) << err();
  // A real object of the trained set still is one.
  Scene tower(kShapes[1], 0.0);
  const double on_tower[3] = {0.6, 0.0, 0.12};
  EXPECT_EQ(grasp_orient(c.ctx, &tower.frame, on_tower, nullptr, &r), GRASP_OK) << err();
}

// An object cut by the image border is reported, with the share of its box's outline on the
// border; the result is still computed.
TEST(Pipeline, AnObjectCutByTheImageBorderIsTruncated) {
  Ctx c;
  ASSERT_EQ(train_fixed(c.ctx), GRASP_OK) << err();
  Scene scene(kShapes[1], 0.0);  // a 6 × 6 cm tower at columns 85..115, rows 60..90
  const double p[3] = {0.6, -0.01, 0.12};
  grasp_preprocess_result pr = {};
  pr.struct_size = sizeof pr;
  grasp_orient_result r = {};
  r.struct_size = sizeof r;
  ASSERT_EQ(grasp_preprocess(c.ctx, &scene.frame, p, nullptr, &pr, nullptr), GRASP_OK) << err();
  EXPECT_EQ(pr.truncated, 0u);
  EXPECT_EQ(pr.border_fraction, 0.0);
  ASSERT_EQ(grasp_orient(c.ctx, &scene.frame, p, nullptr, &r), GRASP_OK) << err();
  EXPECT_EQ(r.truncated, 0u);
  // The same pixels, the image cut at column 100: the tower's right half is outside.
  grasp_frame cut = scene.frame;
  cut.width = 100;
  cut.xyz_stride = size_t(kW) * 3 * sizeof(float);
  ASSERT_EQ(grasp_preprocess(c.ctx, &cut, p, nullptr, &pr, nullptr), GRASP_OK) << err();
  EXPECT_EQ(pr.truncated, 1u);
  EXPECT_EQ(pr.bbox[2], 99u);
  const double bw = pr.bbox[2] - pr.bbox[0] + 1, bh = pr.bbox[3] - pr.bbox[1] + 1;
  EXPECT_DOUBLE_EQ(pr.border_fraction, bh / (2 * (bw + bh)));
  ASSERT_EQ(grasp_orient(c.ctx, &cut, p, nullptr, &r), GRASP_OK) << err();
  EXPECT_EQ(r.truncated, 1u);
  EXPECT_DOUBLE_EQ(r.border_fraction, pr.border_fraction);
  // An API minor 4 result (912 bytes) gets nothing past fit_yaw.
  grasp_orient_result minor4;
  std::memset(&minor4, 0xAB, sizeof minor4);
  minor4.struct_size = 912;
  ASSERT_EQ(grasp_orient(c.ctx, &cut, p, nullptr, &minor4), GRASP_OK) << err();
  const auto* past = reinterpret_cast<const unsigned char*>(&minor4) + 912;
  for (size_t k = 0; k < sizeof minor4 - 912; ++k) EXPECT_EQ(past[k], 0xAB) << k;
}

TEST(Pipeline, TrainAndOrientRejectBadArguments) {
  Ctx c;
  Ds d;
  EXPECT_EQ(grasp_train(nullptr, d.ds, nullptr, nullptr, nullptr), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_train(c.ctx, nullptr, nullptr, nullptr, nullptr), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_train(c.ctx, d.ds, nullptr, nullptr, nullptr), GRASP_E_INVALID_ARGUMENT);  // empty
  EXPECT_NE(err().find("no views"), std::string::npos) << err();
  ASSERT_EQ(fill(d.ds), GRASP_OK) << grasp_error_message();
  grasp_train_options o;
  ASSERT_EQ(grasp_train_options_init(&o, sizeof o), GRASP_OK);
  const grasp_train_options macro = GRASP_TRAIN_OPTIONS_INIT;
  EXPECT_EQ(0, std::memcmp(&o, &macro, sizeof o));
  o.grid_size = 0;
  EXPECT_EQ(grasp_train(c.ctx, d.ds, &o, nullptr, nullptr), GRASP_E_INVALID_ARGUMENT);
  o = macro;
  o.struct_size = sizeof o + 8;
  EXPECT_EQ(grasp_train(c.ctx, d.ds, &o, nullptr, nullptr), GRASP_E_VERSION);
  // Cancelled: the context stays untrained.
  auto cancel = [](int, double f, void*) { return f > 0.1 ? 1 : 0; };
  EXPECT_EQ(grasp_train(c.ctx, d.ds, nullptr, cancel, nullptr), GRASP_E_CANCELLED);
  grasp_model_info info = {};
  info.struct_size = sizeof info;
  ASSERT_EQ(grasp_ctx_model_info(c.ctx, &info), GRASP_OK);
  EXPECT_EQ(info.trained, 0u);
  EXPECT_EQ(grasp_model_save(c.ctx, "/tmp/never.graspmodel"), GRASP_E_NOT_TRAINED);

  o = macro;
  o.svm_select = 0;
  o.svm_degree = 2;
  o.grid_size = 20;
  ASSERT_EQ(grasp_train(c.ctx, d.ds, &o, nullptr, nullptr), GRASP_OK) << err();
  ASSERT_EQ(grasp_ctx_model_info(c.ctx, &info), GRASP_OK);
  EXPECT_EQ(info.svm_degree, 2u);
  EXPECT_EQ(info.grid_size, 20u);
  EXPECT_EQ(info.cv_accuracy, -1.0);

  Scene scene(kShapes[0], 0.0);
  grasp_orient_result r = {};
  r.struct_size = sizeof r;
  const double gp[3] = {0.6, 0, 0.04};
  EXPECT_EQ(grasp_orient(c.ctx, &scene.frame, nullptr, nullptr, &r), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_orient(c.ctx, &scene.frame, gp, nullptr, nullptr), GRASP_E_INVALID_ARGUMENT);
  r.struct_size = 3;
  EXPECT_EQ(grasp_orient(c.ctx, &scene.frame, gp, nullptr, &r), GRASP_E_INVALID_ARGUMENT);
  r.struct_size = sizeof r + 8;
  EXPECT_EQ(grasp_orient(c.ctx, &scene.frame, gp, nullptr, &r), GRASP_E_VERSION);
  r.struct_size = sizeof r;
  grasp_orient_options oo = GRASP_ORIENT_OPTIONS_INIT;
  EXPECT_EQ(grasp_orient(c.ctx, &scene.frame, gp, &oo, &r), GRASP_OK) << err();
  const double inf_point[3] = {INFINITY, 0, 0};
  EXPECT_EQ(grasp_orient(c.ctx, &scene.frame, inf_point, nullptr, &r), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_model_load(c.ctx, nullptr), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_model_save(nullptr, "x"), GRASP_E_INVALID_ARGUMENT);
}

TEST(Pipeline, CrossValidateLeaveOneOut) {
  Ctx c;
  Ds d;
  ASSERT_EQ(fill(d.ds), GRASP_OK) << grasp_error_message();
  std::vector<uint32_t> predicted(36, 99);
  std::vector<double> conf(36, -1), alpha(36, -1);
  grasp_cv_result r = {};
  r.struct_size = sizeof r;
  ASSERT_EQ(grasp_cross_validate(c.ctx, d.ds, nullptr, 0, predicted.data(), conf.data(), alpha.data(), &r,
                                 nullptr, nullptr),
            GRASP_OK)
      << err();
  EXPECT_EQ(r.folds, 36u);
  EXPECT_EQ(r.views, 36u);
  EXPECT_GE(r.accuracy, 0.9);
  size_t right = 0;
  for (uint32_t i = 0; i < 36; ++i) {
    right += predicted[i] == i / 12;
    EXPECT_GT(conf[i], 0.0);
    EXPECT_GE(alpha[i], 0.0);
  }
  EXPECT_NEAR(double(right) / 36, r.accuracy, 1e-12);
  // The context stays untrained.
  grasp_model_info info = {};
  info.struct_size = sizeof info;
  ASSERT_EQ(grasp_ctx_model_info(c.ctx, &info), GRASP_OK);
  EXPECT_EQ(info.trained, 0u);
  EXPECT_EQ(grasp_cross_validate(c.ctx, d.ds, nullptr, 0, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr),
            GRASP_E_INVALID_ARGUMENT);
}

TEST(Pipeline, OrientWithAnArmGivesJointsReachingThePose) {
  Ctx c;
  Ds d;
  ASSERT_EQ(fill(d.ds), GRASP_OK) << grasp_error_message();
  ASSERT_EQ(grasp_train(c.ctx, d.ds, nullptr, nullptr, nullptr), GRASP_OK) << err();
  // The WAM's shoulder (its DH frame 0) 0.5 m behind the objects and 0.35 m above the table
  // top, so that the scene (x ≈ 0.6 m, z ≈ 0–0.12 m) lies in its workspace.
  grasp_arm* arm = nullptr;
  ASSERT_EQ(grasp_arm_open("arm_dh", "{\"preset\": \"wam7\", \"base\": {\"xyz\": [0.1, 0, 0.35], \"rpy\": [0, 0, 0]}}", &arm),
            GRASP_OK)
      << err();
  grasp_orient_options o = GRASP_ORIENT_OPTIONS_INIT;
  o.arm = arm;
  int reached = 0;
  for (int i = 0; i < 6; ++i) {
    const Shape& s = kShapes[i % 3];
    Scene scene(s, 0.5 * i);
    const double p[3] = {0.6, 0.0, s.height};
    grasp_orient_result r = {};
    r.struct_size = sizeof r;
    ASSERT_EQ(grasp_orient(c.ctx, &scene.frame, p, &o, &r), GRASP_OK) << err();
    EXPECT_EQ(r.dof, 7u);
    ASSERT_TRUE(r.ik_status == GRASP_OK || r.ik_status == GRASP_E_UNREACHABLE) << r.ik_status;
    if (r.ik_status != GRASP_OK) continue;
    ++reached;
    double fk[16];
    ASSERT_EQ(grasp_arm_fk(arm, r.q, r.dof, fk), GRASP_OK) << err();
    for (int k = 0; k < 16; ++k) EXPECT_NEAR(fk[k], r.pose[k], 1e-5) << k;
    EXPECT_LE(r.ns_ik, r.ns_total);
  }
  EXPECT_GE(reached, 4);
  // A seed of the wrong length, and an arm with a sensor-frame capture, are refused.
  double seed[3] = {0, 0, 0};
  o.ik_seed = seed;
  o.ik_seed_count = 3;
  Scene scene(kShapes[0], 0.0);
  const double p[3] = {0.6, 0.0, 0.04};
  grasp_orient_result r = {};
  r.struct_size = sizeof r;
  EXPECT_EQ(grasp_orient(c.ctx, &scene.frame, p, &o, &r), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(err().find("ik_seed_count"), std::string::npos) << err();
  o.ik_seed = nullptr;
  o.ik_seed_count = 0;
  scene.frame.coords = GRASP_COORDS_SENSOR;
  EXPECT_EQ(grasp_orient(c.ctx, &scene.frame, p, &o, &r), GRASP_E_INVALID_ARGUMENT);
  grasp_arm_close(arm);
}

TEST(Pipeline, PaperPositionPutsTheHandAtTheGraspPoint) {
  Ctx c;
  Ds d;
  ASSERT_EQ(fill(d.ds), GRASP_OK) << grasp_error_message();
  ASSERT_EQ(grasp_train(c.ctx, d.ds, nullptr, nullptr, nullptr), GRASP_OK) << err();
  Scene scene(kShapes[1], 0.7);
  const double p[3] = {0.59, 0.005, 0.12};
  grasp_orient_options o = GRASP_ORIENT_OPTIONS_INIT;
  grasp_orient_result demo = {}, paper = {};
  demo.struct_size = paper.struct_size = sizeof demo;
  ASSERT_EQ(grasp_orient(c.ctx, &scene.frame, p, &o, &demo), GRASP_OK) << err();
  o.paper_position = 1;
  ASSERT_EQ(grasp_orient(c.ctx, &scene.frame, p, &o, &paper), GRASP_OK) << err();
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(paper.pose[4 * i + 3], p[i]);
    EXPECT_EQ(demo.pose[4 * i + 3], demo.demonstrated_position[i]);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(paper.pose[4 * i + k], demo.pose[4 * i + k]);  // same R_g
  }
  EXPECT_EQ(paper.demonstration, demo.demonstration);
}

// Layer 3's fit check through the C ABI (API minor 3). The slab (16 × 5 cm top, seen from
// above) has demonstrations closing along its length and across it.
TEST(Pipeline, TheFitCheckTakesADemonstrationTheHandSpans) {
  Ctx c;
  Ds d;
  ASSERT_EQ(fill(d.ds), GRASP_OK) << grasp_error_message();
  ASSERT_EQ(grasp_train(c.ctx, d.ds, nullptr, nullptr, nullptr), GRASP_OK) << err();
  grasp_orient_options o;
  ASSERT_EQ(grasp_orient_options_init(&o, sizeof o), GRASP_OK);
  const grasp_orient_options macro = GRASP_ORIENT_OPTIONS_INIT;
  EXPECT_EQ(0, std::memcmp(&o, &macro, sizeof o));
  EXPECT_EQ(o.hand_aperture, 0.0);
  const Shape& slab = kShapes[0];
  int slabs = 0, along = 0, fitted = 0;
  for (int i = 0; i < 12; ++i) {
    const double alpha = 0.1 + i * M_PI / 6;
    Scene scene(slab, alpha);
    // p_g on the slab's top, 2 cm along its length: nearest to a demonstration closing along it.
    const double p[3] = {0.6 + 0.02 * std::cos(alpha), 0.02 * std::sin(alpha), slab.height};
    grasp_orient_result off = {}, on = {};
    off.struct_size = on.struct_size = sizeof off;
    ASSERT_EQ(grasp_orient(c.ctx, &scene.frame, p, nullptr, &off), GRASP_OK) << err();
    EXPECT_EQ(off.fit_tried, 0u);
    if (std::string(off.class_name) != "slab") continue;  // another class's demonstrations
    ++slabs;
    EXPECT_EQ(off.fits, 0u);
    // Closing direction (tool y, the pose's second column) against the slab's length.
    const auto along_length = [&](const grasp_orient_result& r) {
      return std::abs(r.pose[1] * std::cos(alpha) + r.pose[5] * std::sin(alpha)) > 0.7;
    };
    along += along_length(off);
    o.hand_aperture = 0.15;  // the Barrett: spans the 5 cm width, not the 16 cm length
    o.hand_friction = 0.5;
    ASSERT_EQ(grasp_orient(c.ctx, &scene.frame, p, &o, &on), GRASP_OK) << err();
    EXPECT_GE(on.fit_tried, 1u);
    if (!on.fits) continue;
    ++fitted;
    EXPECT_FALSE(along_length(on)) << "alpha " << alpha;
    EXPECT_GT(on.fit_width, 0.03);
    EXPECT_LE(on.fit_width, 0.15);
    // Seen from above, closed across it: what is seen over the palm is the slab's top and the
    // upper edges of its sides, no deeper than the slab; nothing without the check.
    EXPECT_GE(on.fit_depth, 0.0);
    EXPECT_LE(on.fit_depth, slab.height + 0.005);
    EXPECT_EQ(off.fit_depth, 0.0);
    // A hand 24 cm wide spans the length even 2 cm off its centre, where the demonstrations
    // hold the hand: the nearest demonstration, on the first try.
    o.hand_aperture = 0.24;
    grasp_orient_result wide = {};
    wide.struct_size = sizeof wide;
    ASSERT_EQ(grasp_orient(c.ctx, &scene.frame, p, &o, &wide), GRASP_OK) << err();
    EXPECT_EQ(wide.fits, 1u);
    EXPECT_EQ(wide.fit_tried, 1u);
    EXPECT_EQ(wide.demonstration, off.demonstration);
    EXPECT_EQ(0, std::memcmp(wide.rotation, off.rotation, sizeof off.rotation));
    // T's position: the demonstrated one moved by fit_shift along the closing axis (R_g's y).
    // Seen from above (no line of sight), the hand is centred on the slab: the demonstrations
    // hold it 2 cm along the length, so the shift brings it back by about that.
    for (const grasp_orient_result* res : {&on, &wide})
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(res->pose[4 * k + 3], res->demonstrated_position[k] + res->fit_shift * res->rotation[3 * k + 1], 1e-9);
    EXPECT_NEAR(std::abs(wide.fit_shift), 0.02, 0.006);
  }
  EXPECT_GE(slabs, 9);
  EXPECT_GE(along, slabs / 2) << "p_g should mostly be nearest a demonstration along the length";
  EXPECT_GE(fitted, slabs - 1);

  // A hand too narrow for anything: the nearest, said not to fit.
  Scene scene(slab, 0.3);
  const double p[3] = {0.6, 0.0, slab.height};
  o.hand_aperture = 0.01;
  grasp_orient_result r = {}, off = {};
  r.struct_size = off.struct_size = sizeof r;
  ASSERT_EQ(grasp_orient(c.ctx, &scene.frame, p, nullptr, &off), GRASP_OK) << err();
  ASSERT_EQ(grasp_orient(c.ctx, &scene.frame, p, &o, &r), GRASP_OK) << err();
  EXPECT_EQ(r.fits, 0u);
  // The view's 4 demonstrations, then each turned 15° at a time out to ±90° (12 turns; seen
  // from above, every turned closing axis is across the line of sight).
  EXPECT_EQ(r.fit_tried, 4u + 4u * 12u);
  EXPECT_EQ(r.fit_yaw, 0.0);
  EXPECT_EQ(r.demonstration, off.demonstration);
  EXPECT_EQ(0, std::memcmp(r.pose, off.pose, sizeof off.pose));
  // An API minor 3 result (904 bytes) gets nothing past fit_shift.
  grasp_orient_result minor3 = {};
  std::memset(&minor3, 0xAB, sizeof minor3);
  minor3.struct_size = 904;
  ASSERT_EQ(grasp_orient(c.ctx, &scene.frame, p, &o, &minor3), GRASP_OK) << err();
  EXPECT_EQ(minor3.fit_tried, r.fit_tried);
  const auto* past = reinterpret_cast<const unsigned char*>(&minor3) + 904;
  for (size_t k = 0; k < sizeof minor3 - 904; ++k) EXPECT_EQ(past[k], 0xAB) << k;

  // Bad hands are refused, naming the field, and *out is untouched.
  const auto refused = [&](grasp_orient_options bad, const char* field) {
    grasp_orient_result keep = {};
    keep.struct_size = sizeof keep;
    keep.class_id = 77;
    EXPECT_EQ(grasp_orient(c.ctx, &scene.frame, p, &bad, &keep), GRASP_E_INVALID_ARGUMENT) << field;
    EXPECT_NE(err().find(field), std::string::npos) << err();
    EXPECT_EQ(keep.class_id, 77u);
  };
  grasp_orient_options bad = macro;
  bad.hand_aperture = -0.1;
  refused(bad, "max_aperture");
  bad.hand_aperture = NAN;
  refused(bad, "max_aperture");
  bad = macro;
  bad.hand_aperture = 0.15;
  bad.hand_finger_length = -1;
  refused(bad, "finger_length");
  bad.hand_finger_length = 0;
  bad.hand_friction = INFINITY;
  refused(bad, "friction");
  bad.hand_friction = 0;
  bad.fit_candidates = 65;
  refused(bad, "candidates");

  // The first version of both structs (API minor 0..2) still works: no check, no fit fields.
  // The hand fields past 32 bytes hold a hand that fits nothing: they must not be read.
  grasp_orient_options v0 = o;
  ASSERT_EQ(v0.hand_aperture, 0.01);
  v0.struct_size = 32;
  grasp_orient_result head = {};
  std::memset(&head, 0xAB, sizeof head);
  head.struct_size = 880;  // up to demonstrated_position
  ASSERT_EQ(grasp_orient(c.ctx, &scene.frame, p, &v0, &head), GRASP_OK) << err();
  EXPECT_EQ(head.demonstration, off.demonstration);
  EXPECT_EQ(0, std::memcmp(head.pose, off.pose, sizeof off.pose));
  const auto* tail = reinterpret_cast<const unsigned char*>(&head) + 880;
  for (size_t k = 0; k < sizeof head - 880; ++k) EXPECT_EQ(tail[k], 0xAB) << k;
}

// Class probabilities and the unknown-object refusal: the probability is reported with the
// vote share; a threshold above it refuses the object with GRASP_E_UNKNOWN_OBJECT, naming the
// class and its probability, and leaves the result untouched; one below it orients as before.
TEST(Pipeline, ClassProbabilityAndUnknownObjects) {
  Ctx c;
  Ds d;
  ASSERT_EQ(fill(d.ds), GRASP_OK) << err();
  ASSERT_EQ(grasp_train(c.ctx, d.ds, nullptr, nullptr, nullptr), GRASP_OK) << err();
  grasp_model_info info = {};
  info.struct_size = sizeof info;
  ASSERT_EQ(grasp_ctx_model_info(c.ctx, &info), GRASP_OK) << err();
  EXPECT_EQ(info.class_probabilities, 1u);
  grasp_model_info old = {};  // a caller built before API minor 7
  old.struct_size = offsetof(grasp_model_info, class_probabilities);
  EXPECT_EQ(grasp_ctx_model_info(c.ctx, &old), GRASP_OK) << err();
  EXPECT_EQ(old.classes, info.classes);
  for (int i = 0; i < 3; ++i) {
    Scene scene(kShapes[i], 0.3);
    const double p[3] = {0.6, 0.0, kShapes[i].height};
    grasp_orient_result r = {};
    r.struct_size = sizeof r;
    ASSERT_EQ(grasp_orient(c.ctx, &scene.frame, p, nullptr, &r), GRASP_OK) << err();
    EXPECT_GT(r.class_probability, 0.0);
    EXPECT_LE(r.class_probability, 1.0);
    EXPECT_LT(r.most_probable_class, 3u);

    grasp_orient_options o = GRASP_ORIENT_OPTIONS_INIT;
    o.min_class_probability = r.class_probability + 0.5 * (1 - r.class_probability);
    grasp_orient_result refused;
    std::memset(&refused, 0x5A, sizeof refused);
    refused.struct_size = sizeof refused;
    const grasp_orient_result before = refused;
    EXPECT_EQ(grasp_orient(c.ctx, &scene.frame, p, &o, &refused), GRASP_E_UNKNOWN_OBJECT);
    EXPECT_EQ(std::memcmp(&refused, &before, sizeof refused), 0);
    EXPECT_NE(err().find(std::string("\"") + r.class_name + "\""), std::string::npos) << err();
    EXPECT_NE(err().find("min_class_probability"), std::string::npos) << err();
    o.min_class_probability = 0.5 * r.class_probability;
    grasp_orient_result kept = {};
    kept.struct_size = sizeof kept;
    ASSERT_EQ(grasp_orient(c.ctx, &scene.frame, p, &o, &kept), GRASP_OK) << err();
    EXPECT_EQ(kept.class_id, r.class_id);
    EXPECT_EQ(kept.class_probability, r.class_probability);
  }
  Scene scene(kShapes[0], 0.3);
  const double p[3] = {0.6, 0.0, 0.04};
  grasp_orient_result r = {};
  r.struct_size = sizeof r;
  grasp_orient_options o = GRASP_ORIENT_OPTIONS_INIT;
  for (double bad : {1.0, -0.1, std::nan("")}) {
    o.min_class_probability = bad;
    EXPECT_EQ(grasp_orient(c.ctx, &scene.frame, p, &o, &r), GRASP_E_INVALID_ARGUMENT) << bad;
    EXPECT_NE(err().find("min_class_probability"), std::string::npos) << err();
  }
}

// A view whose object is not found (a bare table, as a camera that missed the object sees it)
// fails training, named; with skip_unusable_views it is left out with the demonstrations at its
// α, and the model lists it. A sweep lost whole runs to one such view of 252.
TEST(Pipeline, AnUnusableViewFailsTrainingNamedOrIsLeftOutWhenAsked) {
  Ds ds;
  ASSERT_EQ(fill(ds.ds), GRASP_OK);
  const Shape bare = {"tower", 0.06, 0.06, 0.0, false, false};  // height 0: only the table
  const double alpha = M_PI / 12;
  Scene table(bare, alpha);
  ASSERT_EQ(grasp_dataset_add_view(ds.ds, "tower", alpha, &table.frame, nullptr), GRASP_OK);
  for (int k = 0; k < 2; ++k) {
    grasp_demonstration d = GRASP_DEMONSTRATION_INIT;
    d.class_name = "tower";
    d.alpha = alpha;
    const double pose[16] = {1, 0, 0, 0.6, 0, 1, 0, 0.01 * k, 0, 0, 1, 0.1, 0, 0, 0, 1};
    std::memcpy(d.pose, pose, sizeof pose);
    ASSERT_EQ(grasp_dataset_add_demonstration(ds.ds, &d, nullptr), GRASP_OK);
  }
  grasp_train_options to = GRASP_TRAIN_OPTIONS_INIT;
  to.svm_select = 0;
  Ctx ctx;
  EXPECT_EQ(grasp_train(ctx.ctx, ds.ds, &to, nullptr, nullptr), GRASP_E_NO_OBJECT);
  EXPECT_NE(std::string(grasp_error_message()).find("view 36 (class \"tower\", α 15.000000°)"), std::string::npos)
      << grasp_error_message();
  // A caller built before API minor 14 (the struct without the field) gets the same refusal.
  grasp_train_options old = to;
  old.struct_size = offsetof(grasp_train_options, skip_unusable_views);
  EXPECT_EQ(grasp_train(ctx.ctx, ds.ds, &old, nullptr, nullptr), GRASP_E_NO_OBJECT);

  to.skip_unusable_views = 1;
  ASSERT_EQ(grasp_train(ctx.ctx, ds.ds, &to, nullptr, nullptr), GRASP_OK) << grasp_error_message();
  grasp_model_info info = {};
  info.struct_size = sizeof info;
  ASSERT_EQ(grasp_ctx_model_info(ctx.ctx, &info), GRASP_OK);
  EXPECT_EQ(info.views, 36u);
  EXPECT_EQ(info.demonstrations, 144u);
  EXPECT_EQ(info.skipped_views, 1u);
  EXPECT_EQ(info.skipped_demonstrations, 2u);
  uint32_t view = 0;
  const char* reason = nullptr;
  ASSERT_EQ(grasp_ctx_skipped_view(ctx.ctx, 0, &view, &reason), GRASP_OK);
  EXPECT_EQ(view, 36u);
  EXPECT_NE(std::string(reason).find("view 36 (class \"tower\""), std::string::npos) << reason;
  EXPECT_EQ(grasp_ctx_skipped_view(ctx.ctx, 1, &view, &reason), GRASP_E_INVALID_ARGUMENT);
  // The model orients as one trained without the view.
  Scene tower(kShapes[1], M_PI / 6);
  const double gp[3] = {0.6, 0.0, 0.12};
  grasp_orient_result r = {};
  r.struct_size = sizeof r;
  ASSERT_EQ(grasp_orient(ctx.ctx, &tower.frame, gp, nullptr, &r), GRASP_OK) << grasp_error_message();
  EXPECT_STREQ(r.class_name, "tower");

  // Every view of a class unusable: refused, naming the class. Cross-validation judges every view.
  grasp_dataset* bare_ds = nullptr;
  ASSERT_EQ(grasp_dataset_create(&bare_ds), GRASP_OK);
  for (const Shape& s : {kShapes[0], bare}) {
    Scene scene(s, 0.0);
    ASSERT_EQ(grasp_dataset_add_view(bare_ds, s.name, 0.0, &scene.frame, nullptr), GRASP_OK);
    grasp_demonstration d = GRASP_DEMONSTRATION_INIT;
    d.class_name = s.name;
    const double pose[16] = {1, 0, 0, 0.6, 0, 1, 0, 0, 0, 0, 1, 0.1, 0, 0, 0, 1};
    std::memcpy(d.pose, pose, sizeof pose);
    ASSERT_EQ(grasp_dataset_add_demonstration(bare_ds, &d, nullptr), GRASP_OK);
  }
  EXPECT_EQ(grasp_train(ctx.ctx, bare_ds, &to, nullptr, nullptr), GRASP_E_NO_OBJECT);
  EXPECT_NE(std::string(grasp_error_message()).find("class \"tower\" has no usable view"), std::string::npos)
      << grasp_error_message();
  grasp_cv_result cv = {};
  cv.struct_size = sizeof cv;
  EXPECT_EQ(grasp_cross_validate(ctx.ctx, ds.ds, &to, 0, nullptr, nullptr, nullptr, &cv, nullptr, nullptr),
            GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(std::string(grasp_error_message()).find("skip_unusable_views is for training"), std::string::npos);
  grasp_dataset_destroy(bare_ds);
}

// Layer 1's metric-size extension (API minor 15): off by default and for a caller built before
// it; trained with, a model orients; out of range, refused and the context keeps its model.
TEST(Pipeline, TheSizeBlockIsOptInAndChecked) {
  grasp_train_options o;
  ASSERT_EQ(grasp_train_options_init(&o, sizeof o), GRASP_OK);
  EXPECT_EQ(o.size_weight, 0.0);
  Ds ds;
  ASSERT_EQ(fill(ds.ds), GRASP_OK);
  o.svm_select = 0;
  o.size_weight = 10;
  Ctx c;
  ASSERT_EQ(grasp_train(c.ctx, ds.ds, &o, nullptr, nullptr), GRASP_OK) << err();
  Scene scene(kShapes[0], 0.3);
  const double p[3] = {0.6, 0.0, 0.04};
  grasp_orient_result r = {};
  r.struct_size = sizeof r;
  ASSERT_EQ(grasp_orient(c.ctx, &scene.frame, p, nullptr, &r), GRASP_OK) << err();
  EXPECT_STREQ(r.class_name, kShapes[0].name);
  grasp_model_info info = {};
  info.struct_size = sizeof info;
  ASSERT_EQ(grasp_ctx_model_info(c.ctx, &info), GRASP_OK);
  EXPECT_EQ(info.size_weight, 10.0);
  EXPECT_EQ(info.concavity_angle, 0.0);
  for (double bad : {-1.0, 2e6, std::nan("")}) {
    o.size_weight = bad;
    EXPECT_EQ(grasp_train(c.ctx, ds.ds, &o, nullptr, nullptr), GRASP_E_INVALID_ARGUMENT) << bad;
    EXPECT_NE(err().find("size_weight must be in [0, 1e6]"), std::string::npos) << err();
  }
  grasp_orient_result again = {};
  again.struct_size = sizeof again;
  ASSERT_EQ(grasp_orient(c.ctx, &scene.frame, p, nullptr, &again), GRASP_OK) << err();
  EXPECT_EQ(again.class_id, r.class_id);
  // A caller built before API minor 15 passes the struct without size_weight: the paper's feature.
  grasp_train_options before;
  ASSERT_EQ(grasp_train_options_init(&before, uint32_t(offsetof(grasp_train_options, size_weight))), GRASP_OK);
  before.svm_select = 0;
  before.size_weight = -1;  // beyond its struct_size: not read
  Ctx old;
  EXPECT_EQ(grasp_train(old.ctx, ds.ds, &before, nullptr, nullptr), GRASP_OK) << err();
}
