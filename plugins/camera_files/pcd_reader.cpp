// PCD files through PCL's pcl_io. PCL headers are slow to compile: keep them in this file.
#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <vector>
#include <cmath>
#include <cstdint>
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

// The header keyword PCL 1.13's reader takes a line's first token for: it matches keywords by
// prefix (a "COUNTx" line sets COUNT); nullptr when none.
const char* pcl_keyword(const std::string& token) {
  if (token == "FIELDS" || token == "COLUMNS") return "FIELDS";
  static const char* const kPrefixed[] = {"VERSION", "SIZE", "TYPE", "COUNT", "WIDTH", "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
  for (const char* k : kPrefixed)
    if (token.compare(0, std::char_traits<char>::length(k), k) == 0) return k;
  return nullptr;
}

// The header's field description, checked before PCL parses the file: PCL 1.13's reader trusts
// it, and a malformed one (a COUNT or SIZE token that is not a number, fewer tokens than
// fields) corrupted the heap inside pcl::PCDReader::readBodyASCII (found by
// tests/fuzz/fuzz_camera_pcd under AddressSanitizer: a bad free in PCL). The lines are read as
// PCL reads them: keywords by prefix, the last of a repeated one counting, and on past the
// DATA line while lines start with a keyword (a FIELDS line after DATA redefined the fields
// against the SIZE, TYPE and COUNT before it, and PCL's ASCII reader wrote past its buffer:
// found by the same fuzzer, located with valgrind). Such a line after DATA, or a line before
// it that is no keyword, is refused.
void require_wellformed_header(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ReadError("cannot open '" + file + "'");
  auto bad = [&](const std::string& why) { return FormatError("'" + file + "' has a malformed PCD header: " + why); };
  std::map<std::string, std::vector<std::string>> keys;
  std::string line;
  for (int n = 0; n < 64 && std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string token, w;
    words >> token;
    const char* key = pcl_keyword(token);
    if (keys.count("DATA")) {
      if (key) throw bad("a header line ('" + token + "') after DATA");
      break;  // the body
    }
    if (!key) throw bad("line " + std::to_string(n + 1) + " ('" + token + "') is not a PCD header line");
    std::vector<std::string> values;
    while (words >> w) values.push_back(w);
    keys[key] = values;
  }
  if (!keys.count("DATA")) throw bad("no DATA line within its first 64 lines");
  const std::vector<std::string> fields = keys["FIELDS"];
  if (fields.empty()) throw bad("no FIELDS");
  auto each = [&](const char* key, bool required, const std::function<bool(const std::string&)>& ok) {
    if (!keys.count(key)) {
      if (required) throw bad(std::string("no ") + key);
      return;
    }
    const auto& v = keys[key];
    if (v.size() != fields.size())
      throw bad(std::string(key) + " has " + std::to_string(v.size()) + " values for " + std::to_string(fields.size()) + " fields");
    for (const auto& x : v)
      if (!ok(x)) throw bad(std::string(key) + " value '" + x + "' is not valid");
  };
  auto integer = [](const std::string& x, long lo, long hi) {
    char* end = nullptr;
    const long v = std::strtol(x.c_str(), &end, 10);
    return !x.empty() && *end == '\0' && v >= lo && v <= hi;
  };
  each("SIZE", true, [](const std::string& x) { return x == "1" || x == "2" || x == "4" || x == "8"; });
  each("TYPE", true, [](const std::string& x) { return x == "I" || x == "U" || x == "F"; });
  each("COUNT", false, [&](const std::string& x) { return integer(x, 1, 1 << 16); });
  for (const char* key : {"WIDTH", "HEIGHT"})
    if (!keys.count(key) || keys[key].size() != 1 || !integer(keys[key][0], 1, 1 << 20))
      throw bad(std::string(key) + " is not one positive integer");
}

// The blob PCL's reader returns is not checked against its own header: a malformed file (a
// SIZE that does not parse, ASCII lines with missing values) can leave fields that overrun the
// point or a buffer shorter than width × height points, and pcl::fromPCLPointCloud2 then reads
// past its end (found by tests/fuzz/fuzz_camera_pcd under AddressSanitizer).
void require_consistent(const pcl::PCLPointCloud2& cloud, const std::string& file) {
  auto bad = [&](const std::string& why) { return FormatError("'" + file + "' is malformed: " + why); };
  if (cloud.point_step == 0) throw bad("its points have no size");
  for (const auto& f : cloud.fields) {
    const uint64_t size = pcl::getFieldSize(f.datatype);
    if (size == 0) throw bad("field '" + f.name + "' has an unknown type");
    if (uint64_t(f.offset) + size * std::max<uint64_t>(1, f.count) > cloud.point_step)
      throw bad("field '" + f.name + "' runs past the end of a point (" + std::to_string(cloud.point_step) + " bytes)");
    const bool coordinate = f.name == "x" || f.name == "y" || f.name == "z";
    if (coordinate && f.datatype != pcl::PCLPointField::FLOAT32)
      throw bad("field '" + f.name + "' is not a 4-byte float (TYPE F, SIZE 4)");
    if ((f.name == "rgb" || f.name == "rgba") && size != 4) throw bad("field '" + f.name + "' is not 4 bytes");
  }
  const uint64_t row = uint64_t(cloud.width) * cloud.point_step;
  if (cloud.row_step < row) throw bad("a row is shorter than its points");
  if (uint64_t(cloud.data.size()) < uint64_t(cloud.row_step) * cloud.height)
    throw bad("it holds " + std::to_string(cloud.data.size()) + " bytes of point data, fewer than its " +
              std::to_string(cloud.width) + "x" + std::to_string(cloud.height) + " points need");
}

}  // namespace

CaptureHeader read_pcd_header(const std::string& file) {
  pcl::PCLPointCloud2 cloud;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0, data_type = 0;
  unsigned int data_index = 0;
  require_wellformed_header(file);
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
  require_wellformed_header(file);
  pcl::PCDReader reader;
  if (reader.read(file, blob) != 0) throw ReadError("cannot read PCD file '" + file + "'");
  require_organized(blob, file);
  require_consistent(blob, file);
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
