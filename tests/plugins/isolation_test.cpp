// Isolated drivers through the public C ABI: a driver that crashes, aborts, exits or hangs in
// its child process becomes GRASP_E_PLUGIN naming it and the signal, and this process goes on;
// a good driver gives the same frames, poses and joints isolated as in process.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "grasp/grasp.h"
#include "test_support.h"

using grasp_test::message;

namespace {

const std::string kBroken = GRASP_TEST_BROKEN_DIR;

std::string broken_arm(const std::string& defect) { return kBroken + "/broken_arm_" + defect + ".so"; }
std::string broken_camera(const std::string& defect) { return kBroken + "/broken_camera_" + defect + ".so"; }

grasp_driver_options isolated(uint32_t call_timeout_ms = 0) {
  grasp_driver_options o = GRASP_DRIVER_OPTIONS_INIT;
  o.mode = GRASP_DRIVER_ISOLATED;
  o.call_timeout_ms = call_timeout_ms;
  return o;
}

struct Camera {
  grasp_camera* camera = nullptr;
  ~Camera() { grasp_camera_close(camera); }
};
struct Arm {
  grasp_arm* arm = nullptr;
  ~Arm() { grasp_arm_close(arm); }
};

bool process_gone(int pid) { return ::kill(pid, 0) != 0 && errno == ESRCH; }

int camera_pid(grasp_camera* camera) {
  grasp_camera_info info = GRASP_CAMERA_INFO_INIT;
  EXPECT_EQ(grasp_camera_describe(camera, &info), GRASP_OK) << message();
  EXPECT_EQ(info.isolated, 1u);
  return info.driver_pid;
}

struct Misbehaviour {
  const char* defect;
  const char* says;
};
void PrintTo(const Misbehaviour& m, std::ostream* os) { *os << m.defect; }

class MisbehavingCamera : public ::testing::TestWithParam<Misbehaviour> {};

TEST_P(MisbehavingCamera, IsAPluginErrorAndTheHostGoesOn) {
  const Misbehaviour& m = GetParam();
  const grasp_driver_options o = isolated(300);
  Camera c;
  ASSERT_EQ(grasp_camera_open_v2(broken_camera(m.defect).c_str(), nullptr, &o, &c.camera), GRASP_OK) << message();
  const int pid = camera_pid(c.camera);
  ASSERT_GT(pid, 0);
  grasp_frame f = GRASP_FRAME_INIT;
  EXPECT_EQ(grasp_camera_capture(c.camera, &f), GRASP_E_PLUGIN);
  const std::string first = message();
  EXPECT_NE(first.find("driver 'broken_camera'"), std::string::npos) << first;
  EXPECT_NE(first.find("capture"), std::string::npos) << first;
  EXPECT_NE(first.find(m.says), std::string::npos) << first;
  EXPECT_EQ(f.xyz, nullptr);
  EXPECT_TRUE(process_gone(pid)) << "the child is reaped";
  // Every later call on the handle fails the same way; describe still answers from the host.
  EXPECT_EQ(grasp_camera_capture(c.camera, &f), GRASP_E_PLUGIN);
  EXPECT_NE(message().find(m.says), std::string::npos) << message();
  // The host goes on: the same driver opens again, in a new process.
  Camera again;
  ASSERT_EQ(grasp_camera_open_v2(broken_camera(m.defect).c_str(), nullptr, &o, &again.camera), GRASP_OK) << message();
  EXPECT_NE(camera_pid(again.camera), pid);
}

INSTANTIATE_TEST_SUITE_P(Defects, MisbehavingCamera,
                         ::testing::Values(Misbehaviour{"crash", "killed by signal 11 (SIGSEGV"},
                                           Misbehaviour{"abort", "killed by signal 6 (SIGABRT"},
                                           Misbehaviour{"exit", "exited with status 3 during capture"},
                                           Misbehaviour{"hang", "did not answer capture within 300 ms"}),
                         [](const auto& p) { return std::string(p.param.defect); });

class MisbehavingArm : public ::testing::TestWithParam<Misbehaviour> {};

TEST_P(MisbehavingArm, IsAPluginErrorAndTheHostGoesOn) {
  const Misbehaviour& m = GetParam();
  const grasp_driver_options o = isolated(300);
  Arm a;
  ASSERT_EQ(grasp_arm_open_v2(broken_arm(m.defect).c_str(), nullptr, &o, &a.arm), GRASP_OK) << message();
  grasp_arm_info info = GRASP_ARM_INFO_INIT;
  ASSERT_EQ(grasp_arm_describe(a.arm, &info), GRASP_OK) << message();
  EXPECT_EQ(info.isolated, 1u);
  const double q[3] = {0.1, 0.2, 0.3};
  double pose[16] = {0};
  EXPECT_EQ(grasp_arm_fk(a.arm, q, 3, pose), GRASP_E_PLUGIN);
  EXPECT_NE(message().find("driver 'broken_arm'"), std::string::npos) << message();
  EXPECT_NE(message().find(m.says), std::string::npos) << message();
  EXPECT_EQ(pose[0], 0.0);
  EXPECT_TRUE(process_gone(info.driver_pid));
  // The numeric IK over that fk, and the joints, fail cleanly too.
  const double target[16] = {1, 0, 0, 0.5, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  double out[3];
  EXPECT_EQ(grasp_arm_ik(a.arm, target, q, out, 3), GRASP_E_PLUGIN);
  EXPECT_EQ(grasp_arm_read_joints(a.arm, out, 3), GRASP_E_PLUGIN);
  Arm again;
  ASSERT_EQ(grasp_arm_open_v2(broken_arm(m.defect).c_str(), nullptr, &o, &again.arm), GRASP_OK) << message();
}

INSTANTIATE_TEST_SUITE_P(Defects, MisbehavingArm,
                         ::testing::Values(Misbehaviour{"crash", "killed by signal 11 (SIGSEGV"},
                                           Misbehaviour{"exit", "exited with status 3 during fk"},
                                           Misbehaviour{"hang", "did not answer fk within 300 ms"}),
                         [](const auto& p) { return std::string(p.param.defect); });

TEST(Isolation, ADriverThatCrashesWhileLoadingIsRefused) {
  const grasp_driver_options o = isolated();
  grasp_camera* camera = reinterpret_cast<grasp_camera*>(0x1);
  EXPECT_EQ(grasp_camera_open_v2(broken_camera("crash_on_load").c_str(), nullptr, &o, &camera), GRASP_E_PLUGIN);
  EXPECT_NE(message().find("could not be loaded isolated"), std::string::npos) << message();
  EXPECT_NE(message().find("SIGSEGV"), std::string::npos) << message();
  EXPECT_EQ(camera, reinterpret_cast<grasp_camera*>(0x1));
}

// The same frames, byte for byte, in both modes; the child ends with the handle.
TEST(Isolation, AGoodCameraDeliversTheSameFrames) {
  const std::string pcd = std::string("{\"path\": \"") + GRASP_TEST_DATA_DIR + "/tiny_organized.pcd\"}";
  for (const auto& [driver, config] :
       {std::pair<std::string, std::string>{"camera_files", pcd},
        std::pair<std::string, std::string>{"camera_sim", "{\"object\": \"mug\", \"turntable_step\": 0.5}"}}) {
    SCOPED_TRACE(driver);
    Camera in_process, child;
    const grasp_driver_options o = isolated();
    ASSERT_EQ(grasp_camera_open(driver.c_str(), config.c_str(), &in_process.camera), GRASP_OK) << message();
    ASSERT_EQ(grasp_camera_open_v2(driver.c_str(), config.c_str(), &o, &child.camera), GRASP_OK) << message();
    const int pid = camera_pid(child.camera);
    for (int k = 0; k < 3; ++k) {
      grasp_frame a = GRASP_FRAME_INIT, b = GRASP_FRAME_INIT;
      ASSERT_EQ(grasp_camera_capture(in_process.camera, &a), GRASP_OK) << message();
      ASSERT_EQ(grasp_camera_capture(child.camera, &b), GRASP_OK) << message();
      ASSERT_EQ(a.width, b.width);
      ASSERT_EQ(a.height, b.height);
      EXPECT_EQ(a.coords, b.coords);
      for (uint32_t v = 0; v < a.height; ++v) {
        const char* ra = reinterpret_cast<const char*>(a.xyz) + v * a.xyz_stride;
        const char* rb = reinterpret_cast<const char*>(b.xyz) + v * b.xyz_stride;
        ASSERT_EQ(std::memcmp(ra, rb, size_t(a.width) * 12), 0) << "row " << v;
        ASSERT_EQ(a.rgb == nullptr, b.rgb == nullptr);
        if (a.rgb) {
          ASSERT_EQ(std::memcmp(a.rgb + v * a.rgb_stride, b.rgb + v * b.rgb_stride, size_t(a.width) * 3), 0);
        }
      }
    }
    grasp_camera_close(child.camera);
    child.camera = nullptr;
    EXPECT_TRUE(process_gone(pid));
  }
}

// Poses and joints are the same in both modes, with the driver's IK and with the library's
// numeric IK over the driver's fk.
TEST(Isolation, AGoodArmGivesTheSamePosesAndJoints) {
  for (const char* driver : {"arm_dh", "grasp_arm_dh_fk_only.so"}) {
    SCOPED_TRACE(driver);
    Arm in_process, child;
    const grasp_driver_options o = isolated();
    ASSERT_EQ(grasp_arm_open(driver, "{\"preset\": \"wam7\"}", &in_process.arm), GRASP_OK) << message();
    ASSERT_EQ(grasp_arm_open_v2(driver, "{\"preset\": \"wam7\"}", &o, &child.arm), GRASP_OK) << message();
    grasp_arm_info ia = GRASP_ARM_INFO_INIT, ib = GRASP_ARM_INFO_INIT;
    ASSERT_EQ(grasp_arm_describe(in_process.arm, &ia), GRASP_OK);
    ASSERT_EQ(grasp_arm_describe(child.arm, &ib), GRASP_OK);
    EXPECT_EQ(ia.driver_ik, ib.driver_ik);
    EXPECT_EQ(ib.isolated, 1u);
    EXPECT_EQ(ia.isolated, 0u);
    EXPECT_EQ(ia.driver_pid, 0);
    EXPECT_EQ(std::memcmp(ia.lower, ib.lower, sizeof ia.lower), 0);
    const double q[7] = {0.1, -0.4, 0.3, 1.2, -0.5, 0.6, 0.2};
    double pa[16], pb[16], qa[7], qb[7];
    ASSERT_EQ(grasp_arm_fk(in_process.arm, q, 7, pa), GRASP_OK) << message();
    ASSERT_EQ(grasp_arm_fk(child.arm, q, 7, pb), GRASP_OK) << message();
    EXPECT_EQ(std::memcmp(pa, pb, sizeof pa), 0);
    ASSERT_EQ(grasp_arm_ik(in_process.arm, pa, q, qa, 7), GRASP_OK) << message();
    ASSERT_EQ(grasp_arm_ik(child.arm, pb, q, qb, 7), GRASP_OK) << message();
    for (int j = 0; j < 7; ++j) EXPECT_EQ(qa[j], qb[j]) << j;
    ASSERT_EQ(grasp_arm_move_to(child.arm, q, 7), GRASP_OK) << message();
    double read[7];
    ASSERT_EQ(grasp_arm_read_joints(child.arm, read, 7), GRASP_OK) << message();
    for (int j = 0; j < 7; ++j) EXPECT_NEAR(read[j], q[j], 1e-12);
    ASSERT_EQ(grasp_arm_teach(child.arm, 1), GRASP_OK) << message();
    EXPECT_EQ(grasp_arm_move_to(child.arm, q, 7), GRASP_E_PLUGIN);  // refused in teach mode
    EXPECT_NE(message().find("teach"), std::string::npos) << message();
  }
}

TEST(Isolation, BadOptionsAndAMissingHelperAreRefused) {
  grasp_driver_options o;
  ASSERT_EQ(grasp_driver_options_init(&o, sizeof o), GRASP_OK);
  EXPECT_EQ(o.mode, uint32_t(GRASP_DRIVER_IN_PROCESS));
  grasp_camera* camera = nullptr;
  o.mode = 7;
  EXPECT_EQ(grasp_camera_open_v2("camera_sim", nullptr, &o, &camera), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("options->mode"), std::string::npos) << message();
  o.mode = GRASP_DRIVER_ISOLATED;
  o.call_timeout_ms = 86400001u;
  EXPECT_EQ(grasp_camera_open_v2("camera_sim", nullptr, &o, &camera), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("call_timeout_ms"), std::string::npos) << message();
  o.call_timeout_ms = 0;
  ::setenv("GRASP_DRIVER_HOST", "/nonexistent/grasp-driver-host", 1);
  EXPECT_EQ(grasp_camera_open_v2("camera_sim", nullptr, &o, &camera), GRASP_E_PLUGIN);
  ::unsetenv("GRASP_DRIVER_HOST");
  EXPECT_NE(message().find("grasp-driver-host was not found"), std::string::npos) << message();
  EXPECT_EQ(camera, nullptr);
  // A driver's refusal of its configuration is the same in both modes.
  EXPECT_EQ(grasp_camera_open_v2("camera_sim", "{\"object\": 5}", &o, &camera), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("'object' must be"), std::string::npos) << message();
}

}  // namespace
