// Fuzz target: the JSON configurations of the shipped drivers, through the host. The first byte
// picks the driver (arm_dh, camera_files, camera_sim), the rest is the config_json text. A
// configuration is refused with GRASP_E_INVALID_ARGUMENT (or GRASP_E_IO) and a message in the
// driver's words, or the device opens and works:
// an arm describes itself and round-trips forward and inverse kinematics at the middle of its
// joint range; a camera describes itself and captures a frame of the described size.
#include "fuzz_support.h"

namespace {

void exercise_arm(grasp_arm* arm) {
  grasp_arm_info info = GRASP_ARM_INFO_INIT;
  grasp_fuzz::check_status(grasp_arm_describe(arm, &info), "grasp_arm_describe");
  if (info.dof < 1 || info.dof > GRASP_MAX_DOF) std::abort();
  double q[GRASP_MAX_DOF], pose[16], back[GRASP_MAX_DOF];
  for (uint32_t i = 0; i < info.dof; ++i) {
    if (!(info.lower[i] < info.upper[i])) std::abort();
    q[i] = 0.5 * (info.lower[i] + info.upper[i]);
  }
  const int fk = grasp_arm_fk(arm, q, info.dof, pose);
  grasp_fuzz::check_status(fk, "grasp_arm_fk");
  if (fk == GRASP_OK) grasp_fuzz::check_status(grasp_arm_ik(arm, pose, q, back, info.dof), "grasp_arm_ik");
}

void exercise_camera(grasp_camera* cam) {
  grasp_camera_info info = GRASP_CAMERA_INFO_INIT;
  grasp_fuzz::check_status(grasp_camera_describe(cam, &info), "grasp_camera_describe");
  grasp_frame f = GRASP_FRAME_INIT;
  const int rc = grasp_camera_capture(cam, &f);
  grasp_fuzz::check_status(rc, "grasp_camera_capture");
  if (rc == GRASP_OK && (f.width != info.width || f.height != info.height || f.xyz == nullptr)) std::abort();
}

// A refused configuration is the user's to fix: GRASP_E_INVALID_ARGUMENT (or GRASP_E_IO for a
// file it names that cannot be read), with the driver's own words — not a JSON library's
// exception text, which names no key.
void check_open_refusal(int status, const char* function) {
  grasp_fuzz::check_status(status, function);
  if (status == GRASP_OK) return;
  const std::string message = grasp_error_message();
  if ((status != GRASP_E_INVALID_ARGUMENT && status != GRASP_E_IO) ||
      (message.find("[json.exception") != std::string::npos && message.find("not valid JSON") == std::string::npos)) {
    std::fprintf(stderr, "grasp fuzz: %s refused a configuration with %s: \"%s\"\n", function,
                 grasp_status_name(status), message.c_str());
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return -1;
  const std::string config(reinterpret_cast<const char*>(data) + 1, size - 1);
  if (config.find('\0') != std::string::npos) return -1;  // a C string ends at its first NUL
  switch (data[0] % 3) {
    case 0: {
      grasp_arm* arm = nullptr;
      const int rc = grasp_arm_open("arm_dh", config.c_str(), &arm);
      check_open_refusal(rc, "grasp_arm_open(arm_dh)");
      if (rc == GRASP_OK) exercise_arm(arm);
      grasp_arm_close(arm);
      break;
    }
    case 1:
    case 2: {
      grasp_camera* cam = nullptr;
      const char* driver = data[0] % 3 == 1 ? "camera_files" : "camera_sim";
      const int rc = grasp_camera_open(driver, config.c_str(), &cam);
      check_open_refusal(rc, "grasp_camera_open");
      if (rc == GRASP_OK) exercise_camera(cam);
      grasp_camera_close(cam);
      break;
    }
  }
  return 0;
}
