// PCD files through PCL's pcl_io. PCL headers are slow to compile: keep them in this file.
#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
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

// PCL prints its reader's complaints on stderr (lines beside the host's own); while the driver
// reads, they are silenced and the driver's message says what failed instead. PCL's
// verbosity is one process-wide setting: it is restored afterwards.
class QuietPcl {
 public:
  QuietPcl() : level_(pcl::console::getVerbosityLevel()) { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); }
  ~QuietPcl() { pcl::console::setVerbosityLevel(level_); }
  QuietPcl(const QuietPcl&) = delete;
  QuietPcl& operator=(const QuietPcl&) = delete;

 private:
  pcl::console::VERBOSITY_LEVEL level_;
};

bool has_field(const pcl::PCLPointCloud2& cloud, const char* name) {
  for (const auto& f : cloud.fields)
    if (f.name == name) return true;
  return false;
}

void require_xyz(const pcl::PCLPointCloud2& cloud, const std::string& file) {
  if (!has_field(cloud, "x") || !has_field(cloud, "y") || !has_field(cloud, "z"))
    throw FormatError("'" + file + "' has no x y z fields");
}

// PCD's own convention: a cloud of HEIGHT 1 is unorganized (a list of points); a cloud of one
// column is no image either.
bool organized(const pcl::PCLPointCloud2& cloud) { return cloud.width >= 2 && cloud.height >= 2; }

// The image a cloud is read into: its own for an organized one, the intrinsics' for an
// unorganized one (refused without them, saying what is needed).
CaptureHeader image_of(const pcl::PCLPointCloud2& cloud, const std::string& file, const CaptureHeader* intrinsics) {
  const std::string size = std::to_string(cloud.width) + "x" + std::to_string(cloud.height);
  if (!organized(cloud)) {
    if (intrinsics == nullptr)
      throw FormatError("'" + file + "' is an unorganized cloud (" + size + " points): the pipeline works on the "
                        "camera's image, so the camera's intrinsics are needed to project it (camera_files "
                        "\"intrinsics\": {\"width\", \"height\", \"fx\", \"fy\", \"cx\", \"cy\"}; grasp "
                        "--intrinsics FILE), with its points in the camera's optical frame");
    return *intrinsics;
  }
  CaptureHeader h;
  h.width = cloud.width;
  h.height = cloud.height;
  if (intrinsics != nullptr) {
    if (intrinsics->width != h.width || intrinsics->height != h.height)
      throw FormatError("'" + file + "' is an organized " + size + " cloud but the intrinsics are for a " +
                        std::to_string(intrinsics->width) + "x" + std::to_string(intrinsics->height) + " image");
    h = *intrinsics;
  }
  return h;
}

// An unorganized cloud's points (packed xyz, NaN where unmeasured; rgb packed or empty) into
// the intrinsics' image: pixel (round(fx x / z + cx), round(fy y / z + cy)), the nearest point
// where several fall on one pixel (what the camera would have seen), points at z ≤ 0 or outside
// the image left out. Pixel centres as camera_files' RGB-D deprojection: a point deprojected
// from pixel (u, v) projects back onto it. Fewer than half the measured points inside the
// image means the intrinsics or the frame are not the cloud's: refused, saying so.
void project(const std::vector<float>& xyz, const std::vector<uint8_t>& rgb, const CaptureHeader& k,
             const std::string& file, CapturePixels& out) {
  const size_t n = xyz.size() / 3, pixels = size_t(k.width) * k.height;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  out.width = k.width;
  out.height = k.height;
  out.xyz.assign(3 * pixels, nan);
  out.rgb.assign(rgb.empty() ? 0 : 3 * pixels, 0);
  size_t measured = 0, inside = 0;
  for (size_t i = 0; i < n; ++i) {
    const float* p = &xyz[3 * i];
    if (std::isnan(p[0])) continue;
    ++measured;
    if (!(p[2] > 0)) continue;
    const double u = std::round(k.fx * p[0] / p[2] + k.cx), v = std::round(k.fy * p[1] / p[2] + k.cy);
    if (!(u >= 0 && u < k.width && v >= 0 && v < k.height)) continue;
    ++inside;
    const size_t j = size_t(v) * k.width + size_t(u);
    float* q = &out.xyz[3 * j];
    if (!std::isnan(q[0]) && q[2] <= p[2]) continue;
    std::copy(p, p + 3, q);
    if (!rgb.empty()) std::copy(&rgb[3 * i], &rgb[3 * i] + 3, &out.rgb[3 * j]);
  }
  if (2 * inside < measured)
    throw FormatError("only " + std::to_string(inside) + " of the " + std::to_string(measured) + " points of '" + file +
                      "' project into the intrinsics' " + std::to_string(k.width) + "x" + std::to_string(k.height) +
                      " image: are they the camera's, and the points in its optical frame (z forward)?");
}

