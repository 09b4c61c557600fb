// Bad input through the C ABI, systematically: NULL in every pointer position, sizes that are
// zero, wrapped-around negative or huge, non-finite and absurd coordinates, degenerate objects
// and datasets, damaged model files and dataset folders, and the documented limits. Each case
// must give its documented status and a message saying what to fix — never a crash, a leak
// (the ASan suite runs this file) or a half-written file. Cases already covered elsewhere are
// not repeated: see dataset_test.cpp (add_view / add_demonstration arguments) and
// pipeline_test.cpp (training and orienting arguments, one corrupted model file).
#include <dirent.h>
#include <grasp/grasp.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "file_bytes.h"
#include "height_map_scenes.h"

namespace {

using namespace grasp_test;

std::string err() { return grasp_error_message(); }

std::string scratch(const std::string& name) {
  const std::string dir = testing::TempDir() + "/bad_input_" + name;
  std::system(("rm -rf '" + dir + "' && mkdir -p '" + dir + "'").c_str());
  return dir;
}

std::vector<std::string> files_in(const std::string& dir) {
  std::vector<std::string> out;
  if (DIR* d = ::opendir(dir.c_str())) {
    while (dirent* e = ::readdir(d))
      if (std::string(e->d_name) != "." && std::string(e->d_name) != "..") out.push_back(e->d_name);
    ::closedir(d);
  }
  return out;
}

void write_bytes(const std::string& path, const std::string& bytes) {
  FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  ASSERT_EQ(std::fwrite(bytes.data(), 1, bytes.size(), f), bytes.size());
  std::fclose(f);
}

// The fast training of these tests: fixed SVM parameters (no model selection).
grasp_train_options fast_training() {
  grasp_train_options o = GRASP_TRAIN_OPTIONS_INIT;
  o.svm_select = 0;
  return o;
}

// A context trained on the three height-map shapes, shared by the tests of this file.
grasp_ctx* trained() {
  static Ctx c;
  static const bool ok = [] {
    Ds d;
    const grasp_train_options o = fast_training();
    return fill(d.ds) == GRASP_OK && grasp_train(c.ctx, d.ds, &o, nullptr, nullptr) == GRASP_OK;
  }();
  EXPECT_TRUE(ok) << err();
  return c.ctx;
}

// Expects `status` and a message that names `function` and contains `needle`.
void expect_refused(int status, int expected, const char* function, const std::string& needle) {
  EXPECT_EQ(status, expected) << function << ": " << grasp_status_name(status) << " " << err();
  EXPECT_EQ(err().rfind(function, 0), 0u) << "message should start with " << function << ": " << err();
  EXPECT_NE(err().find(needle), std::string::npos) << "message should mention '" << needle << "': " << err();
}

}  // namespace

