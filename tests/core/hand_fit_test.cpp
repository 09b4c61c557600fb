// Layer 3's fit check (core/hand_fit.h): which of the nearest demonstrations the hand spans.
#include "core/hand_fit.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.h"

using namespace grasp;

namespace {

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

TEST(HandFit, TheFitCheckTakesTheNearestDemonstrationTheHandSpans) {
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

TEST(HandFit, PreferringCentredGripsTakesTheClosingAxisNearestTheCentreOfMass) {
  // A bar 6 cm deep (x), 30 cm long (y), 10 cm tall, seen from +x; top grasps closing across
  // its depth. Demonstration 1, at p_g, grips it 10 cm from its middle; demonstration 2, 10 cm
  // from p_g, at its middle. Both fit.
  const std::vector<Eigen::Vector3f> bar = box_front_and_top(0.06, 0.30, 0.10);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : bar) mean += p.cast<double>();
  mean /= double(bar.size());
  const Eigen::Vector3d down(0, 0, -1), top = Eigen::Vector3d(0, 0, 0.15) - mean;
  std::vector<ApproachRecord> recs;
  recs.push_back({0, 0.0, top + Eigen::Vector3d(0, 0.10, 0), tool_rotation(down, Eigen::Vector3d::UnitX()), 1});
  recs.push_back({0, 0.0, top, tool_rotation(down, Eigen::Vector3d::UnitX()), 2});
  const ApproachTable table(recs, 1);
  const ApproachQuery query{0, 0.0, mean + recs[0].relative_position, mean};
  HandFit hand;
  hand.max_aperture = 0.15;
  const ObservedSurface surface{bar.data(), bar.size(), nullptr, nullptr};
  const ApproachResult first = approach(table, query, hand, surface);
  EXPECT_EQ(first.demonstration, 1u);  // the default: the first that fits
  EXPECT_TRUE(first.fits);
  hand.prefer_centred = 2;
  const ApproachResult centred = approach(table, query, hand, surface);
  EXPECT_EQ(centred.demonstration, 2u);
  EXPECT_TRUE(centred.fits);
  EXPECT_EQ(centred.fit_tried, 2u);
  EXPECT_NEAR(centred.distance, 0.10, 1e-6);
  hand.prefer_centred = 1;  // of one, the first
  EXPECT_EQ(approach(table, query, hand, surface).demonstration, 1u);
  hand.prefer_centred = 33;
  EXPECT_THROW(hand.validate(), Error);
}

TEST(HandFit, TheFitCheckLeavesTheUnseenSideTheRestOfTheAperture) {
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

TEST(HandFit, TheFitCheckRejectsAnEdgeMetAcrossItsCorner) {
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

TEST(HandFit, HandFitValidationNamesTheField) {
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

}  // namespace
