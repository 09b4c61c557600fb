// The physics judge's calibration (include/grasp/physics.h): each test is a physical fact whose
// answer is known without looking at any grasp score — a friction limit, a torque capacity, an
// object left alone, a gentle approach, a smooth lift, a verdict that does not depend on the
// time step. The judge's parameters were chosen by these and by the physical sources its header
// cites, never by the success rates it gives.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "physics_scenes.h"

using namespace physics_scenes;

namespace {

constexpr double kG = 9.81;
const double GRASP_PHYSICS_OPTIONS_INIT_CONTACT_FORCE = grasp_physics_options GRASP_PHYSICS_OPTIONS_INIT.contact_force;

// A grasp from above: the tool's z straight down, the closing axis along the base's y, the
// palm face at (x, y, z).
void top_pose(double x, double y, double z, double out[16]) {
  // tool x = y × z = (0,1,0) × (0,0,−1) = (−1,0,0).
  const double m[16] = {-1, 0, 0, x,  //
                        0, 1, 0, y,   //
                        0, 0, -1, z,  //
                        0, 0, 0, 1};
  std::memcpy(out, m, sizeof m);
}

// A trial with its states every `interval` s.
struct Recorded {
  grasp_physics_result result = GRASP_PHYSICS_RESULT_INIT;
  std::vector<grasp_physics_state> states;
};
Recorded recorded(grasp_physics* p, const grasp_sim_scene* s, const double pose[16], double interval) {
  Recorded r;
  uint32_t n = 0;
  EXPECT_EQ(grasp_physics_trial_recorded(p, s, pose, interval, nullptr, 0, &n, &r.result), GRASP_OK)
      << grasp_physics_error_message();
  r.states.resize(n);
  EXPECT_EQ(grasp_physics_trial_recorded(p, s, pose, interval, r.states.data(), n, &n, &r.result), GRASP_OK);
  return r;
}

// The angle between two poses' rotations, rad, and the distance between their origins, m.
double angle_between(const double a[16], const double b[16]) {
  double trace = 0;  // trace(Ra^T Rb)
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) trace += a[4 * r + c] * b[4 * r + c];
  return std::acos(std::max(-1.0, std::min(1.0, (trace - 1) / 2)));
}
double distance_between(const double a[16], const double b[16]) {
  return std::sqrt(std::pow(a[3] - b[3], 2) + std::pow(a[7] - b[7], 2) + std::pow(a[11] - b[11], 2));
}

grasp_physics_options with_pads(double mu) {
  grasp_physics_options o = GRASP_PHYSICS_OPTIONS_INIT;
  o.pad_friction = mu;
  return o;
}

}  // namespace

// A box 7 cm deep (the fingers' reach, so that its centre of mass lies on the closing axis
// through the pads' centres) held square between the jaws carries what friction carries: its
// weight under 2 μ F is held with under 2 mm of slip up to 80 % of that limit, and it falls
// beyond 110 %.
TEST(PhysicsCalibration, ACentredBoxIsHeldUpTo80PercentOfItsFrictionLimitAndFallsBeyond110) {
  for (const double mu : {0.5, 1.0}) {
    const grasp_physics_options o = with_pads(mu);
    auto p = judge(&o);
    for (const double share : {0.5, 0.8, 1.1}) {
      auto b = box(0.07, 0.06, 0.12);
      const double mass = share * 2 * mu * o.grip_force / kG;
      ASSERT_EQ(grasp_sim_object_set_mass(b.get(), mass), GRASP_OK);
      auto s = scene_with(b.get());
      double pose[16];
      side_pose(0.07, 0.0, 0.06, 0.0, pose);
      const grasp_physics_result r = run(p.get(), s.get(), pose);
      std::printf("mu %.1f, %3.0f%% of the friction limit (%.2f kg): %s, slip %.2f mm, closed %s\n", mu, share * 100, mass,
                  grasp_physics_reason_name(r.reason), r.slip * 1e3, grasp_physics_closed_reason_name(r.closed_reason));
      EXPECT_EQ(r.closed_reason, GRASP_PHYSICS_CLOSED) << "mu " << mu << " share " << share;
      if (share <= 0.8) {
        EXPECT_EQ(r.reason, GRASP_PHYSICS_OK) << "mu " << mu << " share " << share << ": " << r.message;
        EXPECT_LT(r.slip, 0.002) << "mu " << mu << " share " << share;
      } else {
        EXPECT_NE(r.reason, GRASP_PHYSICS_OK) << "mu " << mu << " share " << share;
      }
    }
  }
}

