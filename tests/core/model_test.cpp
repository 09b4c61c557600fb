#include "core/model.h"
#include "core/evaluation.h"

#include <gtest/gtest.h>

#include "grasp/grasp.h"

#include <cstdio>
#include <fstream>

#include "core/error.h"
#include "status_of.h"
#include "training_set.h"

using namespace grasp;
using grasp::test::status_of;

namespace {

const Dataset& dataset() {
  static const Dataset ds = test::training_set();
  return ds;
}

std::shared_ptr<const Model> trained_model() {
  static const std::shared_ptr<const Model> m = [] {
    TrainOptions o;
    return train(dataset(), o, 1, nullptr);
  }();
  return m;
}


}  // namespace

TEST(Model, TrainsAndClassifiesNewPlacements) {
  const auto m = trained_model();
  EXPECT_EQ(m->class_count(), 4u);
  EXPECT_GE(m->report.svm.cv_accuracy, 0.9);
  OrientWorkspace ws;
  OrientResult r;
  int correct = 0, total = 0, rotation_ok = 0, asymmetric = 0, approach_ok = 0;
  Rng rng(11);
  for (auto& [name, shape] : test::classes()) {
    for (int k = 0; k < 6; ++k) {
      test::SceneObject o = shape;
      o.x = 0.55 + 0.1 * rng.uniform();
      o.y = -0.05 + 0.1 * rng.uniform();
      o.theta = 2 * M_PI * rng.uniform();
      const Frame f = test::render(o, test::vga_camera(), test::Noise{0.0015, 0.002, uint64_t(100 + total)});
      // p_g on the side of the object facing the camera, 4 cm up.
      const double phi = M_PI + 0.3 * (rng.uniform() - 0.5);
      const Eigen::Vector3d gp(o.x + 0.03 * std::cos(phi), o.y + 0.03 * std::sin(phi), 0.04);
      orient(*m, f.view(), gp, OrientOptions{}, ws, r);
      ++total;
      const bool right_class = m->class_names[r.class_id] == name;
      correct += right_class;
      if (name == "ell" || name == "mug") {
        ++asymmetric;
        rotation_ok += std::abs(wrap_angle_pi(r.alpha_g - o.theta)) <= 10.5 * M_PI / 180;
      }
      // The approach points into the object, horizontally, from near p_g's side.
      const Eigen::Vector3d approach = r.pose.col(2).head<3>();
      const Eigen::Vector3d inward = -Eigen::Vector3d(std::cos(phi), std::sin(phi), 0);
      approach_ok += right_class && approach.dot(inward) > std::cos(50 * M_PI / 180);
      EXPECT_TRUE((r.pose.topRightCorner<3, 1>().isApprox(r.demonstrated_position, 1e-12)));
      EXPECT_LT((r.demonstrated_position - gp).norm(), 0.1);
      EXPECT_GT(r.confidence, 0);
    }
  }
  EXPECT_GE(correct * 100, total * 90) << correct << "/" << total;
  EXPECT_GE(rotation_ok * 100, asymmetric * 75) << rotation_ok << "/" << asymmetric;
  EXPECT_GE(approach_ok * 100, total * 70) << approach_ok << "/" << total;
}

TEST(Model, TrainingIsDeterministicForASeed) {
  const auto a = train(dataset(), TrainOptions{}, 1, nullptr);
  EXPECT_EQ(serialize_model(*a), serialize_model(*trained_model()));
}

