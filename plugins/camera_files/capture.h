// One recorded capture of the camera_files driver, and the readers for each kind of recording.
//
//   PCD     a .pcd file (x y z, optional rgb or rgba, other fields ignored; ascii, binary or
//           binary_compressed), read with PCL (pcd_reader.cpp, the only file including PCL).
//           An organized cloud (WIDTH and HEIGHT ≥ 2) is the image. An unorganized one
//           (HEIGHT 1) is projected through the camera's intrinsics (given with the
//           configuration) into their width × height image, the nearest point per pixel; its
//           points must then be in the camera's optical frame.
//   RGB-D   a folder holding color.png (8-bit RGB, optional), depth.png (16-bit, depth_unit_m
//           per count, 0 = no measurement) and intrinsics.json (width, height, fx, fy, cx, cy,
//           depth_unit_m), as data/captures/realsense_tabletop/*; read with libpng
//           (rgbd_reader.cpp, png_reader.cpp). Pixel (u, v) with depth z becomes ((u − cx) z / fx,
//           (v − cy) z / fy, z) in the camera optical frame (x right, y down, z forward).
//
// Points come out in the camera frame; NaN where nothing was measured.
#pragma once

#include <cstdint>
#include <nlohmann/json_fwd.hpp>

#include "common/driver_support.h"
#include <string>
#include <vector>

namespace grasp::camera_files {

// What is known about a capture before its pixels are read.
struct CaptureHeader {
  uint32_t width = 0, height = 0;
  bool has_intrinsics = false;
  double fx = 0, fy = 0, cx = 0, cy = 0;
};

// Decoded pixels: width*height*3 floats (packed), rgb width*height*3 bytes or empty.
struct CapturePixels {
  uint32_t width = 0, height = 0;
  std::vector<float> xyz;
  std::vector<uint8_t> rgb;
};

// A failure to read a recording (GRASP_PLUGIN_E_IO) ...
struct ReadError : driver::Failure {
  explicit ReadError(const std::string& message) : driver::Failure(GRASP_PLUGIN_E_IO, message) {}
};
// ... and a recording that is readable but unusable (GRASP_PLUGIN_E_INVALID_ARGUMENT).
struct FormatError : driver::Failure {
  explicit FormatError(const std::string& message) : driver::Failure(GRASP_PLUGIN_E_INVALID_ARGUMENT, message) {}
};

// A camera's pinhole intrinsics from a JSON object {"width", "height", "fx", "fy", "cx", "cy"}
// (pixels; other keys ignored, so an RGB-D capture's intrinsics.json is one); `where` names the
// object in the messages. Throws FormatError for a missing or invalid value.
CaptureHeader intrinsics_from_json(const nlohmann::json& j, const std::string& where);

// `intrinsics` (null: none given) are the camera's: an unorganized cloud is projected through
// them, and an organized one must have their size (its header then carries them). Without
// them an unorganized cloud is refused, saying what is needed.
CaptureHeader read_pcd_header(const std::string& file, const CaptureHeader* intrinsics);
void read_pcd(const std::string& file, const CaptureHeader* intrinsics, CapturePixels& out);

CaptureHeader read_rgbd_header(const std::string& folder);
void read_rgbd(const std::string& folder, CapturePixels& out);

// PNG files (png_reader.cpp, the only file including libpng): width x height checked against
// the file's header before decoding; libpng's messages become the FormatError's. Depth: 16-bit
// greyscale only; colour: any PNG, converted to 8-bit RGB.
void read_png_gray16(const std::string& file, uint32_t width, uint32_t height, std::vector<uint16_t>& out);
void read_png_rgb8(const std::string& file, uint32_t width, uint32_t height, std::vector<uint8_t>& out);

}  // namespace grasp::camera_files