// The same limit on a cylinder, which touches each finger along a line between the pad's
// spheres: the built-in plastic bottle (6.8 cm across) gripped from the side at mid-height.
TEST(PhysicsCalibration, ACylinderIsHeldUpTo80PercentOfItsFrictionLimitAndFallsBeyond110) {
  for (const double mu : {0.5, 1.0}) {
    const grasp_physics_options o = with_pads(mu);
    auto p = judge(&o);
    for (const double share : {0.8, 1.1}) {
      grasp_sim_object* raw = nullptr;
      ASSERT_EQ(grasp_sim_object_create_builtin(&raw, "plastic_bottle"), GRASP_OK);
      ObjectPtr bottle(raw);
      const double mass = share * 2 * mu * o.grip_force / kG;
      ASSERT_EQ(grasp_sim_object_set_mass(raw, mass), GRASP_OK);
      auto s = scene_with(raw);
      double pose[16];
      side_pose(0.068, 0.0, 0.10, 0.0, pose);
      const grasp_physics_result r = run(p.get(), s.get(), pose);
      std::printf("cylinder, mu %.1f, %3.0f%% of the friction limit (%.2f kg): %s, slip %.2f mm\n", mu, share * 100, mass,
                  grasp_physics_reason_name(r.reason), r.slip * 1e3);
      EXPECT_EQ(r.closed_reason, GRASP_PHYSICS_CLOSED);
      if (share <= 0.8) {
        EXPECT_EQ(r.reason, GRASP_PHYSICS_OK) << "mu " << mu << ": " << r.message;
        EXPECT_LT(r.slip, 0.002) << "mu " << mu;
      } else {
        EXPECT_NE(r.reason, GRASP_PHYSICS_OK) << "mu " << mu;
      }
    }
  }
}

// A bar lying on the table gripped from above 10 cm from its centre of mass: gravity's torque
// about the closing axis, W × 10 cm, against the pads' torsional capacity
// (grasp_physics_pad_capacity). Under half of it the bar turns less than 2°; over 1.5× it turns
// more than 20°.
TEST(PhysicsCalibration, AnOffCentreGripTurnsOnlyWhenGravitysTorqueExceedsThePadsCapacity) {
  const double lever = 0.10;
  for (const double mu : {0.5, 1.0}) {
    // Only the pads hold it: the palm stops 1 cm above the bar (the hand goes no further than
    // the planned pose) and is no wider than the fingers, so that the bar's top edge, turning,
    // passes under it (the default 6 cm palm stops the bar at 23°). Lifted 25 cm, so that the
    // bar swings free of the table.
    grasp_sim_hand narrow = GRASP_SIM_HAND_INIT;
    narrow.palm_width = narrow.finger_width;
    grasp_physics_options o = with_pads(mu);
    o.hand = &narrow;
    o.approach_overshoot = 0;
    o.lift = 0.25;
    double capacity = 0;
    ASSERT_EQ(grasp_physics_pad_capacity(&o, &capacity), GRASP_OK) << grasp_physics_error_message();
    auto p = judge(&o);
    for (const double share : {0.5, 1.5}) {
      auto b = box(0.30, 0.05, 0.08);
      const double mass = share * capacity / (lever * kG);
      ASSERT_EQ(grasp_sim_object_set_mass(b.get(), mass), GRASP_OK);
      auto s = scene_with(b.get());
      double pose[16];
      top_pose(0.6 + lever, 0.0, 0.09, pose);
      const grasp_physics_result r = run(p.get(), s.get(), pose);
      std::printf("mu %.1f: capacity %.3f N m; torque %.0f%% of it (%.3f kg): %s, turned %.2f deg, slip %.1f mm\n", mu,
                  capacity, share * 100, mass, grasp_physics_reason_name(r.reason), r.turn * 180 / M_PI, r.slip * 1e3);
      EXPECT_EQ(r.closed_reason, GRASP_PHYSICS_CLOSED);
      if (share < 1) {
        EXPECT_LT(r.turn, 2 * M_PI / 180) << "mu " << mu;
        EXPECT_EQ(r.reason, GRASP_PHYSICS_OK) << r.message;
      } else {
        EXPECT_GT(r.turn, 20 * M_PI / 180) << "mu " << mu;
      }
    }
  }
}

