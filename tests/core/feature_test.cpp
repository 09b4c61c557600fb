#include "core/feature.h"

#include <gtest/gtest.h>

#include "synthetic_scene.h"

using namespace grasp;

namespace {

std::vector<float> feature_of(const Frame& f, uint32_t grid, CanonicalView* keep = nullptr, double* height = nullptr) {
  PreprocessWorkspace ws;
  PreprocessResult r;
  preprocess(f.view(), nullptr, PreprocessOptions{}, 1, ws, r);
  CanonicalView view;
  object_view(f.view(), r, view);
  std::vector<float> out(feature_length(grid));
  std::vector<uint32_t> counts;
  grid_feature(view, grid, out.data(), counts);
  if (keep) *keep = view;
  if (height) *height = r.height;
  return out;
}

}  // namespace

TEST(Feature, LengthIsThreeGridSquared) { EXPECT_EQ(feature_length(50), 7500u); }

// The size block: the object's extents in metres (height, width across the view, depth along
// it) times the weight; the grid feature before it is the paper's.
TEST(Feature, TheSizeBlockIsTheObjectsExtents) {
  EXPECT_EQ(feature_length(50, 0), 7500u);
  EXPECT_EQ(feature_length(50, 2.5), 7500u + kSizeFeatures);
  // A box 0.16 wide (x), 0.06 deep (y), 0.10 high, seen from the camera at x ≈ 0 looking
  // along +x: across the view it is about 0.06, its height 0.10.
  CanonicalView view;
  double height = 0;
  feature_of(render(test::box()), 20, &view, &height);
  float size[kSizeFeatures];
  size_feature(view, height, 2.5, size);
  EXPECT_NEAR(size[0] / 2.5, 0.10, 0.002);
  EXPECT_NEAR(size[1] / 2.5, 0.06, 0.01);
  EXPECT_GT(size[2] / 2.5, 0.02);  // depth: the visible part of 0.16
  EXPECT_LT(size[2] / 2.5, 0.17);
}

TEST(Feature, InvariantUnderTranslation) {
  const Frame f = test::render(test::mug());
  const Eigen::Isometry3d shift(Eigen::Translation3d(0.3, -0.2, 0.1));
  const Frame g = test::transformed(f, shift, Coords::kBase);
  const auto a = feature_of(f, 50), b = feature_of(g, 50);
  EXPECT_LT(test::relative_difference(a, b), 1e-4);
}

TEST(Feature, NearlyInvariantUnderAChangeOfDistance) {
  // The same mug seen from 1.5× farther along the same line of sight: the pixel box shrinks,
  // the grid follows it, the cells average the same parts of the object.
  test::Camera near_cam, far_cam;
  far_cam.eye = near_cam.target + 1.5 * (near_cam.eye - near_cam.target);
  const auto near_f = feature_of(test::render(test::mug(), near_cam), 20);
  const auto far_f = feature_of(test::render(test::mug(), far_cam), 20);
  const auto other = feature_of(test::render(test::box(), near_cam), 20);
  const double same = test::relative_difference(near_f, far_f), different = test::relative_difference(near_f, other);
  EXPECT_LT(same, 0.5);  // measured 0.42: perspective and cell aliasing
  EXPECT_LT(same, different / 2) << same << " vs " << different;
}

TEST(Feature, ObjectNarrowerThanTheGridAndLastColumn) {
  // A 3 × 2 pixel object: the paper's floor(Δ) would be 0. Every pixel lands in a cell inside
  // the grid, the last pixel column in the last grid column, and the cells are the points.
  // The frame around it measured nothing: no viewpoint, so the paper's pixel grid.
  PreprocessResult r;
  const uint32_t width = 10;
  const std::vector<float> nothing(size_t(width) * 8 * 3, NAN);
  const FrameRef frame(width, 8, Coords::kBase, nothing.data(), 0);
  for (uint32_t v = 4; v < 6; ++v)
    for (uint32_t u = 2; u < 5; ++u) {
      r.pixels.push_back(v * width + u);
      r.points.emplace_back(float(u), float(v), 1.0f);
    }
  r.mean = Eigen::Vector3d(3, 4.5, 1);
  r.bbox[0] = 2, r.bbox[1] = 4, r.bbox[2] = 4, r.bbox[3] = 5;
  const uint32_t g = 50;
  std::vector<float> out(feature_length(g), -99.f);
  std::vector<uint32_t> counts;
  CanonicalView view;
  object_view(frame, r, view);
  ASSERT_FALSE(view.from_viewpoint);
  grid_feature(view, g, out.data(), counts);
  uint32_t filled = 0;
  for (uint32_t c : counts) filled += c > 0;
  EXPECT_EQ(filled, 6u);
  // Pixel (u=4, v=5) — last column and row of the box — is cell (49 * 2/2 ...) row 25, col 33.
  const size_t last = size_t(25) * g + 33;
  EXPECT_EQ(counts[last], 1u);
  EXPECT_FLOAT_EQ(out[3 * last + 0], 1.0f);   // 4 − 3
  EXPECT_FLOAT_EQ(out[3 * last + 1], 0.5f);   // 5 − 4.5
  // Empty cells are exactly 0.
  EXPECT_EQ(out[3 * (size_t(49) * g + 49)], 0.f);
  // Grid equal to the box: one pixel per cell, the last index is G − 1, never G.
  grid_feature(view, 3, out.data(), counts);
  EXPECT_EQ(counts.size(), 9u);
  for (size_t i = 0; i < 6; ++i) EXPECT_EQ(counts[i], 1u);
}
