// The teacher: every demonstration passes the grasp check, frames are right-handed tool
// frames, approaches come from the robot's side, and the result is deterministic.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "core/error.h"
#include "sim/mesh_io.h"
#include "sim/teacher.h"
#include "sim/training_set.h"
#include "test_scenes.h"

namespace grasp::sim {
namespace {

class TeacherOnBuiltins : public ::testing::TestWithParam<std::string> {};

TEST_P(TeacherOnBuiltins, EveryDemonstrationPassesTheCheck) {
  for (double theta : {0.0, 2.1}) {
    Scene s;
    s.set_object(std::make_shared<const ObjectModel>(make_builtin(GetParam())), 0.6, 0.0, theta);
    TeacherOptions o;
    o.count = 60;
    o.seed = 9;
    const std::vector<Eigen::Isometry3d> poses = teach(s, o);
    EXPECT_EQ(poses.size(), 60u) << GetParam() << " at θ = " << theta;
    for (const auto& T : poses) {
      const GraspCheckResult r = check_grasp(s, o.hand, T);
      ASSERT_TRUE(r.ok()) << GetParam() << ": " << r.message;
      const Eigen::Matrix3d R = T.linear();
      ASSERT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0, 1e-9);
      ASSERT_NEAR(R.determinant(), 1, 1e-9);
      ASSERT_TRUE(R.col(0).isApprox(R.col(1).cross(R.col(2)), 1e-9));  // x = y × z
      // Horizontal heading of the approach within max_heading of arm → object.
      const Eigen::Vector3d z = R.col(2);
      if (std::hypot(z.x(), z.y()) > 0.5) {
        const double heading = std::atan2(z.y(), z.x());
        EXPECT_LE(std::abs(std::remainder(heading, 2 * M_PI)), o.max_heading + 1e-9);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllBuiltins, TeacherOnBuiltins, ::testing::ValuesIn(builtin_names()));

TEST(Teacher, DemonstrationsVaryInHeightAndAzimuthAndIncludeTopGrasps) {
  Scene s;
  s.set_object(std::make_shared<const ObjectModel>(make_builtin("plastic_bottle")), 0.6, 0.0, 0.0);
  TeacherOptions o;
  o.count = 200;
  const auto poses = teach(s, o);
  ASSERT_EQ(poses.size(), 200u);
  double zmin = 1, zmax = -1, hmin = 10, hmax = -10;
  int top = 0;
  for (const auto& T : poses) {
    zmin = std::min(zmin, T.translation().z());
    zmax = std::max(zmax, T.translation().z());
    const Eigen::Vector3d a = T.linear().col(2);
    if (a.z() < -0.9) {
      ++top;
    } else {
      hmin = std::min(hmin, std::atan2(a.y(), a.x()));
      hmax = std::max(hmax, std::atan2(a.y(), a.x()));
    }
  }
  EXPECT_GT(zmax - zmin, 0.08);
  EXPECT_GT(hmax - hmin, 2.0);
  EXPECT_GT(top, 10);
}

TEST(Teacher, SameSeedSamePoses) {
  Scene s;
  s.set_object(std::make_shared<const ObjectModel>(make_builtin("mug")), 0.6, 0.0, 0.4);
  TeacherOptions o;
  o.count = 30;
  const auto a = teach(s, o), b = teach(s, o);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].matrix(), b[i].matrix());
  o.seed = 2;
  const auto c = teach(s, o);
  EXPECT_NE(a[0].matrix(), c[0].matrix());
}

// Cheap checks first: a pose the weight rule finds carrying its load with room to spare is
// kept without asking the judge; the judge is asked at most keep_calls times, each hint
// getting its share, and teaching stops once as many more undecided poses were dropped.
TEST(Teacher, TheJudgeIsAskedOnlyWhatTheWeightRuleCannotDecideAndAtMostKeepCallsTimes) {
  for (const char* name : {"coffee_can", "drill"}) {
    Scene s;
    s.set_object(std::make_shared<const ObjectModel>(make_builtin(name)), 0.6, 0.0, 0.4);
    TeacherOptions o;
    o.count = 60;
    o.seed = 5;
    std::atomic<uint32_t> asked{0};
    o.keep = [&](const Scene&, const Eigen::Isometry3d&) {
      ++asked;
      return false;  // a judge that keeps nothing: every kept pose was decided by the rule
    };
    o.keep_calls = 7;
    const std::vector<Eigen::Isometry3d> poses = teach(s, o);
    EXPECT_LE(asked.load(), 7u) << name;
    Hand weighing = o.hand;
    weighing.grip_force = GRASP_SIM_GRIP_FORCE;
    for (const auto& T : poses) {
      const GraspCheckResult w = check_grasp(s, weighing, T);
      ASSERT_TRUE(w.ok()) << name << ": " << w.message;
      ASSERT_LE(w.load_share, o.certain_load) << name;
    }
    if (std::string(name) == "coffee_can") {
      EXPECT_EQ(poses.size(), 60u);  // gripped across its middle: the rule decides them all
    } else {
      EXPECT_EQ(poses.size(), 0u);  // the drill's grips are all the judge's to decide
      EXPECT_EQ(asked.load(), 7u);
    }
    // Without the rule every pose is the judge's: none is kept.
    o.certain_load = 0;
    asked = 0;
    EXPECT_TRUE(teach(s, o).empty()) << name;
    EXPECT_EQ(asked.load(), 7u) << name;
  }
  TeacherOptions bad;
  bad.certain_load = 1;
  Scene s;
  s.set_object(std::make_shared<const ObjectModel>(make_builtin("mug")), 0.6, 0.0, 0.0);
  EXPECT_THROW(teach(s, bad), Error);
}

TEST(TrainingSet, ViewsAndDemonstrationsForEachObject) {
  std::vector<TrainingObject> objects = builtin_training_objects();
  ASSERT_EQ(objects.size(), 6u);
  objects.resize(2);
  TrainingSetOptions o;
  o.views = 6;
  o.demo_stride = 3;
  o.demo_scale = 0.1;
  Dataset ds;
  const TrainingSetSummary sum = generate_training_set(ds, objects, o);
  EXPECT_EQ(sum.views, 12u);
  EXPECT_EQ(ds.view_count(), 12u);
  EXPECT_EQ(ds.class_count(), 2u);
  EXPECT_EQ(ds.class_name(0), "coffee_can");
  EXPECT_NEAR(ds.view(1).alpha, M_PI / 3, 1e-12);
  EXPECT_EQ(ds.demonstration_count(), sum.demonstrations);
  // 2 objects x 2 demonstrated views x (about 10% of 300-420).
  EXPECT_GT(sum.demonstrations, 4u * 20u);
  for (const auto& d : ds.demonstrations()) {
    EXPECT_EQ(d.reference, DemoReference::kView);
    const double k = d.alpha / (M_PI / 3);
    EXPECT_NEAR(k, std::round(k), 1e-9);
    EXPECT_EQ(int(std::round(k)) % 3, 0);  // only at demonstrated views
  }
  // The frames are the rendered views: organized 640x480, in base coordinates.
  EXPECT_EQ(ds.view(0).frame.width(), 640u);
  EXPECT_EQ(ds.view(0).frame.coords(), Coords::kBase);
  EXPECT_EQ(ds.view(0).frame.rgb().size(), 640u * 480u * 3u);
}

TEST(TrainingSet, TheSameOnAnyNumberOfThreadsWithProgressOnTheCallingThread) {
  std::vector<TrainingObject> objects = builtin_training_objects();
  objects.resize(3);
  TrainingSetOptions o;
  o.views = 4;
  o.demo_stride = 2;
  o.demo_scale = 0.05;
  const std::thread::id caller = std::this_thread::get_id();
  Dataset serial, parallel;
  std::vector<uint32_t> reported[2];
  for (const uint32_t threads : {1u, 3u}) {
    o.threads = threads;
    std::vector<uint32_t>& seen = reported[threads == 3];
    o.progress = [&](uint32_t done, uint32_t total) {
      EXPECT_EQ(std::this_thread::get_id(), caller);
      EXPECT_EQ(total, 12u);
      seen.push_back(done);
      return true;
    };
    generate_training_set(threads == 1 ? serial : parallel, objects, o);
  }
  for (const auto& r : reported) {  // each view reported once, in order
    ASSERT_EQ(r.size(), 12u);
    for (uint32_t i = 0; i < 12; ++i) EXPECT_EQ(r[i], i + 1);
  }
  ASSERT_EQ(serial.view_count(), parallel.view_count());
  for (size_t i = 0; i < serial.view_count(); ++i) {
    EXPECT_EQ(serial.view(i).class_id, parallel.view(i).class_id);
    EXPECT_EQ(serial.view(i).alpha, parallel.view(i).alpha);
    const std::vector<float>&a = serial.view(i).frame.xyz(), &b = parallel.view(i).frame.xyz();
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)), 0) << "view " << i;  // NaN holes too
  }
  ASSERT_EQ(serial.demonstration_count(), parallel.demonstration_count());
  ASSERT_GT(serial.demonstration_count(), 0u);
  for (size_t i = 0; i < serial.demonstration_count(); ++i) {
    EXPECT_EQ(serial.demonstration(i).class_id, parallel.demonstration(i).class_id);
    EXPECT_EQ(serial.demonstration(i).pose, parallel.demonstration(i).pose) << "demonstration " << i;
  }
  // A progress callback that throws on the calling thread stops the workers; the error is
  // re-raised and the dataset is unchanged.
  o.threads = 2;
  o.progress = [](uint32_t done, uint32_t) -> bool {
    if (done == 2) throw std::runtime_error("progress failed");
    return true;
  };
  Dataset untouched;
  EXPECT_THROW(generate_training_set(untouched, objects, o), std::runtime_error);
  EXPECT_EQ(untouched.view_count(), 0u);
  EXPECT_EQ(untouched.demonstration_count(), 0u);
}