TEST(BadInput, NullInEveryPointerPosition) {
  grasp_ctx* ctx = trained();
  Scene scene(kShapes[0], 0.3);
  const double gp[3] = {0.6, 0.0, 0.04};
  Ds d;
  grasp_demonstration demo = GRASP_DEMONSTRATION_INIT;
  demo.class_name = "slab";
  grasp_frame frame = scene.frame;
  grasp_orient_result r = {};
  r.struct_size = sizeof r;
  grasp_preprocess_result pr = {};
  pr.struct_size = sizeof pr;
  grasp_model_info info = {};
  info.struct_size = sizeof info;
  grasp_cv_result cv = {};
  cv.struct_size = sizeof cv;
  uint32_t n = 0;
  const char* name = nullptr;
  grasp_ctx* out_ctx = nullptr;
  grasp_dataset* out_ds = nullptr;
  grasp_camera* cam = nullptr;
  grasp_arm* arm = nullptr;
  struct Case {
    const char* function;
    const char* argument;  // named in the message
    std::function<int()> call;
  };
  const std::vector<Case> cases = {
      {"grasp_frame_init", "frame", [&] { return grasp_frame_init(nullptr, sizeof(grasp_frame)); }},
      {"grasp_frame_write_pcd", "frame", [&] { return grasp_frame_write_pcd(nullptr, nullptr, "/tmp/x.pcd"); }},
      {"grasp_frame_write_pcd", "path", [&] { return grasp_frame_write_pcd(&frame, nullptr, nullptr); }},
      {"grasp_ctx_options_init", "options", [&] { return grasp_ctx_options_init(nullptr, sizeof(grasp_ctx_options)); }},
      {"grasp_ctx_create", "out", [&] { return grasp_ctx_create(nullptr, GRASP_API_VERSION, nullptr); }},
      {"grasp_dataset_create", "out", [&] { return grasp_dataset_create(nullptr); }},
      {"grasp_demonstration_init", "demo", [&] { return grasp_demonstration_init(nullptr, sizeof demo); }},
      {"grasp_dataset_add_demonstration", "dataset", [&] { return grasp_dataset_add_demonstration(nullptr, &demo, nullptr); }},
      {"grasp_dataset_add_demonstration", "demo", [&] { return grasp_dataset_add_demonstration(d.ds, nullptr, nullptr); }},
      {"grasp_dataset_class_count", "dataset", [&] { return grasp_dataset_class_count(nullptr, &n); }},
      {"grasp_dataset_class_count", "out_count", [&] { return grasp_dataset_class_count(d.ds, nullptr); }},
      {"grasp_dataset_view_count", "dataset", [&] { return grasp_dataset_view_count(nullptr, &n); }},
      {"grasp_dataset_view_count", "out_count", [&] { return grasp_dataset_view_count(d.ds, nullptr); }},
      {"grasp_dataset_demonstration_count", "dataset", [&] { return grasp_dataset_demonstration_count(nullptr, &n); }},
      {"grasp_dataset_demonstration_count", "out_count", [&] { return grasp_dataset_demonstration_count(d.ds, nullptr); }},
      {"grasp_dataset_class_name", "dataset", [&] { return grasp_dataset_class_name(nullptr, 0, &name); }},
      {"grasp_dataset_get_view", "dataset", [&] { return grasp_dataset_get_view(nullptr, 0, nullptr, nullptr, nullptr); }},
      {"grasp_dataset_get_demonstration", "dataset", [&] { return grasp_dataset_get_demonstration(nullptr, 0, &demo); }},
      {"grasp_dataset_save", "dataset", [&] { return grasp_dataset_save(nullptr, "/tmp/x"); }},
      {"grasp_dataset_load", "out", [&] { return grasp_dataset_load("/tmp/x", nullptr); }},
      {"grasp_preprocess_options_init", "options", [&] { return grasp_preprocess_options_init(nullptr, 64); }},
      {"grasp_preprocess", "frame", [&] { return grasp_preprocess(ctx, nullptr, gp, nullptr, &pr, nullptr); }},
      {"grasp_train_options_init", "options", [&] { return grasp_train_options_init(nullptr, 64); }},
      {"grasp_ctx_model_info", "ctx", [&] { return grasp_ctx_model_info(nullptr, &info); }},
      {"grasp_ctx_model_info", "out", [&] { return grasp_ctx_model_info(ctx, nullptr); }},
      {"grasp_ctx_class_name", "ctx", [&] { return grasp_ctx_class_name(nullptr, 0, &name); }},
      {"grasp_ctx_class_name", "out_name", [&] { return grasp_ctx_class_name(ctx, 0, nullptr); }},
      {"grasp_cross_validate", "ctx", [&] { return grasp_cross_validate(nullptr, d.ds, nullptr, 0, nullptr, nullptr, nullptr, &cv, nullptr, nullptr); }},
      {"grasp_cross_validate", "dataset", [&] { return grasp_cross_validate(ctx, nullptr, nullptr, 0, nullptr, nullptr, nullptr, &cv, nullptr, nullptr); }},
      {"grasp_orient_options_init", "options", [&] { return grasp_orient_options_init(nullptr, 64); }},
      {"grasp_orient", "ctx", [&] { return grasp_orient(nullptr, &frame, gp, nullptr, &r); }},
      {"grasp_orient", "frame", [&] { return grasp_orient(ctx, nullptr, gp, nullptr, &r); }},
      {"grasp_model_save", "path", [&] { return grasp_model_save(ctx, nullptr); }},
      {"grasp_model_load", "ctx", [&] { return grasp_model_load(nullptr, "/tmp/x"); }},
      {"grasp_camera_info_init", "info", [&] { return grasp_camera_info_init(nullptr, sizeof(grasp_camera_info)); }},
      {"grasp_camera_open", "out", [&] { return grasp_camera_open("camera_files", "{}", nullptr); }},
      {"grasp_camera_open", "path_or_name", [&] { return grasp_camera_open(nullptr, "{}", &cam); }},
      {"grasp_camera_describe", "camera", [&] { return grasp_camera_describe(nullptr, nullptr); }},
      {"grasp_camera_capture", "camera", [&] { return grasp_camera_capture(nullptr, &frame); }},
      {"grasp_arm_info_init", "info", [&] { return grasp_arm_info_init(nullptr, sizeof(grasp_arm_info)); }},
      {"grasp_arm_open", "out", [&] { return grasp_arm_open("arm_dh", "{}", nullptr); }},
      {"grasp_arm_open", "path_or_name", [&] { return grasp_arm_open(nullptr, "{}", &arm); }},
      {"grasp_arm_describe", "arm", [&] { return grasp_arm_describe(nullptr, nullptr); }},
      {"grasp_arm_fk", "arm", [&] { return grasp_arm_fk(nullptr, gp, 3, nullptr); }},
      {"grasp_arm_ik", "arm", [&] { return grasp_arm_ik(nullptr, nullptr, nullptr, nullptr, 0); }},
      {"grasp_arm_read_joints", "arm", [&] { return grasp_arm_read_joints(nullptr, nullptr, 0); }},
      {"grasp_arm_move_to", "arm", [&] { return grasp_arm_move_to(nullptr, nullptr, 0); }},
      {"grasp_arm_teach", "arm", [&] { return grasp_arm_teach(nullptr, 1); }},
      {"grasp_arm_teach_set_joints", "arm", [&] { return grasp_arm_teach_set_joints(nullptr, nullptr, 0); }},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(std::string(c.function) + "(" + c.argument + " = NULL)");
    expect_refused(c.call(), GRASP_E_INVALID_ARGUMENT, c.function, c.argument);
  }
  // Out-parameters stay untouched.
  EXPECT_EQ(out_ctx, nullptr);
  EXPECT_EQ(out_ds, nullptr);
  EXPECT_EQ(cam, nullptr);
  EXPECT_EQ(arm, nullptr);
  EXPECT_EQ(name, nullptr);
}

