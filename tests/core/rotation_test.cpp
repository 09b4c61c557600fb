#include "core/rotation.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/approach.h"
#include "core/hand_fit.h"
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

TEST(Approach, BackProjectsTheDemonstratedRotationExactly) {
  // One class, demonstrations at 0° and 90°; the query object is at α_g = 80°.
  std::vector<ApproachRecord> recs;
  const Eigen::Matrix3d r0 = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d r90 = Eigen::AngleAxisd(-0.7, Eigen::Vector3d::UnitX()).toRotationMatrix();
  recs.push_back({0, 0.0, Eigen::Vector3d(0.05, 0, 0), r0, 10});
  recs.push_back({0, 0.0, Eigen::Vector3d(-0.05, 0, 0), r0.transpose(), 11});
  recs.push_back({0, M_PI / 2, Eigen::Vector3d(0, 0.05, 0.02), r90, 20});
  recs.push_back({0, M_PI / 2, Eigen::Vector3d(0, -0.05, 0.02), r90.transpose(), 21});
  const ApproachTable table(recs, 1);
  const Eigen::Vector3d mean(0.6, 0.1, 0.05);
  const double alpha_g = 80 * M_PI / 180;
  // p_g chosen so that, rotated by α_t = +10° about the mean, it lands on demonstration 20.
  const double alpha_t = 10 * M_PI / 180;
  const Eigen::Vector3d p_g = mean + rotation_z(-alpha_t) * Eigen::Vector3d(0, 0.05, 0.02);
  const ApproachResult r = table.lookup({0, alpha_g, p_g, mean});
  EXPECT_NEAR(r.alpha_t, alpha_t, 1e-12);
  EXPECT_NEAR(r.view_alpha, M_PI / 2, 1e-12);
  EXPECT_EQ(r.demonstration, 20u);
  EXPECT_NEAR(r.distance, 0.0, 1e-6);
  EXPECT_TRUE(r.projected_point.isApprox(mean + Eigen::Vector3d(0, 0.05, 0.02), 1e-9));
  EXPECT_TRUE(r.rotation.isApprox(rotation_z(-alpha_t) * r90, 1e-12));
  // The smallest rotation wraps around: α_g = 350° goes to the 0° view by +10°.
  const ApproachResult w = table.lookup({0, 350 * M_PI / 180, mean + Eigen::Vector3d(0.05, 0, 0), mean});
  EXPECT_NEAR(w.alpha_t, alpha_t, 1e-12);
  EXPECT_EQ(w.demonstration, 10u);
  EXPECT_THROW(table.lookup({1, 0, p_g, mean}), Error);
}

TEST(KdTree, MatchesBruteForce) {
  Rng rng(4);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 2000; ++i) pts.emplace_back(float(rng.uniform()), float(rng.uniform()), float(rng.uniform() * 0.1));
  const KdTree3 tree(pts);
  for (int q = 0; q < 300; ++q) {
    const Eigen::Vector3f p(float(rng.uniform() * 1.2 - 0.1), float(rng.uniform()), float(rng.uniform()));
    int64_t best = -1;
    float bd = INFINITY;
    for (size_t i = 0; i < pts.size(); ++i)
      if ((pts[i] - p).squaredNorm() < bd) bd = (pts[i] - p).squaredNorm(), best = int64_t(i);
    float d2;
    EXPECT_EQ(tree.nearest(p, &d2), best);
    EXPECT_FLOAT_EQ(d2, bd);
  }
  EXPECT_EQ(KdTree3().nearest(Eigen::Vector3f::Zero()), -1);
}

