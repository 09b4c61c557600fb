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
  if (!j.is_object()) throw FormatError("'" + file + "' must hold a JSON object");
  Intrinsics out;
  auto num = [&](const char* key, bool required, double fallback) {
    if (!j.contains(key)) {
      if (required) throw FormatError("'" + file + "' has no '" + key + "'");
      return fallback;
    }
    if (!j[key].is_number()) throw FormatError("'" + file + "': '" + key + "' must be a number");
    return j[key].get<double>();
  };
  const double w = num("width", true, 0), h = num("height", true, 0);
  constexpr double kSide = GRASP_PLUGIN_MAX_FRAME_SIDE;
  if (!(w >= 1 && w <= kSide && h >= 1 && h <= kSide && w == std::floor(w) && h == std::floor(h)))
    throw FormatError("'" + file + "': width and height must be integers in 1.." + std::to_string(int(kSide)));
  out.header.width = uint32_t(w);
  out.header.height = uint32_t(h);
  out.header.fx = num("fx", true, 0);
  out.header.fy = num("fy", true, 0);
  out.header.cx = num("cx", true, 0);
  out.header.cy = num("cy", true, 0);
  out.header.has_intrinsics = true;
  out.depth_unit = num("depth_unit_m", false, 0.001);
  if (!(out.header.fx > 0 && out.header.fy > 0 && std::isfinite(out.header.fx) && std::isfinite(out.header.fy) &&
        std::isfinite(out.header.cx) && std::isfinite(out.header.cy)))
    throw FormatError("'" + file + "': fx, fy must be positive and cx, cy finite");
  if (!(out.depth_unit > 0 && std::isfinite(out.depth_unit)))
    throw FormatError("'" + file + "': depth_unit_m must be positive");
  return out;
}

}  // namespace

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
