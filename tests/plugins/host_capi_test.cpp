// The plugin host through the public C ABI only (grasp.h + libgrasp.so): broken drivers are
// refused with the right status and message, and the shipped arm drivers behave.
#include <gtest/gtest.h>

#include <array>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include "grasp/grasp.h"
#include "test_support.h"

using grasp_test::message;

namespace {

const std::string kBroken = GRASP_TEST_BROKEN_DIR;
const std::string kPlugins = GRASP_TEST_PLUGIN_DIR;

std::string broken_arm(const std::string& defect) { return kBroken + "/broken_arm_" + defect + ".so"; }
std::string broken_camera(const std::string& defect) { return kBroken + "/broken_camera_" + defect + ".so"; }

// The two driver modes of grasp.h: the refusals below hold in both.
constexpr uint32_t kModes[] = {GRASP_DRIVER_IN_PROCESS, GRASP_DRIVER_ISOLATED};
const char* mode_name(uint32_t mode) { return mode == GRASP_DRIVER_ISOLATED ? "isolated" : "in process"; }
grasp_driver_options driver_options(uint32_t mode) {
  grasp_driver_options o = GRASP_DRIVER_OPTIONS_INIT;
  o.mode = mode;
  return o;
}

struct ArmHandle {
  grasp_arm* arm = nullptr;
  ~ArmHandle() { grasp_arm_close(arm); }
};
struct CameraHandle {
  grasp_camera* camera = nullptr;
  ~CameraHandle() { grasp_camera_close(camera); }
};

// ---- refusals at load time ------------------------------------------------------------------

struct LoadRefusal {
  const char* defect;
  int status;
  const char* says;
};

void PrintTo(const LoadRefusal& p, std::ostream* os) { *os << p.defect; }

class BrokenArmLoad : public ::testing::TestWithParam<LoadRefusal> {};

TEST_P(BrokenArmLoad, IsRefusedWithTheRightStatusAndMessage) {
  const LoadRefusal& p = GetParam();
  for (const uint32_t mode : kModes) {
    SCOPED_TRACE(mode_name(mode));
    const grasp_driver_options o = driver_options(mode);
    grasp_arm* arm = reinterpret_cast<grasp_arm*>(0x1);  // must stay untouched
    EXPECT_EQ(grasp_arm_open_v2(broken_arm(p.defect).c_str(), nullptr, &o, &arm), p.status) << message();
    EXPECT_EQ(arm, reinterpret_cast<grasp_arm*>(0x1));
    EXPECT_NE(message().find(p.says), std::string::npos) << message();
    EXPECT_EQ(message().rfind("grasp_arm_open_v2: ", 0), 0u) << message();
  }
  grasp_arm* arm = nullptr;
  EXPECT_EQ(grasp_arm_open(broken_arm(p.defect).c_str(), nullptr, &arm), p.status) << message();
  EXPECT_EQ(message().rfind("grasp_arm_open: ", 0), 0u) << message();
}

INSTANTIATE_TEST_SUITE_P(
    Defects, BrokenArmLoad,
    ::testing::Values(LoadRefusal{"no_symbol", GRASP_E_PLUGIN, "does not export grasp_arm_plugin_v1"},
                      LoadRefusal{"null_table", GRASP_E_VERSION, "returned no table"},
                      LoadRefusal{"abi_major", GRASP_E_VERSION, "ABI major 2"},
                      LoadRefusal{"small_table", GRASP_E_PLUGIN, "smaller than the first version"},
                      LoadRefusal{"null_fk", GRASP_E_PLUGIN, "mandatory entry 'fk' is NULL"},
                      LoadRefusal{"no_name", GRASP_E_PLUGIN, "name is empty"},
                      LoadRefusal{"open_fails", GRASP_E_INVALID_ARGUMENT, "bad config: no such robot"},
                      LoadRefusal{"null_handle", GRASP_E_PLUGIN, "NULL handle"},
                      LoadRefusal{"bad_dof", GRASP_E_PLUGIN, "dof 0"},
                      LoadRefusal{"nan_limits", GRASP_E_PLUGIN, "has limits"},
                      LoadRefusal{"duplicate_joint_names", GRASP_E_PLUGIN,
                                  "joint_name(1) returned 'shoulder', the name of joint 0 too"},
                      LoadRefusal{"space_in_joint_name", GRASP_E_PLUGIN,
                                  "joint_name(1) returned a name with a character other than printable ASCII (byte 32)"},
                      LoadRefusal{"null_joint_name", GRASP_E_PLUGIN, "joint_name(1) returned NULL"}),
    [](const auto& param_info) { return std::string(param_info.param.defect); });

TEST(PluginLoad, MissingFileIsRefused) {
  grasp_arm* arm = nullptr;
  EXPECT_EQ(grasp_arm_open("/nonexistent/grasp_arm_x.so", nullptr, &arm), GRASP_E_PLUGIN);
  EXPECT_NE(message().find("does not exist"), std::string::npos) << message();
  EXPECT_EQ(arm, nullptr);
}

TEST(PluginLoad, UnknownNameListsTheFoldersSearched) {
  grasp_camera* camera = nullptr;
  EXPECT_EQ(grasp_camera_open("no_such_driver", nullptr, &camera), GRASP_E_PLUGIN);
  EXPECT_NE(message().find("no camera driver named 'no_such_driver'"), std::string::npos) << message();
  EXPECT_NE(message().find(kPlugins), std::string::npos) << message();
}

TEST(PluginLoad, FileThatIsNotASharedObjectIsRefused) {
  const std::string path = std::string(GRASP_TEST_DATA_DIR) + "/tiny_organized.pcd";
  grasp_arm* arm = nullptr;
  EXPECT_EQ(grasp_arm_open(path.c_str(), nullptr, &arm), GRASP_E_PLUGIN);
  EXPECT_NE(message().find("cannot load driver"), std::string::npos) << message();
}

TEST(PluginLoad, CameraDriverIsNotAnArmDriver) {
  grasp_arm* arm = nullptr;
  EXPECT_EQ(grasp_arm_open("camera_files", nullptr, &arm), GRASP_E_PLUGIN);
  EXPECT_NE(message().find("does not export grasp_arm_plugin_v1"), std::string::npos) << message();
}

TEST(PluginLoad, GraspPluginPathIsSearchedFirst) {
  // The broken folder holds broken_arm_<defect>.so: found by name through GRASP_PLUGIN_PATH.
  ASSERT_EQ(::setenv("GRASP_PLUGIN_PATH", ("/nonexistent:" + kBroken).c_str(), 1), 0);
  grasp_arm* arm = nullptr;
  EXPECT_EQ(grasp_arm_open("broken_arm_bad_dof", nullptr, &arm), GRASP_E_PLUGIN);
  EXPECT_NE(message().find(kBroken), std::string::npos) << message();
  ArmHandle good;
  EXPECT_EQ(grasp_arm_open("broken_arm_none", nullptr, &good.arm), GRASP_OK) << message();
  ::unsetenv("GRASP_PLUGIN_PATH");
  grasp_arm* again = nullptr;
  EXPECT_EQ(grasp_arm_open("broken_arm_none", nullptr, &again), GRASP_E_PLUGIN);
}

TEST(PluginLoad, NullArgumentsAreInvalid) {
  grasp_arm* arm = nullptr;
  EXPECT_EQ(grasp_arm_open(nullptr, nullptr, &arm), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_arm_open("arm_dh", nullptr, nullptr), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_arm_open("", nullptr, &arm), GRASP_E_INVALID_ARGUMENT);
  double pose[16];
  double q[7] = {0};
  EXPECT_EQ(grasp_arm_fk(nullptr, q, 7, pose), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("arm is NULL"), std::string::npos) << message();
  EXPECT_EQ(grasp_camera_capture(nullptr, nullptr), GRASP_E_INVALID_ARGUMENT);
  grasp_arm_close(nullptr);
  grasp_camera_close(nullptr);
}

// ---- refusals of garbage at run time ----------------------------------------------------------

TEST(BrokenArmRuntime, NanPoseFromFkIsAPluginError) {
  ArmHandle h;
  ASSERT_EQ(grasp_arm_open(broken_arm("nan_fk").c_str(), nullptr, &h.arm), GRASP_OK) << message();
  const double q[3] = {0, 0, 0};
  double pose[16] = {0};
  EXPECT_EQ(grasp_arm_fk(h.arm, q, 3, pose), GRASP_E_PLUGIN);
  EXPECT_NE(message().find("not a rigid transform"), std::string::npos) << message();
  EXPECT_EQ(pose[0], 0.0);  // untouched
  double target[16] = {1, 0, 0, 0.5, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  double out[3];
  EXPECT_EQ(grasp_arm_ik(h.arm, target, nullptr, out, 3), GRASP_E_PLUGIN) << message();
}

TEST(BrokenArmRuntime, NanJointsAreAPluginError) {
  ArmHandle h;
  ASSERT_EQ(grasp_arm_open(broken_arm("nan_joints").c_str(), nullptr, &h.arm), GRASP_OK) << message();
  double q[3] = {7, 7, 7};
  EXPECT_EQ(grasp_arm_read_joints(h.arm, q, 3), GRASP_E_PLUGIN);
  EXPECT_NE(message().find("non-finite joint"), std::string::npos) << message();
  EXPECT_EQ(q[0], 7.0);  // untouched
  // IK seeded from the current joints needs them: the same clear error.
  const double target[16] = {1, 0, 0, 0.5, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  EXPECT_EQ(grasp_arm_ik(h.arm, target, nullptr, q, 3), GRASP_E_PLUGIN);
  // Forward kinematics does not depend on the joint state and still works.
  double pose[16];
  const double zero[3] = {0, 0, 0};
  EXPECT_EQ(grasp_arm_fk(h.arm, zero, 3, pose), GRASP_OK) << message();
}

// A driver whose fk fails now and then: the failing call reports the driver's message, the
// numeric IK over it fails or succeeds cleanly, and later calls work.
TEST(BrokenArmRuntime, IntermittentFkFailuresAreReportedAndRecovered) {
  ArmHandle h;
  ASSERT_EQ(grasp_arm_open(broken_arm("flaky_fk").c_str(), nullptr, &h.arm), GRASP_OK) << message();
  const double q[3] = {0.3, 0.2, 0.1};
  double pose[16];
  int ok = 0, failed = 0;
  for (int k = 0; k < 9; ++k) {
    const int rc = grasp_arm_fk(h.arm, q, 3, pose);
    if (rc == GRASP_OK) {
      ++ok;
    } else {
      ++failed;
      EXPECT_EQ(rc, GRASP_E_PLUGIN);
      EXPECT_NE(message().find("encoder read timed out"), std::string::npos) << message();
    }
  }
  EXPECT_EQ(ok, 6);
  EXPECT_EQ(failed, 3);
  double out[3];
  const int ik = grasp_arm_ik(h.arm, pose, q, out, 3);
  EXPECT_TRUE(ik == GRASP_OK || ik == GRASP_E_PLUGIN) << grasp_status_name(ik) << " " << message();
  if (ik == GRASP_E_PLUGIN) {
    EXPECT_NE(message().find("encoder read timed out"), std::string::npos) << message();
  }
  // Still usable.
  int later_ok = 0;
  for (int k = 0; k < 3; ++k) later_ok += grasp_arm_fk(h.arm, q, 3, pose) == GRASP_OK;
  EXPECT_EQ(later_ok, 2);
}

// The driver's joint names, in both modes; a driver built before plugin API minor 2 (no
// joint_name entry) gets joint_1 .. joint_<dof>.
TEST(ArmJointNames, AreTheDriversOrJointN) {
  const std::pair<const char*, std::vector<std::string>> cases[] = {
      {"none", {"shoulder", "elbow", "wrist"}}, {"api_minor_1", {"joint_1", "joint_2", "joint_3"}}};
  for (const auto& [defect, expected] : cases) {
    for (const uint32_t mode : kModes) {
      SCOPED_TRACE(std::string(defect) + ", " + mode_name(mode));
      const grasp_driver_options o = driver_options(mode);
      ArmHandle h;
      ASSERT_EQ(grasp_arm_open_v2(broken_arm(defect).c_str(), nullptr, &o, &h.arm), GRASP_OK) << message();
      for (uint32_t i = 0; i < 3; ++i) {
        const char* name = nullptr;
        ASSERT_EQ(grasp_arm_joint_name(h.arm, i, &name), GRASP_OK) << message();
        EXPECT_EQ(std::string(name), expected[i]);
      }
      const char* untouched = "untouched";
      EXPECT_EQ(grasp_arm_joint_name(h.arm, 3, &untouched), GRASP_E_INVALID_ARGUMENT);
      EXPECT_NE(message().find("joint index 3 is out of range (the arm has 3 joints)"), std::string::npos) << message();
      EXPECT_STREQ(untouched, "untouched");
      EXPECT_EQ(grasp_arm_joint_name(h.arm, 0, nullptr), GRASP_E_INVALID_ARGUMENT);
      // The old driver still works otherwise.
      const double q[3] = {0.1, 0.2, 0.3};
      double pose[16];
      EXPECT_EQ(grasp_arm_fk(h.arm, q, 3, pose), GRASP_OK) << message();
    }
  }
  const char* name = nullptr;
  EXPECT_EQ(grasp_arm_joint_name(nullptr, 0, &name), GRASP_E_INVALID_ARGUMENT);
}

TEST(BrokenArmRuntime, DriverWithoutMessageStillGetsOne) {
  ArmHandle h;
  ASSERT_EQ(grasp_arm_open(broken_arm("null_error").c_str(), nullptr, &h.arm), GRASP_OK) << message();
  const double q[3] = {0, 0, 0};
  double pose[16];
  EXPECT_EQ(grasp_arm_fk(h.arm, q, 3, pose), GRASP_E_PLUGIN);
  EXPECT_NE(message().find("(the driver gave no message)"), std::string::npos) << message();
  EXPECT_NE(message().find("broken_arm"), std::string::npos) << message();
}

TEST(BrokenArmRuntime, IkOutsideTheLimitsIsAPluginError) {
  ArmHandle h;
  ASSERT_EQ(grasp_arm_open(broken_arm("bad_ik_limits").c_str(), nullptr, &h.arm), GRASP_OK) << message();
  const double q[3] = {0.3, 0.2, 0.1};
  double pose[16], out[3] = {9, 9, 9};
  ASSERT_EQ(grasp_arm_fk(h.arm, q, 3, pose), GRASP_OK);
  EXPECT_EQ(grasp_arm_ik(h.arm, pose, nullptr, out, 3), GRASP_E_PLUGIN);
  EXPECT_NE(message().find("outside its limits"), std::string::npos) << message();
  EXPECT_EQ(out[0], 9.0);
}

TEST(BrokenArmRuntime, IkThatMissesTheTargetIsAPluginError) {
  ArmHandle h;
  ASSERT_EQ(grasp_arm_open(broken_arm("wrong_ik").c_str(), nullptr, &h.arm), GRASP_OK) << message();
  const double q[3] = {0.3, 0.2, 0.1};
  double pose[16], out[3];
  ASSERT_EQ(grasp_arm_fk(h.arm, q, 3, pose), GRASP_OK);
  EXPECT_EQ(grasp_arm_ik(h.arm, pose, nullptr, out, 3), GRASP_E_PLUGIN);
  EXPECT_NE(message().find("from the target"), std::string::npos) << message();
}

TEST(BrokenArmRuntime, FkOnlyDriverGetsTheNumericSolver) {
  ArmHandle h;
  ASSERT_EQ(grasp_arm_open(broken_arm("none").c_str(), nullptr, &h.arm), GRASP_OK) << message();
  grasp_arm_info info = GRASP_ARM_INFO_INIT;
  ASSERT_EQ(grasp_arm_describe(h.arm, &info), GRASP_OK);
  EXPECT_EQ(info.driver_ik, 0u);
  EXPECT_STREQ(info.driver_name, "broken_arm");
  const double q[3] = {0.3, -0.4, 0.5};
  double pose[16], out[3], back[16];
  ASSERT_EQ(grasp_arm_fk(h.arm, q, 3, pose), GRASP_OK);
  ASSERT_EQ(grasp_arm_ik(h.arm, pose, q, out, 3), GRASP_OK) << message();
  ASSERT_EQ(grasp_arm_fk(h.arm, out, 3, back), GRASP_OK);
  double dp, dr;
  grasp_test::pose_distance(pose, back, &dp, &dr);
  EXPECT_LT(dp, 1e-5);
  EXPECT_LT(dr, 1e-4);
  // Out of the planar arm's reach (0.9 m).
  pose[3] = 2.0;
  EXPECT_EQ(grasp_arm_ik(h.arm, pose, nullptr, out, 3), GRASP_E_UNREACHABLE) << message();
}

struct CameraRefusal {
  const char* defect;
  bool at_open;
  int status;
  const char* says;
};

void PrintTo(const CameraRefusal& p, std::ostream* os) { *os << p.defect; }

class BrokenCamera : public ::testing::TestWithParam<CameraRefusal> {};

TEST_P(BrokenCamera, IsRefusedWithTheRightStatusAndMessage) {
  const CameraRefusal& p = GetParam();
  for (const uint32_t mode : kModes) {
    SCOPED_TRACE(mode_name(mode));
    const grasp_driver_options o = driver_options(mode);
    CameraHandle h;
    const int rc = grasp_camera_open_v2(broken_camera(p.defect).c_str(), nullptr, &o, &h.camera);
    if (p.at_open) {
      EXPECT_EQ(rc, p.status) << message();
      EXPECT_NE(message().find(p.says), std::string::npos) << message();
      continue;
    }
    ASSERT_EQ(rc, GRASP_OK) << message();
    grasp_frame frame = GRASP_FRAME_INIT;
    EXPECT_EQ(grasp_camera_capture(h.camera, &frame), p.status);
    EXPECT_NE(message().find(p.says), std::string::npos) << message();
    EXPECT_EQ(frame.xyz, nullptr);  // untouched
  }
}

INSTANTIATE_TEST_SUITE_P(
    Defects, BrokenCamera,
    ::testing::Values(CameraRefusal{"null_capture", true, GRASP_E_PLUGIN, "mandatory entry 'capture' is NULL"},
                      CameraRefusal{"bad_describe", true, GRASP_E_PLUGIN, "frame size 0x3"},
                      CameraRefusal{"null_xyz", false, GRASP_E_PLUGIN, "xyz NULL"},
                      CameraRefusal{"wrong_size", false, GRASP_E_PLUGIN, "but describe said 4x3"},
                      CameraRefusal{"small_stride", false, GRASP_E_PLUGIN, "xyz_stride 8"},
                      CameraRefusal{"inf_point", false, GRASP_E_PLUGIN, "infinite coordinate at pixel (2, 0)"},
                      CameraRefusal{"capture_io", false, GRASP_E_IO, "cannot read recording.bin"},
                      CameraRefusal{"huge_size", true, GRASP_E_PLUGIN, "frame size 100000x3 is outside 1..8192"},
                      CameraRefusal{"nan_extrinsics", true, GRASP_E_PLUGIN, "extrinsics is not a rigid transform"},
                      CameraRefusal{"unaligned_xyz", false, GRASP_E_PLUGIN, "not aligned to 4 bytes"},
                      CameraRefusal{"small_rgb_stride", false, GRASP_E_PLUGIN, "rgb_stride 5"},
                      CameraRefusal{"changes_struct_size", false, GRASP_E_PLUGIN, "changed struct_size"}),
    [](const auto& param_info) { return std::string(param_info.param.defect); });

// A camera that drops every second frame: each failure is a clear error, and the next capture
// (and everything else in the process) works again.
TEST(BrokenCamera, ErrorInTheMiddleOfASequenceLeavesAUsableCamera) {
  CameraHandle h;
  ASSERT_EQ(grasp_camera_open(broken_camera("fail_midway").c_str(), "{}", &h.camera), GRASP_OK) << message();
  for (int k = 0; k < 6; ++k) {
    grasp_frame frame = GRASP_FRAME_INIT;
    const int rc = grasp_camera_capture(h.camera, &frame);
    if (k % 2 == 0) {
      ASSERT_EQ(rc, GRASP_OK) << k << ": " << message();
      EXPECT_EQ(frame.width, 4u);
      EXPECT_EQ(frame.xyz[2], 1.0f);
    } else {
      EXPECT_EQ(rc, GRASP_E_PLUGIN) << k;
      EXPECT_NE(message().find("frame dropped"), std::string::npos) << message();
      EXPECT_NE(message().find("capture"), std::string::npos) << message();
      EXPECT_EQ(frame.xyz, nullptr);
    }
  }
}

// After every kind of broken driver was refused, the host still loads and uses good drivers.
TEST(BrokenCamera, TheHostStaysUsableAfterEveryRefusal) {
  for (const char* defect : {"null_capture", "bad_describe", "huge_size", "nan_extrinsics", "null_xyz", "wrong_size",
                             "unaligned_xyz", "inf_point", "capture_io", "changes_struct_size"}) {
    CameraHandle bad;
    if (grasp_camera_open(broken_camera(defect).c_str(), nullptr, &bad.camera) == GRASP_OK) {
      grasp_frame frame = GRASP_FRAME_INIT;
      EXPECT_NE(grasp_camera_capture(bad.camera, &frame), GRASP_OK) << defect;
    }
  }
  CameraHandle good;
  const std::string config = std::string("{\"path\": \"") + GRASP_TEST_DATA_DIR + "/tiny_organized.pcd\"}";
  ASSERT_EQ(grasp_camera_open("camera_files", config.c_str(), &good.camera), GRASP_OK) << message();
  grasp_frame frame = GRASP_FRAME_INIT;
  ASSERT_EQ(grasp_camera_capture(good.camera, &frame), GRASP_OK) << message();
  EXPECT_GT(frame.width, 1u);
}

// Distinct cameras captured from distinct threads at once deliver what each delivers alone.
TEST(CameraThreads, ConcurrentCapturesOnDistinctCameras) {
  const std::string files[2] = {std::string(GRASP_TEST_DATA_DIR) + "/tiny_organized.pcd",
                                std::string(GRASP_TEST_DATA_DIR) + "/tiny_organized_binary.pcd"};
  constexpr int kCameras = 4;
  CameraHandle cams[kCameras];
  std::vector<float> reference[kCameras];
  for (int c = 0; c < kCameras; ++c) {
    const std::string config = "{\"path\": \"" + files[c % 2] + "\"}";
    ASSERT_EQ(grasp_camera_open("camera_files", config.c_str(), &cams[c].camera), GRASP_OK) << message();
    grasp_frame f = GRASP_FRAME_INIT;
    ASSERT_EQ(grasp_camera_capture(cams[c].camera, &f), GRASP_OK) << message();
    reference[c].assign(f.xyz, f.xyz + size_t(f.width) * f.height * 3);
  }
  std::vector<int> mismatches(kCameras, 0);
  std::vector<std::thread> threads;
  for (int c = 0; c < kCameras; ++c)
    threads.emplace_back([&, c] {
      for (int k = 0; k < 25; ++k) {
        grasp_frame f = GRASP_FRAME_INIT;
        if (grasp_camera_capture(cams[c].camera, &f) != GRASP_OK ||
            size_t(f.width) * f.height * 3 != reference[c].size() ||
            std::memcmp(f.xyz, reference[c].data(), reference[c].size() * sizeof(float)) != 0)
          ++mismatches[size_t(c)];
      }
    });
  for (auto& t : threads) t.join();
  for (int m : mismatches) EXPECT_EQ(m, 0);
}

TEST(BrokenCamera, CorrectDriverDelivers) {
  CameraHandle h;
  ASSERT_EQ(grasp_camera_open(broken_camera("none").c_str(), "{}", &h.camera), GRASP_OK) << message();
  grasp_frame frame = GRASP_FRAME_INIT;
  ASSERT_EQ(grasp_camera_capture(h.camera, &frame), GRASP_OK) << message();
  EXPECT_EQ(frame.width, 4u);
  EXPECT_EQ(frame.height, 3u);
  EXPECT_EQ(frame.xyz_stride, 48u);
  EXPECT_EQ(frame.coords, uint32_t(GRASP_COORDS_SENSOR));
}

// ---- versioned structs ------------------------------------------------------------------------

TEST(DriverStructs, InitMatchesTheMacroByteForByte) {
  const grasp_camera_info camera_macro = GRASP_CAMERA_INFO_INIT;
  grasp_camera_info camera;
  std::memset(&camera, 0xAB, sizeof camera);
  ASSERT_EQ(grasp_camera_info_init(&camera, sizeof camera), GRASP_OK);
  EXPECT_EQ(std::memcmp(&camera, &camera_macro, sizeof camera), 0);
  const grasp_arm_info arm_macro = GRASP_ARM_INFO_INIT;
  grasp_arm_info arm;
  std::memset(&arm, 0xAB, sizeof arm);
  ASSERT_EQ(grasp_arm_info_init(&arm, sizeof arm), GRASP_OK);
  EXPECT_EQ(std::memcmp(&arm, &arm_macro, sizeof arm), 0);
  EXPECT_EQ(grasp_arm_info_init(&arm, sizeof arm + 8), GRASP_E_VERSION);
  EXPECT_EQ(grasp_arm_info_init(&arm, 4), GRASP_E_INVALID_ARGUMENT);
  EXPECT_EQ(grasp_camera_info_init(nullptr, sizeof camera), GRASP_E_INVALID_ARGUMENT);
}

// ---- arm_dh -----------------------------------------------------------------------------------

const char* const kPresets[] = {"wam7", "panda", "ur5"};

std::string preset_config(const std::string& preset) { return "{\"preset\": \"" + preset + "\"}"; }

TEST(ArmDh, DescribesThePresets) {
  const uint32_t dof[] = {7, 7, 6};
  for (int i = 0; i < 3; ++i) {
    ArmHandle h;
    ASSERT_EQ(grasp_arm_open("arm_dh", preset_config(kPresets[i]).c_str(), &h.arm), GRASP_OK) << message();
    grasp_arm_info info = GRASP_ARM_INFO_INIT;
    ASSERT_EQ(grasp_arm_describe(h.arm, &info), GRASP_OK) << message();
    EXPECT_EQ(info.dof, dof[i]);
    EXPECT_EQ(info.driver_ik, 1u);
    EXPECT_EQ(info.can_set_teach_joints, 1u);
    EXPECT_STREQ(info.driver_name, "arm_dh");
    for (uint32_t j = 0; j < info.dof; ++j) EXPECT_LT(info.lower[j], info.upper[j]);
  }
}

TEST(ArmDh, NamesItsJointsFromTheConfiguration) {
  // config, joint index, its name
  const std::tuple<std::string, uint32_t, const char*> cases[] = {
      {"{\"preset\": \"ur5\"}", 0, "shoulder_pan_joint"},  // the preset's: Universal Robots' URDF names
      {"{\"preset\": \"ur5\"}", 5, "wrist_3_joint"},
      {"{\"preset\": \"ur5\", \"joint_names\": [\"a\", \"b\", \"c\", \"d\", \"e\", \"f\"]}", 5, "f"},
      {"{\"joints\": [{\"a\": 0.3, \"lower\": -1, \"upper\": 1}]}", 0, "joint_1"},  // a table of one's own
  };
  for (const auto& [config, index, expected] : cases) {
    ArmHandle h;
    const char* name = nullptr;
    ASSERT_EQ(grasp_arm_open("arm_dh", config.c_str(), &h.arm), GRASP_OK) << message();
    ASSERT_EQ(grasp_arm_joint_name(h.arm, index, &name), GRASP_OK);
    EXPECT_STREQ(name, expected) << config;
  }
  const std::pair<const char*, const char*> refused[] = {
      {"[\"a\", \"b\"]", "'joint_names' must have 6 strings"},
      {"[\"a\", \"b\", \"c\", \"d\", \"e\", 6]", "'joint_names' must hold strings"},
      {"[\"a\", \"b\", \"c\", \"d\", \"e\", \"a\"]", "joint_names[5] 'a' is also the name of joint 0"},
      {"[\"a\", \"b\", \"c\", \"d\", \"e\", \"\"]", "joint_names[5] is empty"},
      {"[\"a\", \"b\", \"c\", \"d\", \"e\", \"f g\"]", "joint_names[5] 'f g' has a character"},
  };
  for (const auto& [names, says] : refused) {
    grasp_arm* arm = nullptr;
    const std::string config = std::string("{\"preset\": \"ur5\", \"joint_names\": ") + names + "}";
    EXPECT_EQ(grasp_arm_open("arm_dh", config.c_str(), &arm), GRASP_E_INVALID_ARGUMENT) << config;
    EXPECT_NE(message().find(says), std::string::npos) << message();
  }
}

TEST(ArmDh, BadConfigurationIsAnInvalidArgumentThatNamesTheKey) {
  grasp_arm* arm = nullptr;
  EXPECT_EQ(grasp_arm_open("arm_dh", "{\"preset\": \"wam7\", \"jionts\": []}", &arm), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("unknown key 'jionts'"), std::string::npos) << message();
  EXPECT_EQ(grasp_arm_open("arm_dh", "{\"preset\": \"kuka\"}", &arm), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("unknown preset 'kuka'"), std::string::npos) << message();
  EXPECT_EQ(grasp_arm_open("arm_dh", "{", &arm), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("not valid JSON"), std::string::npos) << message();
  EXPECT_EQ(grasp_arm_open("arm_dh", "{}", &arm), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("'joints'"), std::string::npos) << message();
  // Values of the wrong JSON type name their key (found by fuzz_plugin_config).
  EXPECT_EQ(grasp_arm_open("arm_dh", "{\"preset\": \"wam7\", \"convention\": 5}", &arm), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("'convention' must be"), std::string::npos) << message();
  EXPECT_EQ(grasp_arm_open("arm_dh", "{\"joints\": [{\"type\": [], \"lower\": -1, \"upper\": 1}]}", &arm),
            GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("type must be"), std::string::npos) << message();
  EXPECT_EQ(message().find("json.exception"), std::string::npos) << message();
  EXPECT_EQ(arm, nullptr);
}

// A key given twice is refused, naming it (a plain JSON parse keeps the last: the first of
// these opened a Panda); magnitudes no arm has are refused before they reach the kinematics.
TEST(ArmDh, RepeatedKeysAndImpossibleMagnitudesAreRefused) {
  grasp_arm* arm = nullptr;
  EXPECT_EQ(grasp_arm_open("arm_dh", R"({"preset": "wam7", "preset": "panda"})", &arm), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("the key 'preset' appears twice"), std::string::npos) << message();
  EXPECT_EQ(grasp_arm_open("arm_dh", R"({"preset": "wam7", "base": {"xyz": [0, 0, 0], "xyz": [1, 0, 0]}})", &arm),
            GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("the key 'base.xyz' appears twice"), std::string::npos) << message();
  EXPECT_EQ(grasp_arm_open("arm_dh", R"({"preset": "wam7", "base": {"xyz": [1e308, 0, 0]}})", &arm),
            GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("base.xyz = 1e+308 is outside ±100 m"), std::string::npos) << message();
  EXPECT_EQ(grasp_arm_open("arm_dh", R"({"joints": [{"a": 0.1, "theta": 1e9, "lower": -1, "upper": 1}]})", &arm),
            GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("joints[0].theta = 1e+09 is outside ±4π rad"), std::string::npos) << message();
  EXPECT_EQ(grasp_arm_open("arm_dh", R"({"preset": "wam7", "ik": {"max_starts": 1e300}})", &arm),
            GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("ik.max_starts must be an integer in 1..10000"), std::string::npos) << message();
  EXPECT_EQ(arm, nullptr);
  // Repeated keys in the other drivers' configurations.
  grasp_camera* cam = nullptr;
  EXPECT_EQ(grasp_camera_open("camera_sim", R"({"object": "mug", "object": "drill"})", &cam), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("the key 'object' appears twice"), std::string::npos) << message();
  EXPECT_EQ(grasp_camera_open("camera_files", R"({"path": "a.pcd", "path": "b.pcd"})", &cam), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("the key 'path' appears twice"), std::string::npos) << message();
  EXPECT_EQ(cam, nullptr);
}

TEST(CameraSim, BadConfigurationIsAnInvalidArgumentThatNamesTheKey) {
  grasp_camera* cam = nullptr;
  for (const char* key : {"object", "stand_up", "x", "y", "theta", "turntable_step", "camera", "noise", "seed"}) {
    const std::string config = std::string("{\"") + key + "\": {\"nested\": 1}}";
    EXPECT_EQ(grasp_camera_open("camera_sim", config.c_str(), &cam), GRASP_E_INVALID_ARGUMENT) << key;
    EXPECT_NE(message().find(std::string("'") + key + "' must be"), std::string::npos) << message();
    EXPECT_EQ(message().find("json.exception"), std::string::npos) << message();
    grasp_camera_close(cam);
    cam = nullptr;
  }
  EXPECT_EQ(grasp_camera_open("camera_sim", "{\"seed\": -3}", &cam), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("'seed' must be"), std::string::npos) << message();
  EXPECT_EQ(cam, nullptr);
}

TEST(ArmDh, ForwardKinematicsMatchesTheReferencePoses) {
  const std::string data = grasp_test::real_data();
  std::ifstream in(data + "/arms/fk_crosscheck.json");
  ASSERT_TRUE(in);
  const nlohmann::json ref = nlohmann::json::parse(in);
  for (const char* preset : kPresets) {
    ArmHandle h;
    ASSERT_EQ(grasp_arm_open("arm_dh", preset_config(preset).c_str(), &h.arm), GRASP_OK) << message();
    const auto& poses = ref.at(preset).at("reference_fk");
    ASSERT_GE(poses.size(), 5u);
    for (const auto& r : poses) {
      const std::vector<double> q = r.at("q").get<std::vector<double>>();
      double pose[16];
      ASSERT_EQ(grasp_arm_fk(h.arm, q.data(), uint32_t(q.size()), pose), GRASP_OK) << message();
      for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 4; ++col)
          // The reference is printed with 6 decimals: agreement to rounding (5e-7) plus margin.
          EXPECT_NEAR(pose[4 * row + col], r.at("T_dh")[row][col].get<double>(), 1e-6)
              << preset << " row " << row << " col " << col;
      EXPECT_DOUBLE_EQ(pose[15], 1.0);
    }
  }
}

TEST(ArmDh, SanityPosesAtZero) {
  // The README's sanity values, without the reference file.
  const double expect[3][3] = {{0, 0, 0.9109}, {0.088, 0, 0.926}, {-0.81725, -0.19145, -0.005491}};
  for (int i = 0; i < 3; ++i) {
    ArmHandle h;
    ASSERT_EQ(grasp_arm_open("arm_dh", preset_config(kPresets[i]).c_str(), &h.arm), GRASP_OK);
    const double q[7] = {0};
    double pose[16];
    ASSERT_EQ(grasp_arm_fk(h.arm, q, i == 2 ? 6 : 7, pose), GRASP_OK) << message();
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(pose[4 * k + 3], expect[i][k], 1e-9) << kPresets[i];
  }
}

// Random in-limit joints → T = FK(q) → IK(T) → FK again: equal to 1e-5 m / 1e-4 rad.
void round_trips(const char* driver, const char* preset, int samples) {
  ArmHandle h;
  ASSERT_EQ(grasp_arm_open(driver, preset_config(preset).c_str(), &h.arm), GRASP_OK) << message();
  grasp_arm_info info = GRASP_ARM_INFO_INIT;
  ASSERT_EQ(grasp_arm_describe(h.arm, &info), GRASP_OK);
  const uint32_t n = info.dof;
  std::mt19937 rng(1234);
  double worst_p = 0, worst_r = 0;
  for (int s = 0; s < samples; ++s) {
    std::vector<double> q(n), out(n);
    for (uint32_t j = 0; j < n; ++j) q[j] = std::uniform_real_distribution<double>(info.lower[j], info.upper[j])(rng);
    double pose[16], back[16];
    ASSERT_EQ(grasp_arm_fk(h.arm, q.data(), n, pose), GRASP_OK);
    // Seeded from the arm's current joints (far from q): a genuine search.
    ASSERT_EQ(grasp_arm_ik(h.arm, pose, nullptr, out.data(), n), GRASP_OK)
        << driver << " " << preset << " sample " << s << ": " << message();
    for (uint32_t j = 0; j < n; ++j) {
      EXPECT_GE(out[j], info.lower[j]);
      EXPECT_LE(out[j], info.upper[j]);
    }
    ASSERT_EQ(grasp_arm_fk(h.arm, out.data(), n, back), GRASP_OK);
    double dp, dr;
    grasp_test::pose_distance(pose, back, &dp, &dr);
    worst_p = std::max(worst_p, dp);
    worst_r = std::max(worst_r, dr);
    EXPECT_LT(dp, 1e-5) << preset << " sample " << s;
    EXPECT_LT(dr, 1e-4) << preset << " sample " << s;
  }
  ::testing::Test::RecordProperty(std::string(preset) + "_worst_position_m", std::to_string(worst_p));
  ::testing::Test::RecordProperty(std::string(preset) + "_worst_rotation_rad", std::to_string(worst_r));
}

TEST(ArmDh, IkRoundTripsOnAllPresets) {
  for (const char* preset : kPresets) round_trips("arm_dh", preset, 60);
}

TEST(ArmDh, HostNumericIkRoundTripsOnAllPresets) {
  for (const char* preset : kPresets) round_trips("arm_dh_fk_only", preset, 15);
}

TEST(ArmDh, IkPrefersTheSolutionNearestTheSeed) {
  ArmHandle h;
  ASSERT_EQ(grasp_arm_open("arm_dh", preset_config("wam7").c_str(), &h.arm), GRASP_OK);
  const double q[7] = {0.4, 0.5, -0.3, 1.2, 0.2, -0.6, 0.8};
  double pose[16], out[7];
  ASSERT_EQ(grasp_arm_fk(h.arm, q, 7, pose), GRASP_OK);
  double seed[7];
  for (int j = 0; j < 7; ++j) seed[j] = q[j] + 0.02;
  ASSERT_EQ(grasp_arm_ik(h.arm, pose, seed, out, 7), GRASP_OK) << message();
  for (int j = 0; j < 7; ++j) EXPECT_NEAR(out[j], q[j], 0.1) << j;
}

TEST(ArmDh, UnreachablePosesAreReported) {
  for (const char* driver : {"arm_dh", "arm_dh_fk_only"}) {
    ArmHandle h;
    ASSERT_EQ(grasp_arm_open(driver, preset_config("ur5").c_str(), &h.arm), GRASP_OK);
    const double far[16] = {1, 0, 0, 3.0, 0, 1, 0, 0, 0, 0, 1, 0.5, 0, 0, 0, 1};
    double out[6] = {7, 7, 7, 7, 7, 7};
    EXPECT_EQ(grasp_arm_ik(h.arm, far, nullptr, out, 6), GRASP_E_UNREACHABLE) << driver;
    EXPECT_NE(message().find("no joint vector within the limits"), std::string::npos) << message();
    EXPECT_EQ(out[0], 7.0);
  }
}

TEST(ArmDh, ArgumentChecks) {
  ArmHandle h;
  ASSERT_EQ(grasp_arm_open("arm_dh", preset_config("panda").c_str(), &h.arm), GRASP_OK);
  double q[7] = {0, -0.7, 0, -2.3, 0, 1.5, 0.7}, pose[16];
  EXPECT_EQ(grasp_arm_fk(h.arm, q, 6, pose), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("does not match the arm's dof 7"), std::string::npos) << message();
  const double not_rigid[16] = {2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  EXPECT_EQ(grasp_arm_ik(h.arm, not_rigid, nullptr, q, 7), GRASP_E_INVALID_ARGUMENT);
  q[3] = 0.5;  // J4 must be negative on the Panda
  EXPECT_EQ(grasp_arm_move_to(h.arm, q, 7), GRASP_E_INVALID_ARGUMENT);
  EXPECT_NE(message().find("outside the joint limits"), std::string::npos) << message();
  q[3] = std::nan("");
  EXPECT_EQ(grasp_arm_fk(h.arm, q, 7, pose), GRASP_E_INVALID_ARGUMENT);
  grasp_arm_info info;
  info.struct_size = 4;
  EXPECT_EQ(grasp_arm_describe(h.arm, &info), GRASP_E_INVALID_ARGUMENT);
  info.struct_size = sizeof(grasp_arm_info) + 8;
  EXPECT_EQ(grasp_arm_describe(h.arm, &info), GRASP_E_VERSION);
}

TEST(ArmDh, KeepsAJointStateWithMoveAndTeachMode) {
  ArmHandle h;
  ASSERT_EQ(grasp_arm_open("arm_dh", preset_config("wam7").c_str(), &h.arm), GRASP_OK);
  double q[7];
  ASSERT_EQ(grasp_arm_read_joints(h.arm, q, 7), GRASP_OK);
  for (double v : q) EXPECT_EQ(v, 0.0);
  const double target[7] = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7};
  ASSERT_EQ(grasp_arm_move_to(h.arm, target, 7), GRASP_OK) << message();
  ASSERT_EQ(grasp_arm_read_joints(h.arm, q, 7), GRASP_OK);
  for (int j = 0; j < 7; ++j) EXPECT_EQ(q[j], target[j]);

  const double operator_q[7] = {-0.5, 0.1, 0.2, 1.0, -0.3, 0.4, -1.0};
  EXPECT_EQ(grasp_arm_teach_set_joints(h.arm, operator_q, 7), GRASP_E_PLUGIN);
  EXPECT_NE(message().find("needs teach mode"), std::string::npos) << message();
  ASSERT_EQ(grasp_arm_teach(h.arm, 1), GRASP_OK);
  EXPECT_EQ(grasp_arm_move_to(h.arm, target, 7), GRASP_E_PLUGIN);
  EXPECT_NE(message().find("teach mode"), std::string::npos) << message();
  ASSERT_EQ(grasp_arm_teach_set_joints(h.arm, operator_q, 7), GRASP_OK) << message();
  ASSERT_EQ(grasp_arm_read_joints(h.arm, q, 7), GRASP_OK);
  for (int j = 0; j < 7; ++j) EXPECT_EQ(q[j], operator_q[j]);
  // IK seeded by the current (taught) joints returns them for their own pose.
  double pose[16], out[7];
  ASSERT_EQ(grasp_arm_fk(h.arm, q, 7, pose), GRASP_OK);
  ASSERT_EQ(grasp_arm_ik(h.arm, pose, nullptr, out, 7), GRASP_OK);
  for (int j = 0; j < 7; ++j) EXPECT_NEAR(out[j], operator_q[j], 1e-6);
  ASSERT_EQ(grasp_arm_teach(h.arm, 0), GRASP_OK);
  EXPECT_EQ(grasp_arm_move_to(h.arm, target, 7), GRASP_OK) << message();
}

TEST(ArmDh, ConcurrentIkCallsOnOneArm) {
  ArmHandle h;
  ASSERT_EQ(grasp_arm_open("arm_dh", preset_config("ur5").c_str(), &h.arm), GRASP_OK);
  const double q[6] = {0.3, -1.2, 1.1, -0.8, -1.4, 0.6};
  double pose[16];
  ASSERT_EQ(grasp_arm_fk(h.arm, q, 6, pose), GRASP_OK);
  std::vector<std::thread> threads;
  std::array<int, 4> failures{};
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < 25; ++i) {
        double out[6], back[16];
        if (grasp_arm_ik(h.arm, pose, nullptr, out, 6) != GRASP_OK || grasp_arm_fk(h.arm, out, 6, back) != GRASP_OK) {
          ++failures[size_t(t)];
          continue;
        }
        double dp, dr;
        grasp_test::pose_distance(pose, back, &dp, &dr);
        if (dp > 1e-5 || dr > 1e-4) ++failures[size_t(t)];
      }
    });
  for (auto& th : threads) th.join();
  for (int f : failures) EXPECT_EQ(f, 0);
}