TEST(KdTree, KNearestMatchesASortOfAllDistances) {
  Rng rng(9);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 500; ++i) pts.emplace_back(float(rng.uniform()), float(rng.uniform()), float(rng.uniform()));
  pts.push_back(pts[17]);  // a tie: the lower index comes first
  const KdTree3 tree(pts);
  uint32_t index[64];
  float d2[64];
  for (int q = 0; q < 100; ++q) {
    const Eigen::Vector3f p = q == 0 ? pts[17] : Eigen::Vector3f(float(rng.uniform()), float(rng.uniform()), float(rng.uniform()));
    std::vector<std::pair<float, uint32_t>> all;
    for (uint32_t i = 0; i < pts.size(); ++i) all.push_back({(pts[i] - p).squaredNorm(), i});
    std::sort(all.begin(), all.end());
    for (size_t k : {size_t(1), size_t(7), size_t(64)}) {
      ASSERT_EQ(tree.nearest_k(p, k, index, d2), k);
      for (size_t j = 0; j < k; ++j) {
        EXPECT_EQ(index[j], all[j].second) << "query " << q << " k " << k << " rank " << j;
        EXPECT_FLOAT_EQ(d2[j], all[j].first);
      }
    }
  }
  EXPECT_EQ(tree.nearest_k(pts[17], 64, index, d2), 64u);
  EXPECT_EQ(index[0], 17u);
  EXPECT_EQ(index[1], 500u);
  EXPECT_EQ(tree.nearest_k(pts[0], 0, index, d2), 0u);
  EXPECT_EQ(KdTree3().nearest_k(Eigen::Vector3f::Zero(), 5, index, d2), 0u);
  const KdTree3 three({Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(3, 0, 0)});
  ASSERT_EQ(three.nearest_k(Eigen::Vector3f(2.9f, 0, 0), 10, index, d2), 3u);  // fewer than k
  EXPECT_EQ(index[0], 2u);
  EXPECT_EQ(index[1], 1u);
  EXPECT_EQ(index[2], 0u);
}

// The surface of an axis-aligned box (sx × sy × sz, on z = 0, centred on x = y = 0) seen from
// +x: its front face and top, as one view would measure them, every 5 mm.
static std::vector<Eigen::Vector3f> box_front_and_top(double sx, double sy, double sz) {
  std::vector<Eigen::Vector3f> pts;
  for (double y = -sy / 2; y <= sy / 2 + 1e-9; y += 0.005) {
    for (double z = 0; z <= sz + 1e-9; z += 0.005) pts.emplace_back(float(sx / 2), float(y), float(z));
    for (double x = -sx / 2; x <= sx / 2 + 1e-9; x += 0.005) pts.emplace_back(float(x), float(y), float(sz));
  }
  return pts;
}

// A tool rotation approaching along `approach` and closing along `closing` (unit, orthogonal):
// columns x = y × z, y = closing, z = approach.
static Eigen::Matrix3d tool_rotation(const Eigen::Vector3d& approach, const Eigen::Vector3d& closing) {
  Eigen::Matrix3d r;
  r.col(2) = approach;
  r.col(1) = closing;
  r.col(0) = closing.cross(approach);
  return r;
}

