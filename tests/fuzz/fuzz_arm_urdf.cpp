// Fuzz target: the arm_urdf driver (urdfdom and TinyXML behind it), through the host: the input
// written as a URDF file, grasp_arm_open on it, and on success describe and forward kinematics at
// the lower limits and at zero. Whatever the file holds, the host reports a documented status
// (a cycle, deep nesting, a huge origin: each refused with its reason), never a hang or a crash.
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = grasp_fuzz::scratch_folder() + "/arm.urdf";
  static const std::string config = "{\"urdf\": \"" + path + "\"}";
  grasp_fuzz::write_file(path, data, size);
  grasp_arm* arm = nullptr;
  const int rc = grasp_arm_open("arm_urdf", config.c_str(), &arm);
  grasp_fuzz::check_status(rc, "grasp_arm_open");
  if (rc != GRASP_OK) return 0;
  grasp_arm_info info = GRASP_ARM_INFO_INIT;
  grasp_fuzz::check_status(grasp_arm_describe(arm, &info), "grasp_arm_describe");
  double q[GRASP_MAX_DOF] = {0}, pose[16];
  grasp_fuzz::check_status(grasp_arm_fk(arm, q, info.dof, pose), "grasp_arm_fk");
  for (uint32_t i = 0; i < info.dof; ++i) q[i] = info.lower[i];
  grasp_fuzz::check_status(grasp_arm_fk(arm, q, info.dof, pose), "grasp_arm_fk");
  grasp_arm_close(arm);
  return 0;
}
