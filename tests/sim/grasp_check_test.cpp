// The grasp check on a cylinder: a known antipodal grasp holds; grasps that hit the table,
// are too wide, or squeeze outside the friction cone are rejected with their reason. On a
// bar: a grip through its centre of mass holds, one far from it turns out of the hand, an
// object heavier than the pads carry slips out.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "sim/grasp_check.h"
#include "test_scenes.h"

namespace grasp::sim {
namespace {

using testing::cylinder_object;

// A horizontal side grasp approaching along +x at height z, palm `standoff` from a cylinder
// of radius r at (0.6, 0), fingers closing along base y, rolled by `roll` about the approach.
Eigen::Isometry3d side_grasp(double r, double z, double standoff = 0.01, double roll = 0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(0, 0, -1);  // x = y × z
  R.col(1) = Eigen::Vector3d(0, 1, 0);   // closing
  R.col(2) = Eigen::Vector3d(1, 0, 0);   // approach
  T.linear() = Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()).toRotationMatrix() * R;
  T.translation() = Eigen::Vector3d(0.6 - r - standoff, 0, z);
  return T;
}

Scene cylinder_scene(double r, double h = 0.2) {
  Scene s;
  s.set_object(cylinder_object(r, h), 0.6, 0.0, 0.0);
  return s;
}

TEST(GraspCheck, AcceptsAnAntipodalGraspOnACylinder) {
  const Scene s = cylinder_scene(0.04);
  const Hand hand;
  const GraspCheckResult r = check_grasp(s, hand, side_grasp(0.04, 0.1));
  ASSERT_TRUE(r.ok()) << failure_name(r.reason) << ": " << r.message;
  EXPECT_NEAR(r.width, 0.08, 1e-3);
  EXPECT_LT(r.angle[0], 0.05);
  EXPECT_LT(r.angle[1], 0.05);
  EXPECT_NEAR(r.contact[0].y(), 0.04, 1e-3);
  EXPECT_NEAR(r.contact[1].y(), -0.04, 1e-3);
  EXPECT_GT(r.normal[0].y(), 0.99);   // out of the object, towards the +y plate
  EXPECT_LT(r.normal[1].y(), -0.99);
  EXPECT_TRUE(r.message.empty());
}

TEST(GraspCheck, RejectsAGraspThatHitsTheTable) {
  const Scene s = cylinder_scene(0.04);
  const GraspCheckResult r = check_grasp(s, Hand(), side_grasp(0.04, 0.015));
  EXPECT_EQ(r.reason, GraspFailure::kTableCollision) << r.message;
  EXPECT_NE(r.message.find("table"), std::string::npos);
}

TEST(GraspCheck, RejectsAnObjectTooWideForTheAperture) {
  const Scene s = cylinder_scene(0.1);  // 20 cm across, the Barrett opens 15 cm
  const GraspCheckResult r = check_grasp(s, Hand(), side_grasp(0.1, 0.1));
  EXPECT_EQ(r.reason, GraspFailure::kTooWide) << r.message;
  EXPECT_NE(r.message.find("wide"), std::string::npos);
}

TEST(GraspCheck, RejectsContactsOutsideTheFrictionCone) {
  const Scene s = cylinder_scene(0.04);
  // Closing axis 45° off the horizontal: the plates touch the wall, whose normal is
  // horizontal, 45° from the closing axis — outside atan(0.5) = 26.6°.
  const GraspCheckResult r = check_grasp(s, Hand(), side_grasp(0.04, 0.1, 0.01, M_PI / 4));
  EXPECT_EQ(r.reason, GraspFailure::kFrictionCone) << r.message;
  EXPECT_GT(r.angle[0], 0.6);
  // With enough friction the same grasp holds.
  Hand sticky;
  sticky.friction = 1.5;
  EXPECT_TRUE(check_grasp(s, sticky, side_grasp(0.04, 0.1, 0.01, M_PI / 4)).ok());
}

TEST(GraspCheck, RejectsAPalmInsideTheObject) {
  const Scene s = cylinder_scene(0.04);
  const GraspCheckResult r = check_grasp(s, Hand(), side_grasp(0.04, 0.1, -0.03));
  EXPECT_EQ(r.reason, GraspFailure::kObjectCollision) << r.message;
}

TEST(GraspCheck, RejectsAnOffCentreGraspWhoseFingerLandsOnTheObject) {
  const Scene s = cylinder_scene(0.04);
  Eigen::Isometry3d T = side_grasp(0.04, 0.1);
  T.translation().y() += 0.06;
  const GraspCheckResult r = check_grasp(s, Hand(), T);
  EXPECT_EQ(r.reason, GraspFailure::kObjectCollision) << r.message;
  EXPECT_NE(r.message.find("finger"), std::string::npos);
}

TEST(GraspCheck, ReportsNoContactWhenNothingIsBetweenTheFingers) {
  const Scene s = cylinder_scene(0.04);
  Eigen::Isometry3d T = side_grasp(0.04, 0.1);
  T.translation().y() += 0.3;
  const GraspCheckResult aside = check_grasp(s, Hand(), T);
  EXPECT_EQ(aside.reason, GraspFailure::kNoContact) << aside.message;
  // Too far back: the fingers (7 cm) do not reach the object.
  const GraspCheckResult far = check_grasp(s, Hand(), side_grasp(0.04, 0.1, 0.09));
  EXPECT_EQ(far.reason, GraspFailure::kNoContact) << far.message;
}

TEST(GraspCheck, RejectsAnObjectThinnerThanMinWidth) {
  Scene s;
  TriangleMesh sheet;
  sheet.append(make_box(0.1, 0.001, 0.2, {1, 2, 3}), translation(0, 0, 0.1));
  s.set_object(std::make_shared<const ObjectModel>(make_mesh_object("sheet", sheet)), 0.6, 0, 0);
  const GraspCheckResult r = check_grasp(s, Hand(), side_grasp(0.05, 0.1));
  EXPECT_EQ(r.reason, GraspFailure::kTooThin) << r.message;
}

TEST(GraspCheck, PandaHandIsNarrowerThanTheBarrett) {
  const Scene s = cylinder_scene(0.045);  // 9 cm: fits the Barrett, not the Panda
  EXPECT_TRUE(check_grasp(s, hand_preset("barrett"), side_grasp(0.045, 0.1)).ok());
  EXPECT_EQ(check_grasp(s, hand_preset("panda"), side_grasp(0.045, 0.1)).reason, GraspFailure::kTooWide);
}

TEST(GraspCheck, AGuardedApproachStopsBeforeThePalmTouches) {
  // Side and oblique approaches at many headings, tilts and offsets onto a cylinder's rim and a
  // box's edges: the hand stops `standoff` before its first contact with the object, so the
  // swept palm never hits it.
  const Hand hand;
  int approached = 0, at_object = 0;
  for (const Scene& s : {cylinder_scene(0.05, 0.14), [] {
         Scene b;
         b.set_object(testing::box_object(0.09, 0.06, 0.2), 0.6, 0.0, 0.4);
         return b;
       }()}) {
    for (int k = 0; k < 60; ++k) {
      const double heading = (k % 12) * M_PI / 6, tilt = (k / 12) * 0.15, dz = 0.02 * ((k * 7) % 5) - 0.04;
      const Eigen::Vector3d z(std::cos(heading) * std::cos(tilt), std::sin(heading) * std::cos(tilt), -std::sin(tilt));
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      const Eigen::Vector3d y = Eigen::Vector3d::UnitZ().cross(z).normalized();
      pose.linear().col(0) = y.cross(z);
      pose.linear().col(1) = y;
      pose.linear().col(2) = z;
      pose.translation() = Eigen::Vector3d(0.6, 0.0, 0.12 + dz) - 0.3 * z;
      const auto placed = approach_until_contact(s, hand, pose, 0.005);
      if (!placed) continue;
      ++approached;
      // Stopped 5 mm before its first contact with the object (or sooner, at the table).
      const double first = std::min(palm_clearance(s, hand, *placed), fingers_clearance(s, hand, *placed));
      EXPECT_GE(first, 0.005 - 1e-9) << k;
      at_object += std::abs(first - 0.005) < 1e-9;
      const GraspCheckResult r = check_grasp(s, hand, *placed);
      EXPECT_EQ(r.message.find("the palm hits"), std::string::npos) << k << ": " << r.message;
    }
  }
  EXPECT_GT(approached, 100);
  EXPECT_GT(at_object, approached * 3 / 4);
}

// Straight down, closing along base x, the palm centred at (x, 0) 40 cm up.
Eigen::Isometry3d down_at(double x) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = Eigen::Vector3d(0, 1, 0);  // x = y × z
  pose.linear().col(1) = Eigen::Vector3d(1, 0, 0);   // closing
  pose.linear().col(2) = Eigen::Vector3d(0, 0, -1);  // approach
  pose.translation() = Eigen::Vector3d(x, 0, 0.4);
  return pose;
}

