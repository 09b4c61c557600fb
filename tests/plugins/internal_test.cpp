// Internal code of the plugin host and the arm_dh driver: the DH Jacobian, the damped least
// squares solver, the driver configuration, the handshake at several host versions, the search
// path, and the Arm contract of core/arm.h (thread-safe, allocation-free in steady state).
#include <gtest/gtest.h>

#include "alloc_counter.h"
#include <cstdlib>
#include <new>
#include <random>

#include "config.h"
#include "core/error.h"
#include "dh_chain.h"
#include "kinematics/dls_ik.h"
#include "plugins/host.h"
#include "plugins/library.h"
#include "presets.h"

using grasp_test::g_allocations;
using grasp_test::g_counting;

namespace {

using grasp::arm_dh::ArmConfig;
using grasp::arm_dh::parse_config;
using grasp::kinematics::Jacobian;
using grasp::kinematics::JointVector;

JointVector random_joints(const grasp::arm_dh::DhChain& chain, std::mt19937& rng) {
  JointVector q(chain.dof());
  for (int i = 0; i < chain.dof(); ++i)
    q[i] = std::uniform_real_distribution<double>(chain.joints[size_t(i)].lower, chain.joints[size_t(i)].upper)(rng);
  return q;
}

void expect_jacobian_matches_finite_differences(const grasp::arm_dh::DhChain& chain) {
  std::mt19937 rng(7);
  for (int s = 0; s < 20; ++s) {
    const JointVector q = random_joints(chain, rng);
    Eigen::Matrix4d t;
    chain.pose(q, t);
    Jacobian j(6, chain.dof());
    chain.jacobian(q, t, j);
    const double h = 1e-6;
    for (int i = 0; i < chain.dof(); ++i) {
      JointVector qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      Eigen::Matrix4d tp, tm;
      chain.pose(qp, tp);
      chain.pose(qm, tm);
      const Eigen::Vector3d v = (tp.block<3, 1>(0, 3) - tm.block<3, 1>(0, 3)) / (2 * h);
      const Eigen::Vector3d w = grasp::kinematics::pose_error(tp, tm).tail<3>() / (2 * h);
      EXPECT_LT((v - j.block<3, 1>(0, i)).norm(), 1e-7) << "joint " << i;
      EXPECT_LT((w - j.block<3, 1>(3, i)).norm(), 1e-7) << "joint " << i;
    }
  }
}

TEST(DhChain, AnalyticJacobianMatchesFiniteDifferencesForEveryPreset) {
  for (const std::string& name : grasp::arm_dh::preset_names()) {
    SCOPED_TRACE(name);
    expect_jacobian_matches_finite_differences(
        parse_config("{\"preset\": \"" + name + "\", \"base\": {\"xyz\": [0.1, 0.2, 0.3], \"rpy\": [0.1, 0.2, 0.3]},"
                     " \"tool\": {\"xyz\": [0, 0.01, 0.1], \"rpy\": [0, 0, 0.5]}}")
            .chain);
  }
}

TEST(DhChain, PrismaticJointsInBothConventions) {
  for (const char* convention : {"standard", "modified"}) {
    SCOPED_TRACE(convention);
    const ArmConfig c = parse_config(std::string("{\"convention\": \"") + convention +
                                     "\", \"joints\": ["
                                     "{\"a\": 0.1, \"alpha\": 0.5, \"d\": 0.2, \"lower\": -2, \"upper\": 2},"
                                     "{\"type\": \"prismatic\", \"alpha\": -1.2, \"d\": 0.1, \"lower\": 0, \"upper\": 0.5},"
                                     "{\"a\": 0.3, \"alpha\": 1.0, \"theta\": 0.3, \"lower\": -2, \"upper\": 2}]}");
    EXPECT_EQ(grasp::kinematics::revolute_mask(c.chain.joints), 0b101u);
    expect_jacobian_matches_finite_differences(c.chain);
  }
}

TEST(DlsIk, ConvergesToTheToleranceAndStaysInTheLimits) {
  const ArmConfig c = parse_config("{\"preset\": \"panda\"}");
  std::vector<double> lower, upper;
  for (const auto& j : c.chain.joints) {
    lower.push_back(j.lower);
    upper.push_back(j.upper);
  }
  std::mt19937 rng(3);
  int iterations = 0, starts = 0;
  for (int s = 0; s < 50; ++s) {
    const JointVector q = random_joints(c.chain, rng);
    Eigen::Matrix4d target;
    c.chain.pose(q, target);
    double out[7];
    const auto r = grasp::kinematics::solve_ik(c.chain, target, lower.data(), upper.data(), c.initial_joints.data(), out, c.ik);
    ASSERT_TRUE(r.converged) << s;
    EXPECT_LE(r.position_error, 1e-9);
    EXPECT_LE(r.orientation_error, 1e-9);
    for (int i = 0; i < 7; ++i) {
      EXPECT_GE(out[i], lower[size_t(i)]);
      EXPECT_LE(out[i], upper[size_t(i)]);
    }
    iterations += r.iterations;
    starts += r.starts;
  }
  RecordProperty("mean_iterations", std::to_string(iterations / 50.0));
  RecordProperty("mean_starts", std::to_string(starts / 50.0));
}

TEST(DlsIk, WrapsContinuousJointsTowardsTheSeed) {
  const ArmConfig c = parse_config("{\"preset\": \"ur5\"}");
  std::vector<double> lower, upper;
  for (const auto& j : c.chain.joints) {
    lower.push_back(j.lower);
    upper.push_back(j.upper);
  }
  JointVector q(6);
  q << 0.3, -1.0, 1.2, -0.5, 0.8, 2.0;
  Eigen::Matrix4d target;
  c.chain.pose(q, target);
  // A seed 2π away on joints 1 and 6: the answer must follow it.
  double seed[6] = {0.3 - 6.283185307179586, -1.0, 1.2, -0.5, 0.8, 2.0 - 6.283185307179586};
  double out[6];
  ASSERT_TRUE(grasp::kinematics::solve_ik(c.chain, target, lower.data(), upper.data(), seed, out, c.ik).converged);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(out[i], seed[i], 1e-6) << i;
}

TEST(ArmDhConfig, RefusesMistakesWithAMessage) {
  auto message_of = [](const std::string& text) {
    try {
      parse_config(text);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_NE(message_of("{\"preset\": \"wam7\", \"convention\": \"weird\"}").find("'convention'"), std::string::npos);
  EXPECT_NE(message_of("{\"joints\": [{\"a\": 0, \"lower\": 1, \"upper\": 0}]}").find("lower < upper"), std::string::npos);
  EXPECT_NE(message_of("{\"joints\": [{\"a\": 0}]}").find("needs 'lower'"), std::string::npos);
  EXPECT_NE(message_of("{\"preset\": \"wam7\", \"initial_joints\": [0]}").find("7 numbers"), std::string::npos);
  EXPECT_NE(message_of("{\"preset\": \"panda\", \"initial_joints\": [0,0,0,0,0,0,0]}").find("outside the joint limits"),
            std::string::npos);
  EXPECT_NE(message_of("{\"preset\": \"wam7\", \"base\": [1,0,0]}").find("16 numbers"), std::string::npos);
  EXPECT_NE(message_of("{\"preset\": \"wam7\", \"ik\": {\"max_starts\": 0}}").find("ik.max_starts must be"), std::string::npos);
  EXPECT_EQ(message_of("{\"preset\": \"wam7\", \"ik\": {\"max_starts\": 8}}"), "(accepted)");
}

const std::string kPlugins = GRASP_TEST_PLUGIN_DIR;

TEST(Handshake, RefusesAnotherHostAbiMajorAndAcceptsOtherMinors) {
  using grasp::plugins::Kind;
  using grasp::plugins::Library;
  const std::string arm = kPlugins + "/grasp_arm_dh.so";
  for (uint32_t minor : {0u, 1u, 2u, 100u}) {
    auto lib = Library::load_file(arm, Kind::kArm, GRASP_PLUGIN_ABI_VERSION, minor);
    EXPECT_EQ(lib->name(), "arm_dh");
    EXPECT_TRUE(lib->has_entry(offsetof(grasp_arm_plugin_api, ik), 1));
    EXPECT_FALSE(lib->has_entry(sizeof(grasp_arm_plugin_api), 2));  // not there in minor 1
  }
  for (uint32_t major : {0u, 2u}) {
    try {
      Library::load_file(arm, Kind::kArm, major, 0);
      ADD_FAILURE() << "ABI major " << major << " accepted";
    } catch (const grasp::Error& e) {
      EXPECT_EQ(e.status(), grasp::Status::kVersion);
      EXPECT_NE(std::string(e.what()).find("returned no table"), std::string::npos) << e.what();
    }
  }
}

TEST(SearchPath, ExplicitPathThenEnvironmentThenInstalledThenBuildTree) {
  ::setenv("GRASP_PLUGIN_PATH", "/a:/b", 1);
  const auto folders = grasp::plugins::search_folders();
  ASSERT_GE(folders.size(), 4u);
  EXPECT_EQ(folders[0], "/a");
  EXPECT_EQ(folders[1], "/b");
  EXPECT_EQ(folders.back(), kPlugins);
  const auto files = grasp::plugins::candidate_files("arm_dh");
  EXPECT_EQ(files[0], "/a/grasp_arm_dh.so");
  EXPECT_EQ(files[1], "/a/libgrasp_arm_dh.so");
  EXPECT_EQ(files[2], "/a/arm_dh.so");
  EXPECT_EQ(grasp::plugins::candidate_files("./x.so"), std::vector<std::string>{"./x.so"});
  ::unsetenv("GRASP_PLUGIN_PATH");
}

struct OpenedArm {
  grasp_arm handle;
  explicit OpenedArm(const std::string& driver, const std::string& config) {
    handle.impl = std::make_unique<grasp::plugins::PluginArm>(
        grasp::plugins::Library::load(driver, grasp::plugins::Kind::kArm), config);
  }
};

TEST(ArmContract, ArmImplGivesTheInternalArmOfAHandle) {
  OpenedArm arm("arm_dh", "{\"preset\": \"wam7\"}");
  grasp::Arm& a = grasp::plugins::arm_impl(&arm.handle);
  EXPECT_EQ(a.dof(), 7u);
  EXPECT_THROW(grasp::plugins::arm_impl(static_cast<grasp_arm*>(nullptr)), grasp::Error);
}

TEST(ArmContract, InverseKinematicsDoesNotAllocateAfterTheFirstCall) {
  // The counter sees allocations at all (the replacement operator new is in effect).
  g_allocations = 0;
  g_counting = true;
  delete new std::string(100, 'x');
  g_counting = false;
  ASSERT_GE(g_allocations.load(), 1);
  for (const char* driver : {"arm_dh", "arm_dh_fk_only"}) {
    SCOPED_TRACE(driver);
    OpenedArm arm(driver, "{\"preset\": \"ur5\"}");
    const grasp::Arm& a = grasp::plugins::arm_impl(&arm.handle);
    const double q[6] = {0.3, -1.2, 1.1, -0.8, -1.4, 0.6};
    const Eigen::Matrix4d target = arm.handle.impl->forward_kinematics(q);
    double out[6];
    a.inverse_kinematics(target, nullptr, out);  // the first call may allocate
    g_allocations = 0;
    g_counting = true;
    for (int i = 0; i < 20; ++i) {
      a.inverse_kinematics(target, nullptr, out);
      a.inverse_kinematics(target, q, out);
    }
    g_counting = false;
    EXPECT_EQ(g_allocations.load(), 0);
  }
}

TEST(ArmContract, UnreachableIsAnErrorWithItsStatus) {
  OpenedArm arm("arm_dh", "{\"preset\": \"panda\"}");
  Eigen::Matrix4d far = Eigen::Matrix4d::Identity();
  far(0, 3) = 4.0;
  double out[7];
  try {
    grasp::plugins::arm_impl(&arm.handle).inverse_kinematics(far, nullptr, out);
    ADD_FAILURE() << "no error";
  } catch (const grasp::Error& e) {
    EXPECT_EQ(e.status(), grasp::Status::kUnreachable);
  }
}

}  // namespace
