// RGB-D capture folders: depth.png + color.png (png_reader.cpp), intrinsics.json.
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <nlohmann/json.hpp>
#include <sys/stat.h>

#include "capture.h"
#include "common/driver_support.h"
#include "common/strict_json.h"

namespace grasp::camera_files {
namespace {

bool exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

struct Intrinsics {
  CaptureHeader header;
  double depth_unit = 0.001;
};

// The most an intrinsics.json may hold: a few numbers.
constexpr off_t kMaxIntrinsicsBytes = 64 * 1024;

Intrinsics read_intrinsics(const std::string& folder) {
  const std::string file = folder + "/intrinsics.json";
  // A regular file of a sane size, checked before reading: a device (/dev/zero, or a link to
  // it) never ends, a FIFO would block.
  struct stat st;
  if (::stat(file.c_str(), &st) != 0) throw ReadError("cannot open '" + file + "': " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw ReadError("'" + file + "' is a device, FIFO or socket, not a file");
  if (st.st_size > kMaxIntrinsicsBytes)
    throw FormatError("'" + file + "' is " + std::to_string(st.st_size) + " bytes, more than the " +
                      std::to_string(kMaxIntrinsicsBytes) + " an intrinsics.json may hold");
  std::ifstream in(file);
  if (!in) throw ReadError("cannot open '" + file + "'");
  std::string text(size_t(kMaxIntrinsicsBytes) + 1, '\0');
  in.read(&text[0], std::streamsize(text.size()));
  text.resize(size_t(in.gcount()));
  if (text.size() > size_t(kMaxIntrinsicsBytes)) throw FormatError("'" + file + "' grew past its size while read");
  nlohmann::json j;
  try {
    j = json::parse_strict(text);
  } catch (const nlohmann::json::exception& e) {
    throw FormatError("'" + file + "' is not valid JSON: " + e.what());
  } catch (const json::DuplicateKey& e) {
    throw FormatError("'" + file + "': " + e.what());
  }
  Intrinsics out;
  out.header = intrinsics_from_json(j, "'" + file + "'");
  if (j.contains("depth_unit_m")) {
    if (!j["depth_unit_m"].is_number()) throw FormatError("'" + file + "': 'depth_unit_m' must be a number");
    out.depth_unit = j["depth_unit_m"].get<double>();
  }
  if (!(out.depth_unit > 0 && std::isfinite(out.depth_unit)))
    throw FormatError("'" + file + "': depth_unit_m must be positive");
  return out;
}

}  // namespace

CaptureHeader intrinsics_from_json(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) throw FormatError(where + " must hold a JSON object");
  auto num = [&](const char* key) {
    if (!j.contains(key)) throw FormatError(where + " has no '" + key + "'");
    if (!j[key].is_number()) throw FormatError(where + ": '" + key + "' must be a number");
    return j[key].get<double>();
  };
  const double w = num("width"), h = num("height");
  constexpr double kSide = GRASP_PLUGIN_MAX_FRAME_SIDE;
  if (!(w >= 1 && w <= kSide && h >= 1 && h <= kSide && w == std::floor(w) && h == std::floor(h)))
    throw FormatError(where + ": width and height must be integers in 1.." + std::to_string(int(kSide)));
  CaptureHeader out;
  out.width = uint32_t(w);
  out.height = uint32_t(h);
  out.fx = num("fx");
  out.fy = num("fy");
  out.cx = num("cx");
  out.cy = num("cy");
  out.has_intrinsics = true;
  if (!(out.fx > 0 && out.fy > 0 && std::isfinite(out.fx) && std::isfinite(out.fy) && std::isfinite(out.cx) &&
        std::isfinite(out.cy)))
    throw FormatError(where + ": fx, fy must be positive and cx, cy finite");
  return out;
}

CaptureHeader read_rgbd_header(const std::string& folder) {
  if (!exists(folder + "/depth.png")) throw ReadError("'" + folder + "' has no depth.png");
  return read_intrinsics(folder).header;
}

void read_rgbd(const std::string& folder, CapturePixels& out) {
  const Intrinsics in = read_intrinsics(folder);
  const CaptureHeader& h = in.header;
  const std::string depth_file = folder + "/depth.png";
  std::vector<uint16_t> depth;
  read_png_gray16(depth_file, h.width, h.height, depth);
  out.width = h.width;
  out.height = h.height;
  out.xyz.resize(size_t(h.width) * h.height * 3);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (uint32_t v = 0; v < h.height; ++v) {
    const uint16_t* row = depth.data() + size_t(v) * h.width;
    for (uint32_t u = 0; u < h.width; ++u) {
      float* p = &out.xyz[(size_t(v) * h.width + u) * 3];
      if (row[u] == 0) {
        p[0] = p[1] = p[2] = nan;
        continue;
      }
      grasp::driver::deproject(u, v, row[u] * in.depth_unit, h.fx, h.fy, h.cx, h.cy, p);
    }
  }
  out.rgb.clear();
  const std::string color_file = folder + "/color.png";
  if (exists(color_file)) read_png_rgb8(color_file, h.width, h.height, out.rgb);
}

}  // namespace grasp::camera_files
