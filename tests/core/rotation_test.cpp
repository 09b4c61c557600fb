#include "core/rotation.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/angles.h"
#include "core/error.h"
#include "core/feature.h"
#include "synthetic_scene.h"

using namespace grasp;

namespace {

struct Sample {
  ShapeSignature shape;
  std::vector<float> grid;     // the layer-1 grid feature
  std::vector<float> feature;  // its rotation feature
};

constexpr uint32_t kGrid = 30;

Sample sample_of(const test::SceneObject& obj, const test::Noise& noise = {}, uint32_t grid_size = kGrid) {
  const Frame f = test::render(obj, {}, noise);
  PreprocessWorkspace ws;
  PreprocessResult r;
  preprocess(f.view(), nullptr, PreprocessOptions{}, 1, ws, r);
  CanonicalView view;
  object_view(f.view(), r, view);
  Sample s;
  s.shape = shape_signature(view, true);
  s.grid.resize(feature_length(grid_size));
  std::vector<uint32_t> counts;
  grid_feature(view, grid_size, s.grid.data(), counts);
  s.feature.resize(rotation_feature_length(grid_size));
  rotation_feature(s.grid.data(), grid_size, s.feature.data());
  return s;
}

// 36 training views at 10°, as in the paper.
struct Views {
  std::vector<ShapeSignature> shapes;
  std::vector<double> alphas;
  std::vector<std::vector<float>> features;
  std::vector<const float*> rows;
  ClassRotationViews view() {
    rows.clear();
    for (const auto& f : features) rows.push_back(f.data());
    return ClassRotationViews{shapes.data(), alphas.data(), rows.data(), uint32_t(shapes.size()), rotation_feature_length(kGrid)};
  }
};

Views training_views(test::SceneObject obj) {
  Views v;
  for (int i = 0; i < 36; ++i) {
    obj.theta = i * 10 * M_PI / 180;
    Sample s = sample_of(obj);
    v.shapes.push_back(s.shape);
    v.features.push_back(std::move(s.feature));
    v.alphas.push_back(obj.theta);
  }
  return v;
}

RotationOptions with_method(RotationMethod m) {
  RotationOptions o;
  o.method = m;
  return o;
}

double angle_error_deg(double a, double b) { return std::abs(wrap_angle_pi(a - b)) * 180 / M_PI; }

}  // namespace

class RotationMethods : public testing::TestWithParam<RotationMethod> {};
INSTANTIATE_TEST_SUITE_P(PaperAndFeature, RotationMethods,
                         testing::Values(RotationMethod::kMoments, RotationMethod::kFeature));

TEST_P(RotationMethods, RecoversTheRotationOfAnAsymmetricObject) {
  Views views = training_views(test::ell());
  int within_one_step = 0, total = 0;
  for (int deg = 5; deg < 360; deg += 25) {
    test::SceneObject q = test::ell();
    q.theta = (deg + 3) * M_PI / 180;  // off the training grid, noisy
    const Sample s = sample_of(q, test::Noise{0.001, 0, uint64_t(deg)});
    const RotationEstimate e = estimate_rotation(s.shape, s.feature.data(), views.view(), with_method(GetParam()));
    ++total;
    within_one_step += angle_error_deg(e.alpha, q.theta) <= 10.0;
    EXPECT_EQ(e.candidate_count, 6u);
    for (uint32_t c = 1; c < e.candidate_count; ++c) {
      if (GetParam() == RotationMethod::kMoments) {  // nearest normals first
        EXPECT_LE(e.candidates[c - 1].normal_angle, e.candidates[c].normal_angle);
      } else {  // least feature distance first, and the first is the chosen view
        EXPECT_LE(e.candidates[c - 1].score, e.candidates[c].score);
      }
    }
    if (GetParam() == RotationMethod::kFeature) {
      EXPECT_EQ(e.view, e.candidates[0].view);
    }
  }
  // The paper reports 87.5% within one step for asymmetric objects.
  EXPECT_GE(within_one_step * 100, total * 80) << within_one_step << "/" << total;
}

TEST_P(RotationMethods, ASymmetricObjectIsConfusedOnlyByItsSymmetry) {
  // The box is symmetric under a half turn: errors are near 0° or near 180°.
  Views views = training_views(test::box());
  for (int deg = 10; deg < 360; deg += 40) {
    test::SceneObject q = test::box();
    q.theta = deg * M_PI / 180;
    const Sample s = sample_of(q);
    const RotationEstimate e = estimate_rotation(s.shape, s.feature.data(), views.view(), with_method(GetParam()));
    const double err = angle_error_deg(e.alpha, q.theta);
    EXPECT_TRUE(err <= 10.0 || err >= 170.0) << deg << "° estimated as " << e.alpha * 180 / M_PI << "°";
  }
}

