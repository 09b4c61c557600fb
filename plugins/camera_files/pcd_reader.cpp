// PCD files through PCL's pcl_io. PCL headers are slow to compile: keep them in this file.
#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <limits>

#include "capture.h"

namespace grasp::camera_files {
namespace {

bool has_field(const pcl::PCLPointCloud2& cloud, const char* name) {
  for (const auto& f : cloud.fields)
    if (f.name == name) return true;
  return false;
}

void require_organized(const pcl::PCLPointCloud2& cloud, const std::string& file) {
  if (!has_field(cloud, "x") || !has_field(cloud, "y") || !has_field(cloud, "z"))
    throw FormatError("'" + file + "' has no x y z fields");
  if (cloud.height < 2 || cloud.width < 2)
    throw FormatError("'" + file + "' is not an organized cloud (" + std::to_string(cloud.width) + "x" +
                      std::to_string(cloud.height) + "); camera_files replays organized clouds only");
}

}  // namespace

CaptureHeader read_pcd_header(const std::string& file) {
  pcl::PCLPointCloud2 cloud;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0, data_type = 0;
  unsigned int data_index = 0;
  pcl::PCDReader reader;
  if (reader.readHeader(file, cloud, origin, orientation, version, data_type, data_index) != 0)
    throw ReadError("cannot read the PCD header of '" + file + "'");
  require_organized(cloud, file);
  CaptureHeader h;
  h.width = cloud.width;
  h.height = cloud.height;
  return h;
}

void read_pcd(const std::string& file, CapturePixels& out) {
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  if (reader.read(file, blob) != 0) throw ReadError("cannot read PCD file '" + file + "'");
  require_organized(blob, file);
  const size_t n = size_t(blob.width) * blob.height;
  out.width = blob.width;
  out.height = blob.height;
  out.xyz.resize(3 * n);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  auto store = [&](size_t i, float x, float y, float z) {
    const bool ok = std::isfinite(x) && std::isfinite(y) && std::isfinite(z);
    out.xyz[3 * i] = ok ? x : nan;
    out.xyz[3 * i + 1] = ok ? y : nan;
    out.xyz[3 * i + 2] = ok ? z : nan;
  };
  if (has_field(blob, "rgb") || has_field(blob, "rgba")) {
    pcl::PointCloud<pcl::PointXYZRGBA> cloud;
    pcl::fromPCLPointCloud2(blob, cloud);
    out.rgb.resize(3 * n);
    for (size_t i = 0; i < n; ++i) {
      const auto& p = cloud.points[i];
      store(i, p.x, p.y, p.z);
      out.rgb[3 * i] = p.r;
      out.rgb[3 * i + 1] = p.g;
      out.rgb[3 * i + 2] = p.b;
    }
  } else {
    pcl::PointCloud<pcl::PointXYZ> cloud;
    pcl::fromPCLPointCloud2(blob, cloud);
    out.rgb.clear();
    for (size_t i = 0; i < n; ++i) store(i, cloud.points[i].x, cloud.points[i].y, cloud.points[i].z);
  }
}

}  // namespace grasp::camera_files