// The grasp check's weight rule (grasp/sim.h, rule 7) and MuJoCo on the same grips of a 30 × 5
// × 10 cm bar from above, the palm 5 mm over it: what the pads carry by friction (a 3 kg bar
// through its centre of mass, 34 N against 2 × μ 1 × 15 N) and by torsion (1 kg gripped 12 cm
// from its centre, 1.36 N·m against the contact patches' 0.6 N·m) both judges refuse, and a
// 0.5 kg bar through its centre both hold. Between them they differ, and the check is the
// stricter: 1 kg 6–9 cm off centre turns 0.5–7° in MuJoCo's hand, its top edge against the
// palm, and stays within the held verdict's 2 cm of slip; the check, weighing the pads alone,
// calls it turning.
TEST(PhysicsCalibration, TheChecksWeightRuleAndThePhysicsAgreeOnWhatThePadsCannotCarry) {
  auto p = judge();
  grasp_sim_hand weighing = GRASP_SIM_HAND_INIT;
  weighing.grip_force = GRASP_SIM_GRIP_FORCE;
  struct Case {
    double kg, offset;
    int check;  // GRASP_SIM_GRASP_*
    bool held;
  };
  for (const Case& c : {Case{0.5, 0.0, GRASP_SIM_GRASP_OK, true}, Case{3.0, 0.0, GRASP_SIM_GRASP_TOO_HEAVY, false},
                        Case{1.0, 0.12, GRASP_SIM_GRASP_TURNS, false}}) {
    auto b = box(0.30, 0.05, 0.10);
    ASSERT_EQ(grasp_sim_object_set_mass(b.get(), c.kg), GRASP_OK);
    auto s = scene_with(b.get());
    double planned[16], pose[16];
    top_pose(0.6 + c.offset, 0.0, 0.4, planned);
    ASSERT_EQ(grasp_sim_approach(s.get(), &weighing, planned, GRASP_SIM_EXECUTE_STANDOFF, pose), GRASP_OK)
        << grasp_error_message();
    grasp_sim_grasp_result g = GRASP_SIM_GRASP_RESULT_INIT;
    ASSERT_EQ(grasp_sim_check_grasp(s.get(), &weighing, pose, &g), GRASP_OK) << grasp_error_message();
    const grasp_physics_result r = run(p.get(), s.get(), pose);
    std::printf("%.1f kg, %2.0f cm off centre: check %s (load %.2f of 1, torque %.2f of %.2f N m); physics %s, "
                "turned %.1f deg\n",
                c.kg, 100 * c.offset, grasp_sim_grasp_reason_name(g.reason), g.load_share, g.torque, g.torque_capacity,
                grasp_physics_reason_name(r.reason), r.turn * 180 / M_PI);
    EXPECT_EQ(g.reason, c.check) << g.message;
    EXPECT_EQ(r.reason == GRASP_PHYSICS_OK, c.held) << r.message;
    EXPECT_NEAR(g.mass, c.kg, 1e-12);
    // Both weigh the same solid: the bar's centre.
    EXPECT_NEAR(g.centre_of_mass[0], 0.6, 1e-9);
    EXPECT_NEAR(g.centre_of_mass[2], 0.05, 1e-9);
  }
}