TEST(Model, RefusesUnusableDatasets) {
  Dataset empty;
  EXPECT_EQ(status_of([&] { train(empty, TrainOptions{}, 1, nullptr); }), Status::kInvalidArgument);
  Dataset no_demos;
  no_demos.add_view("can", 0, test::render(test::can()));
  EXPECT_EQ(status_of([&] { train(no_demos, TrainOptions{}, 1, nullptr); }), Status::kInvalidArgument);
  Dataset orphan = Dataset();
  orphan.add_view("can", 0, test::render(test::can()));
  orphan.add_demonstration("can", 1.0, Eigen::Matrix4d::Identity(), DemoReference::kView, {});
  try {
    train(orphan, TrainOptions{}, 1, nullptr);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), Status::kInvalidArgument);
    EXPECT_NE(std::string(e.what()).find("no view at that α"), std::string::npos) << e.what();
  }
  TrainOptions bad;
  bad.grid_size = 1;
  EXPECT_EQ(status_of([&] { train(dataset(), bad, 1, nullptr); }), Status::kInvalidArgument);
  // Cancellation.
  EXPECT_EQ(status_of([&] { train(dataset(), TrainOptions{}, 1, [](TrainStage, double f) { return f < 0.5; }); }),
            Status::kCancelled);
}

// A model keeps the preprocessing it was trained with, the concavity cut's options included
// (format 6), and orients with them.
TEST(ModelFile, KeepsTheConcavityCut) {
  TrainOptions t;
  t.preprocess.concavity_angle = kClutterConcavityAngle;
  t.preprocess.normal_radius = 5;
  const auto m = train(dataset(), t, 1, nullptr);
  const auto loaded = deserialize_model(serialize_model(*m));
  EXPECT_EQ(loaded->options.preprocess.concavity_angle, t.preprocess.concavity_angle);
  EXPECT_EQ(loaded->options.preprocess.normal_radius, 5u);
}

// A model keeps the size block's weight (format 6), and its features have the block's length.
TEST(ModelFile, KeepsTheSizeWeight) {
  TrainOptions t;
  t.size_weight = 10;
  const auto m = train(dataset(), t, 1, nullptr);
  EXPECT_EQ(size_t(m->view_features.cols()), feature_length(t.grid_size) + kSizeFeatures);
  const auto loaded = deserialize_model(serialize_model(*m));
  EXPECT_EQ(loaded->options.size_weight, 10.0);
  EXPECT_EQ(serialize_model(*loaded), serialize_model(*m));
}

// Layer 1's metric-size extension trains and classifies: two boxes of one shape, one 1.6 times
// the other, on placements between the training views. (On these clean renders the paper's
// feature tells them apart too; where it does not — real captures against a simulated
// training set — is measured in docs/ARCHITECTURE.md, "Layer 1 and size".)
TEST(LayerOne, TheSizeBlockTrainsAndClassifies) {
  const test::SceneObject small = {{test::Part{false, {0, 0, 0.06}, {0.05, 0.03, 0.06}}}};
  const test::SceneObject large = {{test::Part{false, {0, 0, 0.096}, {0.08, 0.048, 0.096}}}};
  Dataset ds;
  for (const auto& [name, shape] : {std::pair<std::string, test::SceneObject>{"small", small}, {"large", large}}) {
    for (int i = 0; i < 12; ++i) {
      test::SceneObject o = shape;
      o.theta = i * M_PI / 6;
      ds.add_view(name, o.theta, test::render(o, test::vga_camera(), test::Noise{0.0015, 0.002, uint64_t(i + 1)}));
      ds.add_demonstration(name, o.theta, test::side_grasp(o, o.theta, 0.05, 0.05), DemoReference::kView,
                           Eigen::Vector3d::Zero());
    }
  }
  auto accuracy = [&](double size_weight) {
    TrainOptions t;
    t.size_weight = size_weight;
    const auto m = train(ds, t, 1, nullptr);
    OrientWorkspace ws;
    OrientResult r;
    int right = 0, n = 0;
    for (int k = 0; k < 2; ++k)
      for (int i = 0; i < 12; ++i) {
        test::SceneObject o = k == 0 ? small : large;
        o.theta = i * M_PI / 6 + M_PI / 12;
        const Frame f = test::render(o, test::vga_camera(), test::Noise{0.0015, 0.002, uint64_t(100 + i)});
        orient(*m, f.view(), Eigen::Vector3d(0.6, 0, 0.05), OrientOptions{}, ws, r);
        right += m->class_names[r.class_id] == (k == 0 ? "small" : "large");
        ++n;
      }
    return double(right) / n;
  };
  EXPECT_GE(accuracy(0), 0.95);
  EXPECT_GE(accuracy(10), 0.95);
}

