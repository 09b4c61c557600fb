// libgrasp_physics through its C ABI (grasp/physics.h) and libgrasp's: trials in MuJoCo that
// must hold, that must fail, determinism, and refused input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "physics_scenes.h"

using namespace physics_scenes;

TEST(Physics, ABoxSquarelyBetweenTheJawsIsLiftedAndHeld) {
  auto b = box(0.06, 0.06, 0.12);
  auto s = scene_with(b.get());
  auto p = judge();
  double pose[16];
  side_pose(0.06, 0.0, 0.06, 0.01, pose);
  const grasp_physics_result r = run(p.get(), s.get(), pose);
  EXPECT_EQ(r.reason, GRASP_PHYSICS_OK) << r.message;
  EXPECT_EQ(r.touched, GRASP_PHYSICS_TOUCHED_OBJECT);
  EXPECT_GT(r.rise, 0.08);
  EXPECT_LT(r.slip, 0.02);
  EXPECT_NEAR(r.opening, 0.06, 0.005);  // the plates closed on the box's 6 cm
  EXPECT_NEAR(r.mass, 400 * 0.06 * 0.06 * 0.12, 1e-9);
  EXPECT_STREQ(r.message, "");
  // Closed, the paper's verdict, too; the box stands up to atan(3 cm / 6 cm) of tilt.
  EXPECT_EQ(r.closed_reason, GRASP_PHYSICS_CLOSED);
  EXPECT_STREQ(grasp_physics_closed_reason_name(r.closed_reason), "closed");
  EXPECT_NEAR(r.tipping_angle, std::atan(0.5), 1e-4);  // as it rests: sunk a few micrometres
  EXPECT_LT(r.tilt, 0.01);
  EXPECT_LT(r.turn, 0.01);
}

TEST(Physics, ClosingOnAirBesideTheBoxFails) {
  auto b = box(0.06, 0.06, 0.12);
  auto s = scene_with(b.get());
  auto p = judge();
  double pose[16];
  side_pose(0.06, 0.20, 0.06, 0.01, pose);  // 20 cm to the side: the hand passes it
  const grasp_physics_result r = run(p.get(), s.get(), pose);
  EXPECT_EQ(r.reason, GRASP_PHYSICS_NO_CONTACT) << r.message;
  EXPECT_EQ(r.closed_reason, GRASP_PHYSICS_CLOSED_NO_CONTACT);
  EXPECT_STREQ(grasp_physics_closed_reason_name(r.closed_reason), "no_contact");
  EXPECT_STREQ(grasp_physics_closed_reason_name(99), "unknown");
  EXPECT_EQ(r.touched, GRASP_PHYSICS_TOUCHED_NOTHING);
  EXPECT_LT(std::abs(r.rise), 0.005);
  EXPECT_STREQ(grasp_physics_reason_name(r.reason), "no_contact");
  // Too low: the fingers (2.5 cm wide about the tool's x) meet the table before the box, and
  // the result says what the approach stopped at.
  side_pose(0.06, 0.0, 0.008, 0.01, pose);
  const grasp_physics_result low = run(p.get(), s.get(), pose);
  EXPECT_EQ(low.touched, GRASP_PHYSICS_TOUCHED_TABLE);
  EXPECT_NE(low.reason, GRASP_PHYSICS_OK);
  if (low.reason == GRASP_PHYSICS_NO_CONTACT) {
    EXPECT_NE(std::string(low.message).find("table"), std::string::npos) << low.message;
  }
}

TEST(Physics, AGraspAcrossASideWiderThanTheApertureFails) {
  auto b = box(0.06, 0.20, 0.12);  // 20 cm across the closing axis; the hand opens 15 cm
  auto s = scene_with(b.get());
  auto p = judge();
  double pose[16];
  side_pose(0.06, 0.0, 0.06, 0.01, pose);
  const grasp_physics_result r = run(p.get(), s.get(), pose);
  EXPECT_NE(r.reason, GRASP_PHYSICS_OK) << r.message;
  EXPECT_LT(r.rise, 0.05);
}