TEST(BadInput, ZeroNegativeAndHugeSizes) {
  grasp_ctx* ctx = trained();
  Scene scene(kShapes[1], 0.0);
  const double gp[3] = {0.6, 0.0, 0.12};
  grasp_orient_result r = {};
  r.struct_size = sizeof r;
  struct Size {
    uint32_t width, height;
    size_t stride;
    const char* needle;
  };
  const uint32_t minus_one = uint32_t(-1);
  const Size sizes[] = {
      {0, kH, 0, "frame size"},
      {kW, 0, 0, "frame size"},
      {minus_one, kH, 0, "frame size"},
      {kW, minus_one, 0, "frame size"},
      {GRASP_MAX_FRAME_SIDE + 1, 1, 0, "frame size"},
      {kW, kH, size_t(kW) * 12 - 4, "xyz_stride"},  // one float short of a row
      {kW, kH, size_t(-12), "xyz_stride"},           // a negative stride, wrapped around
      {kW, kH, (std::numeric_limits<size_t>::max() / 2) & ~size_t(3), "xyz_stride"},  // past the address space
  };
  for (const Size& s : sizes) {
    SCOPED_TRACE(std::to_string(s.width) + "x" + std::to_string(s.height) + " stride " + std::to_string(s.stride));
    grasp_frame f = scene.frame;
    f.width = s.width;
    f.height = s.height;
    f.xyz_stride = s.stride;
    expect_refused(grasp_orient(ctx, &f, gp, nullptr, &r), GRASP_E_INVALID_ARGUMENT, "grasp_orient", s.needle);
    grasp_preprocess_result pr = {};
    pr.struct_size = sizeof pr;
    expect_refused(grasp_preprocess(ctx, &f, gp, nullptr, &pr, nullptr), GRASP_E_INVALID_ARGUMENT, "grasp_preprocess",
                   s.needle);
    Ds d;
    expect_refused(grasp_dataset_add_view(d.ds, "tower", 0, &f, nullptr), GRASP_E_INVALID_ARGUMENT,
                   "grasp_dataset_add_view", s.needle);
  }
  // Struct sizes: zero and wrapped-around are refused in every versioned struct.
  for (uint32_t size : {0u, 3u, minus_one}) {
    r.struct_size = size;
    EXPECT_NE(grasp_orient(ctx, &scene.frame, gp, nullptr, &r), GRASP_OK);
    EXPECT_NE(err().find("struct_size"), std::string::npos) << err();
    grasp_orient_options o = GRASP_ORIENT_OPTIONS_INIT;
    o.struct_size = size;
    r.struct_size = sizeof r;
    EXPECT_NE(grasp_orient(ctx, &scene.frame, gp, &o, &r), GRASP_OK);
    EXPECT_NE(err().find("struct_size"), std::string::npos) << err();
  }
  // Index arguments past the end, and a wrapped-around negative one.
  const char* name = nullptr;
  EXPECT_EQ(grasp_ctx_class_name(ctx, minus_one, &name), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(name, nullptr);
  // A configuration longer than GRASP_MAX_CONFIG_LENGTH.
  const std::string huge(GRASP_MAX_CONFIG_LENGTH + 1, ' ');
  grasp_arm* arm = nullptr;
  expect_refused(grasp_arm_open("arm_dh", huge.c_str(), &arm), GRASP_E_INVALID_ARGUMENT, "grasp_arm_open", "config");
  EXPECT_EQ(arm, nullptr);
}

TEST(BadInput, NonFiniteAndAbsurdCoordinates) {
  grasp_ctx* ctx = trained();
  const double gp[3] = {0.6, 0.0, 0.04};
  // Unmeasured pixels may be NaN or ±Inf: they are skipped. Absurd but finite values (1e30,
  // -1e30, FLT_MAX) are measured points far from everything: outliers, never a crash, never a
  // non-finite result.
  const float values[] = {NAN, INFINITY, -INFINITY, 1e30f, -1e30f, std::numeric_limits<float>::max()};
  for (uint32_t coords : {uint32_t(GRASP_COORDS_BASE), uint32_t(GRASP_COORDS_SENSOR)})
    for (float value : values)
      for (int every : {97, 7}) {  // about 1% and 14% of the pixels
        SCOPED_TRACE("value " + std::to_string(value) + " every " + std::to_string(every) + " coords " +
                     std::to_string(coords));
        Scene scene(kShapes[0], 0.5);
        scene.frame.coords = coords;
        for (size_t i = 0; i < scene.xyz.size(); i += size_t(every)) scene.xyz[i] = value;
        grasp_orient_result r = {};
        r.struct_size = sizeof r;
        const int rc = grasp_orient(ctx, &scene.frame, gp, nullptr, &r);
        ASSERT_TRUE(rc == GRASP_OK || rc == GRASP_E_NO_OBJECT) << grasp_status_name(rc) << " " << err();
        if (rc == GRASP_OK) {
          for (double x : r.pose) EXPECT_TRUE(std::isfinite(x)) << err();
          EXPECT_TRUE(std::isfinite(r.alpha_g));
        } else {
          EXPECT_FALSE(err().empty());
        }
      }
  // Grasp points that are not finite, or absurdly far.
  Scene scene(kShapes[0], 0.5);
  grasp_orient_result r = {};
  r.struct_size = sizeof r;
  for (double bad : {double(NAN), double(INFINITY), -double(INFINITY)}) {
    const double p[3] = {0.6, bad, 0.04};
    expect_refused(grasp_orient(ctx, &scene.frame, p, nullptr, &r), GRASP_E_INVALID_ARGUMENT, "grasp_orient",
                   "grasp_point");
  }
  const double far[3] = {1e30, 0, 0};
  expect_refused(grasp_orient(ctx, &scene.frame, far, nullptr, &r), GRASP_E_NO_OBJECT, "grasp_orient", "");
}

TEST(BadInput, DegenerateFramesAndObjects) {
  grasp_ctx* ctx = trained();
  grasp_orient_result r = {};
  r.struct_size = sizeof r;
  const double gp[3] = {0.6, 0.0, 0.04};
  // All NaN: nothing measured.
  std::vector<float> nan(size_t(kW) * kH * 3, NAN);
  grasp_frame f = GRASP_FRAME_INIT;
  f.width = kW;
  f.height = kH;
  f.xyz = nan.data();
  expect_refused(grasp_orient(ctx, &f, gp, nullptr, &r), GRASP_E_NO_OBJECT, "grasp_orient", "");
  f.coords = GRASP_COORDS_SENSOR;
  expect_refused(grasp_orient(ctx, &f, gp, nullptr, &r), GRASP_E_NO_OBJECT, "grasp_orient", "");
  // A table with an "object" of 3 points.
  Scene scene(kShapes[0], 0.0);
  for (size_t i = 2; i < scene.xyz.size(); i += 3) scene.xyz[i] = 0;  // flat table
  for (size_t p : {size_t(75) * kW + 100, size_t(75) * kW + 101, size_t(76) * kW + 100}) scene.xyz[p * 3 + 2] = 0.05f;
  const double on_top[3] = {0.6, 0.0, 0.05};
  expect_refused(grasp_orient(ctx, &scene.frame, on_top, nullptr, &r), GRASP_E_NO_OBJECT, "grasp_orient", "");
  // A 1 × 1 frame and a single row.
  grasp_frame one = scene.frame;
  one.width = 1;
  one.height = 1;
  expect_refused(grasp_orient(ctx, &one, on_top, nullptr, &r), GRASP_E_NO_OBJECT, "grasp_orient", "");
  one.width = kW;
  expect_refused(grasp_orient(ctx, &one, on_top, nullptr, &r), GRASP_E_NO_OBJECT, "grasp_orient", "");
  // Training on an all-NaN view names the view.
  Ds d;
  f.coords = GRASP_COORDS_BASE;
  ASSERT_EQ(grasp_dataset_add_view(d.ds, "ghost", 0, &f, nullptr), GRASP_OK) << err();
  grasp_demonstration demo = GRASP_DEMONSTRATION_INIT;
  demo.class_name = "ghost";
  ASSERT_EQ(grasp_dataset_add_demonstration(d.ds, &demo, nullptr), GRASP_OK) << err();
  Ctx c;
  const grasp_train_options o = fast_training();
  expect_refused(grasp_train(c.ctx, d.ds, &o, nullptr, nullptr), GRASP_E_NO_OBJECT, "grasp_train", "view 0");
}

TEST(BadInput, FifosDevicesFarDemonstrationsAndBadClassNames) {
  // A FIFO or a device given as a model or a dataset's index is refused at once, not read (a
  // FIFO's open would wait for a writer forever; /dev/zero never ends).
  const std::string dir = scratch("fifo");
  const std::string fifo = dir + "/model.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  Ctx c;
  expect_refused(grasp_model_load(c.ctx, fifo.c_str()), GRASP_E_IO, "grasp_model_load", "not a regular file");
  expect_refused(grasp_model_load(c.ctx, "/dev/zero"), GRASP_E_IO, "grasp_model_load", "not a regular file");
  const std::string ds_dir = dir + "/dataset";
  ASSERT_EQ(::mkdir(ds_dir.c_str(), 0755), 0);
  ASSERT_EQ(::mkfifo((ds_dir + "/dataset.json").c_str(), 0600), 0);
  grasp_dataset* loaded = nullptr;
  const int rc = grasp_dataset_load(ds_dir.c_str(), &loaded);
  EXPECT_NE(rc, GRASP_OK);
  EXPECT_NE(err().find("not a regular file"), std::string::npos) << err();
  EXPECT_EQ(loaded, nullptr);

  // A demonstration 1e15 m away (whose squared distance overflows float in layer 3's search)
  // is refused where it enters; the dataset is unchanged.
  Ds d;
  grasp_demonstration demo = GRASP_DEMONSTRATION_INIT;
  demo.class_name = "mug";
  for (const double far : {1e15, 1e20, 1001.0}) {
    demo.pose[3] = far;
    expect_refused(grasp_dataset_add_demonstration(d.ds, &demo, nullptr), GRASP_E_INVALID_ARGUMENT,
                   "grasp_dataset_add_demonstration", "GRASP_MAX_DEMO_DISTANCE");
  }
  demo.pose[3] = 999.0;
  EXPECT_EQ(grasp_dataset_add_demonstration(d.ds, &demo, nullptr), GRASP_OK) << err();
  demo.pose[3] = 0.5;
  demo.reference = GRASP_DEMO_REF_MEAN;
  demo.object_mean[1] = -2e3;
  expect_refused(grasp_dataset_add_demonstration(d.ds, &demo, nullptr), GRASP_E_INVALID_ARGUMENT,
                 "grasp_dataset_add_demonstration", "object_mean");
  // Class names: valid UTF-8 without control characters.
  demo = GRASP_DEMONSTRATION_INIT;
  for (const char* bad : {"mug\nforged", "mug\xff", "\xc0\xafmug", "tab\there"}) {
    demo.class_name = bad;
    expect_refused(grasp_dataset_add_demonstration(d.ds, &demo, nullptr), GRASP_E_INVALID_ARGUMENT,
                   "grasp_dataset_add_demonstration", "class name");
  }
  uint32_t demos = 0;
  ASSERT_EQ(grasp_dataset_demonstration_count(d.ds, &demos), GRASP_OK);
  EXPECT_EQ(demos, 1u);
}

TEST(BadInput, UnusableDatasets) {
  const grasp_train_options o = fast_training();
  Ctx c;
  grasp_model_info info = {};
  info.struct_size = sizeof info;
  // A class with views but no demonstrations is named.
  {
    Ds d;
    ASSERT_EQ(fill(d.ds), GRASP_OK);
    Scene scene(kShapes[1], 0.0);
    ASSERT_EQ(grasp_dataset_add_view(d.ds, "lonely", 0, &scene.frame, nullptr), GRASP_OK);
    expect_refused(grasp_train(c.ctx, d.ds, &o, nullptr, nullptr), GRASP_E_INVALID_ARGUMENT, "grasp_train",
                   "\"lonely\" has views but no demonstrations");
  }
  // A class with demonstrations but no views.
  {
    Ds d;
    ASSERT_EQ(fill(d.ds), GRASP_OK);
    grasp_demonstration demo = GRASP_DEMONSTRATION_INIT;
    demo.class_name = "phantom";
    demo.reference = GRASP_DEMO_REF_MEAN;
    ASSERT_EQ(grasp_dataset_add_demonstration(d.ds, &demo, nullptr), GRASP_OK);
    expect_refused(grasp_train(c.ctx, d.ds, &o, nullptr, nullptr), GRASP_E_INVALID_ARGUMENT, "grasp_train",
                   "\"phantom\" has demonstrations but no views");
  }
  // A demonstration referring to a view that does not exist.
  {
    Ds d;
    ASSERT_EQ(fill(d.ds), GRASP_OK);
    grasp_demonstration demo = GRASP_DEMONSTRATION_INIT;
    demo.class_name = "slab";
    demo.alpha = 0.1;  // the slab's views are 30° apart from 0
    ASSERT_EQ(grasp_dataset_add_demonstration(d.ds, &demo, nullptr), GRASP_OK);
    expect_refused(grasp_train(c.ctx, d.ds, &o, nullptr, nullptr), GRASP_E_INVALID_ARGUMENT, "grasp_train", "view");
  }
  ASSERT_EQ(grasp_ctx_model_info(c.ctx, &info), GRASP_OK);
  EXPECT_EQ(info.trained, 0u);  // every refusal left the context untrained
  // A single class trains, and orienting names it.
  {
    Ds d;
    for (int i = 0; i < 4; ++i) {
      Scene scene(kShapes[1], i * M_PI / 2);
      ASSERT_EQ(grasp_dataset_add_view(d.ds, "tower", i * M_PI / 2, &scene.frame, nullptr), GRASP_OK);
      grasp_demonstration demo = GRASP_DEMONSTRATION_INIT;
      demo.class_name = "tower";
      demo.alpha = i * M_PI / 2;
      const double pose[16] = {0, 1, 0, 0.62, 1, 0, 0, 0, 0, 0, -1, 0.12, 0, 0, 0, 1};
      std::memcpy(demo.pose, pose, sizeof pose);
      ASSERT_EQ(grasp_dataset_add_demonstration(d.ds, &demo, nullptr), GRASP_OK);
    }
    ASSERT_EQ(grasp_train(c.ctx, d.ds, &o, nullptr, nullptr), GRASP_OK) << err();
    Scene scene(kShapes[1], 0.3);
    const double gp[3] = {0.6, 0.0, 0.12};
    grasp_orient_result r = {};
    r.struct_size = sizeof r;
    ASSERT_EQ(grasp_orient(c.ctx, &scene.frame, gp, nullptr, &r), GRASP_OK) << err();
    EXPECT_STREQ(r.class_name, "tower");
  }
}

TEST(BadInput, DamagedModelFilesAreRefusedAndTheModelKept) {
  grasp_ctx* ctx = trained();
  const std::string dir = scratch("model");
  const std::string good = dir + "/good.graspmodel", bad = dir + "/bad.graspmodel";
  ASSERT_EQ(grasp_model_save(ctx, good.c_str()), GRASP_OK) << err();
  const std::string bytes = read_bytes(good);
  ASSERT_GT(bytes.size(), 1000u);
  Ctx other;
  ASSERT_EQ(grasp_model_load(other.ctx, good.c_str()), GRASP_OK) << err();
  Scene scene(kShapes[2], 1.0);
  const double gp[3] = {0.6, 0.0, 0.08};
  grasp_orient_result before = {};
  before.struct_size = sizeof before;
  ASSERT_EQ(grasp_orient(other.ctx, &scene.frame, gp, nullptr, &before), GRASP_OK) << err();
  auto expect_kept = [&] {
    grasp_orient_result now = {};
    now.struct_size = sizeof now;
    ASSERT_EQ(grasp_orient(other.ctx, &scene.frame, gp, nullptr, &now), GRASP_OK) << err();
    EXPECT_EQ(now.class_id, before.class_id);
    EXPECT_EQ(0, std::memcmp(now.pose, before.pose, sizeof now.pose));
  };
  // Truncated at every section boundary's neighbourhood and at spread-out lengths.
  std::vector<size_t> lengths = {0, 1, 7, 8, 12, 15, 16, 17, 31, 32, bytes.size() / 2, bytes.size() - 1};
  for (size_t k = 1; k < 64; ++k) lengths.push_back(bytes.size() * k / 64);
  for (size_t len : lengths) {
    write_bytes(bad, bytes.substr(0, len));
    const int rc = grasp_model_load(other.ctx, bad.c_str());
    EXPECT_EQ(rc, GRASP_E_CORRUPT) << "truncated to " << len << ": " << err();
    EXPECT_NE(err().find(bad), std::string::npos) << err();
  }
  // One bit flipped anywhere: refused (the header's fields are checked, the sections carry a CRC).
  const size_t step = std::max<size_t>(997, bytes.size() / 300) | 1;  // every header byte, ~300 beyond
  for (size_t at = 0; at < bytes.size(); at += (at < 64 ? 1 : step)) {
    std::string flipped = bytes;
    flipped[at] = char(flipped[at] ^ (1 << (at % 8)));
    write_bytes(bad, flipped);
    const int rc = grasp_model_load(other.ctx, bad.c_str());
    EXPECT_TRUE(rc == GRASP_E_CORRUPT || rc == GRASP_E_VERSION) << "bit flipped at " << at << ": " << grasp_status_name(rc);
  }
  // A newer format version, and the older one whose features are of another kind.
  std::string future = bytes;
  future[8] = 7;
  write_bytes(bad, future);
  expect_refused(grasp_model_load(other.ctx, bad.c_str()), GRASP_E_VERSION, "grasp_model_load", "newer");
  future[8] = 1;
  write_bytes(bad, future);
  expect_refused(grasp_model_load(other.ctx, bad.c_str()), GRASP_E_VERSION, "grasp_model_load", "train the model again");
  // Trailing bytes, an empty file, a folder, and a file larger than GRASP_MAX_MODEL_BYTES (sparse).
  write_bytes(bad, bytes + "x");
  expect_refused(grasp_model_load(other.ctx, bad.c_str()), GRASP_E_CORRUPT, "grasp_model_load", "trailing");
  write_bytes(bad, "");
  expect_refused(grasp_model_load(other.ctx, bad.c_str()), GRASP_E_CORRUPT, "grasp_model_load", bad);
  expect_refused(grasp_model_load(other.ctx, dir.c_str()), GRASP_E_IO, "grasp_model_load", "not a regular file");
  write_bytes(bad, bytes);
  ASSERT_EQ(::truncate(bad.c_str(), off_t(GRASP_MAX_MODEL_BYTES) + 1), 0);
  expect_refused(grasp_model_load(other.ctx, bad.c_str()), GRASP_E_CORRUPT, "grasp_model_load", "more than");
  expect_kept();
  std::system(("rm -rf '" + dir + "'").c_str());
}

TEST(BadInput, FailedSavesLeaveNoHalfWrittenFile) {
  grasp_ctx* ctx = trained();
  const std::string dir = scratch("save");
  // Into a folder that does not exist, and onto a folder.
  expect_refused(grasp_model_save(ctx, (dir + "/missing/m.graspmodel").c_str()), GRASP_E_IO, "grasp_model_save",
                 "missing");
  ASSERT_EQ(::mkdir((dir + "/taken").c_str(), 0755), 0);
  expect_refused(grasp_model_save(ctx, (dir + "/taken").c_str()), GRASP_E_IO, "grasp_model_save", "taken");
  EXPECT_EQ(files_in(dir), std::vector<std::string>{"taken"});
  EXPECT_TRUE(files_in(dir + "/taken").empty());
  // An untrained context writes nothing.
  Ctx empty;
  expect_refused(grasp_model_save(empty.ctx, (dir + "/m.graspmodel").c_str()), GRASP_E_NOT_TRAINED,
                 "grasp_model_save", "grasp_train");
  EXPECT_EQ(files_in(dir), std::vector<std::string>{"taken"});
  // A dataset folder whose path is a file.
  Ds d;
  Scene scene(kShapes[0], 0.0);
  ASSERT_EQ(grasp_dataset_add_view(d.ds, "slab", 0, &scene.frame, nullptr), GRASP_OK);
  write_bytes(dir + "/plain", "not a folder");
  expect_refused(grasp_dataset_save(d.ds, (dir + "/plain").c_str()), GRASP_E_IO, "grasp_dataset_save", "plain");
  EXPECT_EQ(read_bytes(dir + "/plain"), "not a folder");
  std::system(("rm -rf '" + dir + "'").c_str());
}

TEST(BadInput, DatasetWhoseFilesDisappeared) {
  const std::string dir = scratch("dataset");
  Ds d;
  for (int i = 0; i < 3; ++i) {
    Scene scene(kShapes[0], i);
    ASSERT_EQ(grasp_dataset_add_view(d.ds, "slab", i, &scene.frame, nullptr), GRASP_OK);
  }
  ASSERT_EQ(grasp_dataset_save(d.ds, dir.c_str()), GRASP_OK) << err();
  std::vector<std::string> views = files_in(dir + "/views");
  ASSERT_EQ(views.size(), 3u);
  grasp_dataset* out = nullptr;
  // A view file truncated, then gone.
  const std::string victim = dir + "/views/" + views[1];
  const std::string pcd = read_bytes(victim);
  write_bytes(victim, pcd.substr(0, pcd.size() / 2));
  expect_refused(grasp_dataset_load(dir.c_str(), &out), GRASP_E_CORRUPT, "grasp_dataset_load", views[1]);
  ASSERT_EQ(std::remove(victim.c_str()), 0);
  expect_refused(grasp_dataset_load(dir.c_str(), &out), GRASP_E_IO, "grasp_dataset_load", views[1]);
  // The index gone.
  ASSERT_EQ(std::remove((dir + "/dataset.json").c_str()), 0);
  expect_refused(grasp_dataset_load(dir.c_str(), &out), GRASP_E_IO, "grasp_dataset_load", "dataset.json");
  EXPECT_EQ(out, nullptr);
  // The whole folder gone.
  std::system(("rm -rf '" + dir + "'").c_str());
  expect_refused(grasp_dataset_load(dir.c_str(), &out), GRASP_E_IO, "grasp_dataset_load", "dataset.json");
  EXPECT_EQ(out, nullptr);
}

TEST(BadInput, LimitsAreClearErrors) {
  // 1 × 1 views: the limits are reached without the memory of real frames.
  const float point[3] = {0.6f, 0.0f, 0.0f};
  grasp_frame tiny = GRASP_FRAME_INIT;
  tiny.width = tiny.height = 1;
  tiny.xyz = point;
  {
    Ds d;
    for (uint32_t c = 0; c < GRASP_MAX_CLASSES; ++c)
      ASSERT_EQ(grasp_dataset_add_view(d.ds, ("class" + std::to_string(c)).c_str(), 0, &tiny, nullptr), GRASP_OK);
    expect_refused(grasp_dataset_add_view(d.ds, "one too many", 0, &tiny, nullptr), GRASP_E_INVALID_ARGUMENT,
                   "grasp_dataset_add_view", std::to_string(GRASP_MAX_CLASSES) + " classes");
    uint32_t n = 0;
    ASSERT_EQ(grasp_dataset_class_count(d.ds, &n), GRASP_OK);
    EXPECT_EQ(n, uint32_t(GRASP_MAX_CLASSES));
    ASSERT_EQ(grasp_dataset_view_count(d.ds, &n), GRASP_OK);
    EXPECT_EQ(n, uint32_t(GRASP_MAX_CLASSES));  // the refused view was not added
  }
  {
    Ds d;
    for (uint32_t i = 0; i < GRASP_MAX_VIEWS; ++i)
      ASSERT_EQ(grasp_dataset_add_view(d.ds, "many", 0, &tiny, nullptr), GRASP_OK) << i;
    expect_refused(grasp_dataset_add_view(d.ds, "many", 0, &tiny, nullptr), GRASP_E_INVALID_ARGUMENT,
                   "grasp_dataset_add_view", std::to_string(GRASP_MAX_VIEWS) + " views");
    // A model that could exceed GRASP_MAX_MODEL_BYTES is refused before any work.
    grasp_demonstration demo = GRASP_DEMONSTRATION_INIT;
    demo.class_name = "many";
    ASSERT_EQ(grasp_dataset_add_demonstration(d.ds, &demo, nullptr), GRASP_OK);
    Ctx c;
    grasp_train_options o = fast_training();
    o.grid_size = 256;
    int calls = 0;
    auto progress = [](int, double, void* user) {
      ++*static_cast<int*>(user);
      return 0;
    };
    expect_refused(grasp_train(c.ctx, d.ds, &o, progress, &calls), GRASP_E_INVALID_ARGUMENT, "grasp_train",
                   "GRASP_MAX_MODEL_BYTES");
    EXPECT_EQ(calls, 0);  // refused before the first view was processed
  }
}
