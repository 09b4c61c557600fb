#include "core/dataset_io.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "core/random.h"

namespace grasp {

namespace {

std::string parent_of(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
}

void sync_folder(const std::string& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

void make_folder(const std::string& folder) {
  if (::mkdir(folder.c_str(), 0755) != 0 && errno != EEXIST)
    fail(Status::kIo, "cannot create folder " + folder + ": " + std::strerror(errno));
  struct stat st;
  if (::stat(folder.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    fail(Status::kIo, folder + " exists and is not a folder");
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(Status::kIo, "cannot open " + path + ": " + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) fail(Status::kIo, "cannot read " + path);
  return ss.str();
}

// A token unique to this write: time, pid and a counter.
std::string generation_token() {
  static std::atomic<uint64_t> counter{0};
  const uint64_t t = uint64_t(std::chrono::system_clock::now().time_since_epoch().count());
  Rng rng(t ^ (uint64_t(::getpid()) << 32) ^ counter++);
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(rng.next()));
  return std::string(buf, 12);
}

float pack_rgb(const uint8_t* c) {
  const uint32_t v = (uint32_t(c[0]) << 16) | (uint32_t(c[1]) << 8) | uint32_t(c[2]);
  float f;
  std::memcpy(&f, &v, 4);
  return f;
}

// RFC 4180 quoting of one field (class names may hold commas and quotes).
std::string csv_quote(const std::string& s) {
  if (s.find_first_of(",\"") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::vector<std::string> csv_split(const std::string& line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cells.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cells.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.emplace_back();
    } else if (c != '\r') {
      cells.back() += c;
    }
  }
  return cells;
}

}  // namespace

void write_file_atomically(const std::string& path, const std::string& bytes) {
  require(!path.empty(), "file path is empty");
  static std::atomic<uint64_t> counter{0};
  const std::string tmp = path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail(Status::kIo, "cannot create " + tmp + ": " + std::strerror(errno));
  auto fail_io = [&](const std::string& what) {
    const int err = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    fail(Status::kIo, what + " " + tmp + ": " + std::strerror(err));
  };
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t k = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) fail_io("cannot write");
    done += size_t(k);
  }
  if (::fsync(fd) != 0) fail_io("cannot sync");
  if (::close(fd) != 0) {
    ::unlink(tmp.c_str());
    fail(Status::kIo, "cannot close " + tmp);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail(Status::kIo, "cannot rename " + tmp + " to " + path + ": " + std::strerror(err));
  }
  sync_folder(parent_of(path));
}

void write_pcd(const FrameView& f, const std::string& path) {
  const bool rgb = f.has_rgb();
  std::ostringstream h;
  h << "# .PCD v0.7 - Point Cloud Data file format (written by grasp)\nVERSION 0.7\n"
    << "FIELDS x y z" << (rgb ? " rgb" : "") << "\nSIZE 4 4 4" << (rgb ? " 4" : "")
    << "\nTYPE F F F" << (rgb ? " F" : "") << "\nCOUNT 1 1 1" << (rgb ? " 1" : "")
    << "\nWIDTH " << f.width() << "\nHEIGHT " << f.height() << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS "
    << f.pixel_count() << "\nDATA binary\n";
  std::string out = h.str();
  const size_t stride = rgb ? 16 : 12, start = out.size();
  out.resize(start + f.pixel_count() * stride);
  char* p = &out[start];
  for (uint32_t v = 0; v < f.height(); ++v)
    for (uint32_t u = 0; u < f.width(); ++u, p += stride) {
      std::memcpy(p, f.point(u, v), 12);
      if (rgb) {
        const float c = pack_rgb(f.color(u, v));
        std::memcpy(p + 12, &c, 4);
      }
    }
  write_file_atomically(path, out);
}

Frame read_pcd(const std::string& path, Coords coords) {
  const std::string bytes = read_file(path);
  auto corrupt = [&](const std::string& why) { fail(Status::kCorrupt, path + ": " + why); };
  std::vector<std::string> fields;
  std::vector<int> sizes, counts;
  std::vector<char> types;
  uint64_t width = 0, height = 0, points = 0;
  std::string data;
  size_t pos = 0;
  while (data.empty()) {
    const size_t eol = bytes.find('\n', pos);
    if (eol == std::string::npos) corrupt("PCD header ends before its DATA line");
    std::istringstream line(bytes.substr(pos, eol - pos));
    pos = eol + 1;
    std::string key;
    line >> key;
    if (key.empty() || key[0] == '#') continue;
    if (key == "FIELDS") {
      for (std::string s; line >> s;) fields.push_back(s);
    } else if (key == "SIZE") {
      for (int s; line >> s;) sizes.push_back(s);
    } else if (key == "TYPE") {
      for (char c; line >> c;) types.push_back(c);
    } else if (key == "COUNT") {
      for (int c; line >> c;) counts.push_back(c);
    } else if (key == "WIDTH") {
      line >> width;
    } else if (key == "HEIGHT") {
      line >> height;
    } else if (key == "POINTS") {
      line >> points;
    } else if (key == "DATA") {
      line >> data;
    }
  }
  if (fields.empty() || sizes.size() != fields.size() || types.size() != fields.size())
    corrupt("PCD FIELDS, SIZE and TYPE differ in length");
  if (counts.empty()) counts.assign(fields.size(), 1);
  if (counts.size() != fields.size()) corrupt("PCD COUNT differs in length from FIELDS");
  if (width == 0 || height == 0 || width > kMaxFrameSide || height > kMaxFrameSide)
    corrupt("PCD is not an organized cloud of at most " + std::to_string(kMaxFrameSide) +
            " per side (WIDTH " + std::to_string(width) + ", HEIGHT " + std::to_string(height) + ")");
  if (points != 0 && points != width * height) corrupt("PCD POINTS differs from WIDTH × HEIGHT");
  // Byte offsets of x, y, z and colour within a point.
  int ox = -1, oy = -1, oz = -1, oc = -1;
  size_t point_size = 0;
  std::vector<size_t> column_of(fields.size());
  size_t columns = 0;
  for (size_t i = 0; i < fields.size(); ++i) {
    if (sizes[i] <= 0 || sizes[i] > 8 || counts[i] <= 0 || counts[i] > 1024) corrupt("PCD field size or count out of range");
    const bool f4 = sizes[i] == 4 && types[i] == 'F';
    if (fields[i] == "x" && f4) ox = int(point_size);
    if (fields[i] == "y" && f4) oy = int(point_size);
    if (fields[i] == "z" && f4) oz = int(point_size);
    if ((fields[i] == "rgb" || fields[i] == "rgba") && sizes[i] == 4) oc = int(point_size);
    column_of[i] = columns;
    columns += size_t(counts[i]);
    point_size += size_t(sizes[i]) * size_t(counts[i]);
  }
  if (ox < 0 || oy < 0 || oz < 0) corrupt("PCD has no float x, y and z fields");
  const size_t n = size_t(width * height);
  std::vector<float> xyz(n * 3);
  std::vector<uint8_t> rgb(oc >= 0 ? n * 3 : 0);
  auto set_color = [&](size_t i, uint32_t v) {
    rgb[3 * i] = uint8_t(v >> 16);
    rgb[3 * i + 1] = uint8_t(v >> 8);
    rgb[3 * i + 2] = uint8_t(v);
  };
  if (data == "binary") {
    if (bytes.size() - pos < n * point_size) corrupt("PCD binary data is truncated");
    const char* p = bytes.data() + pos;
    for (size_t i = 0; i < n; ++i, p += point_size) {
      std::memcpy(&xyz[3 * i], p + ox, 4);
      std::memcpy(&xyz[3 * i + 1], p + oy, 4);
      std::memcpy(&xyz[3 * i + 2], p + oz, 4);
      if (oc >= 0) {
        uint32_t v;
        std::memcpy(&v, p + oc, 4);
        set_color(i, v);
      }
    }
  } else if (data == "ascii") {
    std::istringstream in(bytes.substr(pos));
    size_t cx = 0, cy = 0, cz = 0, cc = 0;
    for (size_t i = 0; i < fields.size(); ++i) {
      if (fields[i] == "x") cx = column_of[i];
      if (fields[i] == "y") cy = column_of[i];
      if (fields[i] == "z") cz = column_of[i];
      if (fields[i] == "rgb" || fields[i] == "rgba") cc = column_of[i];
    }
    std::vector<std::string> tok(columns);
    for (size_t i = 0; i < n; ++i) {
      for (size_t c = 0; c < columns; ++c)
        if (!(in >> tok[c])) corrupt("PCD ascii data ends at point " + std::to_string(i));
      auto num = [&](size_t c) {
        const std::string& s = tok[c];
        if (s == "nan" || s == "NaN" || s == "-nan") return NAN;
        char* end = nullptr;
        const float v = std::strtof(s.c_str(), &end);
        if (end == s.c_str()) corrupt("PCD ascii value \"" + s + "\" is not a number");
        return v;
      };
      xyz[3 * i] = num(cx);
      xyz[3 * i + 1] = num(cy);
      xyz[3 * i + 2] = num(cz);
      if (oc >= 0) {
        // PCL writes rgb as a float whose bits are the colour, or as an integer.
        const std::string& s = tok[cc];
        uint32_t v = 0;
        if (s.find_first_of(".eE") != std::string::npos) {
          const float fv = std::strtof(s.c_str(), nullptr);
          std::memcpy(&v, &fv, 4);
        } else {
          v = uint32_t(std::strtoul(s.c_str(), nullptr, 10));
        }
        set_color(i, v);
      }
    }
  } else if (data == "binary_compressed") {
    fail(Status::kCorrupt, path + ": PCD DATA binary_compressed is not read here; convert it with "
                                  "`pcl_convert_pcd_ascii_binary in.pcd out.pcd 1` (binary)");
  } else {
    corrupt("PCD DATA \"" + data + "\" is not ascii or binary");
  }
  return Frame(uint32_t(width), uint32_t(height), coords, std::move(xyz), std::move(rgb));
}

void save_dataset(const Dataset& ds, const std::string& folder) {
  require(!folder.empty(), "dataset folder is empty");
  make_folder(folder);
  make_folder(folder + "/views");
  // The previous generation, removed once the new one is in place.
  std::string previous;
  {
    std::ifstream in(folder + "/dataset.json");
    if (in) {
      try {
        previous = nlohmann::json::parse(in).value("generation", "");
      } catch (const std::exception&) {
        previous.clear();
      }
    }
  }
  const std::string gen = generation_token();
  nlohmann::json j;
  j["format"] = "grasp-dataset";
  j["version"] = 1;
  j["generation"] = gen;
  j["classes"] = nlohmann::json::array();
  for (size_t c = 0; c < ds.class_count(); ++c) j["classes"].push_back(ds.class_name(c));
  j["views"] = nlohmann::json::array();
  char name[64];
  for (size_t i = 0; i < ds.view_count(); ++i) {
    const View& v = ds.view(i);
    std::snprintf(name, sizeof name, "views/%s-%06zu.pcd", gen.c_str(), i);
    write_pcd(v.frame.view(), folder + "/" + name);
    j["views"].push_back({{"class", ds.class_name(v.class_id)}, {"alpha", v.alpha}, {"file", name}});
  }
  std::ostringstream csv;
  csv.precision(17);
  csv << "class,alpha,reference";
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) csv << ",t" << r << c;
  csv << ",mean_x,mean_y,mean_z\n";
  for (const Demonstration& d : ds.demonstrations()) {
    csv << csv_quote(ds.class_name(d.class_id)) << ',' << d.alpha << ','
        << (d.reference == DemoReference::kView ? "view" : "mean");
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) csv << ',' << d.pose(r, c);
    for (int k = 0; k < 3; ++k) csv << ',' << d.object_mean[k];
    csv << '\n';
  }
  const std::string demos = "demonstrations-" + gen + ".csv";
  write_file_atomically(folder + "/" + demos, csv.str());
  j["demonstrations"] = demos;
  write_file_atomically(folder + "/dataset.json", j.dump(1) + "\n");  // the commit point

  // Remove files of other generations (the previous dataset, and leftovers of crashed writes).
  const std::string prefix = gen + "-";
  if (DIR* dir = ::opendir((folder + "/views").c_str())) {
    while (dirent* e = ::readdir(dir)) {
      const std::string f = e->d_name;
      if (f.size() > 4 && f.compare(f.size() - 4, 4, ".pcd") == 0 && f.rfind(prefix, 0) != 0 &&
          f.find('-') == 12)
        ::unlink((folder + "/views/" + f).c_str());
    }
    ::closedir(dir);
  }
  if (!previous.empty() && previous != gen) ::unlink((folder + "/demonstrations-" + previous + ".csv").c_str());
}

