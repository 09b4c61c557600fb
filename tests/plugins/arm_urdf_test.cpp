// The arm_urdf driver through the public C ABI: the URDFs generated from arm_dh's presets
// (data/arms/urdf) have arm_dh's kinematics, and bad URDFs and configurations are refused with a
// message that names the problem.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "grasp/grasp.h"
#include "test_support.h"

using grasp_test::message;

namespace {

struct ArmHandle {
  grasp_arm* arm = nullptr;
  ~ArmHandle() { grasp_arm_close(arm); }
};

const char* const kPresets[] = {"wam7", "panda", "ur5"};

std::string urdf_path(const std::string& preset) { return grasp_test::real_data() + "/arms/urdf/" + preset + ".urdf"; }
std::string urdf_config(const std::string& preset, const std::string& extra = "") {
  return "{\"urdf\": \"" + urdf_path(preset) + "\"" + extra + "}";
}
std::string dh_config(const std::string& preset, const std::string& extra = "") {
  return "{\"preset\": \"" + preset + "\"" + extra + "}";
}

double max_abs_difference(const double* a, const double* b) {
  double worst = 0;
  for (int i = 0; i < 16; ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  return worst;
}

TEST(ArmUrdf, ForwardKinematicsEqualsArmDhOnRandomJoints) {
  for (const char* preset : kPresets) {
    ArmHandle dh, urdf;
    ASSERT_EQ(grasp_arm_open("arm_dh", dh_config(preset).c_str(), &dh.arm), GRASP_OK) << message();
    ASSERT_EQ(grasp_arm_open("arm_urdf", urdf_config(preset).c_str(), &urdf.arm), GRASP_OK) << message();
    grasp_arm_info a = GRASP_ARM_INFO_INIT, b = GRASP_ARM_INFO_INIT;
    ASSERT_EQ(grasp_arm_describe(dh.arm, &a), GRASP_OK);
    ASSERT_EQ(grasp_arm_describe(urdf.arm, &b), GRASP_OK);
    ASSERT_EQ(a.dof, b.dof) << preset;
    EXPECT_STREQ(b.driver_name, "arm_urdf");
    for (uint32_t j = 0; j < a.dof; ++j) {
      EXPECT_EQ(a.lower[j], b.lower[j]) << preset << " joint " << j;
      EXPECT_EQ(a.upper[j], b.upper[j]) << preset << " joint " << j;
    }
    std::mt19937 rng(42);
    double worst = 0;
    for (int s = 0; s < 2000; ++s) {
      // Within and beyond the limits: FK must not depend on them.
      std::vector<double> q(a.dof);
      for (uint32_t j = 0; j < a.dof; ++j)
        q[j] = std::uniform_real_distribution<double>(a.lower[j] - 0.5, a.upper[j] + 0.5)(rng);
      double pa[16], pb[16];
      ASSERT_EQ(grasp_arm_fk(dh.arm, q.data(), a.dof, pa), GRASP_OK);
      ASSERT_EQ(grasp_arm_fk(urdf.arm, q.data(), a.dof, pb), GRASP_OK);
      worst = std::max(worst, max_abs_difference(pa, pb));
    }
    EXPECT_LT(worst, 1e-9) << preset;  // metres and rotation-matrix entries
    std::printf("%s: max |FK_urdf - FK_dh| over 2000 joint vectors = %.3g\n", preset, worst);
  }
}

TEST(ArmUrdf, ForwardKinematicsMatchesTheIndependentReferencePoses) {
  // fk_crosscheck.json's poses were checked against the arms' own public URDFs (README).
  std::ifstream in(grasp_test::real_data() + "/arms/fk_crosscheck.json");
  ASSERT_TRUE(in);
  const nlohmann::json ref = nlohmann::json::parse(in);
  for (const char* preset : kPresets) {
    ArmHandle h;
    ASSERT_EQ(grasp_arm_open("arm_urdf", urdf_config(preset).c_str(), &h.arm), GRASP_OK) << message();
    for (const auto& r : ref.at(preset).at("reference_fk")) {
      const std::vector<double> q = r.at("q").get<std::vector<double>>();
      double pose[16];
      ASSERT_EQ(grasp_arm_fk(h.arm, q.data(), uint32_t(q.size()), pose), GRASP_OK) << message();
      for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 4; ++col)
          EXPECT_NEAR(pose[4 * row + col], r.at("T_dh")[row][col].get<double>(), 1e-6) << preset;
    }
  }
}

// Solves IK for `samples` poses (FK of random in-limit joints) with both drivers; returns how
// many solutions agree to 1e-6 rad. `near`: seeded 0.05 rad from the joints that made the pose,
// else from the arm's start joints (a search over restarts).
int same_ik_solutions(const char* preset, const std::string& extra, bool near, int samples) {
  ArmHandle dh, urdf;
  const std::string tool = ", \"tool\": {\"xyz\": [0, 0, 0.1], \"rpy\": [0, 0, 0.3]}" + extra;
  EXPECT_EQ(grasp_arm_open("arm_dh", dh_config(preset, tool).c_str(), &dh.arm), GRASP_OK) << message();
  EXPECT_EQ(grasp_arm_open("arm_urdf", urdf_config(preset, tool).c_str(), &urdf.arm), GRASP_OK) << message();
  if (dh.arm == nullptr || urdf.arm == nullptr) return -1;
  grasp_arm_info info = GRASP_ARM_INFO_INIT;
  EXPECT_EQ(grasp_arm_describe(dh.arm, &info), GRASP_OK);
  std::mt19937 rng(7);
  int same = 0;
  for (int s = 0; s < samples; ++s) {
    std::vector<double> q(info.dof), seed(info.dof), qa(info.dof), qb(info.dof);
    for (uint32_t j = 0; j < info.dof; ++j) {
      // Kept 0.05 rad inside the limits so that the near seed is within them too.
      q[j] = std::uniform_real_distribution<double>(info.lower[j] + 0.05, info.upper[j] - 0.05)(rng);
      seed[j] = q[j] + (s % 2 ? 0.05 : -0.05);
    }
    double target[16], reached[16];
    EXPECT_EQ(grasp_arm_fk(dh.arm, q.data(), info.dof, target), GRASP_OK);
    const double* from = near ? seed.data() : nullptr;
    EXPECT_EQ(grasp_arm_ik(dh.arm, target, from, qa.data(), info.dof), GRASP_OK) << preset << ": " << message();
    EXPECT_EQ(grasp_arm_ik(urdf.arm, target, from, qb.data(), info.dof), GRASP_OK) << preset << ": " << message();
    EXPECT_EQ(grasp_arm_fk(urdf.arm, qb.data(), info.dof, reached), GRASP_OK);
    double dp, dr;
    grasp_test::pose_distance(target, reached, &dp, &dr);
    EXPECT_LT(dp, 1e-8) << preset;
    EXPECT_LT(dr, 1e-8) << preset;
    double diff = 0;
    for (uint32_t j = 0; j < info.dof; ++j) diff = std::max(diff, std::abs(qa[j] - qb[j]));
    same += diff < 1e-6;
  }
  return same;
}

TEST(ArmUrdf, SolvesIkAsArmDhDoesFromANearbySeed) {
  // The same solver over (to 1e-15) the same FK converges to the same joints.
  for (const char* preset : kPresets) EXPECT_EQ(same_ik_solutions(preset, "", true, 40), 40) << preset;
}

TEST(ArmUrdf, SolvesIkAsArmDhDoesFromTheSameStartJoints) {
  // Seeded by the arm's start joints (a search over restarts, tens of iterations from far
  // away): with the DH preset's start joints given to arm_urdf too (a URDF has no start pose;
  // arm_urdf's default is 0 clamped into the limits), the 1e-15 FK differences do not change
  // which of the pose's solutions is found.
  for (const char* preset : kPresets) {
    ArmHandle dh;
    ASSERT_EQ(grasp_arm_open("arm_dh", dh_config(preset).c_str(), &dh.arm), GRASP_OK) << message();
    grasp_arm_info info = GRASP_ARM_INFO_INIT;
    ASSERT_EQ(grasp_arm_describe(dh.arm, &info), GRASP_OK);
    std::vector<double> start(info.dof);
    ASSERT_EQ(grasp_arm_read_joints(dh.arm, start.data(), info.dof), GRASP_OK);
    const std::string extra = ", \"initial_joints\": " + nlohmann::json(start).dump();
    EXPECT_EQ(same_ik_solutions(preset, extra, false, 30), 30) << preset;
  }
}

TEST(ArmUrdf, FoldsFixedJointsAndTurnsAboutAnyAxis) {
  // base -(fixed, 0.1 up)- a -(revolute about y at x = 0.2)- b -(prismatic along x)- c -(fixed)- tip
  const std::string xml = R"(<robot name="r">
    <link name="base"/><link name="a"/><link name="b"/><link name="c"/><link name="tip"/>
    <joint name="f0" type="fixed"><parent link="base"/><child link="a"/><origin xyz="0 0 0.1"/></joint>
    <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0.2 0 0"/>
      <axis xyz="0 2 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    <joint name="j2" type="prismatic"><parent link="b"/><child link="c"/>
      <axis xyz="1 0 0"/><limit lower="0" upper="0.5" effort="1" velocity="1"/></joint>
    <joint name="f1" type="fixed"><parent link="c"/><child link="tip"/><origin xyz="0 0 0.05"/></joint>
  </robot>)";
  nlohmann::json config = {{"urdf_xml", xml}};
  ArmHandle h;
  ASSERT_EQ(grasp_arm_open("arm_urdf", config.dump().c_str(), &h.arm), GRASP_OK) << message();
  grasp_arm_info info = GRASP_ARM_INFO_INIT;
  ASSERT_EQ(grasp_arm_describe(h.arm, &info), GRASP_OK);
  ASSERT_EQ(info.dof, 2u);
  // The moving joints' URDF names; fixed ones are not joints of the arm.
  const char* name = nullptr;
  ASSERT_EQ(grasp_arm_joint_name(h.arm, 0, &name), GRASP_OK);
  EXPECT_STREQ(name, "j1");
  ASSERT_EQ(grasp_arm_joint_name(h.arm, 1, &name), GRASP_OK);
  EXPECT_STREQ(name, "j2");
  EXPECT_EQ(grasp_arm_joint_name(h.arm, 2, &name), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(info.lower[1], 0.0);
  EXPECT_EQ(info.upper[1], 0.5);
  const double q[2] = {0.4, 0.3};
  double pose[16];
  ASSERT_EQ(grasp_arm_fk(h.arm, q, 2, pose), GRASP_OK);
  // Rotation θ about y maps (x, 0, z) to (x cos θ + z sin θ, 0, -x sin θ + z cos θ).
  const double c = std::cos(0.4), s = std::sin(0.4);
  const double x = 0.3, z = 0.05;
  EXPECT_NEAR(pose[3], 0.2 + x * c + z * s, 1e-12);
  EXPECT_NEAR(pose[7], 0.0, 1e-12);
  EXPECT_NEAR(pose[11], 0.1 - x * s + z * c, 1e-12);
  EXPECT_NEAR(pose[0], c, 1e-12);
  EXPECT_NEAR(pose[2], s, 1e-12);
  // IK on it (the prismatic joint and the y axis in the Jacobian).
  double back[2];
  ASSERT_EQ(grasp_arm_ik(h.arm, pose, nullptr, back, 2), GRASP_OK) << message();
  EXPECT_NEAR(back[0], 0.4, 1e-8);
  EXPECT_NEAR(back[1], 0.3, 1e-8);
}

TEST(ArmUrdf, ChainBetweenNamedLinksOfABranchingTree) {
  const std::string xml = R"(<robot name="two_arms">
    <link name="torso"/><link name="l1"/><link name="r1"/><link name="r2"/>
    <joint name="left" type="continuous"><parent link="torso"/><child link="l1"/><axis xyz="0 0 1"/></joint>
    <joint name="right" type="revolute"><parent link="torso"/><child link="r1"/><origin xyz="0 -0.2 0"/>
      <axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
    <joint name="right2" type="continuous"><parent link="r1"/><child link="r2"/><origin xyz="0.3 0 0"/>
      <axis xyz="0 0 1"/></joint>
  </robot>)";
  ArmHandle h;
  nlohmann::json config = {{"urdf_xml", xml}};
  EXPECT_EQ(grasp_arm_open("arm_urdf", config.dump().c_str(), &h.arm), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("branches at link 'torso'"), std::string::npos) << message();
  EXPECT_NE(message().find("tip_link"), std::string::npos) << message();
  config["tip_link"] = "r2";
  ASSERT_EQ(grasp_arm_open("arm_urdf", config.dump().c_str(), &h.arm), GRASP_OK) << message();
  grasp_arm_info info = GRASP_ARM_INFO_INIT;
  ASSERT_EQ(grasp_arm_describe(h.arm, &info), GRASP_OK);
  ASSERT_EQ(info.dof, 2u);
  EXPECT_EQ(info.lower[0], -2.0);
  EXPECT_NEAR(info.lower[1], -2 * M_PI, 1e-15);  // continuous
  EXPECT_NEAR(info.upper[1], 2 * M_PI, 1e-15);
  grasp_arm_close(h.arm);
  h.arm = nullptr;
  config["base_link"] = "r1";
  ASSERT_EQ(grasp_arm_open("arm_urdf", config.dump().c_str(), &h.arm), GRASP_OK) << message();
  ASSERT_EQ(grasp_arm_describe(h.arm, &info), GRASP_OK);
  EXPECT_EQ(info.dof, 1u);
  grasp_arm_close(h.arm);
  h.arm = nullptr;
  config["base_link"] = "l1";
  EXPECT_EQ(grasp_arm_open("arm_urdf", config.dump().c_str(), &h.arm), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("tip_link 'r2' is not below base_link 'l1'"), std::string::npos) << message();
}