TEST(ModelFile, SaveLoadGivesIdenticalResults) {
  const auto m = trained_model();
  const std::string path = testing::TempDir() + "/grasp_model_test.graspmodel";
  save_model(*m, path);
  const auto loaded = load_model(path);
  EXPECT_EQ(serialize_model(*loaded), serialize_model(*m));
  OrientWorkspace ws;
  OrientResult a, b;
  for (int k = 0; k < 8; ++k) {
    test::SceneObject o = test::classes()[size_t(k % 4)].second;
    o.theta = k * 0.7;
    const Frame f = test::render(o, test::vga_camera());
    const Eigen::Vector3d gp(0.57, 0, 0.04);
    orient(*m, f.view(), gp, OrientOptions{}, ws, a);
    orient(*loaded, f.view(), gp, OrientOptions{}, ws, b);
    EXPECT_EQ(a.class_id, b.class_id);
    EXPECT_EQ(a.alpha_g, b.alpha_g);
    EXPECT_EQ(a.demonstration, b.demonstration);
    EXPECT_EQ(a.pose, b.pose);
  }
  std::remove(path.c_str());
}

// A model of format 2 (written before the smallest object's limits were options) loads, with
// their defaults; data/model_format2.graspmodel was written by that release's fuzz_make_seeds.
TEST(ModelFile, Format2LoadsWithTheDefaultsOfLaterOptions) {
  const auto m = load_model(std::string(GRASP_TEST_CORE_DATA) + "/model_format2.graspmodel");
  ASSERT_TRUE(m);
  const PreprocessOptions defaults;
  EXPECT_EQ(m->options.preprocess.min_object_height, defaults.min_object_height);
  EXPECT_EQ(m->options.preprocess.min_object_pixels, defaults.min_object_pixels);
  EXPECT_GE(m->class_count(), 1u);
  // It records no training camera (format 4 does).
  EXPECT_EQ(m->training_camera.source, CameraSource::kNone);
  // Nor class probabilities (format 5 does): orient reports −1, and refuses a threshold.
  EXPECT_FALSE(m->classifier.has_probability());
  // Nor the concavity cut (format 6 does): it isolates as it was trained, without.
  EXPECT_EQ(m->options.preprocess.concavity_angle, 0.0);
  // Written again, it is format 6 and reads back the same.
  const std::string bytes = serialize_model(*m);
  EXPECT_EQ(bytes[8], 6);
  EXPECT_EQ(serialize_model(*deserialize_model(bytes)), bytes);
}

TEST(ModelFile, TruncatedAndCorruptedFilesAreRefused) {
  const std::string bytes = serialize_model(*trained_model());
  // Every truncation is an error, never a crash.
  for (size_t len = 0; len < bytes.size(); len += 1 + len / 7)
    EXPECT_EQ(status_of([&] { deserialize_model(bytes.substr(0, len)); }), Status::kCorrupt) << len;
  // Bit flips anywhere are caught (magic, header or checksums).
  for (size_t pos = 0; pos < bytes.size(); pos += (pos < 64 ? 3 : bytes.size() / 61)) {
    std::string b = bytes;
    b[pos] = char(b[pos] ^ 0x10);
    const Status s = status_of([&] { deserialize_model(b); });
    EXPECT_TRUE(s == Status::kCorrupt || s == Status::kVersion) << pos;
  }
  std::string future = bytes;
  future[8] = 7;  // format version 7
  EXPECT_EQ(status_of([&] { deserialize_model(future); }), Status::kVersion);
  std::string old = bytes;
  old[8] = 1;  // format version 1: features of another kind, refused with a request to retrain
  EXPECT_EQ(status_of([&] { deserialize_model(old); }), Status::kVersion);
  EXPECT_EQ(status_of([&] { deserialize_model(bytes + "x"); }), Status::kCorrupt);
  EXPECT_EQ(status_of([&] { load_model("/nonexistent/dir/model"); }), Status::kIo);
  EXPECT_EQ(status_of([&] { load_model(testing::TempDir()); }), Status::kIo);  // a folder
  EXPECT_EQ(status_of([&] { save_model(*trained_model(), "/nonexistent/dir/model"); }), Status::kIo);
}