TEST(Physics, TheSameTrialGivesTheSameResultAndAWeakGripDropsAHeavyBox) {
  auto b = box(0.06, 0.06, 0.12);
  auto s = scene_with(b.get());
  auto p = judge();
  double pose[16];
  side_pose(0.06, 0.005, 0.07, 0.02, pose);
  const grasp_physics_result a = run(p.get(), s.get(), pose), c = run(p.get(), s.get(), pose);
  EXPECT_EQ(std::memcmp(&a, &c, sizeof a), 0);
  auto fresh = judge();
  const grasp_physics_result d = run(fresh.get(), s.get(), pose);
  EXPECT_EQ(std::memcmp(&a, &d, sizeof a), 0);
  // 0.17 kg weighs 1.7 N; two pads at 0.5 N and μ 1 carry 1 N.
  grasp_physics_options weak = GRASP_PHYSICS_OPTIONS_INIT;
  weak.grip_force = 0.5;
  auto w = judge(&weak);
  const grasp_physics_result e = run(w.get(), s.get(), pose);
  EXPECT_TRUE(e.reason == GRASP_PHYSICS_DROPPED || e.reason == GRASP_PHYSICS_SLIPPED) << e.message;
}

TEST(Physics, AnObjectsOwnMassReplacesTheDensitysAndTooHeavyIsNotHeld) {
  auto b = box(0.06, 0.06, 0.12);
  auto light = scene_with(b.get());
  // 3.5 kg weighs 34.3 N; two pads at 15 N and μ 1 carry at most 30 N.
  ASSERT_EQ(grasp_sim_object_set_mass(b.get(), 3.5), GRASP_OK) << grasp_error_message();
  auto heavy = scene_with(b.get());
  auto p = judge();  // one judge: the model is rebuilt when only the mass differs
  double pose[16];
  side_pose(0.06, 0.0, 0.06, 0.01, pose);
  const grasp_physics_result held = run(p.get(), light.get(), pose);
  EXPECT_EQ(held.reason, GRASP_PHYSICS_OK) << held.message;
  EXPECT_NEAR(held.mass, 400 * 0.06 * 0.06 * 0.12, 1e-9);
  const grasp_physics_result dropped = run(p.get(), heavy.get(), pose);
  EXPECT_EQ(dropped.mass, 3.5);
  EXPECT_TRUE(dropped.reason == GRASP_PHYSICS_DROPPED || dropped.reason == GRASP_PHYSICS_SLIPPED) << dropped.message;
}