// The header keyword PCL 1.13's reader takes a line's first token for: it matches keywords by
// prefix (a "COUNTx" line sets COUNT, a "COLUMNS>" line the fields); nullptr when none.
const char* pcl_keyword(const std::string& token) {
  if (token.compare(0, 6, "FIELDS") == 0 || token.compare(0, 7, "COLUMNS") == 0) return "FIELDS";
  static const char* const kPrefixed[] = {"VERSION", "SIZE", "TYPE", "COUNT", "WIDTH", "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
  for (const char* k : kPrefixed)
    if (token.compare(0, std::char_traits<char>::length(k), k) == 0) return k;
  return nullptr;
}

// Every claim of the header, checked against the limits and the file's size before PCL reads
// it: PCL 1.13's reader trusts the header. A malformed field description (a COUNT or SIZE token
// that is not a number, fewer tokens than fields) corrupted the heap inside
// pcl::PCDReader::readBodyASCII; a FIELDS line after DATA redefined the fields against the SIZE,
// TYPE and COUNT before it and its ASCII reader wrote past its buffer; a binary_compressed body
// whose uncompressed size is 0 crashed readBodyBinary (SIGSEGV); and POINTS, WIDTH × HEIGHT or a
// compressed body's uncompressed size are allocated before the body is read, so a 200-byte file
// claiming 10^9 points took gigabytes. The lines are read as PCL reads them: keywords by
// prefix, and on past the DATA line while lines start with a keyword. Such a line after DATA,
// a line before it that is no keyword, or a keyword given twice is refused: PCL acts on each
// line as it comes (a first POINTS 10000000 made it allocate 680 MB before the last POINTS 6
// replaced it; found by fuzz_camera_pcd), so every occurrence would need checking.
//
// What the body must then hold, as the file's size bounds it:
//   ascii              at least 2 bytes per value (a digit and a separator) of every point;
//   binary             points × point size bytes;
//   binary_compressed  the 8-byte sizes, a compressed size within the file, and an uncompressed
//                      size of exactly points × point size and at most 88 times the compressed
//                      one (LZF's largest expansion: a 3-byte back reference yields 264 bytes).
struct HeaderSize {
  uint64_t width = 0, height = 0;
};

HeaderSize require_wellformed_header(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ReadError("cannot open '" + file + "'");
  auto bad = [&](const std::string& why) { return FormatError("'" + file + "' has a malformed PCD header: " + why); };
  std::map<std::string, std::vector<std::string>> keys;
  std::string line;
  std::streamoff body = -1;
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
    if (keys.count(key)) throw bad("the header repeats " + std::string(key));
    keys[key] = values;
    if (std::strcmp(key, "DATA") == 0) body = in.tellg();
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
    errno = 0;
    const long v = std::strtol(x.c_str(), &end, 10);
    return !x.empty() && *end == '\0' && errno == 0 && v >= lo && v <= hi;
  };
  each("SIZE", true, [](const std::string& x) { return x == "1" || x == "2" || x == "4" || x == "8"; });
  each("TYPE", true, [](const std::string& x) { return x == "I" || x == "U" || x == "F"; });
  each("COUNT", false, [&](const std::string& x) { return integer(x, 1, 1 << 16); });
  // The limits are on what they protect: the points (and so the bytes) a file may make the
  // reader allocate, and an image's sides; an unorganized cloud's WIDTH is its point count.
  constexpr long kSide = GRASP_PLUGIN_MAX_FRAME_SIDE, kMaxPoints = kSide * kSide;
  for (const char* key : {"WIDTH", "HEIGHT"})
    if (!keys.count(key) || keys[key].size() != 1 || !integer(keys[key][0], 1, kMaxPoints))
      throw bad(std::string(key) + " is not one integer in 1.." + std::to_string(kMaxPoints));
  const uint64_t width = std::stoul(keys["WIDTH"][0]), height = std::stoul(keys["HEIGHT"][0]);
  const uint64_t points = width * height;
  if (points > uint64_t(kMaxPoints))
    throw bad("WIDTH x HEIGHT is " + std::to_string(points) + " points, more than " + std::to_string(kMaxPoints));
  if (width >= 2 && height >= 2 && (width > uint64_t(kSide) || height > uint64_t(kSide)))
    throw bad("an organized cloud's WIDTH and HEIGHT are an image's sides, at most " + std::to_string(kSide) +
              " (this one is " + std::to_string(width) + "x" + std::to_string(height) + ")");
  if (keys.count("POINTS") &&
      (keys["POINTS"].size() != 1 || !integer(keys["POINTS"][0], 0, kMaxPoints) ||
       uint64_t(std::stol(keys["POINTS"][0])) != points))
    throw bad("POINTS is not WIDTH x HEIGHT = " + std::to_string(points));
  uint64_t values = 0, point_size = 0;
  for (size_t f = 0; f < fields.size(); ++f) {
    const uint64_t count = keys.count("COUNT") ? std::stoul(keys["COUNT"][f]) : 1;
    values += count;
    point_size += count * std::stoul(keys["SIZE"][f]);
  }
  const std::vector<std::string>& data = keys["DATA"];
  const std::string kind = data.size() == 1 ? data[0] : "";
  if (kind != "ascii" && kind != "binary" && kind != "binary_compressed")
    throw bad("DATA is not ascii, binary or binary_compressed");

  in.clear();
  in.seekg(0, std::ios::end);
  const std::streamoff end = in.tellg();
  if (body < 0 || end < body) throw ReadError("cannot find the body of '" + file + "'");
  const uint64_t body_bytes = uint64_t(end - body);
  auto short_body = [&](const std::string& why) {
    return FormatError("'" + file + "' claims " + std::to_string(width) + "x" + std::to_string(height) +
                       " points but " + why);
  };
  if (kind == "ascii") {
    if (points * values * 2 > body_bytes + 1)
      throw short_body("its " + std::to_string(body_bytes) + " bytes of text cannot hold " +
                       std::to_string(points * values) + " values");
  } else if (kind == "binary") {
    if (points * point_size > body_bytes)
      throw short_body("holds " + std::to_string(body_bytes) + " bytes of points, not " +
                       std::to_string(points * point_size));
  } else {
    uint32_t sizes[2] = {0, 0};
    in.seekg(body);
    if (body_bytes < 8 || !in.read(reinterpret_cast<char*>(sizes), 8))
      throw short_body("its compressed body has no sizes");
    const uint64_t compressed = sizes[0], uncompressed = sizes[1];
    if (uncompressed != points * point_size)
      throw short_body("its compressed body unpacks to " + std::to_string(uncompressed) + " bytes, not " +
                       std::to_string(points * point_size));
    if (compressed == 0 || compressed > body_bytes - 8)
      throw short_body("its compressed body claims " + std::to_string(compressed) + " bytes of " +
                       std::to_string(body_bytes - 8) + " in the file");
    if (uncompressed > 88 * compressed)
      throw short_body(std::to_string(compressed) + " compressed bytes cannot unpack to " +
                       std::to_string(uncompressed) + " (LZF expands at most 88 times)");
  }
  return {width, height};
}