// The capacity is what the pad's spheres give: 2 μ F × their mean distance from the pad's
// centre, 2 × 2 of them at the centres of the quarters of the 2.5 × 7 cm plate.
TEST(PhysicsCalibration, ThePadsCapacityIsTwiceMuTimesGripForceTimesTheirMeanLever) {
  grasp_physics_options o = GRASP_PHYSICS_OPTIONS_INIT;
  double c = 0;
  ASSERT_EQ(grasp_physics_pad_capacity(&o, &c), GRASP_OK);
  const double lever = std::hypot(0.025 / 4, 0.07 / 4);
  EXPECT_NEAR(c, 2 * 1.0 * 15 * lever, 1e-12);
  o.pad_friction = 0.5;
  o.grip_force = 30;
  ASSERT_EQ(grasp_physics_pad_capacity(&o, &c), GRASP_OK);
  EXPECT_NEAR(c, 2 * 0.5 * 30 * lever, 1e-12);
  o.pad_friction = -1;
  EXPECT_EQ(grasp_physics_pad_capacity(&o, &c), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_physics_pad_capacity(nullptr, nullptr), GRASP_E_INVALID_ARGUMENT);
}

// The object weighs as its solid, whatever shape it collides as: a flagpole (2 × 2 × 20 cm) at
// a corner of a 10 × 10 × 2 cm base has its centre of mass (1.14, 1.14, 4.14) cm from the base's
// centre, where its convex hull's would be far higher. Its tipping angle, from that centre to
// the base's nearest edge, is atan(3.86 / 4.14) = 43.0°, as the hull and as convex pieces.
TEST(PhysicsCalibration, AnObjectWeighsAsItsSolidNotAsItsHull) {
  auto flagpole = boxes({{-0.05, 0.05, -0.05, 0.05, 0.0, 0.02}, {0.03, 0.05, 0.03, 0.05, 0.02, 0.22}});
  auto s = scene_with(flagpole.get());
  const double base = 10 * 10 * 2, pole = 2 * 2 * 20;
  const double cx = 4 * pole / (base + pole), cz = (1 * base + 12 * pole) / (base + pole);  // cm
  const double expected = std::atan2(5 - cx, cz);
  for (const uint32_t collision : {GRASP_PHYSICS_COLLISION_HULL, GRASP_PHYSICS_COLLISION_DECOMPOSED}) {
    grasp_physics_options o = GRASP_PHYSICS_OPTIONS_INIT;
    o.collision = collision;
    auto p = judge(&o);
    double pose[16];
    side_pose(0.10, 0.30, 0.06, 0.0, pose);  // beside it: only its standing is judged
    const grasp_physics_result r = run(p.get(), s.get(), pose);
    std::printf("flagpole as %s: tipping angle %.2f deg (the solid's %.2f deg)\n", collision ? "pieces" : "its hull",
                r.tipping_angle * 180 / M_PI, expected * 180 / M_PI);
    EXPECT_NEAR(r.tipping_angle, expected, 1e-4);  // as it rests: sunk a few micrometres
    EXPECT_NEAR(r.mass, 400 * (base + pole) * 1e-6, 1e-9);
    // And it turns as that solid: the model's inertia about the centre of mass, about z, is the
    // two boxes' (each m (a² + b²) / 12, moved to the common centre by m d²).
    const std::string path = ::testing::TempDir() + "grasp_flagpole.xml";
    ASSERT_EQ(grasp_physics_save_mjcf(p.get(), s.get(), path.c_str()), GRASP_OK) << grasp_physics_error_message();
    std::ifstream f(path);
    std::stringstream text;
    text << f.rdbuf();
    std::remove(path.c_str());
    const size_t at = text.str().find("fullinertia=\"");
    ASSERT_NE(at, std::string::npos);
    double ixx = 0, iyy = 0, izz = 0;
    std::istringstream(text.str().substr(at + 13)) >> ixx >> iyy >> izz;
    const double rho = 400, mb = rho * base * 1e-6, mp = rho * pole * 1e-6, c = cx / 100;
    const double izz_solid = mb * (0.1 * 0.1 + 0.1 * 0.1) / 12 + mb * 2 * c * c + mp * (0.02 * 0.02 * 2) / 12 +
                             mp * 2 * (0.04 - c) * (0.04 - c);
    EXPECT_NEAR(izz, izz_solid, 1e-9 + 1e-6 * izz_solid);
  }
}

