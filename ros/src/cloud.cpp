#include "cloud.h"

#include "common/driver_support.h"

#include <cmath>
#include <cstring>

namespace grasp_orienter {
namespace {

constexpr uint8_t kFloat32 = 7, kUint32 = 6;  // sensor_msgs/PointField datatypes

const Field* find(const CloudView& c, const char* name) {
  for (const Field& f : c.fields)
    if (f.name == name) return &f;
  return nullptr;
}

[[noreturn]] void fail(const std::string& message) { throw OrientError(message); }

}  // namespace

grasp_frame Frame::view() const {
  grasp_frame f = GRASP_FRAME_INIT;
  f.width = width;
  f.height = height;
  f.coords = base_coords ? GRASP_COORDS_BASE : GRASP_COORDS_SENSOR;
  f.xyz = xyz.data();
  f.rgb = rgb.empty() ? nullptr : rgb.data();
  return f;
}

Frame convert(const CloudView& c, const Eigen::Matrix4d& m, bool base_coords) {
  if (c.height <= 1)
    fail("the cloud is not organized (height " + std::to_string(c.height) +
         "): grasp needs the camera's image grid (an organized cloud, e.g. /camera/depth_registered/points)");
  if (c.width == 0) fail("the cloud is empty (width 0)");
  if (c.is_bigendian) fail("the cloud is big-endian; grasp_ros reads little-endian clouds");
  const Field* fx = find(c, "x");
  const Field* fy = find(c, "y");
  const Field* fz = find(c, "z");
  if (!fx || !fy || !fz) fail("the cloud has no x, y and z fields");
  for (const Field* f : {fx, fy, fz}) {
    if (f->datatype != kFloat32) fail("field '" + f->name + "' is not FLOAT32 (datatype " + std::to_string(f->datatype) + ")");
    if (uint64_t(f->offset) + 4 > c.point_step) fail("field '" + f->name + "' lies beyond point_step");
  }
  const Field* fc = find(c, "rgb");
  if (!fc) fc = find(c, "rgba");
  if (fc && ((fc->datatype != kFloat32 && fc->datatype != kUint32) || uint64_t(fc->offset) + 4 > c.point_step))
    fc = nullptr;  // a colour field we cannot read: go on with geometry only
  if (c.row_step < uint64_t(c.width) * c.point_step) fail("row_step is smaller than width × point_step");
  if (c.data == nullptr || c.size < uint64_t(c.row_step) * c.height)
    fail("the cloud's data (" + std::to_string(c.size) + " bytes) is shorter than height × row_step (" +
         std::to_string(uint64_t(c.row_step) * c.height) + ")");
  if (c.width > GRASP_MAX_FRAME_SIDE || c.height > GRASP_MAX_FRAME_SIDE)
    fail("the cloud is larger than " + std::to_string(GRASP_MAX_FRAME_SIDE) + " pixels a side");

  Frame out;
  out.width = c.width;
  out.height = c.height;
  out.base_coords = base_coords;
  out.xyz.resize(size_t(c.width) * c.height * 3);
  if (fc) out.rgb.resize(size_t(c.width) * c.height * 3);
  const bool identity = m == Eigen::Matrix4d::Identity();
  double rows[16];  // row-major, as transform_point takes it
  for (int k = 0; k < 16; ++k) rows[k] = m(k / 4, k % 4);
  for (uint32_t v = 0; v < c.height; ++v) {
    const uint8_t* row = c.data + size_t(v) * c.row_step;
    for (uint32_t u = 0; u < c.width; ++u) {
      const uint8_t* p = row + size_t(u) * c.point_step;
      float x, y, z;
      std::memcpy(&x, p + fx->offset, 4);
      std::memcpy(&y, p + fy->offset, 4);
      std::memcpy(&z, p + fz->offset, 4);
      float* o = &out.xyz[(size_t(v) * c.width + u) * 3];
      if (identity || !(std::isfinite(x) && std::isfinite(y) && std::isfinite(z))) {
        o[0] = x;
        o[1] = y;
        o[2] = z;
      } else {
        grasp::driver::transform_point(rows, x, y, z, o);
      }
      if (fc) {
        uint32_t packed;
        std::memcpy(&packed, p + fc->offset, 4);  // PCL's packing: 0x00RRGGBB (rgba: alpha on top)
        uint8_t* rgb = &out.rgb[(size_t(v) * c.width + u) * 3];
        rgb[0] = uint8_t(packed >> 16);
        rgb[1] = uint8_t(packed >> 8);
        rgb[2] = uint8_t(packed);
      }
    }
  }
  return out;
}

}  // namespace grasp_orienter
