#include "core/view.h"

#include <gtest/gtest.h>

#include "core/approach.h"
#include "core/dataset.h"
#include "core/feature.h"
#include "core/rotation.h"
#include "synthetic_scene.h"

using namespace grasp;

namespace {

struct Seen {
  PreprocessResult object;
  CanonicalView view;
};

Seen see(const Frame& f) {
  PreprocessWorkspace ws;
  Seen s;
  preprocess(f.view(), nullptr, PreprocessOptions{}, 1, ws, s.object);
  object_view(f.view(), s.object, s.view);
  return s;
}

std::vector<float> feature(const CanonicalView& v, uint32_t grid = 30) {
  std::vector<float> out(feature_length(grid));
  std::vector<uint32_t> counts;
  grid_feature(v, grid, out.data(), counts);
  return out;
}

// Layer 2's rotation feature of a G = 30 grid feature.
std::vector<float> rotation_of(const std::vector<float>& grid) {
  std::vector<float> out(rotation_feature_length(30));
  rotation_feature(grid.data(), 30, out.data());
  return out;
}

// The paper's pixel grid for the same object: the view of a frame that measured nothing.
CanonicalView pixel_view(const Frame& f, const PreprocessResult& object) {
  const std::vector<float> nothing(f.xyz().size(), NAN);
  CanonicalView v;
  object_view(FrameRef(f.width(), f.height(), Coords::kBase, nothing.data(), 0), object, v);
  EXPECT_FALSE(v.from_viewpoint);
  return v;
}

}  // namespace

TEST(CanonicalView, RecoversTheCameraCentreOfABaseFrameCapture) {
  test::Camera cam;
  test::Noise noise;
  noise.sigma = 0.002;  // along the rays, as stereo depth noise is
  for (const auto& obj : {test::mug(), test::can(), test::box()}) {
    const Seen s = see(test::render(obj, cam, noise));
    ASSERT_TRUE(s.view.from_viewpoint);
    EXPECT_LT((s.view.viewpoint - cam.eye).norm(), 1e-3) << s.view.viewpoint.transpose();
    EXPECT_GE(s.view.row_planes, 3u);
    EXPECT_GE(s.view.column_planes, 3u);
    const Eigen::Vector3d d = s.object.mean - cam.eye;
    EXPECT_NEAR(s.view.bearing, std::atan2(d.y(), d.x()), 1e-3);
  }
}

TEST(CanonicalView, FallsBackToThePixelGridWhenTheCloudIsNoPinholeImage) {
  // Noise across the rays: a row's points no longer lie on a plane through one centre.
  test::Camera cam;
  Frame f = test::render(test::mug(), cam);
  std::vector<float> xyz = f.xyz();
  Rng rng(3);
  for (float& x : xyz)
    if (std::isfinite(x)) x += float(0.02 * (rng.uniform() - 0.5));
  const Frame g(f.width(), f.height(), Coords::kBase, std::move(xyz));
  PreprocessWorkspace ws;
  PreprocessOptions po;
  po.table_epsilon = 0.02;
  PreprocessResult r;
  preprocess(g.view(), nullptr, po, 1, ws, r);
  CanonicalView v;
  object_view(g.view(), r, v);
  EXPECT_FALSE(v.from_viewpoint);
  EXPECT_EQ(v.bearing, 0.0);
  EXPECT_EQ(v.box_min.x(), double(r.bbox[0]));
  EXPECT_EQ(v.box_size.x(), double(r.bbox[2] - r.bbox[0] + 1));
}

TEST(CanonicalView, AnObjectMovedSidewaysKeepsItsFeature) {
  // A solid of revolution looks the same from every bearing; off the image centre the pixel
  // grid still sees it rolled and sheared by the tilted camera's perspective.
  test::SceneObject centre = test::can(), side = test::can();
  side.y = 0.15;
  const Frame fc = test::render(centre), fs = test::render(side);
  const Seen c = see(fc), s = see(fs);
  ASSERT_TRUE(c.view.from_viewpoint && s.view.from_viewpoint);
  const double canonical = test::relative_difference(feature(c.view), feature(s.view));
  const double pixels = test::relative_difference(feature(pixel_view(fc, c.object)), feature(pixel_view(fs, s.object)));
  const double other = test::relative_difference(feature(c.view), feature(see(test::render(test::box())).view));
  EXPECT_LT(canonical, pixels / 2) << canonical << " vs " << pixels;
  EXPECT_LT(canonical, other / 4) << canonical << " vs another object " << other;
}

TEST(CanonicalView, SensorFrameCaptureHasTheSameView) {
  // The same capture in the camera's own coordinates: the viewpoint is the origin, and the
  // canonical view does not depend on the working frame preprocessing chose for it.
  test::Camera cam;
  const Frame base = test::render(test::mug(), cam);
  const Frame sensor = test::transformed(base, cam.pose().inverse(), Coords::kSensor);
  const Seen b = see(base), s = see(sensor);
  ASSERT_TRUE(b.view.from_viewpoint && s.view.from_viewpoint);
  EXPECT_LT(test::relative_difference(feature(b.view), feature(s.view)), 0.05);
}

// Rotation estimates within one 10° step of `queries` mug placements turned by 22.5° steps at
// (0.6, 0.15), against 36 training views at the image centre; `canonical` false: the paper's
// pixel grid and base-frame offsets throughout.
int rotations_right(bool canonical, int queries) {
  auto view_of = [&](const Frame& f) {
    Seen s = see(f);
    return canonical ? s.view : pixel_view(f, s.object);
  };
  std::vector<ShapeSignature> shapes;
  std::vector<double> apparent;
  std::vector<std::vector<float>> features;
  std::vector<const float*> rows;
  test::SceneObject obj = test::mug();
  for (int i = 0; i < 36; ++i) {
    obj.theta = i * 10 * M_PI / 180;
    const CanonicalView v = view_of(test::render(obj));
    shapes.push_back(shape_signature(v, true));
    apparent.push_back(wrap_angle_2pi(obj.theta - v.bearing));
    features.push_back(rotation_of(feature(v)));
  }
  for (const auto& f : features) rows.push_back(f.data());
  const ClassRotationViews views{shapes.data(), apparent.data(), rows.data(), 36, rotation_feature_length(30)};
  int right = 0;
  obj.y = 0.15;
  for (int k = 0; k < queries; ++k) {
    obj.theta = (k * 360.0 / queries + 5) * M_PI / 180;
    const CanonicalView q = view_of(test::render(obj));
    EXPECT_EQ(canonical, std::abs(q.bearing) > 0.2);  // the camera sees it from 15° aside
    const RotationEstimate e = estimate_rotation(shape_signature(q, true), rotation_of(feature(q)).data(), views, RotationOptions{});
    right += std::abs(wrap_angle_pi(e.alpha + q.bearing - obj.theta)) <= 10 * M_PI / 180;
  }
  return right;
}

TEST(CanonicalView, RotationIsEstimatedFromAnotherBearing) {
  // The apparent rotation the views match on, plus the query's bearing, is the rotation.
  const int canonical = rotations_right(true, 16), pixels = rotations_right(false, 16);
  EXPECT_GT(canonical, pixels);
  EXPECT_GE(canonical, 12);
}