// The paper's verdict sees what a closing did. A box too heavy to slide (100 kg) standing
// wholly on the +y side of the hand's closing axis: only the +y finger reaches it (each finger
// closes to the axis) — one side. A light panel (1 × 10 × 30 cm, tipping angle 1.9°) met near
// its top by the palm, square, is caught by the fingers even when it is struck at 25 cm/s
// (closed; the guarded 1 cm/s leaves it standing). Struck there by the tip of one finger, the
// hand beside it, it topples and the fingers close on air — pushed over.
TEST(PhysicsCalibration, TheClosedVerdictSeesOneSideAndPushedOver) {
  auto p = judge();
  auto heavy = box(0.07, 0.04, 0.12);
  ASSERT_EQ(grasp_sim_object_set_mass(heavy.get(), 100.0), GRASP_OK);
  auto s = scene_with(heavy.get());
  double pose[16];
  side_pose(0.07, -0.035, 0.06, 0.0, pose);  // the box's 4 cm from y = +1.5 to +5.5 cm of the hand
  const grasp_physics_result one = run(p.get(), s.get(), pose);
  std::printf("heavy box beside the axis: %s, %s\n", grasp_physics_closed_reason_name(one.closed_reason),
              grasp_physics_reason_name(one.reason));
  EXPECT_EQ(one.closed_reason, GRASP_PHYSICS_CLOSED_ONE_SIDE);
  EXPECT_NE(one.reason, GRASP_PHYSICS_OK);
  auto panel = box(0.01, 0.10, 0.30);
  auto sp = scene_with(panel.get());
  side_pose(0.01, 0.0, 0.26, 0.0, pose);
  const grasp_physics_result square = run(p.get(), sp.get(), pose);
  EXPECT_EQ(square.closed_reason, GRASP_PHYSICS_CLOSED);
  EXPECT_LT(square.tilt, square.tipping_angle);
  grasp_physics_options fast = GRASP_PHYSICS_OPTIONS_INIT;
  fast.approach_speed = 0.25;
  auto pf = judge(&fast);
  EXPECT_EQ(run(pf.get(), sp.get(), pose).closed_reason, GRASP_PHYSICS_CLOSED);
  side_pose(0.01, 0.12, 0.26, 0.0, pose);  // the −y finger 4.5 cm from the panel's centre line
  const grasp_physics_result over = run(pf.get(), sp.get(), pose);
  std::printf("panel met near its top: tipping angle %.2f deg, %s (tilted %.1f deg), %s\n", over.tipping_angle * 180 / M_PI,
              grasp_physics_closed_reason_name(over.closed_reason), over.tilt * 180 / M_PI,
              grasp_physics_reason_name(over.reason));
  EXPECT_NEAR(over.tipping_angle, std::atan(0.005 / 0.15), 1e-4);
  EXPECT_EQ(over.closed_reason, GRASP_PHYSICS_CLOSED_PUSHED_OVER);
}