struct Refusal {
  const char* config;
  const char* says;
};

TEST(ArmUrdf, RefusesBadUrdfsAndConfigurationsNamingTheProblem) {
  const std::string one = R"(<robot name="r"><link name="a"/><link name="b"/>)";
  auto joint = [&](const std::string& body) { return one + body + "</robot>"; };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"{}", "exactly one of 'urdf'"},
      {nlohmann::json{{"urdf", "/nonexistent/arm.urdf"}}.dump(), "does not exist"},
      {nlohmann::json{{"urdf", "/tmp"}}.dump(), "folder"},
      {nlohmann::json{{"urdf", urdf_path("ur5")}, {"urdf_xml", "<robot/>"}}.dump(), "exactly one of"},
      {nlohmann::json{{"urdf_xml", "<robot name='r'><link name='a'></robot>"}}.dump(), "the URDF is not valid"},
      {nlohmann::json{{"urdf_xml", "not xml at all"}}.dump(), "the URDF is not valid"},
      {nlohmann::json{{"urdf_xml", joint(R"(<joint name="j" type="floating"><parent link="a"/><child link="b"/></joint>)")}}.dump(),
       "joint 'j' is floating or planar"},
      {nlohmann::json{{"urdf_xml", joint(R"(<joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>)")}}.dump(),
       "no moving joint"},
      {nlohmann::json{{"urdf_xml", joint(R"(<joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>)")}}.dump(),
       "zero axis"},
      {nlohmann::json{{"urdf_xml", joint(R"(<joint name="j" type="revolute"><parent link="a"/><child link="b"/><limit lower="1" upper="-1" effort="1" velocity="1"/></joint>)")}}.dump(),
       "lower < upper"},
      {nlohmann::json{{"urdf_xml", joint(R"(<joint name="my joint" type="revolute"><parent link="a"/><child link="b"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>)")}}.dump(),
       "the URDF's moving joints[0] 'my joint' has a character other than printable ASCII without spaces"},
      {nlohmann::json{{"urdf_xml", joint(R"(<joint name="j" type="revolute"><parent link="a"/><child link="b"/><origin xyz="1e308 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>)")}}.dump(),
       "joint 'j' has an origin that is not finite or lies farther than 100 m"},
      {nlohmann::json{{"urdf_xml", joint(R"(<joint name="f" type="fixed"><parent link="a"/><child link="b"/><origin xyz="0 0 -1e5"/></joint>)")}}.dump(),
       "joint 'f' has an origin"},
      {urdf_config("ur5", ", \"tip_link\": \"nowhere\""), "tip_link 'nowhere' is not a link"},
      {urdf_config("ur5", ", \"base_link\": \"nowhere\""), "base_link 'nowhere' is not a link"},
      {urdf_config("ur5", ", \"tip_link\": 3"), "'tip_link' must be a non-empty string"},
      {urdf_config("ur5", ", \"initial_joints\": [0, 0]"), "'initial_joints' must have 6 numbers"},
      {urdf_config("ur5", ", \"tool\": {\"xyz\": [0, 0]}"), "tool.xyz must have 3 numbers"},
      {urdf_config("ur5", ", \"preset\": \"ur5\""), "unknown key 'preset'"},
      {"{\"urdf\": ", "not valid JSON"},
  };
  for (const auto& [config, says] : cases) {
    grasp_arm* arm = nullptr;
    EXPECT_EQ(grasp_arm_open("arm_urdf", config.c_str(), &arm), GRASP_E_INVALID_ARGUMENT) << config;
    EXPECT_EQ(arm, nullptr);
    EXPECT_NE(message().find(says), std::string::npos) << config << "\n  said: " << message();
  }
  // An axis of (1e308, 0, 0) is the x axis: the arm opens and its forward kinematics are finite.
  {
    const std::string huge_axis = joint(
        R"(<joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="1e308 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>)");
    grasp_arm* a = nullptr;
    ASSERT_EQ(grasp_arm_open("arm_urdf", nlohmann::json{{"urdf_xml", huge_axis}}.dump().c_str(), &a), GRASP_OK) << message();
    ArmHandle h{a};
    const double q[1] = {0.5};
    double pose[16];
    ASSERT_EQ(grasp_arm_fk(a, q, 1, pose), GRASP_OK) << message();
    for (double v : pose) EXPECT_TRUE(std::isfinite(v));
    EXPECT_NEAR(pose[5], std::cos(0.5), 1e-12);  // turned about x
  }
  // A mimic joint (as parallel grippers have) is refused by name.
  const std::string mimic = R"(<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
    <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    <joint name="j2" type="revolute"><parent link="b"/><child link="c"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
      <mimic joint="j1"/></joint></robot>)";
  grasp_arm* arm = nullptr;
  EXPECT_EQ(grasp_arm_open("arm_urdf", nlohmann::json{{"urdf_xml", mimic}}.dump().c_str(), &arm),
            GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("joint 'j2' mimics joint 'j1'"), std::string::npos) << message();
}