TEST(Approach, TheFitCheckTakesTheNearestDemonstrationTheHandSpans) {
  // A box 6 cm deep (x), 16 cm wide (y), 20 cm tall, seen from +x. Demonstration 1, the
  // nearest to p_g, comes down from above closing along y: across 16 cm. Demonstration 2,
  // 2 cm farther, comes down from above closing along x: across 6 cm. Demonstration 3 comes
  // from beside the box, where the palm meets nothing.
  const std::vector<Eigen::Vector3f> box = box_front_and_top(0.06, 0.16, 0.20);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : box) mean += p.cast<double>();
  mean /= double(box.size());
  const Eigen::Vector3d down(0, 0, -1);
  std::vector<ApproachRecord> recs;
  const Eigen::Vector3d top = Eigen::Vector3d(0, 0, 0.25) - mean;
  recs.push_back({0, 0.0, top, tool_rotation(down, Eigen::Vector3d::UnitY()), 1});
  recs.push_back({0, 0.0, top + Eigen::Vector3d(0, 0, 0.02), tool_rotation(down, Eigen::Vector3d::UnitX()), 2});
  recs.push_back({0, 0.0, top + Eigen::Vector3d(0, 0.3, -0.1), tool_rotation(down, Eigen::Vector3d::UnitX()), 3});
  const ApproachTable table(recs, 1);
  const Eigen::Vector3d p_g = mean + top;  // on demonstration 1

  // Off (the paper): the nearest.
  const ApproachResult paper = table.lookup({0, 0.0, p_g, mean});
  EXPECT_EQ(paper.demonstration, 1u);
  EXPECT_EQ(paper.fit_tried, 0u);
  EXPECT_FALSE(paper.fits);

  HandFit barrett;
  barrett.max_aperture = 0.15;
  barrett.validate();
  const ApproachResult fit = approach(table, {0, 0.0, p_g, mean}, barrett, {box.data(), box.size(), nullptr, nullptr});
  EXPECT_EQ(fit.demonstration, 2u);
  EXPECT_TRUE(fit.fits);
  EXPECT_EQ(fit.fit_tried, 2u);
  EXPECT_NEAR(fit.fit_width, 0.06, 1e-6);  // front face to back edge of the top
  EXPECT_NEAR(fit.distance, 0.02, 1e-6);
  EXPECT_TRUE(fit.rotation.isApprox(recs[1].rotation, 1e-12));

  // A wider hand spans the 16 cm side: the nearest fits.
  HandFit wide = barrett;
  wide.max_aperture = 0.17;
  const ApproachResult w = approach(table, {0, 0.0, p_g, mean}, wide, {box.data(), box.size(), nullptr, nullptr});
  EXPECT_EQ(w.demonstration, 1u);
  EXPECT_TRUE(w.fits);
  EXPECT_NEAR(w.fit_width, 0.16, 1e-6);

  // A hand narrower than both sides: none fits, the nearest is returned and says so.
  HandFit narrow = barrett;
  narrow.max_aperture = 0.05;
  const ApproachResult n = approach(table, {0, 0.0, p_g, mean}, narrow, {box.data(), box.size(), nullptr, nullptr});
  EXPECT_EQ(n.demonstration, 1u);
  EXPECT_FALSE(n.fits);
  EXPECT_EQ(n.fit_yaw, 0.0);
  // The three as demonstrated, then each turned 15° at a time out to ±90° (12 turns).
  EXPECT_EQ(n.fit_tried, 3u + 3u * 12u);
  EXPECT_NEAR(n.fit_width, 0.16, 1e-6);
  // With the camera known (on +x, above), a turned pose is tried only where the line of sight
  // is at least 53° off its closing axis (|cos| <= kYawSightLimit): demonstration 1 (closing
  // along y) turned ±15° and ±30°, demonstrations 2 and 3 (along x, the line of sight) turned
  // ±60°, ±75° and ±90°.
  const Eigen::Vector3d camera(1.0, 0, 0.5);
  const ApproachResult nc = approach(table, {0, 0.0, p_g, mean}, narrow, {box.data(), box.size(), nullptr, &camera});
  EXPECT_FALSE(nc.fits);
  EXPECT_EQ(nc.fit_tried, 3u + 4u + 6u + 6u);

  // Only the palm path that misses the box left to try: no fit.
  HandFit one = barrett;
  one.candidates = 1;
  const ApproachResult beside =
      approach(table, {0, 0.0, mean + recs[2].relative_position, mean}, one, {box.data(), box.size(), nullptr, nullptr});
  EXPECT_EQ(beside.demonstration, 3u);
  EXPECT_FALSE(beside.fits);
  EXPECT_EQ(beside.fit_width, 0.0);

  // A denser box (each point 16 times, 0.1 mm apart, more than kFitPoints in all) gives the
  // same choice.
  std::vector<Eigen::Vector3f> dense;
  for (const auto& p : box)
    for (int k = 0; k < 16; ++k) dense.push_back(p + Eigen::Vector3f(0, 0, 1e-4f * float(k)));
  ASSERT_GT(dense.size(), size_t(kFitPoints));
  EXPECT_EQ(approach(table, {0, 0.0, p_g, mean}, barrett, {dense.data(), dense.size(), nullptr, nullptr}).demonstration, 2u);
}