// What an object stands up to is measured as it rests on the table: a 6 × 6 × 12 cm box whose
// mesh is turned 3° about x in its own frame (a scan not levelled) settles onto its face and
// stands up to atan(3 / 6) = 26.6°, as an upright one does. In its own frame only one edge of
// its base lies within 2 mm of its lowest point.
TEST(PhysicsCalibration, ATiltedMeshStandsOnItsBaseAsItRests) {
  const double sx = 0.06, sy = 0.06, sz = 0.12, a = 3 * M_PI / 180;
  std::vector<double> v;
  for (int i = 0; i < 8; ++i) {
    const double x = (i & 1 ? 0.5 : -0.5) * sx, y = (i & 2 ? 0.5 : -0.5) * sy, z = i & 4 ? sz : 0.0;
    v.push_back(x);
    v.push_back(std::cos(a) * y - std::sin(a) * z);
    v.push_back(std::sin(a) * y + std::cos(a) * z + 0.5 * sy * std::sin(a));  // its lowest corner at z = 0
  }
  grasp_sim_object* raw = nullptr;
  ASSERT_EQ(grasp_sim_object_create_mesh(&raw, "tilted", v.data(), 8, kBoxFaces, 12), GRASP_OK) << grasp_error_message();
  ObjectPtr tilted(raw);
  auto s = scene_with(raw);
  auto p = judge();
  double pose[16];
  side_pose(0.10, 0.30, 0.06, 0.0, pose);  // beside it
  const grasp_physics_result r = run(p.get(), s.get(), pose);
  std::printf("box turned 3 deg in its frame: tipping angle %.2f deg\n", r.tipping_angle * 180 / M_PI);
  EXPECT_NEAR(r.tipping_angle, std::atan(0.5), 0.2 * M_PI / 180);
}

// Objects nobody touches stay where they were put: from the end of the settling (the first
// state at or after 50 ms) to the end of a whole trial that passes beside them, less than
// 0.1 mm and 0.1°.
TEST(PhysicsCalibration, AnUntouchedObjectStaysWhereItRests) {
  std::vector<ObjectPtr> objects;
  objects.push_back(box(0.07, 0.06, 0.12));
  for (const char* name : {"mug", "plastic_bottle", "drill", "coffee_can", "detergent"}) {
    grasp_sim_object* o = nullptr;
    ASSERT_EQ(grasp_sim_object_create_builtin(&o, name), GRASP_OK);
    objects.emplace_back(o);
  }
  auto p = judge();
  for (const auto& object : objects) {
    auto s = scene_with(object.get());
    double pose[16];
    side_pose(0.10, 0.30, 0.06, 0.0, pose);  // 30 cm to the side: the hand passes it
    const Recorded rec = recorded(p.get(), s.get(), pose, 0.01);
    ASSERT_GT(rec.states.size(), 10u);
    size_t settled = 0;
    while (rec.states[settled].time < 0.05 - 1e-9) ++settled;
    const grasp_physics_state &a = rec.states[settled], &e = rec.states.back();
    const double moved = distance_between(a.object_pose, e.object_pose), turned = angle_between(a.object_pose, e.object_pose);
    std::printf("untouched %.2f s: moved %.4f mm, turned %.4f deg (sank %.4f mm settling)\n", e.time - a.time, moved * 1e3,
                turned * 180 / M_PI, (rec.states[0].object_pose[11] - a.object_pose[11]) * 1e3);
    EXPECT_GT(e.time - a.time, 1.0);
    EXPECT_LT(moved, 1e-4);
    EXPECT_LT(turned, 0.1 * M_PI / 180);
    EXPECT_EQ(rec.result.reason, GRASP_PHYSICS_NO_CONTACT);
  }
}

