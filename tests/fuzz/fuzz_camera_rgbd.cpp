// Fuzz target: the camera_files driver's RGB-D reader (intrinsics.json, depth.png, color.png via
// OpenCV), through the host. The input packs the capture folder's files, separated by kSeparator
// lines (fuzz_support.h): intrinsics.json, depth.png, then optionally color.png.
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string folder = [] {
    const std::string f = grasp_fuzz::scratch_folder() + "/capture";
    if (::mkdir(f.c_str(), 0755) != 0) std::abort();
    return f;
  }();
  static const std::string config = "{\"path\": \"" + folder + "\"}";
  const std::vector<std::string> parts = grasp_fuzz::split_parts(data, size);
  if (parts.size() < 2 || parts.size() > 3) return -1;  // not a capture folder: reject the input
  grasp_fuzz::write_file(folder + "/intrinsics.json", parts[0].data(), parts[0].size());
  grasp_fuzz::write_file(folder + "/depth.png", parts[1].data(), parts[1].size());
  if (parts.size() == 3) grasp_fuzz::write_file(folder + "/color.png", parts[2].data(), parts[2].size());
  else ::unlink((folder + "/color.png").c_str());
  grasp_camera* cam = nullptr;
  const int rc = grasp_camera_open("camera_files", config.c_str(), &cam);
  grasp_fuzz::check_status(rc, "grasp_camera_open");
  if (rc != GRASP_OK) return 0;
  grasp_fuzz::capture_and_check(cam, 1);
  grasp_camera_close(cam);
  return 0;
}