TEST(ModelFile, ClassNamesAreCheckedWhereTheyEnter) {
  // A model file whose checksums are right but whose class names could forge lines of output
  // (a newline), truncate a C string (NUL) or break a JSON writer (invalid UTF-8) is corrupt.
  for (const std::string& name : {std::string("mug\ngrasp info: forged"), std::string("mu\0g", 4),
                                  std::string("mug\xff"), std::string("\xc0\xafmug"), std::string("\xed\xa0\x80")}) {
    Model m = *trained_model();
    m.class_names[0] = name;
    const std::string bytes = serialize_model(m);
    try {
      deserialize_model(bytes);
      ADD_FAILURE() << "accepted a class name of " << name.size() << " bytes";
    } catch (const Error& e) {
      EXPECT_EQ(e.status(), Status::kCorrupt);
      EXPECT_NE(std::string(e.what()).find("class name"), std::string::npos) << e.what();
    }
  }
  Model m = *trained_model();
  m.class_names[0] = "mug \xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80";  // é € 😀: valid UTF-8 is a name
  EXPECT_EQ(deserialize_model(serialize_model(m))->class_names[0], m.class_names[0]);
}

TEST(CrossValidation, LeaveOneOutMatchesThePapersProtocol) {
  const CrossValidation cv = cross_validate(dataset(), TrainOptions{}, 1, 0, nullptr);
  EXPECT_EQ(cv.folds, dataset().view_count());
  EXPECT_GE(cv.accuracy(), 0.95);  // paper, Table 2: 97.69%
  // Rotation of the asymmetric classes within one 10° step of the truth (paper: 87.5%); the
  // held-out view itself is not a candidate, so ±10° is the best possible.
  int ok = 0, total = 0;
  for (size_t i = 0; i < cv.true_class.size(); ++i) {
    const std::string& name = dataset().class_name(cv.true_class[i]);
    if (name != "ell" && name != "mug") continue;
    ++total;
    ok += std::abs(wrap_angle_pi(cv.estimated_alpha[i] - cv.true_alpha[i])) <= 10.5 * M_PI / 180;
  }
  EXPECT_GE(ok * 100, total * 75) << ok << "/" << total;
  const CrossValidation five = cross_validate(dataset(), TrainOptions{}, 1, 5, nullptr);
  EXPECT_EQ(five.folds, 5u);
  EXPECT_GE(five.accuracy(), 0.9);
}

// grasp.h's GRASP_TRAIN_OPTIONS_INIT says what TrainOptions{} says (its literal parts are
// checked at compile time in src/capi/pipeline.cpp; these are the others).
TEST(TrainOptions, CMacroDefaultsAreTheCores) {
  const grasp_train_options c = GRASP_TRAIN_OPTIONS_INIT;
  const TrainOptions core;
  EXPECT_EQ(c.grid_size, core.grid_size);
  EXPECT_EQ(c.svm_select != 0, core.svm.select);
  EXPECT_EQ(c.svm_folds, core.svm.folds);
  EXPECT_EQ(c.preprocess, nullptr);  // the preprocessing defaults: GRASP_PREPROCESS_OPTIONS_INIT
}
