#include "core/preprocess.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.h"
#include "synthetic_scene.h"
#include "training_set.h"

using namespace grasp;
using grasp::test::render;

namespace {

// Pixels where the object (not the table, not the floor) is the first surface hit.
size_t object_pixel_count(const Frame& f) {
  size_t n = 0;
  for (size_t i = 0; i < f.xyz().size(); i += 3)
    if (std::isfinite(f.xyz()[i]) && f.xyz()[i + 2] > 0.002f) ++n;
  return n;
}

}  // namespace

TEST(Preprocess, FindsTheTableAndKeepsTheObject) {
  const Frame f = render(test::can());
  PreprocessWorkspace ws;
  PreprocessResult r;
  const Eigen::Vector3d gp(0.6, 0, 0.1);
  preprocess(f.view(), &gp, PreprocessOptions{}, 1, ws, r);
  EXPECT_NEAR(r.table.normal.z(), 1.0, 1e-6);
  EXPECT_NEAR(r.table.offset, 0.0, 1e-4);  // float pixels: 0.1 mm
  const size_t truth = object_pixel_count(f);
  // Everything above the table belongs to the can; only points within ε_T of the table go.
  EXPECT_GT(r.points.size(), truth * 85 / 100);
  EXPECT_LE(r.points.size(), truth);
  for (const Eigen::Vector3f& p : r.points) EXPECT_GT(p.z(), 0.0099f);
  EXPECT_NEAR(r.mean.x(), 0.6 - 0.02, 0.03);  // the camera sees the can's near side
  EXPECT_NEAR(r.mean.y(), 0.0, 0.005);
  EXPECT_EQ(r.measured, r.removed_table + r.removed_isolation + r.removed_outliers + r.points.size());
  // Pixels ascending and matching points.
  for (size_t i = 1; i < r.pixels.size(); ++i) ASSERT_LT(r.pixels[i - 1], r.pixels[i]);
}

TEST(Preprocess, RecoversATiltedTablesNormal) {
  // The whole scene tilted by 6° about x: the table normal is known exactly.
  const Eigen::Isometry3d tilt(Eigen::AngleAxisd(6 * M_PI / 180, Eigen::Vector3d::UnitX()));
  const Frame f = test::transformed(render(test::box()), tilt, Coords::kBase);
  PreprocessWorkspace ws;
  PreprocessResult r;
  const Eigen::Vector3d gp = tilt * Eigen::Vector3d(0.6, 0, 0.1);
  preprocess(f.view(), &gp, PreprocessOptions{}, 3, ws, r);
  const Eigen::Vector3d expected = tilt.linear() * Eigen::Vector3d::UnitZ();
  EXPECT_LT(std::acos(std::min(1.0, r.table.normal.dot(expected))), 0.2 * M_PI / 180);
  // A tilt beyond the tolerance is not a table.
  const Eigen::Isometry3d steep(Eigen::AngleAxisd(30 * M_PI / 180, Eigen::Vector3d::UnitX()));
  const Frame g = test::transformed(render(test::box()), steep, Coords::kBase);
  EXPECT_THROW(preprocess(g.view(), nullptr, PreprocessOptions{}, 3, ws, r), Error);
}

TEST(Preprocess, IqrRuleRemovesInjectedOutliersAndKeepsInliers) {
  Frame clean = render(test::can());
  std::vector<float> xyz = clean.xyz();
  // Throw 40 object pixels 0.5 m up along z: far outside Q3 + 1.5 IQR of z.
  std::vector<size_t> moved;
  for (size_t i = 0; i < xyz.size() && moved.size() < 40; i += 3 * 37)
    if (std::isfinite(xyz[i]) && xyz[i + 2] > 0.02f) {
      xyz[i + 2] += 0.5f;
      moved.push_back(i / 3);
    }
  ASSERT_EQ(moved.size(), 40u);
  const Frame f(clean.width(), clean.height(), Coords::kBase, xyz);
  PreprocessOptions o;
  o.cluster_distance = 0.9;  // let isolation keep them: this test is about the IQR rule
  PreprocessWorkspace ws;
  PreprocessResult with, without;
  const Eigen::Vector3d gp(0.6, 0, 0.1);
  preprocess(f.view(), &gp, o, 1, ws, with);
  preprocess(clean.view(), &gp, o, 1, ws, without);
  for (size_t px : moved)
    EXPECT_FALSE(std::binary_search(with.pixels.begin(), with.pixels.end(), uint32_t(px))) << px;
  EXPECT_GE(with.removed_outliers, 40u);
  // Inliers stay: all but the moved pixels of the clean result survive.
  EXPECT_GE(with.points.size() + 40, without.points.size());
  EXPECT_LT(without.removed_outliers, without.points.size() / 50);
}