// urdfdom accepts links that are each other's parents when a valid root remains, and then walking
// the chain (down from base_link, up from tip_link) spun forever; the joints' graph is checked
// before urdfdom sees the document, and the walks span at most the URDF's links.
TEST(ArmUrdf, RefusesAJointCycleBelowAValidRoot) {
  const std::string xml = R"(<robot name="loop"><link name="root"/><link name="a"/><link name="b"/>
    <joint name="ab" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>
    <joint name="ba" type="continuous"><parent link="b"/><child link="a"/><axis xyz="0 0 1"/></joint>
  </robot>)";
  for (const nlohmann::json& config : {nlohmann::json{{"urdf_xml", xml}, {"base_link", "a"}},
                                       nlohmann::json{{"urdf_xml", xml}, {"tip_link", "b"}}}) {
    grasp_arm* arm = nullptr;
    EXPECT_EQ(grasp_arm_open("arm_urdf", config.dump().c_str(), &arm), GRASP_E_INVALID_ARGUMENT) << config;
    EXPECT_EQ(arm, nullptr);
    EXPECT_NE(message().find("the URDF's joints form a cycle through link '"), std::string::npos) << message();
  }
  // A link with two parents: urdfdom refused it ("Two root links found") and leaked the cyclic
  // tree it had built (found by fuzz_arm_urdf); it is refused before urdfdom builds anything.
  const std::string two_parents = R"(<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
    <joint name="ab" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>
    <joint name="bc" type="continuous"><parent link="b"/><child link="c"/><axis xyz="0 0 1"/></joint>
    <joint name="cb" type="continuous"><parent link="c"/><child link="b"/><axis xyz="0 0 1"/></joint>
  </robot>)";
  grasp_arm* arm = nullptr;
  EXPECT_EQ(grasp_arm_open("arm_urdf", nlohmann::json{{"urdf_xml", two_parents}}.dump().c_str(), &arm),
            GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("link 'b' is the child of two joints ('ab' and 'cb')"), std::string::npos) << message();
}