// The guarded approach stops on contact: until the fingers close, the palm's first touch
// moves a resting object less than 1 mm and loads the hand less than 5 N — a light box met
// square by the palm, and the teacher's demonstrations of the built-in objects.
TEST(PhysicsCalibration, TheApproachStopsOnContactWithoutPushing) {
  auto p = judge();
  auto b = box(0.07, 0.06, 0.12);
  ASSERT_EQ(grasp_sim_object_set_mass(b.get(), 0.1), GRASP_OK);
  auto s = scene_with(b.get());
  double pose[16];
  side_pose(0.07, 0.0, 0.06, 0.0, pose);
  const grasp_physics_result r = run(p.get(), s.get(), pose);
  std::printf("box 0.1 kg: pushed %.3f mm, impact %.2f N, load %.2f N\n", r.approach_push * 1e3, r.approach_peak,
              r.approach_load);
  EXPECT_EQ(r.touched, GRASP_PHYSICS_TOUCHED_OBJECT);
  EXPECT_LT(r.approach_push, 0.001);
  EXPECT_LT(r.approach_load, 5.0);
  EXPECT_LE(r.approach_load, GRASP_PHYSICS_OPTIONS_INIT_CONTACT_FORCE);
  EXPECT_NEAR(r.approach_travel, 0.10, 0.002);  // it stopped at the box's face
  size_t touched = 0;
  double impact_sum = 0;
  for (const char* name : {"mug", "plastic_bottle", "drill", "coffee_can", "mouthwash", "detergent"}) {
    grasp_sim_object* o = nullptr;
    ASSERT_EQ(grasp_sim_object_create_builtin(&o, name), GRASP_OK);
    ObjectPtr object(o);
    auto sc = scene_with(object.get());
    grasp_sim_teacher_options t = GRASP_SIM_TEACHER_OPTIONS_INIT;
    t.count = 8;
    std::vector<double> poses(16 * 8);
    uint32_t n = 0;
    ASSERT_EQ(grasp_sim_teach(sc.get(), &t, poses.data(), 8, &n), GRASP_OK) << grasp_error_message();
    double worst_push = 0, worst_load = 0, worst_peak = 0;
    for (uint32_t i = 0; i < n; ++i) {
      const grasp_physics_result d = run(p.get(), sc.get(), poses.data() + 16 * i);
      if (d.touched != GRASP_PHYSICS_TOUCHED_OBJECT) continue;
      ++touched;
      impact_sum += d.approach_peak;
      worst_push = std::max(worst_push, d.approach_push);
      worst_load = std::max(worst_load, d.approach_load);
      worst_peak = std::max(worst_peak, d.approach_peak);
    }
    std::printf("%s: %u demonstrations, the worst push %.3f mm, load %.2f N (impact %.2f N)\n", name, n, worst_push * 1e3,
                worst_load, worst_peak);
    EXPECT_LT(worst_push, 0.001) << name;
    EXPECT_LT(worst_load, 5.0) << name;
    EXPECT_LE(worst_load, GRASP_PHYSICS_OPTIONS_INIT_CONTACT_FORCE) << name;  // the back-off's doing
  }
  EXPECT_GT(touched, 10u);
  std::printf("first touch over %zu grasps: a mean impact of %.2f N\n", touched, impact_sum / double(touched));
}

// The lift is an arm's: the hand's acceleration, from its recorded heights every step, stays
// under the 2 m/s² an arm accelerates its tool at in a pick (the target's profile is
// lift_accel's 1.5; the hand, pulled by the arm's stiff weld, overshoots it a little at the
// profile's corners), and it ends at rest lift above where it closed.
TEST(PhysicsCalibration, TheLiftAcceleratesNoHarderThanAnArm) {
  auto p = judge();
  auto b = box(0.07, 0.06, 0.12);
  auto s = scene_with(b.get());
  double pose[16];
  side_pose(0.07, 0.0, 0.06, 0.0, pose);
  const grasp_physics_options o = GRASP_PHYSICS_OPTIONS_INIT;
  const Recorded rec = recorded(p.get(), s.get(), pose, o.timestep);
  std::vector<double> z;
  for (const auto& st : rec.states)
    if (st.phase >= GRASP_PHYSICS_PHASE_LIFT) z.push_back(st.hand_pose[11]);
  ASSERT_GT(z.size(), 100u);
  double peak = 0;
  for (size_t i = 2; i < z.size(); ++i)
    peak = std::max(peak, std::abs(z[i] - 2 * z[i - 1] + z[i - 2]) / (o.timestep * o.timestep));
  std::printf("lift: peak acceleration %.2f m/s^2 (limit %.1f), rose %.4f m\n", peak, o.lift_accel, z.back() - z.front());
  EXPECT_LT(peak, 2.0);
  EXPECT_NEAR(z.back() - z.front(), o.lift, 0.003);
  EXPECT_EQ(rec.result.reason, GRASP_PHYSICS_OK) << rec.result.message;
}