// PCL's header reader and ours must agree on the cloud's size: a header ours accepts may be
// read by PCL's otherwise (found by fuzz_camera_pcd: lines holding a lone carriage return
// between SIZE and TYPE made PCL's cloud 0 points where ours was 3 × 2, and converting 0
// points read through a null pointer).
void require_same_size(const pcl::PCLPointCloud2& cloud, const HeaderSize& header, const std::string& file) {
  if (cloud.width != header.width || cloud.height != header.height || uint64_t(cloud.width) * cloud.height == 0)
    throw FormatError("'" + file + "' is malformed: its header reads as " + std::to_string(header.width) + "x" +
                      std::to_string(header.height) + " points but PCL's reader made it " +
                      std::to_string(cloud.width) + "x" + std::to_string(cloud.height));
}

// The blob PCL's reader returns is not checked against its own header: a malformed file (a
// SIZE that does not parse, ASCII lines with missing values) can leave fields that overrun the
// point or a buffer shorter than width × height points, and pcl::fromPCLPointCloud2 then reads
// past its end (found by tests/fuzz/fuzz_camera_pcd under AddressSanitizer).
void require_consistent(const pcl::PCLPointCloud2& cloud, const HeaderSize& header, const std::string& file) {
  auto bad = [&](const std::string& why) { return FormatError("'" + file + "' is malformed: " + why); };
  require_same_size(cloud, header, file);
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

CaptureHeader read_pcd_header(const std::string& file, const CaptureHeader* intrinsics) {
  pcl::PCLPointCloud2 cloud;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0, data_type = 0;
  unsigned int data_index = 0;
  const HeaderSize size = require_wellformed_header(file);
  pcl::PCDReader reader;
  const QuietPcl quiet;
  if (reader.readHeader(file, cloud, origin, orientation, version, data_type, data_index) != 0)
    throw ReadError("cannot read the PCD header of '" + file + "'");
  require_xyz(cloud, file);
  require_same_size(cloud, size, file);
  return image_of(cloud, file, intrinsics);
}

void read_pcd(const std::string& file, const CaptureHeader* intrinsics, CapturePixels& out) {
  pcl::PCLPointCloud2 blob;
  const HeaderSize size = require_wellformed_header(file);
  pcl::PCDReader reader;
  {
    const QuietPcl quiet;
    if (reader.read(file, blob) != 0)
      throw FormatError("cannot read PCD file '" + file + "': PCL could not decode its body (an ascii line with "
                        "another number of values than the fields, or compressed data that does not unpack)");
  }
  require_xyz(blob, file);
  require_consistent(blob, size, file);
  const CaptureHeader image = image_of(blob, file, intrinsics);
  // The points as the file holds them (an organized cloud's are its image's pixels).
  const size_t n = size_t(blob.width) * blob.height;
  std::vector<float> xyz(3 * n);
  std::vector<uint8_t> rgb;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  auto store = [&](size_t i, float x, float y, float z) {
    const bool ok = std::isfinite(x) && std::isfinite(y) && std::isfinite(z);
    xyz[3 * i] = ok ? x : nan;
    xyz[3 * i + 1] = ok ? y : nan;
    xyz[3 * i + 2] = ok ? z : nan;
  };
  if (has_field(blob, "rgb") || has_field(blob, "rgba")) {
    pcl::PointCloud<pcl::PointXYZRGBA> cloud;
    pcl::fromPCLPointCloud2(blob, cloud);
    rgb.resize(3 * n);
    for (size_t i = 0; i < n; ++i) {
      const auto& p = cloud.points[i];
      store(i, p.x, p.y, p.z);
      rgb[3 * i] = p.r;
      rgb[3 * i + 1] = p.g;
      rgb[3 * i + 2] = p.b;
    }
  } else {
    pcl::PointCloud<pcl::PointXYZ> cloud;
    pcl::fromPCLPointCloud2(blob, cloud);
    for (size_t i = 0; i < n; ++i) store(i, cloud.points[i].x, cloud.points[i].y, cloud.points[i].z);
  }
  if (!organized(blob)) {
    project(xyz, rgb, image, file, out);
    return;
  }
  out.width = blob.width;
  out.height = blob.height;
  out.xyz = std::move(xyz);
  out.rgb = std::move(rgb);
}

}  // namespace grasp::camera_files