TEST(Rotation, SignatureHalvesAndNormal) {
  const ShapeSignature s = sample_of(test::box()).shape;
  EXPECT_NEAR(s.moments[0] + s.moments[2], 1.0, 1e-6);  // shares of the pixels
  EXPECT_NEAR(s.normal.norm(), 1.0, 1e-5);
}

TEST(RotationFeature, IsTheBoxMeanAtEverySampledCell) {
  EXPECT_EQ(rotation_smoothing_radius(50), 4u);
  EXPECT_EQ(rotation_feature_length(50), 3u * 13 * 13);
  EXPECT_EQ(rotation_smoothing_radius(2), 1u);
  EXPECT_EQ(rotation_feature_length(2), 3u * 2 * 2);
  EXPECT_EQ(rotation_smoothing_radius(256), 21u);
  EXPECT_EQ(rotation_feature_length(256), 3u * 13 * 13);
  // A grid whose channel k at (r, c) is r + 100 c + 1000 k: the box mean at an inner sample
  // is its centre's value, at the corner the mean of the cells on the grid.
  const uint32_t g = 50;
  std::vector<float> grid(feature_length(g));
  for (uint32_t r = 0; r < g; ++r)
    for (uint32_t c = 0; c < g; ++c)
      for (uint32_t k = 0; k < 3; ++k) grid[3 * (r * g + c) + k] = float(r + 100 * c + 1000 * k);
  std::vector<float> out(rotation_feature_length(g));
  rotation_feature(grid.data(), g, out.data());
  const uint32_t s = 13;
  // Sample (2, 3) is cell (8, 12): window rows 4..12, columns 8..16.
  for (uint32_t k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(out[3 * (2 * s + 3) + k], float(8 + 1200 + 1000 * k));
  // Sample (0, 0): rows 0..4, columns 0..4, mean row 2, mean column 2.
  EXPECT_FLOAT_EQ(out[0], 2 + 200);
  // Sample (12, 12) is cell (48, 48): rows 44..49, columns 44..49, means 46.5.
  EXPECT_FLOAT_EQ(out[3 * (12 * s + 12) + 1], float(46.5 + 4650 + 1000));
}

TEST(RotationFeature, AThinPartMovedByItsWidthIsNearerThanAPartHidden) {
  // The synthetic mug's handle is 1.6 cm thick: one 10° step moves it by about that. Compared
  // on the raw grid features, the views nearest a handle-in-sight query are often ones where
  // the handle is hidden; on the smoothed rotation features they are its neighbours.
  const test::SceneObject mug = test::mug();
  std::vector<ShapeSignature> shapes;
  std::vector<double> alphas;
  std::vector<std::vector<float>> raw, smooth;
  for (int i = 0; i < 36; ++i) {
    test::SceneObject o = mug;
    o.theta = i * 10 * M_PI / 180;
    Sample s = sample_of(o, {}, 50);
    shapes.push_back(s.shape);
    alphas.push_back(o.theta);
    raw.push_back(std::move(s.grid));
    smooth.push_back(std::move(s.feature));
  }
  auto rows_of = [](const std::vector<std::vector<float>>& f) {
    std::vector<const float*> rows;
    for (const auto& x : f) rows.push_back(x.data());
    return rows;
  };
  const std::vector<const float*> raw_rows = rows_of(raw), smooth_rows = rows_of(smooth);
  const ClassRotationViews raw_views{shapes.data(), alphas.data(), raw_rows.data(), 36, feature_length(50)};
  const ClassRotationViews smooth_views{shapes.data(), alphas.data(), smooth_rows.data(), 36, rotation_feature_length(50)};
  int raw_right = 0, smooth_right = 0, queries = 0;
  for (int deg = 4; deg < 360; deg += 10, ++queries) {
    test::SceneObject q = mug;
    q.theta = deg * M_PI / 180;
    const Sample s = sample_of(q, test::Noise{0.001, 0, uint64_t(deg)}, 50);
    raw_right += angle_error_deg(estimate_rotation(s.shape, s.grid.data(), raw_views, RotationOptions{}).alpha, q.theta) <= 10.0;
    smooth_right +=
        angle_error_deg(estimate_rotation(s.shape, s.feature.data(), smooth_views, RotationOptions{}).alpha, q.theta) <= 10.0;
  }
  // Measured: raw 25, smoothed 32 of 36.
  EXPECT_GT(smooth_right, raw_right);
  EXPECT_GE(smooth_right, 30) << "of " << queries;
}