// The IQR rule alone, on one row of known values along x: 0..40, with 100, −50 and 70 added.
// Nearest-rank quartiles of the 44 values are 9 and 31 (IQR 22): k = 1.5 keeps [−24, 64], so the
// three added values go; k = 3 keeps [−57, 97], so only 100 goes.
TEST(RemoveOutliers, KeepsWhatLiesWithinKIqrOfTheQuartiles) {
  std::vector<float> xyz;
  for (int i = 0; i <= 40; ++i) xyz.insert(xyz.end(), {float(i), 0.f, 1.f});
  xyz.insert(xyz.end(), {100.f, 0.f, 1.f, -50.f, 0.f, 1.f, 70.f, 0.f, 1.f});
  const uint32_t n = uint32_t(xyz.size() / 3);
  const Frame f(n, 1, Coords::kBase, xyz);
  PreprocessWorkspace ws;
  for (uint32_t i = 0; i < n; ++i) ws.above.push_back(i);
  PreprocessOptions o;
  PreprocessResult out;
  remove_outliers(f.view(), o, ws, out);
  EXPECT_EQ(out.removed_outliers, 3u);
  EXPECT_EQ(out.points.size(), 41u);
  EXPECT_EQ(out.bbox[0], 0u);
  EXPECT_EQ(out.bbox[2], 40u);
  EXPECT_FLOAT_EQ(float(out.mean.x()), 20.f);
  o.iqr_step = 3.0;
  remove_outliers(f.view(), o, ws, out);
  EXPECT_EQ(out.removed_outliers, 1u);
  EXPECT_EQ(out.points.size(), 43u);
}

TEST(Preprocess, IsolatesTheObjectNearTheGraspPoint) {
  // Two objects: a can at y = −0.15 and a box at y = +0.15; p_g on each picks each.
  test::SceneObject both = test::can();
  both.parts[0].center.y() = -0.15;
  test::Part b = test::box().parts[0];
  b.center.y() = 0.15;
  both.parts.push_back(b);
  const Frame f = render(both);
  PreprocessWorkspace ws;
  PreprocessResult r;
  const Eigen::Vector3d on_can(0.6, -0.15, 0.1), on_box(0.6, 0.15, 0.08);
  preprocess(f.view(), &on_can, PreprocessOptions{}, 1, ws, r);
  EXPECT_NEAR(r.mean.y(), -0.15, 0.01);
  EXPECT_GT(r.removed_isolation, 100u);
  preprocess(f.view(), &on_box, PreprocessOptions{}, 1, ws, r);
  EXPECT_NEAR(r.mean.y(), 0.15, 0.01);
  // A grasp point far from everything finds no object.
  const Eigen::Vector3d nowhere(0.6, 0.0, 0.5);
  try {
    preprocess(f.view(), &nowhere, PreprocessOptions{}, 1, ws, r);
    FAIL() << "expected kNoObject";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), Status::kNoObject);
  }
}

// The concavity cut (isolation in clutter): objects that touch or stand on each other are one
// cluster by distance; cutting concave folds (kClutterConcavityAngle) keeps the object at p_g alone,
// and an object alone keeps its points with the cut. Exact renderings, so which object a
// point belongs to is known from its position.
namespace {

struct Isolated {
  size_t kept = 0, of_target = 0;
  double share() const { return double(of_target) / double(kept); }  // precision
};
template <class OnTarget>
Isolated isolate(const Frame& f, const Eigen::Vector3d& p_g, bool cut, OnTarget on_target) {
  PreprocessOptions o;
  o.concavity_angle = cut ? kClutterConcavityAngle : 0.0;
  PreprocessWorkspace ws;
  PreprocessResult r;
  preprocess(f.view(), &p_g, o, 1, ws, r);
  Isolated out;
  out.kept = r.points.size();
  for (const auto& p : r.points) out.of_target += on_target(p.cast<double>());
  return out;
}

// A can touching the side of a box (radius 5 cm at y 8 cm, the box's face at y 3 cm), a grasp
// point on the can, and which points are the can's.
test::Part touching_can() {
  test::Part can = test::can().parts[0];
  can.center.y() = 0.08;
  return can;
}
test::SceneObject can_touching_a_box() {
  test::SceneObject touching = test::box();
  touching.parts.push_back(touching_can());
  return touching;
}
const Eigen::Vector3d kOnCan(0.6, 0.08, 0.14);
bool is_can(const Eigen::Vector3d& p) { return std::hypot(p.x() - 0.6, p.y() - 0.08) < 0.052; }

}  // namespace