TEST(GraspCheck, TheGuardedApproachStopsAtTheHandsFirstContactPalmFingerOrTable) {
  const Hand hand;  // 15 cm open, 7 cm fingers, 2 mm table clearance
  // A rim grasp of an open tray (20 × 20 cm, its bottom 1 cm thick, walls 1 cm thick and 5 cm
  // tall) across its +x wall: the inner finger is over the tray's bottom, the outer over the
  // table. The palm alone would stop 5 mm over the rim, the fingertips 1.5 cm under the table.
  TriangleMesh tray;
  tray.append(make_box(0.20, 0.20, 0.01, {200, 200, 200}), translation(0, 0, 0.005));
  for (const double side : {-1.0, 1.0}) {
    tray.append(make_box(0.01, 0.20, 0.05, {200, 200, 200}), translation(side * 0.095, 0, 0.025));
    tray.append(make_box(0.20, 0.01, 0.05, {200, 200, 200}), translation(0, side * 0.095, 0.025));
  }
  Scene s;
  s.set_object(std::make_shared<const ObjectModel>(make_mesh_object("tray", std::move(tray))), 0.6, 0.0, 0.0);
  const Eigen::Isometry3d rim = down_at(0.6 + 0.095);
  ASSERT_NEAR(palm_clearance(s, hand, rim), 0.4 - 0.05, 1e-9);
  ASSERT_NEAR(fingers_clearance(s, hand, rim), 0.4 - 0.01 - hand.finger_length, 1e-9);
  auto placed = approach_until_contact(s, hand, rim, 0.005);
  ASSERT_TRUE(placed);
  // The inner fingertip 5 mm over the bottom; the palm clear of the rim.
  EXPECT_NEAR(placed->translation().z(), 0.01 + hand.finger_length + 0.005, 1e-9);
  EXPECT_GT(palm_clearance(s, hand, *placed), 0.02);
  // Above the table, unlike the palm's stop: its fingertips 1.5 cm under the table top.
  EXPECT_NE(check_grasp(s, hand, *placed).reason, GraspFailure::kTableCollision);
  Eigen::Isometry3d palm_stop = rim;
  palm_stop.translation().z() = 0.05 + 0.005;
  EXPECT_EQ(check_grasp(s, hand, palm_stop).reason, GraspFailure::kTableCollision);

  // A 4 × 4 × 3 cm block from above: the fingers reach the table before the palm the block's
  // top; the approach stops with the fingertips table_clearance + 5 mm over the table.
  Scene block;
  block.set_object(testing::box_object(0.04, 0.04, 0.03), 0.6, 0.0, 0.0);
  placed = approach_until_contact(block, hand, down_at(0.6), 0.005);
  ASSERT_TRUE(placed);
  EXPECT_NEAR(placed->translation().z(), block.table.height + hand.table_clearance + 0.005 + hand.finger_length, 1e-9);
  const GraspCheckResult b = check_grasp(block, hand, *placed);
  EXPECT_TRUE(b.ok()) << b.message;

  // A finger first: a side grasp whose +y finger meets a post beside the cylinder's path.
  TriangleMesh post;
  post.append(make_cylinder(0.03, 0.2, 48, {200, 200, 200}), translation(0, 0, 0.1));
  post.append(make_box(0.02, 0.02, 0.2, {200, 200, 200}), translation(-0.03, 0.085, 0.1));
  Scene side;
  side.set_object(std::make_shared<const ObjectModel>(make_mesh_object("post", std::move(post))), 0.6, 0.0, 0.0);
  placed = approach_until_contact(side, hand, side_grasp(0.03, 0.1, 0.3), 0.005);
  ASSERT_TRUE(placed);
  EXPECT_NEAR(fingers_clearance(side, hand, *placed), 0.005, 1e-9);
  EXPECT_GT(palm_clearance(side, hand, *placed), 0.02);
  // Nothing in the path of the palm or the fingers: no approach, whatever the table.
  EXPECT_FALSE(approach_until_contact(block, hand, down_at(0.9), 0.005));
}