TEST(ArmDh, BaseAndToolOffsetsCompose) {
  ArmHandle plain, placed;
  ASSERT_EQ(grasp_arm_open("arm_dh", preset_config("wam7").c_str(), &plain.arm), GRASP_OK);
  ASSERT_EQ(grasp_arm_open("arm_dh",
                           "{\"preset\": \"wam7\", \"base\": {\"xyz\": [0, 0, 0.346]}, "
                           "\"tool\": {\"xyz\": [0, 0, 0.12]}}",
                           &placed.arm),
            GRASP_OK)
      << message();
  const double q[7] = {0.2, 0.3, -0.1, 1.0, 0.2, 0.3, -0.4};
  double a[16], b[16];
  ASSERT_EQ(grasp_arm_fk(plain.arm, q, 7, a), GRASP_OK);
  ASSERT_EQ(grasp_arm_fk(placed.arm, q, 7, b), GRASP_OK);
  // b = Tz(0.346) · a · Tz(0.12): position shifts by 0.346 up and 0.12 along the tool z axis.
  for (int r = 0; r < 3; ++r) {
    const double expect = a[4 * r + 3] + 0.12 * a[4 * r + 2] + (r == 2 ? 0.346 : 0.0);
    EXPECT_NEAR(b[4 * r + 3], expect, 1e-12);
  }
}

}  // namespace