TEST(Preprocess, TheConcavityCutKeepsTouchingAndStackedObjectsApart) {
  const Frame side_by_side = render(can_touching_a_box(), test::vga_camera());
  const Isolated cut = isolate(side_by_side, kOnCan, true, is_can);
  EXPECT_LT(isolate(side_by_side, kOnCan, false, is_can).share(), 0.8) << "without the cut the box is in the can's cluster";
  EXPECT_GT(cut.share(), 0.99);
  // Recall against the can rendered alone.
  test::SceneObject can_alone;
  can_alone.parts = {touching_can()};
  const Isolated alone = isolate(render(can_alone, test::vga_camera()), kOnCan, true, is_can);
  EXPECT_GT(double(cut.of_target), 0.85 * double(alone.of_target));

  // A small box standing on a larger one (its faces inset from the larger one's).
  test::SceneObject stacked;
  stacked.parts = {test::Part{false, {0, 0, 0.04}, {0.08, 0.06, 0.04}}, test::Part{false, {0, 0, 0.11}, {0.04, 0.03, 0.03}}};
  const Frame pile = render(stacked, test::vga_camera());
  auto is_top = [](const Eigen::Vector3d& p) { return p.z() > 0.0805; };
  const Eigen::Vector3d on_top(0.6, 0.0, 0.14);
  EXPECT_LT(isolate(pile, on_top, false, is_top).share(), 0.8);
  EXPECT_GT(isolate(pile, on_top, true, is_top).share(), 0.99);
  // And p_g on the lower box keeps the lower box without the one on it.
  auto is_bottom = [](const Eigen::Vector3d& p) { return p.z() < 0.0815; };
  EXPECT_GT(isolate(pile, Eigen::Vector3d(0.6, -0.05, 0.08), true, is_bottom).share(), 0.99);

  // A convex object alone keeps its points.
  for (const test::SceneObject& o : {test::can(), test::box()}) {
    const Frame f = render(o, test::vga_camera());
    const Eigen::Vector3d on(0.6, 0.0, 0.1);
    auto any = [](const Eigen::Vector3d&) { return true; };
    EXPECT_GT(double(isolate(f, on, true, any).kept), 0.97 * double(isolate(f, on, false, any).kept));
  }
}

// A frame stored mirrored (its columns reversed) turns the grid's tangent normals away from
// the camera; the cut still finds the same object (the table's sampling differs with the pixel
// order, so the points kept may differ by a few).
TEST(Preprocess, TheConcavityCutDoesNotDependOnTheImagesHandedness) {
  const Frame f = render(can_touching_a_box(), test::vga_camera());
  std::vector<float> mirrored(f.xyz().size());
  const uint32_t w = f.width(), h = f.height();
  for (uint32_t v = 0; v < h; ++v)
    for (uint32_t u = 0; u < w; ++u)
      for (int k = 0; k < 3; ++k)
        mirrored[3 * (size_t(v) * w + (w - 1 - u)) + size_t(k)] = f.xyz()[3 * (size_t(v) * w + u) + size_t(k)];
  const Frame m(w, h, f.coords(), std::move(mirrored));
  const Isolated a = isolate(f, kOnCan, true, is_can), b = isolate(m, kOnCan, true, is_can);
  EXPECT_GT(b.share(), 0.99);
  EXPECT_NEAR(double(b.kept), double(a.kept), 0.01 * double(a.kept));
}

TEST(Preprocess, SensorFrameCaptureEstimatesUp) {
  const test::Camera cam;
  const Frame base = render(test::can(), cam);
  const Frame sensor = test::transformed(base, cam.pose().inverse(), Coords::kSensor);
  PreprocessWorkspace ws;
  PreprocessResult rb, rs;
  const Eigen::Vector3d gp(0.6, 0, 0.1);
  const Eigen::Vector3d gp_sensor = cam.pose().inverse() * gp;
  preprocess(base.view(), &gp, PreprocessOptions{}, 1, ws, rb);
  preprocess(sensor.view(), &gp_sensor, PreprocessOptions{}, 1, ws, rs);
  // The implied frame's up is the base's up, seen from the camera.
  const Eigen::Vector3d up_in_sensor = rs.working_from_input.linear().transpose() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d truth = cam.pose().linear().transpose() * Eigen::Vector3d::UnitZ();
  EXPECT_LT((up_in_sensor - truth).norm(), 1e-3);
  // Same object pixels, up to a handful at the table boundary.
  EXPECT_NEAR(double(rs.pixels.size()), double(rb.pixels.size()), rb.pixels.size() * 0.01);
}