TEST(Approach, TheFitCheckLeavesTheUnseenSideTheRestOfTheAperture) {
  // Only the front face of a box is seen (x = 0.03, 16 cm wide, 20 cm tall), from a camera
  // on +x: how deep the box is, the camera does not see. The hand comes from above closing
  // along x, the line of sight.
  std::vector<Eigen::Vector3f> face;
  for (double y = -0.08; y <= 0.08 + 1e-9; y += 0.005)
    for (double z = 0; z <= 0.20 + 1e-9; z += 0.005) face.emplace_back(0.03f, float(y), float(z));
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : face) mean += p.cast<double>();
  mean /= double(face.size());
  const Eigen::Matrix3d r = tool_rotation(Eigen::Vector3d(0, 0, -1), Eigen::Vector3d::UnitX());
  const Eigen::Vector3d demo(0, 0, 0.25);  // the demonstrated hand, centred on x = 0
  const ApproachTable table({{0, 0.0, demo - mean, r, 7}}, 1);
  HandFit barrett;
  barrett.max_aperture = 0.15;
  const Eigen::Vector3d camera(1.0, 0, 0.5);
  const ApproachResult seen = approach(table, {0, 0.0, demo, mean}, barrett, {face.data(), face.size(), nullptr, &camera});
  const ApproachResult blind = approach(table, {0, 0.0, demo, mean}, barrett, {face.data(), face.size(), nullptr, nullptr});
  ASSERT_TRUE(seen.fits);
  ASSERT_TRUE(blind.fits);
  for (const ApproachResult* res : {&seen, &blind}) {
    EXPECT_EQ(res->demonstration, 7u);
    EXPECT_TRUE(res->demonstrated_position.isApprox(demo, 1e-12));
    // The hand moves along its closing axis only, by fit_shift.
    EXPECT_TRUE(res->hand_position.isApprox(demo + r.col(1) * res->fit_shift, 1e-12));
  }
  // Without a line of sight the hand is centred on what it sees: the face, at x = 0.03.
  EXPECT_NEAR(blind.fit_shift, 0.03, 1e-6);
  // With it, the camera-side plate (+x) stays near the face, and the far plate has room for
  // a box more than 12 cm deep, against 7.5 cm centred.
  const double near_plate = seen.hand_position.x() + barrett.max_aperture / 2;
  const double far_plate = seen.hand_position.x() - barrett.max_aperture / 2;
  EXPECT_GT(near_plate, 0.03);
  EXPECT_LT(near_plate, 0.03 + 2 * kNearClearance);
  EXPECT_GT(0.03 - far_plate, 0.12);
  EXPECT_NEAR(0.03 - (blind.hand_position.x() - barrett.max_aperture / 2), 0.075, 1e-6);

  // With friction: the face's normals (towards the camera, +x) face the camera-side plate;
  // the far plate meets the box where it is not seen, so that patch is not judged.
  const std::vector<Eigen::Vector3f> facing_camera(face.size(), Eigen::Vector3f::UnitX());
  HandFit firm = barrett;
  firm.friction = 0.5;
  const ArrayNormals toward_camera(facing_camera.data());
  const ApproachResult f = approach(table, {0, 0.0, demo, mean}, firm, {face.data(), face.size(), &toward_camera, &camera});
  EXPECT_TRUE(f.fits);
  EXPECT_EQ(f.fit_shift, seen.fit_shift);
  // A face turned 60° from the closing axis is outside a 26.6° cone: the demonstration does
  // not fit as shown, and the hand is turned about the vertical until its closing axis is
  // within the cone of the face's normal.
  const Eigen::Vector3f oblique(0.5f, 0.8660254f, 0.f);
  const std::vector<Eigen::Vector3f> turned(face.size(), oblique);
  const ArrayNormals turned_normals(turned.data());
  const ApproachResult t = approach(table, {0, 0.0, demo, mean}, firm, {face.data(), face.size(), &turned_normals, &camera});
  EXPECT_TRUE(t.fits);
  EXPECT_NE(t.fit_yaw, 0.0);
  EXPECT_GT(t.fit_tried, 1u);
  EXPECT_TRUE(t.rotation.isApprox(rotation_z(t.fit_yaw) * r, 1e-12));
  EXPECT_TRUE(t.demonstrated_position.isApprox(mean + rotation_z(t.fit_yaw) * (demo - mean), 1e-12));
  EXPECT_GE(std::abs(t.rotation.col(1).dot(oblique.cast<double>())), std::cos(std::atan(0.5)));
  EXPECT_TRUE(t.hand_position.isApprox(t.demonstrated_position + t.rotation.col(1) * t.fit_shift, 1e-12));
  EXPECT_EQ(f.fit_yaw, 0.0);  // the face seen square-on fits as demonstrated
}