Dataset load_dataset(const std::string& folder) {
  require(!folder.empty(), "dataset folder is empty");
  const std::string index = folder + "/dataset.json";
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_file(index));
  } catch (const nlohmann::json::exception& e) {
    fail(Status::kCorrupt, index + ": " + e.what());
  }
  auto corrupt = [&](const std::string& why) { fail(Status::kCorrupt, index + ": " + why); };
  if (!j.is_object() || j.value("format", "") != "grasp-dataset") corrupt("not a grasp dataset index");
  if (!j["version"].is_number_unsigned()) corrupt("no format version");
  if (j["version"].get<uint64_t>() > 1)
    fail(Status::kVersion, index + ": dataset format " + j["version"].dump() + " is newer than this library's 1");
  if (!j["views"].is_array() || !j["demonstrations"].is_string()) corrupt("views or demonstrations missing");
  Dataset ds;
  try {
    for (const auto& v : j["views"]) {
      if (!v.is_object() || !v["class"].is_string() || !v["alpha"].is_number() || !v["file"].is_string())
        corrupt("a view needs class, alpha and file");
      const std::string file = v["file"].get<std::string>();
      if (file.find("..") != std::string::npos || file.empty() || file[0] == '/') corrupt("view file " + file + " is outside the dataset");
      ds.add_view(v["class"].get<std::string>(), v["alpha"].get<double>(),
                  read_pcd(folder + "/" + file, Coords::kBase));
    }
    const std::string demos_name = j["demonstrations"].get<std::string>();
    if (demos_name.find('/') != std::string::npos) corrupt("demonstrations file is outside the dataset");
    const std::string demos_path = folder + "/" + demos_name;
    std::istringstream csv(read_file(demos_path));
    std::string line;
    std::getline(csv, line);  // header
    size_t line_no = 1;
    while (std::getline(csv, line)) {
      ++line_no;
      if (line.empty()) continue;
      const std::vector<std::string> cells = csv_split(line);
      if (cells.size() != 3 + 16 + 3)
        fail(Status::kCorrupt, demos_path + ":" + std::to_string(line_no) + ": expected 22 columns, found " +
                                   std::to_string(cells.size()));
      auto num = [&](size_t c) {
        char* end = nullptr;
        const double v = std::strtod(cells[c].c_str(), &end);
        if (end == cells[c].c_str() || *end != '\0')
          fail(Status::kCorrupt, demos_path + ":" + std::to_string(line_no) + ": \"" + cells[c] + "\" is not a number");
        return v;
      };
      Eigen::Matrix4d pose;
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) pose(r, c) = num(size_t(3 + r * 4 + c));
      const Eigen::Vector3d mean(num(19), num(20), num(21));
      DemoReference ref;
      if (cells[2] == "view") ref = DemoReference::kView;
      else if (cells[2] == "mean") ref = DemoReference::kMean;
      else fail(Status::kCorrupt, demos_path + ":" + std::to_string(line_no) + ": reference must be view or mean");
      ds.add_demonstration(cells[0], num(1), pose, ref, mean);
    }
  } catch (const Error& e) {
    // A value the dataset refuses (bad pose, long name) is a corrupt file here.
    if (e.status() == Status::kInvalidArgument) fail(Status::kCorrupt, folder + ": " + e.what());
    throw;
  }
  return ds;
}

}  // namespace grasp