// TinyXML parses recursively: a document nested 100,000 deep overflowed the stack (SIGSEGV),
// from a file and inline, under the configuration's 1 MB limit. The depth is counted first.
TEST(ArmUrdf, RefusesXmlNestedDeeperThanARobotDescription) {
  auto nested = [](int depth) {
    std::string xml = "<robot name=\"deep\"><link name=\"a\"/>";
    for (int i = 0; i < depth; ++i) xml += "<x>";
    for (int i = 0; i < depth; ++i) xml += "</x>";
    return xml + "</robot>";
  };
  const std::string file = testing::TempDir() + "grasp_deep_" + std::to_string(::getpid()) + ".urdf";
  {
    std::ofstream out(file);
    out << nested(100000);
  }
  for (const nlohmann::json& config : {nlohmann::json{{"urdf", file}}, nlohmann::json{{"urdf_xml", nested(50000)}}}) {
    grasp_arm* arm = nullptr;
    EXPECT_EQ(grasp_arm_open("arm_urdf", config.dump().c_str(), &arm), GRASP_E_INVALID_ARGUMENT);
    EXPECT_NE(message().find("the URDF nests its elements more than 64 deep"), std::string::npos) << message();
  }
  std::remove(file.c_str());
  // Depth is counted past comments, CDATA and quoted '>': a real arm with all three still opens.
  std::ifstream in(urdf_path("ur5"));
  std::string ur5((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t robot = ur5.find("<robot");
  ASSERT_NE(robot, std::string::npos);
  const size_t robot_end = ur5.find('>', robot);
  ur5.insert(robot_end + 1, "<![CDATA[<<<<]]><!-- > -->");
  ur5.insert(robot_end, " note=\"<a><b>\"");
  ur5.insert(robot, "<!-- <a><b><c> --><?note x?>");
  grasp_arm* arm = nullptr;
  ASSERT_EQ(grasp_arm_open("arm_urdf", nlohmann::json{{"urdf_xml", ur5}}.dump().c_str(), &arm), GRASP_OK) << message();
  grasp_arm_close(arm);
}

}  // namespace