TEST(Approach, TheFitCheckRejectsAnEdgeMetAcrossItsCorner) {
  // A square prism turned 45° (a diamond, corners at (±a, 0) and (0, ±a)), every face seen
  // with its normal. Demonstration 1, the nearest, closes along y: corner to corner, each
  // plate meets two faces 45° off its axis (their mean normal is the axis itself).
  // Demonstration 2, 1 cm farther, closes along (1, 1)/√2, across two faces.
  const double a = 0.05, h = 0.10;
  const Eigen::Vector3d corner[4] = {{a, 0, 0}, {0, a, 0}, {-a, 0, 0}, {0, -a, 0}};
  std::vector<Eigen::Vector3f> pts, normals;
  for (int f = 0; f < 4; ++f) {
    const Eigen::Vector3d p0 = corner[f], p1 = corner[(f + 1) % 4];
    const Eigen::Vector3d n = (0.5 * (p0 + p1)).normalized();
    for (double t = 0; t <= 1 + 1e-9; t += 0.02)
      for (double z = 0; z <= h + 1e-9; z += 0.005) {
        pts.push_back((p0 + t * (p1 - p0) + Eigen::Vector3d(0, 0, z)).cast<float>());
        normals.push_back(n.cast<float>());
      }
  }
  for (double x = -a; x <= a + 1e-9; x += 0.005)
    for (double y = -a; y <= a + 1e-9; y += 0.005)
      if (std::abs(x) + std::abs(y) <= a) {
        pts.emplace_back(float(x), float(y), float(h));
        normals.emplace_back(0.f, 0.f, 1.f);
      }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p.cast<double>();
  mean /= double(pts.size());
  const Eigen::Vector3d down(0, 0, -1), above = Eigen::Vector3d(0, 0, h + 0.05) - mean;
  const ApproachTable table({{0, 0.0, above, tool_rotation(down, Eigen::Vector3d::UnitY()), 1},
                             {0, 0.0, above + Eigen::Vector3d(0, 0, 0.01),
                              tool_rotation(down, Eigen::Vector3d(1, 1, 0).normalized()), 2}},
                            1);
  HandFit hand;
  hand.max_aperture = 0.15;
  // Without friction both fit (10 cm corner to corner): the nearest.
  const ArrayNormals faces(normals.data());
  EXPECT_EQ(approach(table, {0, 0.0, mean + above, mean}, hand, {pts.data(), pts.size(), &faces, nullptr}).demonstration, 1u);
  hand.friction = 0.5;  // a 26.6° cone
  const ApproachResult r = approach(table, {0, 0.0, mean + above, mean}, hand, {pts.data(), pts.size(), &faces, nullptr});
  EXPECT_EQ(r.demonstration, 2u);
  EXPECT_TRUE(r.fits);
  EXPECT_NEAR(r.fit_width, a * std::sqrt(2.0), 0.003);
  // Normals edge-on to the closing axis are no evidence: with only the top face's normals
  // (the sides seen edge-on, as from straight above), the nearest is kept.
  std::vector<Eigen::Vector3f> up(normals.size(), Eigen::Vector3f(0, 0, 1));
  const ArrayNormals top_only(up.data());
  EXPECT_EQ(approach(table, {0, 0.0, mean + above, mean}, hand, {pts.data(), pts.size(), &top_only, nullptr}).demonstration, 1u);
}

TEST(Approach, HandFitValidationNamesTheField) {
  HandFit h;
  h.validate();  // off: fine
  h.max_aperture = -0.1;
  EXPECT_THROW(h.validate(), Error);
  h.max_aperture = NAN;
  EXPECT_THROW(h.validate(), Error);
  h.max_aperture = 0.15;
  h.validate();
  h.finger_length = 0;
  try {
    h.validate();
    ADD_FAILURE() << "a zero finger length passed";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("finger_length"), std::string::npos) << e.what();
  }
  h.finger_length = 0.07;
  h.candidates = 0;
  EXPECT_THROW(h.validate(), Error);
  h.candidates = HandFit::kMaxFitCandidates + 1;
  EXPECT_THROW(h.validate(), Error);
  h.candidates = HandFit::kMaxFitCandidates;
  h.validate();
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
