// Fuzz target: the camera_files driver's PCD reader (PCL's pcd_io behind the driver), through the
// host: grasp_camera_open on the input written as a .pcd file, describe, two captures; then the
// same with a small camera's intrinsics, through which an unorganized cloud is projected. Whatever
// the file holds, the host reports a documented status or delivers frames of the described size.
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = grasp_fuzz::scratch_folder() + "/input.pcd";
  static const std::string configs[2] = {
      "{\"path\": \"" + path + "\"}",
      "{\"path\": \"" + path + "\", \"intrinsics\": {\"width\": 16, \"height\": 12, \"fx\": 10, \"fy\": 10, "
                                  "\"cx\": 7.5, \"cy\": 5.5}}"};
  grasp_fuzz::write_file(path, data, size);
  for (const std::string& config : configs) {
    grasp_camera* cam = nullptr;
    const int rc = grasp_camera_open("camera_files", config.c_str(), &cam);
    grasp_fuzz::check_status(rc, "grasp_camera_open");
    if (rc != GRASP_OK) continue;
    grasp_fuzz::capture_and_check(cam, 2);
    grasp_camera_close(cam);
  }
  return 0;
}