// A top grasp (approach straight down, closing along base y) of a 30 × 5 × 10 cm box lying
// along x, `offset` along the box from its middle, the palm 5 mm above its top.
Eigen::Isometry3d top_grasp(const Scene& s, double offset) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = Eigen::Vector3d(-1, 0, 0);  // x = y × z
  pose.linear().col(1) = Eigen::Vector3d(0, 1, 0);   // closing
  pose.linear().col(2) = Eigen::Vector3d(0, 0, -1);  // approach
  pose.translation() = Eigen::Vector3d(0.6 + offset, 0, 0.4);
  const auto placed = approach_until_contact(s, Hand(), pose, 0.005);
  EXPECT_TRUE(placed.has_value());
  return placed.value_or(pose);
}

Scene bar_scene(double kg) {
  Scene s;
  s.set_object(with_mass(*testing::box_object(0.30, 0.05, 0.10), kg), 0.6, 0.0, 0.0);
  return s;
}

TEST(GraspCheck, AGripFarFromTheCentreOfMassTurnsOutOfTheHand) {
  // 1 kg lifted at 1.5 m/s²: 11.3 N. Gripped through its centre of mass the pads (2 × μ 1 ×
  // 15 N = 30 N) carry it; 12 cm along the bar gravity's torque about the closing axis is
  // 11.3 N × 0.12 m = 1.36 N·m, more than the two 2.5 × 6.5 cm contact patches resist
  // (μ F (r₊ + r₋), r about 1.8 cm: about 0.55 N·m).
  const Scene s = bar_scene(1.0);
  Hand hand;
  hand.grip_force = GRASP_SIM_GRIP_FORCE;
  const GraspCheckResult centred = check_grasp(s, hand, top_grasp(s, 0.0));
  ASSERT_TRUE(centred.ok()) << failure_name(centred.reason) << ": " << centred.message;
  EXPECT_DOUBLE_EQ(centred.mass, 1.0);
  EXPECT_NEAR(centred.centre_of_mass.x(), 0.6, 1e-9);
  EXPECT_NEAR(centred.centre_of_mass.z(), 0.05, 1e-9);
  EXPECT_NEAR(centred.weight_across, 1.0 * (9.81 + 1.5), 1e-9);
  EXPECT_NEAR(centred.friction_capacity, 30.0, 1e-9);
  EXPECT_LT(centred.torque, 1e-9);
  EXPECT_NEAR(centred.load_share, std::pow(11.31 / 30, 2), 1e-6);
  EXPECT_GT(centred.torque_capacity, 0.4);
  EXPECT_LT(centred.torque_capacity, 0.7);

  const GraspCheckResult far = check_grasp(s, hand, top_grasp(s, 0.12));
  EXPECT_EQ(far.reason, GraspFailure::kTurns) << far.message;
  EXPECT_NEAR(far.lever, 0.12, 0.005);  // with the patches' middle 2 cm above the centre
  EXPECT_NEAR(far.torque, 11.31 * 0.12, 0.02);
  EXPECT_GT(far.load_share, 1.0);
  EXPECT_NE(far.message.find("centre of mass"), std::string::npos) << far.message;
  // 3 cm off centre: 0.34 N·m, within what the patches hold with the weight.
  const GraspCheckResult near = check_grasp(s, hand, top_grasp(s, 0.03));
  EXPECT_TRUE(near.ok()) << near.message;
  EXPECT_LT(near.load_share, 1.0);
  EXPECT_GT(near.load_share, centred.load_share);

  // The weight rule off (the default: the paper's check): the far grip passes, unweighed.
  const GraspCheckResult unweighed = check_grasp(s, Hand(), top_grasp(s, 0.12));
  EXPECT_TRUE(unweighed.ok()) << unweighed.message;
  EXPECT_EQ(unweighed.mass, 0.0);
  // A firmer grip holds it: 50 N per finger.
  Hand firm = hand;
  firm.grip_force = 50;
  EXPECT_TRUE(check_grasp(s, firm, top_grasp(s, 0.12)).ok());
}