TEST(Physics, ARecordedTrialIsTheSameTrialWithItsStatesInOrder) {
  auto b = box(0.06, 0.06, 0.12);
  auto s = scene_with(b.get());
  auto p = judge();
  double pose[16];
  side_pose(0.06, 0.0, 0.06, 0.01, pose);
  const grasp_physics_result plain = run(p.get(), s.get(), pose);
  uint32_t count = 0;
  grasp_physics_result r = GRASP_PHYSICS_RESULT_INIT;
  ASSERT_EQ(grasp_physics_trial_recorded(p.get(), s.get(), pose, 0.02, nullptr, 0, &count, &r), GRASP_OK)
      << grasp_physics_error_message();
  EXPECT_EQ(std::memcmp(&plain, &r, sizeof r), 0);  // recording changes nothing
  ASSERT_GT(count, 50u);
  std::vector<grasp_physics_state> states(count + 1);
  states.back().time = -7;  // past the capacity given: untouched
  uint32_t again = 0;
  ASSERT_EQ(grasp_physics_trial_recorded(p.get(), s.get(), pose, 0.02, states.data(), count, &again, &r), GRASP_OK);
  EXPECT_EQ(again, count);
  EXPECT_EQ(states.back().time, -7);
  EXPECT_EQ(states[0].time, 0.0);
  EXPECT_EQ(states[0].phase, GRASP_PHYSICS_PHASE_APPROACH);
  EXPECT_EQ(states[count - 1].phase, GRASP_PHYSICS_PHASE_HOLD);
  bool saw[4] = {false, false, false, false};
  for (uint32_t i = 0; i < count; ++i) {
    saw[states[i].phase] = true;
    if (i) {
      EXPECT_GT(states[i].time, states[i - 1].time);
      EXPECT_GE(states[i].phase, states[i - 1].phase);
    }
  }
  EXPECT_TRUE(saw[0] && saw[1] && saw[2] && saw[3]);
  // The box started on the table (its frame at its base) and ended lifted with the hand; the
  // last closing state is where the plates stopped on its 6 cm.
  double table = -1;
  ASSERT_EQ(grasp_sim_scene_table(s.get(), &table, nullptr, nullptr), GRASP_OK);
  EXPECT_NEAR(states[0].object_pose[11], table, 1e-12);
  EXPECT_NEAR(states[count - 1].object_pose[11] - states[0].object_pose[11], r.rise, 0.01);
  uint32_t closed = 0;
  while (states[closed + 1].phase <= GRASP_PHYSICS_PHASE_CLOSE) ++closed;
  EXPECT_EQ(states[closed].phase, GRASP_PHYSICS_PHASE_CLOSE);
  EXPECT_NEAR(0.15 - states[closed].joints[0] - states[closed].joints[1], r.opening, 1e-12);
  EXPECT_EQ(states[closed].finger_count, 2u);
  uint32_t few = 0;
  std::vector<grasp_physics_state> three(3);
  ASSERT_EQ(grasp_physics_trial_recorded(p.get(), s.get(), pose, 0.02, three.data(), 3, &few, &r), GRASP_OK);
  EXPECT_EQ(few, count);
  EXPECT_EQ(std::memcmp(three.data(), states.data(), 3 * sizeof(grasp_physics_state)), 0);
  EXPECT_EQ(grasp_physics_trial_recorded(p.get(), s.get(), pose, 0.0, nullptr, 0, &few, &r), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(std::string(grasp_physics_error_message()).find("interval"), std::string::npos);
  EXPECT_EQ(grasp_physics_trial_recorded(p.get(), s.get(), pose, 0.02, nullptr, 4, &few, &r), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_physics_trial_recorded(p.get(), s.get(), pose, 0.02, nullptr, 0, nullptr, &r), GRASP_E_INVALID_ARGUMENT);
}

namespace {
// `object`'s simulated training set with options `d`: each demonstration's α and pose.
std::vector<std::pair<double, std::vector<double>>> training_demonstrations(const grasp_sim_object* object,
                                                                           const grasp_sim_dataset_options& d) {
  std::vector<std::pair<double, std::vector<double>>> out;
  grasp_dataset* ds = nullptr;
  EXPECT_EQ(grasp_dataset_create(&ds), GRASP_OK);
  std::unique_ptr<grasp_dataset, void (*)(grasp_dataset*)> owner(ds, grasp_dataset_destroy);
  const grasp_sim_object* objects[] = {object};
  uint32_t views = 0, count = 0;
  EXPECT_EQ(grasp_sim_generate_dataset(ds, objects, nullptr, 1, &d, &views, &count), GRASP_OK) << grasp_error_message();
  for (uint32_t i = 0; i < count; ++i) {
    grasp_demonstration dm = GRASP_DEMONSTRATION_INIT;
    EXPECT_EQ(grasp_dataset_get_demonstration(ds, i, &dm), GRASP_OK);
    out.emplace_back(dm.alpha, std::vector<double>(dm.pose, dm.pose + 16));
  }
  return out;
}
}  // namespace

TEST(Physics, TheTeachersFilterKeepsOnlyDemonstrationsThatHoldOnAnyThreadCount) {
  grasp_sim_object* raw = nullptr;
  ASSERT_EQ(grasp_sim_object_create_builtin(&raw, "plastic_bottle"), GRASP_OK);
  ObjectPtr bottle(raw);
  auto s = scene_with(bottle.get());
  grasp_physics_filter* f = nullptr;
  ASSERT_EQ(grasp_physics_filter_create(&f, nullptr), GRASP_OK) << grasp_physics_error_message();
  std::unique_ptr<grasp_physics_filter, void (*)(grasp_physics_filter*)> owner(f, grasp_physics_filter_destroy);
  grasp_sim_teacher_options o = GRASP_SIM_TEACHER_OPTIONS_INIT;
  o.count = 6;
  o.demo_filter = grasp_physics_filter_keep;
  o.demo_filter_user_data = f;
  o.demo_filter_certain_load = 0;  // every pose judged in a trial (the bottle's grips the rule decides)
  std::vector<double> poses(16 * 6);
  uint32_t n = 0;
  ASSERT_EQ(grasp_sim_teach(s.get(), &o, poses.data(), 6, &n), GRASP_OK) << grasp_error_message();
  uint64_t trials = 0, held = 0;
  ASSERT_EQ(grasp_physics_filter_counts(f, &trials, &held), GRASP_OK);
  EXPECT_GT(n, 0u);
  EXPECT_EQ(held, n);
  EXPECT_GE(trials, held);
  EXPECT_LE(trials, 3u * 6u);
  auto p = judge();
  for (uint32_t i = 0; i < n; ++i) EXPECT_EQ(run(p.get(), s.get(), poses.data() + 16 * i).reason, GRASP_PHYSICS_OK);
  // A training set filtered on two threads is the one filtered on one.
  std::vector<std::pair<double, std::vector<double>>> demos[2];
  for (const uint32_t threads : {1u, 2u}) {
    grasp_sim_dataset_options d = GRASP_SIM_DATASET_OPTIONS_INIT;
    d.view_count = 4;
    d.demo_stride = 1;
    d.demo_scale = 0.02;
    d.threads = threads;
    d.demo_filter = grasp_physics_filter_keep;
    d.demo_filter_user_data = f;
    d.demo_filter_certain_load = 0;
    demos[threads - 1] = training_demonstrations(bottle.get(), d);
    EXPECT_GT(demos[threads - 1].size(), 0u);
  }
  EXPECT_EQ(demos[0], demos[1]);
  EXPECT_EQ(grasp_physics_filter_keep(nullptr, s.get(), poses.data()), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_physics_filter_counts(nullptr, &trials, &held), GRASP_E_INVALID_ARGUMENT);
}

// The teacher as `grasp demo` runs it by default (cheap checks first, then at most 8 trials a
// view): a sample of its demonstrations re-judged in physics all hold — where the geometric
// teacher's drill grips often fail (on the handle, turning about the closing axis).
TEST(Physics, TheDefaultTeachersDemonstrationsHoldWhenJudgedAgain) {
  grasp_physics_filter* f = nullptr;
  ASSERT_EQ(grasp_physics_filter_create(&f, nullptr), GRASP_OK) << grasp_physics_error_message();
  std::unique_ptr<grasp_physics_filter, void (*)(grasp_physics_filter*)> owner(f, grasp_physics_filter_destroy);
  auto p = judge();
  for (const char* name : {"drill", "detergent", "coffee_can"}) {
    grasp_sim_object* raw = nullptr;
    ASSERT_EQ(grasp_sim_object_create_builtin(&raw, name), GRASP_OK);
    ObjectPtr object(raw);
    for (const bool filtered : {true, false}) {
      if (!filtered && std::string(name) != "drill") continue;
      grasp_sim_dataset_options d = GRASP_SIM_DATASET_OPTIONS_INIT;
      d.view_count = 12;  // demonstrated views at 0°, 90°, 180°, 270°
      d.seed = 3;
      if (filtered) {
        d.demo_filter = grasp_physics_filter_keep;
        d.demo_filter_user_data = f;
        d.demo_filter_calls = 8;
      }
      const auto demos = training_demonstrations(object.get(), d);
      const uint32_t count = uint32_t(demos.size());
      ASSERT_GT(count, 0u) << name;
      // About 16 of them, spread over the views.
      const uint32_t stride = std::max(1u, count / 16);
      uint32_t judged = 0, failed = 0;
      for (uint32_t i = 0; i < count; i += stride) {
        auto s = scene_with(object.get(), demos[i].first);
        const grasp_physics_result r = run(p.get(), s.get(), demos[i].second.data());
        ++judged;
        if (r.reason != GRASP_PHYSICS_OK) {
          ++failed;
          if (filtered) ADD_FAILURE() << name << " demonstration " << i << " of " << count << ": " << r.message;
        }
      }
      EXPECT_GE(judged, 8u) << name;
      if (!filtered) {
        EXPECT_GE(failed, judged / 5) << "the geometric teacher's drill grips: " << failed << " of " << judged;
      }
    }
  }
}

TEST(Physics, TheBarrettHandWrapsABoxAndFailsOnAirAndOnTooWide) {
  grasp_physics_options o = GRASP_PHYSICS_OPTIONS_INIT;
  o.hand_model = GRASP_PHYSICS_HAND_BARRETT;
  auto p = judge(&o);
  double pose[16];
  // A box deep enough along the approach for the curling fingers to meet its sides: held, the
  // tips closed on its 6 cm.
  auto b = box(0.10, 0.06, 0.12);
  auto s = scene_with(b.get());
  side_pose(0.10, 0.0, 0.06, 0.01, pose);
  const grasp_physics_result r = run(p.get(), s.get(), pose);
  EXPECT_EQ(r.reason, GRASP_PHYSICS_OK) << r.message;
  EXPECT_EQ(r.closed_reason, GRASP_PHYSICS_CLOSED);
  EXPECT_GT(r.rise, 0.08);
  EXPECT_NEAR(r.opening, 0.06, 0.02);
  // Recorded: three fingers, the spread 0, fingers 1 and 2 closing from +y, finger 3 from −y.
  std::vector<grasp_physics_state> st(400);
  uint32_t n = 0;
  grasp_physics_result rr = GRASP_PHYSICS_RESULT_INIT;
  ASSERT_EQ(grasp_physics_trial_recorded(p.get(), s.get(), pose, 0.02, st.data(), 400, &n, &rr), GRASP_OK);
  EXPECT_EQ(std::memcmp(&r, &rr, sizeof r), 0);
  ASSERT_GT(n, 0u);
  EXPECT_EQ(st[0].finger_count, 3u);
  EXPECT_NEAR(st[0].joints[0], 45 * M_PI / 180, 1e-9);  // pre-shaped
  EXPECT_EQ(st[0].joints[3], 0.0);
  EXPECT_GT(st[0].finger_points[0][2][1], 0.05);   // finger 1's tip on +y
  EXPECT_LT(st[0].finger_points[2][2][1], -0.05);  // finger 3's on −y
  // Beside the box: closing on air.
  side_pose(0.10, 0.25, 0.06, 0.01, pose);
  EXPECT_EQ(run(p.get(), s.get(), pose).reason, GRASP_PHYSICS_NO_CONTACT);
  // 20 cm across the closing axis: wider than the pre-shaped hand.
  auto wide = box(0.10, 0.20, 0.12);
  auto sw = scene_with(wide.get());
  side_pose(0.10, 0.0, 0.06, 0.01, pose);
  const grasp_physics_result w = run(p.get(), sw.get(), pose);
  EXPECT_NE(w.reason, GRASP_PHYSICS_OK) << w.message;
  EXPECT_LT(w.rise, 0.05);
  // The spread is checked.
  o.spread = 4;
  grasp_physics* bad = nullptr;
  EXPECT_EQ(grasp_physics_create(&bad, &o), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(std::string(grasp_physics_error_message()).find("spread"), std::string::npos);
}

// The Barrett's plan: an object narrower than the 8.0 cm its proximal links leave when the
// fingertips meet at spread 0, and seen less than 6.5 cm deep, is gripped spread
// (grasp_physics_barrett_spread).
TEST(Physics, TheBarrettIsSpreadForAThinBottleAndThenHoldsIt) {
  grasp_physics_options o = GRASP_PHYSICS_OPTIONS_INIT;
  o.hand_model = GRASP_PHYSICS_HAND_BARRETT;
  double spread = -1;
  ASSERT_EQ(grasp_physics_barrett_spread(&o, 0.064, 0.064, &spread), GRASP_OK);
  EXPECT_EQ(spread, 0.8);
  ASSERT_EQ(grasp_physics_barrett_spread(&o, 0.079, 0.064, &spread), GRASP_OK);
  EXPECT_EQ(spread, 0.8);
  // At or beyond the gap (from the kinematics) or the depth, and unknown (0): the options'.
  o.spread = 0.3;
  for (const auto& [w, d] : {std::pair{0.0, 0.05}, {0.05, 0.0}, {0.081, 0.05}, {0.05, 0.066}, {0.2, 0.2}}) {
    ASSERT_EQ(grasp_physics_barrett_spread(&o, w, d, &spread), GRASP_OK);
    EXPECT_EQ(spread, 0.3) << w << " " << d;
  }
  o.spread = 0;
  EXPECT_EQ(grasp_physics_barrett_spread(&o, -0.01, 0.05, &spread), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(std::string(grasp_physics_error_message()).find("width"), std::string::npos);
  EXPECT_EQ(grasp_physics_barrett_spread(&o, 0.05, NAN, &spread), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(std::string(grasp_physics_error_message()).find("depth"), std::string::npos);
  EXPECT_EQ(grasp_physics_barrett_spread(&o, 0.05, 0.05, nullptr), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_physics_barrett_spread(nullptr, 0.05, 0.05, &spread), GRASP_OK);  // defaults
  EXPECT_EQ(spread, 0.8);

  // The built-in water bottle (6.4 cm, 25 cm tall) gripped from the side at half its height.
  grasp_sim_object* raw = nullptr;
  ASSERT_EQ(grasp_sim_object_create_builtin(&raw, "water_bottle"), GRASP_OK) << grasp_error_message();
  ObjectPtr bottle(raw);
  auto s = scene_with(bottle.get());
  auto p = judge(&o);
  grasp_eval_plan plan = GRASP_EVAL_PLAN_INIT;
  side_pose(0.064, 0.0, 0.126, 0.01, plan.pose);
  // Without the width (and so with grasp_physics_trial): the palm stops on it, the fingers
  // close behind it and stop against each other.
  const grasp_physics_result plain = run(p.get(), s.get(), plan.pose);
  EXPECT_EQ(plain.reason, GRASP_PHYSICS_NO_CONTACT) << plain.message;
  EXPECT_EQ(plain.touched, GRASP_PHYSICS_TOUCHED_OBJECT);
  grasp_physics_result r = GRASP_PHYSICS_RESULT_INIT;
  ASSERT_EQ(grasp_physics_trial_plan(p.get(), s.get(), &plan, &r), GRASP_OK) << grasp_physics_error_message();
  EXPECT_EQ(std::memcmp(&r, &plain, sizeof r), 0);
  // Seen as wide but deep (a box's narrow side): not spread, the same trial.
  plan.width = 0.064;
  plan.depth = 0.12;
  ASSERT_EQ(grasp_physics_trial_plan(p.get(), s.get(), &plan, &r), GRASP_OK) << grasp_physics_error_message();
  EXPECT_EQ(std::memcmp(&r, &plain, sizeof r), 0);
  // As it is, 6.4 cm wide and deep: spread, the fingers pass finger 3 and wrap it; closed and
  // held.
  plan.depth = 0.064;
  plan.fits = 1;
  ASSERT_EQ(grasp_physics_trial_plan(p.get(), s.get(), &plan, &r), GRASP_OK) << grasp_physics_error_message();
  EXPECT_EQ(r.closed_reason, GRASP_PHYSICS_CLOSED);
  EXPECT_EQ(r.reason, GRASP_PHYSICS_OK) << r.message;
  EXPECT_GT(r.rise, 0.08);
  // As the experiments' judge: the same verdicts.
  grasp_eval_verdict v = GRASP_EVAL_VERDICT_INIT;
  ASSERT_EQ(grasp_physics_eval_plan_judge(p.get(), s.get(), &plan, &v), GRASP_OK) << grasp_physics_error_message();
  EXPECT_EQ(v.held, GRASP_PHYSICS_OK);
  EXPECT_EQ(v.closed, GRASP_PHYSICS_CLOSED);
  EXPECT_STREQ(v.held_name, "ok");
  // The parallel jaw opens fully whatever the width: the same trial with and without it.
  auto jaw = judge(nullptr);
  const grasp_physics_result jaw_plain = run(jaw.get(), s.get(), plan.pose);
  ASSERT_EQ(grasp_physics_trial_plan(jaw.get(), s.get(), &plan, &r), GRASP_OK) << grasp_physics_error_message();
  EXPECT_EQ(std::memcmp(&r, &jaw_plain, sizeof r), 0);
  // Bad plans are refused and write nothing.
  grasp_physics_result untouched = GRASP_PHYSICS_RESULT_INIT;
  untouched.rise = 42;
  grasp_eval_plan bad = plan;
  bad.width = -0.01;
  EXPECT_EQ(grasp_physics_trial_plan(p.get(), s.get(), &bad, &untouched), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(std::string(grasp_physics_error_message()).find("width"), std::string::npos);
  bad = plan;
  bad.depth = INFINITY;
  EXPECT_EQ(grasp_physics_trial_plan(p.get(), s.get(), &bad, &untouched), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(std::string(grasp_physics_error_message()).find("depth"), std::string::npos);
  bad = plan;
  bad.fits = 2;
  EXPECT_EQ(grasp_physics_trial_plan(p.get(), s.get(), &bad, &untouched), GRASP_E_INVALID_ARGUMENT);
  bad = plan;
  bad.struct_size = 8;
  EXPECT_EQ(grasp_physics_trial_plan(p.get(), s.get(), &bad, &untouched), GRASP_E_VERSION);
  bad = plan;
  bad.pose[0] = 2;  // not rigid
  EXPECT_EQ(grasp_physics_trial_plan(p.get(), s.get(), &bad, &untouched), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_physics_trial_plan(p.get(), s.get(), nullptr, &untouched), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_physics_eval_plan_judge(p.get(), s.get(), nullptr, &v), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_physics_eval_plan_judge(nullptr, s.get(), &plan, &v), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(untouched.rise, 42);
}

TEST(Physics, ThePandaHandsJawHoldsWhatFitsItsEightCentimetres) {
  grasp_sim_hand panda = GRASP_SIM_HAND_INIT;
  ASSERT_EQ(grasp_sim_hand_preset(&panda, "panda"), GRASP_OK);
  grasp_physics_options o = GRASP_PHYSICS_OPTIONS_INIT;
  o.hand = &panda;
  o.grip_force = 70;   // the Franka Hand's continuous force
  o.timestep = 0.001;  // at 2 ms MuJoCo's soft contacts eject the 0.17 kg box from a 70 N grip
  auto p = judge(&o);
  double pose[16];
  auto b = box(0.06, 0.06, 0.12);
  auto s = scene_with(b.get());
  side_pose(0.06, 0.0, 0.06, 0.01, pose);
  const grasp_physics_result r = run(p.get(), s.get(), pose);
  EXPECT_EQ(r.reason, GRASP_PHYSICS_OK) << r.message;
  EXPECT_NEAR(r.opening, 0.06, 0.005);
  auto wide = box(0.06, 0.10, 0.12);  // 10 cm: wider than its 8 cm opening
  auto sw = scene_with(wide.get());
  EXPECT_NE(run(p.get(), sw.get(), pose).reason, GRASP_PHYSICS_OK);
}

// A square ring standing on z = 0: outer 12 x 12 cm, a 6 x 6 cm hole through it, 3 cm tall,
// as four closed boxes (the mesh is their union).
ObjectPtr ring() {
  return boxes({{-0.06, -0.03, -0.06, 0.06, 0.0, 0.03}, {0.03, 0.06, -0.06, 0.06, 0.0, 0.03},
                {-0.03, 0.03, -0.06, -0.03, 0.0, 0.03}, {-0.03, 0.03, 0.03, 0.06, 0.0, 0.03}});
}

TEST(Physics, ADecomposedObjectKeepsTheOpeningItsHullFills) {
  auto r = ring();
  auto s = scene_with(r.get());
  // A small hand coming straight down over the hole's centre.
  grasp_sim_hand small = GRASP_SIM_HAND_INIT;
  small.max_aperture = 0.02;
  small.finger_width = 0.01;
  small.finger_thickness = 0.005;
  small.palm_width = 0.02;
  small.palm_depth = 0.02;
  small.finger_length = 0.02;
  const double down[16] = {1, 0, 0, 0.6, 0, -1, 0, 0, 0, 0, -1, 0.08, 0, 0, 0, 1};  // tool z = −z
  grasp_physics_options o = GRASP_PHYSICS_OPTIONS_INIT;
  o.hand = &small;
  auto hull = judge(&o);
  const grasp_physics_result a = run(hull.get(), s.get(), down);
  EXPECT_EQ(a.touched, GRASP_PHYSICS_TOUCHED_OBJECT) << a.message;  // the hull's top fills the hole
  o.collision = GRASP_PHYSICS_COLLISION_DECOMPOSED;
  auto parts = judge(&o);
  const grasp_physics_result b = run(parts.get(), s.get(), down);
  // Down the hole as far as the approach goes (0.10 back + 0.05 overshoot), past the ring's top.
  EXPECT_EQ(b.touched, GRASP_PHYSICS_TOUCHED_NOTHING) << b.message;
  EXPECT_NEAR(b.approach_travel, 0.15, 1e-9);
  EXPECT_LT(a.approach_travel, 0.14);
  EXPECT_NEAR(b.mass, a.mass, 1e-12);  // the same mass, spread over the pieces
  // The MJCF names the pieces.
  const std::string path = ::testing::TempDir() + "grasp_physics_ring.xml";
  ASSERT_EQ(grasp_physics_save_mjcf(parts.get(), s.get(), path.c_str()), GRASP_OK) << grasp_physics_error_message();
  std::ifstream f(path);
  std::stringstream text;
  text << f.rdbuf();
  EXPECT_NE(text.str().find("object_part3"), std::string::npos);
  std::remove(path.c_str());
  o.collision = 7;
  grasp_physics* bad = nullptr;
  EXPECT_EQ(grasp_physics_create(&bad, &o), GRASP_E_INVALID_ARGUMENT);
  o.collision = GRASP_PHYSICS_COLLISION_DECOMPOSED;
  o.collision_parts = 65;
  EXPECT_EQ(grasp_physics_create(&bad, &o), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(std::string(grasp_physics_error_message()).find("collision_parts"), std::string::npos);
}

TEST(Physics, RefusesInvertedMeshesBadPosesAndBadOptions) {
  auto inverted = box(0.06, 0.06, 0.12, true);
  auto s = scene_with(inverted.get());
  auto p = judge();
  double pose[16];
  side_pose(0.06, 0.0, 0.06, 0.01, pose);
  grasp_physics_result r = GRASP_PHYSICS_RESULT_INIT;
  r.rise = 42;
  EXPECT_EQ(grasp_physics_trial(p.get(), s.get(), pose, &r), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(std::string(grasp_physics_error_message()).find("inverted normals"), std::string::npos)
      << grasp_physics_error_message();
  EXPECT_EQ(r.rise, 42);  // untouched

  auto b = box(0.06, 0.06, 0.12);
  auto good = scene_with(b.get());
  double skew[16];
  std::memcpy(skew, pose, sizeof skew);
  skew[0] = 2;  // not a rotation
  EXPECT_EQ(grasp_physics_trial(p.get(), good.get(), skew, &r), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(std::string(grasp_physics_error_message()).find("tool_pose"), std::string::npos);
  EXPECT_EQ(grasp_physics_trial(p.get(), good.get(), nullptr, &r), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_physics_trial(p.get(), nullptr, pose, &r), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_physics_trial(nullptr, good.get(), pose, &r), GRASP_E_INVALID_ARGUMENT);
  grasp_sim_scene* empty = nullptr;
  ASSERT_EQ(grasp_sim_scene_create(&empty, nullptr), GRASP_OK);
  ScenePtr empty_owner(empty);
  EXPECT_EQ(grasp_physics_trial(p.get(), empty, pose, &r), GRASP_E_NO_OBJECT);
  grasp_physics_result small = GRASP_PHYSICS_RESULT_INIT;
  small.struct_size = 8;
  EXPECT_EQ(grasp_physics_trial(p.get(), good.get(), pose, &small), GRASP_E_VERSION);

  const struct {
    const char* field;
    void (*set)(grasp_physics_options&);
  } bad[] = {
      {"timestep", [](grasp_physics_options& o) { o.timestep = 0; }},
      {"timestep", [](grasp_physics_options& o) { o.timestep = NAN; }},
      {"grip_force", [](grasp_physics_options& o) { o.grip_force = -1; }},
      {"density", [](grasp_physics_options& o) { o.density = 0; }},
      {"hold", [](grasp_physics_options& o) { o.hold = -1; }},
      {"hand_model", [](grasp_physics_options& o) { o.hand_model = 7; }},
  };
  for (const auto& b2 : bad) {
    grasp_physics_options o = GRASP_PHYSICS_OPTIONS_INIT;
    b2.set(o);
    grasp_physics* out = reinterpret_cast<grasp_physics*>(&o);
    EXPECT_EQ(grasp_physics_create(&out, &o), GRASP_E_INVALID_ARGUMENT) << b2.field;
    EXPECT_NE(std::string(grasp_physics_error_message()).find(b2.field), std::string::npos) << grasp_physics_error_message();
    EXPECT_EQ(out, reinterpret_cast<grasp_physics*>(&o));  // untouched
  }
}

// A caller built against API minor 5 passes shorter structs: its options get the new fields'
// defaults, and its result is written only as far as its struct_size.
TEST(Physics, StructsOfAnOlderMinorAreAcceptedAndOnlyTheirBytesWritten) {
  auto b = box(0.06, 0.06, 0.12);
  auto s = scene_with(b.get());
  double pose[16];
  side_pose(0.06, 0.0, 0.06, 0.01, pose);
  grasp_physics_options old_options = GRASP_PHYSICS_OPTIONS_INIT;
  old_options.struct_size = uint32_t(offsetof(grasp_physics_options, contact_force));
  old_options.contact_force = -1;  // beyond the old struct: not read
  auto p = judge(&old_options);
  ASSERT_TRUE(p);
  struct {
    grasp_physics_result r;
    unsigned char guard[8];
  } out;
  std::memset(&out, 0xAB, sizeof out);
  out.r.struct_size = uint32_t(offsetof(grasp_physics_result, closed_reason));
  ASSERT_EQ(grasp_physics_trial(p.get(), s.get(), pose, &out.r), GRASP_OK) << grasp_physics_error_message();
  EXPECT_EQ(out.r.struct_size, offsetof(grasp_physics_result, closed_reason));
  EXPECT_EQ(out.r.reason, GRASP_PHYSICS_OK) << out.r.message;
  const auto* tail = reinterpret_cast<const unsigned char*>(&out.r) + offsetof(grasp_physics_result, closed_reason);
  for (size_t i = 0; i < sizeof(grasp_physics_result) - offsetof(grasp_physics_result, closed_reason); ++i)
    ASSERT_EQ(tail[i], 0xAB) << "byte " << i << " past the old struct was written";
  for (const unsigned char g : out.guard) ASSERT_EQ(g, 0xAB);
  // The same trial as with today's structs.
  const grasp_physics_result now = run(judge().get(), s.get(), pose);
  EXPECT_EQ(std::memcmp(&now.reason, &out.r.reason, offsetof(grasp_physics_result, closed_reason) - sizeof(uint32_t)), 0);
}

TEST(Physics, WritesTheTrialModelAsMjcf) {
  auto b = box(0.06, 0.06, 0.12);
  auto s = scene_with(b.get());
  auto p = judge();
  const std::string path = ::testing::TempDir() + "grasp_physics_trial.xml";
  ASSERT_EQ(grasp_physics_save_mjcf(p.get(), s.get(), path.c_str()), GRASP_OK) << grasp_physics_error_message();
  std::ifstream f(path);
  std::stringstream text;
  text << f.rdbuf();
  EXPECT_NE(text.str().find("<mujoco model=\"grasp_trial\">"), std::string::npos);
  EXPECT_NE(text.str().find("name=\"f1_close\""), std::string::npos);
  std::remove(path.c_str());
  EXPECT_EQ(grasp_physics_save_mjcf(p.get(), s.get(), "/nonexistent-dir/x.xml"), GRASP_E_IO);
}
