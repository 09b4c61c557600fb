// Fuzz target: the camera_rosbag driver (its bag reader, bzip2 and lz4 chunks, the wire checks
// before roscpp deserializes a message), through the host: the input written as a .bag file,
// grasp_camera_open on it, describe, three captures. Every length the file claims is checked
// against the bytes present: with run.sh's limits an allocation on a claim's word (over 256 MB,
// or over 1 GB resident) is a finding.
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = grasp_fuzz::scratch_folder() + "/input.bag";
  static const std::string config = "{\"path\": \"" + path + "\", \"base_frame\": \"base_link\"}";
  grasp_fuzz::write_file(path, data, size);
  grasp_camera* cam = nullptr;
  const int rc = grasp_camera_open("camera_rosbag", config.c_str(), &cam);
  grasp_fuzz::check_status(rc, "grasp_camera_open");
  if (rc != GRASP_OK) return 0;
  grasp_fuzz::capture_and_check(cam, 3);
  grasp_camera_close(cam);
  return 0;
}