TEST(TrainingSet, CancellingLeavesTheDatasetUnchanged) {
  TrainingSetOptions o;
  o.views = 4;
  o.demo_scale = 0.05;
  o.progress = [](uint32_t done, uint32_t) { return done < 3; };
  for (const uint32_t threads : {1u, 2u}) {
    o.threads = threads;
    Dataset ds;
    try {
      generate_training_set(ds, builtin_training_objects(), o);
      FAIL() << "not cancelled";
    } catch (const Error& e) {
      EXPECT_EQ(e.status(), Status::kCancelled);
      EXPECT_NE(std::string(e.what()).find("after 3 of 24 views"), std::string::npos) << e.what();
    }
    EXPECT_EQ(ds.view_count(), 0u);
    EXPECT_EQ(ds.demonstration_count(), 0u);
  }
}

}  // namespace
}  // namespace grasp::sim

namespace grasp::sim {
namespace {

TEST(TrainingSet, FromYcbMeshes) {
  std::vector<TrainingObject> objects;
  for (const char* name : {"002_master_chef_can", "025_mug"}) {
    const std::string path = testing::real_data(std::string("meshes/ycb/") + name + "/textured.obj");
    ASSERT_TRUE(std::ifstream(path)) << path << " is missing from the repository";
    objects.push_back({std::make_shared<const ObjectModel>(make_mesh_object(name, load_mesh(path))), ""});
  }
  TrainingSetOptions o;
  o.views = 2;
  o.demo_stride = 2;
  o.demo_scale = 0.06;  // 20 of the generic 333 per view
  Dataset ds;
  const TrainingSetSummary sum = generate_training_set(ds, objects, o);
  EXPECT_EQ(sum.views, 4u);
  EXPECT_EQ(ds.class_name(1), "025_mug");
  EXPECT_GE(sum.demonstrations, 2u * 15u);
  Scene s;
  s.set_object(objects[1].model, o.position.x(), o.position.y(), 0.0);
  for (const auto& d : ds.demonstrations()) {
    if (d.class_id != 1) continue;
    Eigen::Isometry3d T;
    T.matrix() = d.pose;
    EXPECT_TRUE(check_grasp(s, o.hand, T).ok());
  }
}

std::shared_ptr<const ObjectModel> ycb(const std::string& name) {
  const std::string path = testing::real_data("meshes/ycb/" + name + "/textured.obj");
  return std::make_shared<const ObjectModel>(make_mesh_object(name, load_mesh(path)));
}

TEST(Teacher, OpenContainersGetRimHintsMeasuredOnTheirMesh) {
  // The YCB bowl: rim 8.1 cm in radius at 5.5 cm, the outer wall leaning out.
  const auto bowl = ycb("024_bowl");
  const GraspHint* rim = nullptr;
  for (const auto& h : bowl->hints)
    if (h.kind == GraspHint::Kind::kRim) rim = &h;
  ASSERT_NE(rim, nullptr);
  EXPECT_NEAR(rim->rim_radius, 0.081, 0.003);
  EXPECT_GT(rim->wall_angle, 10 * M_PI / 180);
  EXPECT_LT(rim->wall_angle, 50 * M_PI / 180);
  EXPECT_LT(rim->z_max, 0.055);
  // A closed can and box get none.
  for (const char* closed : {"002_master_chef_can", "003_cracker_box"}) {
    const auto object = ycb(closed);  // held: the hints live in it
    for (const auto& h : object->hints) EXPECT_NE(h.kind, GraspHint::Kind::kRim) << closed;
  }
}

TEST(Teacher, DemonstratesTheBowlByItsRim) {
  // Too wide (16 cm) for the Barrett's 15 cm across, too shallow (5.5 cm) for a top grasp
  // into it with 7 cm fingers: without rim grasps the teacher found none.
  const auto bowl = ycb("024_bowl");
  for (double theta : {2.0}) {
    Scene s;
    s.set_object(bowl, 0.6, 0.0, theta);
    TeacherOptions o;
    o.count = 20;
    const auto poses = teach(s, o);
    EXPECT_EQ(poses.size(), 20u) << theta;
    const Eigen::Vector3d centre(0.6, 0.0, 0.0);
    for (const auto& T : poses) {
      EXPECT_TRUE(check_grasp(s, o.hand, T).ok());
      // The hand straddles the wall: the point between the fingers lies near the rim's radius,
      // and the hand comes from above.
      const Eigen::Vector3d grip = T * Eigen::Vector3d(0, 0, 0.5 * o.hand.finger_length);
      EXPECT_NEAR((grip - centre).head<2>().norm(), 0.075, 0.02);
      EXPECT_LT(T.linear()(2, 2), -0.5);
    }
  }
}

}  // namespace
}  // namespace grasp::sim
