// Fuzz target: the camera_files driver's PCD reader (PCL's pcd_io behind the driver), through the
// host: grasp_camera_open on the input written as a .pcd file, describe, two captures. Whatever
// the file holds, the host reports a documented status or delivers frames of the described size.
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = grasp_fuzz::scratch_folder() + "/input.pcd";
  static const std::string config = "{\"path\": \"" + path + "\"}";
  grasp_fuzz::write_file(path, data, size);
  grasp_camera* cam = nullptr;
  const int rc = grasp_camera_open("camera_files", config.c_str(), &cam);
  grasp_fuzz::check_status(rc, "grasp_camera_open");
  if (rc != GRASP_OK) return 0;
  grasp_fuzz::capture_and_check(cam, 2);
  grasp_camera_close(cam);
  return 0;
}