// Sensor input is tested against the table in input coordinates and only kept points are moved
// into the working frame; the result must be exactly that of moving every point first (in
// float, as the working frame is built) and testing it there. Stressed with points placed within
// ±1 µm of ±ε from the table, in rows that no plane sample or neighbourhood fit reads (so the
// plane, and hence where ±ε lies, is the same with and without them).
TEST(Preprocess, SensorFrameTableTestIsTheTestOnMovedPoints) {
  test::Camera cam;  // 640 x 480: the 9-pixel fits around the ~10-pixel sample grid leave free rows
  cam.width = 640;
  cam.height = 480;
  cam.focal = 560;
  const Frame sensor = test::transformed(render(test::can(), cam), cam.pose().inverse(), Coords::kSensor);
  const PreprocessOptions o;
  PreprocessWorkspace ws;
  PreprocessResult first;
  preprocess(sensor.view(), nullptr, o, 1, ws, first);
  const uint32_t w = sensor.width(), h = sensor.height();
  const int stride = std::max(1, int(std::sqrt(double(w) * h / 3000)));  // the plane sample's grid
  const int half = int(o.neighbourhood_size / 2);
  std::vector<float> xyz = sensor.xyz();
  const Eigen::Isometry3d in_from_w = first.working_from_input.inverse();
  int placed = 0;
  for (uint32_t v = 0; v < h && placed < 404; ++v) {
    if (std::abs(int(v % uint32_t(stride)) - stride / 2) <= half) continue;  // a fit may read this row
    for (uint32_t u = 0; u < w && placed < 404; ++u) {
      float* p = &xyz[3 * (size_t(v) * w + u)];
      if (!is_measured(p)) continue;
      const Eigen::Vector3d q = first.working_from_input * Eigen::Vector3d(p[0], p[1], p[2]);
      const double d = first.table.signed_distance(q);
      if (std::abs(d) >= o.table_epsilon) continue;  // table pixels only
      const double target = ((placed / 101) % 2 ? -1 : 1) * o.table_epsilon + (placed % 101 - 50) * 2e-8;
      const Eigen::Vector3d moved = in_from_w * (q + (target - d) * first.table.normal);
      for (int k = 0; k < 3; ++k) p[k] = float(moved[k]);
      ++placed;
    }
  }
  ASSERT_EQ(placed, 404);
  const Frame stressed(w, h, Coords::kSensor, xyz);
  PreprocessResult r;
  preprocess(stressed.view(), nullptr, o, 1, ws, r);
  // The reference: every point moved with the reported transform, tested on the reported plane.
  const Eigen::Matrix3f rot = r.working_from_input.linear().cast<float>();
  const Eigen::Vector3f t = r.working_from_input.translation().cast<float>();
  const Eigen::Vector3f n = r.table.normal.cast<float>();
  const float off = float(r.table.offset), eps = float(o.table_epsilon);
  uint32_t measured = 0, kept = 0, near_eps = 0;
  for (size_t i = 0; i < size_t(w) * h; ++i) {
    const Eigen::Vector3f q = rot * Eigen::Map<const Eigen::Vector3f>(&xyz[3 * i]) + t;
    if (!is_measured(q.data())) continue;
    ++measured;
    const float d = n[0] * q[0] + n[1] * q[1] + n[2] * q[2] + off;
    if (std::abs(std::abs(d) - eps) < 2e-6f) ++near_eps;
    if (std::abs(d) < eps || d < 0) continue;
    ++kept;
  }
  EXPECT_GE(near_eps, 400u);  // the placed points do straddle ±ε of the plane this run found
  EXPECT_EQ(r.measured, measured);
  EXPECT_EQ(r.measured - r.removed_table, kept);
}

TEST(Preprocess, ReportsWhyNothingWasFound) {
  std::vector<float> nan(64 * 48 * 3, NAN);
  const Frame empty(64, 48, Coords::kBase, nan);
  PreprocessWorkspace ws;
  PreprocessResult r;
  try {
    preprocess(empty.view(), nullptr, PreprocessOptions{}, 1, ws, r);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), Status::kNoObject);
    EXPECT_NE(std::string(e.what()).find("plane"), std::string::npos) << e.what();
  }
  PreprocessOptions bad;
  bad.iqr_step = -1;
  const Frame f = render(test::can());
  EXPECT_THROW(preprocess(f.view(), nullptr, bad, 1, ws, r), Error);
}

TEST(Preprocess, SameSeedSameResult) {
  const Frame f = render(test::mug(), {}, test::Noise{0.002, 0.01, 3});
  PreprocessWorkspace ws;
  PreprocessResult a, b;
  preprocess(f.view(), nullptr, PreprocessOptions{}, 42, ws, a);
  preprocess(f.view(), nullptr, PreprocessOptions{}, 42, ws, b);
  EXPECT_EQ(a.pixels, b.pixels);
  EXPECT_EQ(a.table.normal, b.table.normal);
}