TEST(GraspCheck, AnObjectHeavierThanThePadsCarrySlipsOut) {
  // 3 kg: 33.9 N, more than 2 × μ 1 × 15 N even through its centre of mass.
  const Scene s = bar_scene(3.0);
  Hand hand;
  hand.grip_force = GRASP_SIM_GRIP_FORCE;
  const GraspCheckResult r = check_grasp(s, hand, top_grasp(s, 0.0));
  EXPECT_EQ(r.reason, GraspFailure::kTooHeavy) << r.message;
  EXPECT_NE(r.message.find("slips"), std::string::npos) << r.message;
}

TEST(GraspCheck, AnObjectOfUnknownMassWeighsItsVolumeAtTheAssumedDensity) {
  // 30 × 5 × 10 cm = 1.5 l at 400 kg/m³: 0.6 kg, its centre of mass the box's centre (the
  // scene turned: the centre turns with it).
  Scene s;
  s.set_object(testing::box_object(0.30, 0.05, 0.10), 0.6, 0.1, 0.7);
  EXPECT_NEAR(s.enclosed_volume(), 0.0015, 1e-9);
  EXPECT_NEAR(s.object_mass(), 0.0015 * GRASP_SIM_ASSUMED_DENSITY, 1e-9);
  EXPECT_LT((s.centre_of_mass() - Eigen::Vector3d(0.6, 0.1, 0.05)).norm(), 1e-9);
  // An inward-wound mesh encloses the same solid.
  TriangleMesh inverted = testing::box_object(0.30, 0.05, 0.10)->mesh;
  for (auto& t : inverted.triangles) std::swap(t[1], t[2]);
  s.set_object(std::make_shared<const ObjectModel>(make_mesh_object("inverted", inverted)), 0.6, 0.0, 0.0);
  EXPECT_NEAR(s.enclosed_volume(), 0.0015, 1e-9);
  EXPECT_LT((s.centre_of_mass() - Eigen::Vector3d(0.6, 0.0, 0.05)).norm(), 1e-9);
}

TEST(GraspCheck, RefusesMisuse) {
  Scene empty;
  EXPECT_THROW(check_grasp(empty, Hand(), side_grasp(0.04, 0.1)), Error);
  const Scene s = cylinder_scene(0.04);
  Eigen::Isometry3d skew = side_grasp(0.04, 0.1);
  skew.matrix()(0, 0) = 2;
  EXPECT_THROW(check_grasp(s, Hand(), skew), Error);
  Hand bad;
  bad.max_aperture = -1;
  EXPECT_THROW(check_grasp(s, bad, side_grasp(0.04, 0.1)), Error);
  for (double Hand::*field : {&Hand::grip_force, &Hand::pad_friction, &Hand::lift_accel}) {
    Hand h;
    h.*field = -1;
    EXPECT_THROW(check_grasp(s, h, side_grasp(0.04, 0.1)), Error);
    h.*field = std::nan("");
    EXPECT_THROW(check_grasp(s, h, side_grasp(0.04, 0.1)), Error);
  }
}

}  // namespace
}  // namespace grasp::sim