// A verdict is the physics', not the time step's: the planned grasps of
// tests/physics/data/planned_trials.json (70 of them, scripts/record_physics_trials.py: layer 3's
// poses for every built-in object) judged at 2 ms and at 1 ms agree on at least 95 % of both
// verdicts.
TEST(PhysicsCalibration, VerdictsDoNotDependOnTheTimeStep) {
  std::ifstream f(GRASP_PHYSICS_TEST_DATA "/planned_trials.json");
  ASSERT_TRUE(f) << "no " GRASP_PHYSICS_TEST_DATA "/planned_trials.json";
  const nlohmann::json doc = nlohmann::json::parse(f);
  const auto& trials = doc.at("trials");
  ASSERT_GE(trials.size(), 50u);
  grasp_physics_options fine = GRASP_PHYSICS_OPTIONS_INIT;
  fine.timestep /= 2;
  auto coarse_judge = judge(), fine_judge = judge(&fine);
  size_t same_held = 0, same_closed = 0, held = 0, closed = 0;
  for (const auto& t : trials) {
    grasp_sim_object* raw = nullptr;
    ASSERT_EQ(grasp_sim_object_create_builtin(&raw, t.at("object").get<std::string>().c_str()), GRASP_OK);
    ObjectPtr object(raw);
    grasp_sim_scene* s = nullptr;
    ASSERT_EQ(grasp_sim_scene_create(&s, nullptr), GRASP_OK);
    ScenePtr scene(s);
    ASSERT_EQ(grasp_sim_scene_set_object(s, raw, 0.6, 0.0, t.at("theta").get<double>()), GRASP_OK);
    const std::vector<double> pose = t.at("tool_pose").get<std::vector<double>>();
    ASSERT_EQ(pose.size(), 16u);
    const grasp_physics_result a = run(coarse_judge.get(), s, pose.data()), b = run(fine_judge.get(), s, pose.data());
    same_held += (a.reason == GRASP_PHYSICS_OK) == (b.reason == GRASP_PHYSICS_OK);
    same_closed += (a.closed_reason == GRASP_PHYSICS_CLOSED) == (b.closed_reason == GRASP_PHYSICS_CLOSED);
    held += a.reason == GRASP_PHYSICS_OK;
    closed += a.closed_reason == GRASP_PHYSICS_CLOSED;
    if ((a.reason == GRASP_PHYSICS_OK) != (b.reason == GRASP_PHYSICS_OK) ||
        (a.closed_reason == GRASP_PHYSICS_CLOSED) != (b.closed_reason == GRASP_PHYSICS_CLOSED))
      std::printf("%s at %.0f deg: 2 ms %s/%s, 1 ms %s/%s\n", t.at("object").get<std::string>().c_str(),
                  t.at("theta").get<double>() * 180 / M_PI, grasp_physics_reason_name(a.reason),
                  grasp_physics_closed_reason_name(a.closed_reason), grasp_physics_reason_name(b.reason),
                  grasp_physics_closed_reason_name(b.closed_reason));
  }
  const double n = double(trials.size());
  std::printf("%zu trials: held %zu, closed %zu at 2 ms; the same held verdict at 1 ms %zu, closed %zu\n", trials.size(), held,
              closed, same_held, same_closed);
  EXPECT_GE(same_held / n, 0.95);
  EXPECT_GE(same_closed / n, 0.95);
  // Both outcomes of both verdicts occur: agreement is not trivial.
  EXPECT_GT(held, 0u);
  EXPECT_LT(held, trials.size());
  EXPECT_GT(closed, 0u);
  EXPECT_LT(closed, trials.size());
}
