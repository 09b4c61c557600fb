#include "core/dataset_io.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "core/file_io.h"
#include "core/random.h"
#include "common/strict_json.h"

namespace grasp {

namespace {

void make_folder(const std::string& folder) {
  if (::mkdir(folder.c_str(), 0755) != 0 && errno != EEXIST)
    fail(Status::kIo, "cannot create folder " + folder + ": " + std::strerror(errno));
  struct stat st;
  if (::stat(folder.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    fail(Status::kIo, folder + " exists and is not a folder");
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

// Saves into one folder are serialised: the folder is flock()ed while a save runs, so that a
// view file of this library's naming that the committed index does not list is a leftover of a
// save that crashed or failed, never one in progress. Waits up to 10 s for another save.
class FolderLock {
 public:
  explicit FolderLock(const std::string& folder) {
    fd_ = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd_ < 0) fail(Status::kIo, "cannot open folder " + folder + ": " + std::strerror(errno));
    for (int tries = 0; ::flock(fd_, LOCK_EX | LOCK_NB) != 0; ++tries) {
      if (errno != EWOULDBLOCK || tries == 200) {
        ::close(fd_);
        fail(Status::kIo, "cannot lock " + folder + " for saving (another process has been saving a dataset "
                                                    "there for 10 s)");
      }
      ::usleep(50000);
    }
  }
  ~FolderLock() { ::close(fd_); }  // releases the lock
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

// A view file name as save_dataset writes them: <12 hex digits>-<6 or more digits>.pcd.
bool is_view_file_name(const std::string& f) {
  if (f.size() < 12 + 1 + 6 + 4 || f.compare(f.size() - 4, 4, ".pcd") != 0 || f[12] != '-') return false;
  for (size_t i = 0; i < 12; ++i)
    if (!std::isxdigit(static_cast<unsigned char>(f[i]))) return false;
  for (size_t i = 13; i + 4 < f.size(); ++i)
    if (!std::isdigit(static_cast<unsigned char>(f[i]))) return false;
  return true;
}

// Removes what earlier saves into `folder` left when they crashed or failed: their
// temporaries, and view files the committed dataset.json does not list (all of them when there
// is no index yet). With an index that cannot be read, view files are left alone.
void remove_leftovers(const std::string& folder) {
  remove_stale_temporaries(folder);
  remove_stale_temporaries(folder + "/views");
  std::vector<std::string> committed;
  struct stat st;
  const std::string index = folder + "/dataset.json";
  if (::stat(index.c_str(), &st) == 0) {
    try {
      const nlohmann::json j = nlohmann::json::parse(read_file(index));
      for (const auto& v : j.at("views")) committed.push_back(v.at("file").get<std::string>());
    } catch (const std::exception&) {
      return;
    }
  }
  std::sort(committed.begin(), committed.end());
  DIR* dir = ::opendir((folder + "/views").c_str());
  if (dir == nullptr) return;
  while (const dirent* e = ::readdir(dir)) {
    const std::string f = e->d_name;
    if (is_view_file_name(f) && !std::binary_search(committed.begin(), committed.end(), "views/" + f))
      ::unlink((folder + "/views/" + f).c_str());
  }
  ::closedir(dir);
}

// Removes the view files of generation `gen` (a save that failed before its commit).
void remove_generation(const std::string& folder, const std::string& gen) {
  DIR* dir = ::opendir((folder + "/views").c_str());
  if (dir == nullptr) return;
  while (const dirent* e = ::readdir(dir)) {
    const std::string f = e->d_name;
    if (is_view_file_name(f) && f.compare(0, 12, gen) == 0) ::unlink((folder + "/views/" + f).c_str());
  }
  ::closedir(dir);
}

float pack_rgb(const uint8_t* c) {
  const uint32_t v = (uint32_t(c[0]) << 16) | (uint32_t(c[1]) << 8) | uint32_t(c[2]);
  float f;
  std::memcpy(&f, &v, 4);
  return f;
}

}  // namespace


void write_pcd(const FrameRef& f, const std::string& path) {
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

namespace {

// dataset.json's "camera" (docs/dataset-format.md).
nlohmann::json camera_to_json(const CameraGeometry& g) {
  nlohmann::json pose = nlohmann::json::array();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) pose.push_back(g.camera_in_object.matrix()(r, c));
  return {{"source", g.source == CameraSource::kGiven ? "given" : "measured"},
          {"image_size", {g.width, g.height}},
          {"intrinsics", {{"fx", g.fx}, {"fy", g.fy}, {"cx", g.cx}, {"cy", g.cy}, {"skew", g.skew}}},
          {"reprojection_rms", g.reprojection_rms},
          {"height_above_table", g.height_above_table},
          {"pitch", g.pitch},
          {"roll", g.roll},
          {"object_distance", g.object_distance},
          {"depth_range", {g.min_depth, g.max_depth}},
          {"camera_in_object", pose}};
}

// Throws Error(kInvalidArgument) naming what is missing or out of range.
CameraGeometry camera_from_json(const nlohmann::json& j) {
  require(j.is_object(), "must be an object");
  auto member = [&](const nlohmann::json& o, const char* key) -> const nlohmann::json& {
    const auto it = o.find(key);
    require(it != o.end(), std::string("has no \"") + key + "\"");
    return *it;
  };
  auto number = [&](const nlohmann::json& o, const char* key) {
    const nlohmann::json& x = member(o, key);
    require(x.is_number(), std::string("\"") + key + "\" must be a number");
    return x.get<double>();
  };
  auto numbers = [&](const char* key, size_t n) {
    const nlohmann::json& a = member(j, key);
    require(a.is_array() && a.size() == n, std::string("\"") + key + "\" must hold " + std::to_string(n) + " numbers");
    std::vector<double> out;
    for (const auto& x : a) {
      require(x.is_number(), std::string("\"") + key + "\" must hold numbers");
      out.push_back(x.get<double>());
    }
    return out;
  };
  CameraGeometry g;
  const nlohmann::json& source = member(j, "source");
  require(source.is_string() && (source == "given" || source == "measured"), "\"source\" must be \"given\" or \"measured\"");
  g.source = source == "given" ? CameraSource::kGiven : CameraSource::kMeasured;
  const std::vector<double> size = numbers("image_size", 2);
  require(size[0] >= 1 && size[0] <= kMaxFrameSide && size[1] >= 1 && size[1] <= kMaxFrameSide &&
              size[0] == std::floor(size[0]) && size[1] == std::floor(size[1]),
          "\"image_size\" must be two whole numbers 1.." + std::to_string(kMaxFrameSide));
  g.width = uint32_t(size[0]);
  g.height = uint32_t(size[1]);
  const nlohmann::json& k = member(j, "intrinsics");
  require(k.is_object(), "\"intrinsics\" must be an object");
  g.fx = number(k, "fx");
  g.fy = number(k, "fy");
  g.cx = number(k, "cx");
  g.cy = number(k, "cy");
  g.skew = number(k, "skew");
  g.reprojection_rms = number(j, "reprojection_rms");
  g.height_above_table = number(j, "height_above_table");
  g.pitch = number(j, "pitch");
  g.roll = number(j, "roll");
  g.object_distance = number(j, "object_distance");
  const std::vector<double> depth = numbers("depth_range", 2);
  g.min_depth = depth[0];
  g.max_depth = depth[1];
  const std::vector<double> pose = numbers("camera_in_object", 16);
  g.camera_in_object.matrix() = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(pose.data());
  validate_recorded(g);
  return g;
}

// The index of `ds` (the format at the top of dataset_io.h), its views in `files`.
nlohmann::json index_json(const Dataset& ds, const std::string& gen, const std::vector<std::string>& files) {
  nlohmann::json j;
  j["format"] = "grasp-dataset";
  j["version"] = 1;
  j["generation"] = gen;
  j["frame"] = "base: right-handed, z up (normal to the table), x forward, y left; metres, radians";
  j["tool_frame"] = "z = approach (palm towards object), y = finger closing, x = y × z";
  j["classes"] = nlohmann::json::array();
  for (size_t c = 0; c < ds.class_count(); ++c) j["classes"].push_back(ds.class_name(c));
  j["views"] = nlohmann::json::array();
  for (size_t i = 0; i < ds.view_count(); ++i) {
    const ViewRecord& v = ds.view(i);
    j["views"].push_back({{"class", ds.class_name(v.class_id)}, {"alpha", v.alpha}, {"file", files.at(i)}});
  }
  if (ds.camera().source != CameraSource::kNone) j["camera"] = camera_to_json(ds.camera());
  j["demonstrations"] = nlohmann::json::array();
  for (const Demonstration& d : ds.demonstrations()) {
    nlohmann::json pose = nlohmann::json::array();
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) pose.push_back(d.pose(r, c));
    nlohmann::json rec = {{"class", ds.class_name(d.class_id)},
                          {"alpha", d.alpha},
                          {"reference", d.reference == DemoReference::kView ? "view" : "mean"},
                          {"pose", pose}};
    if (d.reference == DemoReference::kMean)
      rec["object_mean"] = {d.object_mean.x(), d.object_mean.y(), d.object_mean.z()};
    j["demonstrations"].push_back(std::move(rec));
  }
  return j;
}

// The name of view `i` of generation `gen`, as the index lists it.
std::string view_file(const std::string& gen, size_t i) {
  char name[64];
  std::snprintf(name, sizeof name, "views/%s-%06zu.pcd", gen.c_str(), i);
  return name;
}

// The teaching session's lock: folder/teach.lock, flock()ed exclusively by a TeachFolder for its
// life. Its content is the holder's pid, for the message another process gets.
const char* const kTeachLock = "teach.lock";

// The pid a teaching lock file holds (its holder wrote it), read from its start.
std::string lock_holder(int fd) {
  char pid[32] = {0};
  (void)!::pread(fd, pid, sizeof pid - 1, 0);
  return pid;
}

// Fails with kIo when a teaching session (of any process, this one's included) holds `folder`:
// a save there would replace the dataset under it.
void refuse_if_taught(const std::string& folder) {
  const std::string path = folder + "/" + kTeachLock;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return;  // never taught here
  const bool held = ::flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  const std::string holder = held ? lock_holder(fd) : "";
  ::close(fd);
  if (held)
    fail(Status::kIo, folder + " is being taught (grasp teach or grasp_ros_teach, pid " + holder +
                          "): its dataset is saved by that session; stop it first");
}

}  // namespace

void save_dataset(const Dataset& ds, const std::string& folder) {
  require(!folder.empty(), "dataset folder is empty");
  make_folder(folder);
  make_folder(folder + "/views");
  const FolderLock lock(folder);
  refuse_if_taught(folder);
  remove_leftovers(folder);
  // The previous generation, removed once the new one is in place.
  const std::string gen = generation_token();
  std::vector<std::string> files;
  try {
    for (size_t i = 0; i < ds.view_count(); ++i) {
      files.push_back(view_file(gen, i));
      write_pcd(ds.view(i).frame.view(), folder + "/" + files.back());
    }
    write_file_atomically(folder + "/dataset.json", index_json(ds, gen, files).dump(1) + "\n");  // the commit point
  } catch (...) {
    remove_generation(folder, gen);  // a failed save (a full disk) leaves the previous dataset only
    throw;
  }

  // Remove files of other generations (the previous dataset, and leftovers of crashed writes).
  const std::string prefix = gen + "-";
  if (DIR* dir = ::opendir((folder + "/views").c_str())) {
    while (dirent* e = ::readdir(dir)) {
      const std::string f = e->d_name;
      if (is_view_file_name(f) && f.rfind(prefix, 0) != 0)
        ::unlink((folder + "/views/" + f).c_str());
    }
    ::closedir(dir);
  }
}

TeachFolder::TeachFolder(const std::string& folder, Dataset& dataset) : folder_(folder), ds_(dataset) {
  require(!folder.empty(), "dataset folder is empty");
  make_folder(folder);
  make_folder(folder + "/views");
  const std::string path = folder + "/" + kTeachLock;
  lock_fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) fail(Status::kIo, "cannot open " + path + ": " + std::strerror(errno));
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    const std::string holder = lock_holder(lock_fd_);
    ::close(lock_fd_);
    fail(Status::kIo, folder + " is being taught by another session (pid " + holder +
                          "); one teaching session per dataset folder");
  }
  try {
    const std::string me = std::to_string(::getpid());
    if (::ftruncate(lock_fd_, 0) != 0 || ::pwrite(lock_fd_, me.data(), me.size(), 0) != ssize_t(me.size()))
      fail(Status::kIo, "cannot write " + path + ": " + std::strerror(errno));
    struct stat st;
    Dataset read;
    if (::stat((folder + "/dataset.json").c_str(), &st) == 0) read = load_dataset(folder, &files_);
    ds_ = std::move(read);
    const FolderLock lock(folder);
    remove_leftovers(folder);
  } catch (...) {
    ::close(lock_fd_);
    throw;
  }
}

TeachFolder::~TeachFolder() { ::close(lock_fd_); }  // releases the teaching lock

void TeachFolder::commit() {
  const FolderLock lock(folder_);
  write_file_atomically(folder_ + "/dataset.json", index_json(ds_, generation_token(), files_).dump(1) + "\n");
}

uint32_t TeachFolder::add_view(std::string_view class_name, double alpha, const FrameRef& frame) {
  const uint32_t index = ds_.add_view(class_name, alpha, frame);
  const std::string file = view_file(generation_token(), index);
  try {
    write_pcd(frame, folder_ + "/" + file);
    files_.push_back(file);
    try {
      commit();
    } catch (...) {
      files_.pop_back();
      ::unlink((folder_ + "/" + file).c_str());
      throw;
    }
  } catch (...) {
    ds_.remove_last_view();
    throw;
  }
  return index;
}

int TeachFolder::current_view() const { return int(ds_.view_count()) - 1; }

uint32_t TeachFolder::add_demonstration(const Eigen::Matrix4d& pose) {
  require(current_view() >= 0, "capture a view before recording a demonstration");
  const ViewRecord& v = ds_.view(size_t(current_view()));
  const uint32_t index =
      ds_.add_demonstration(ds_.class_name(v.class_id), v.alpha, pose, DemoReference::kView, Eigen::Vector3d::Zero());
  try {
    commit();
  } catch (...) {
    ds_.remove_last_demonstration();
    throw;
  }
  return index;
}

bool TeachFolder::of_view(const Demonstration& d, size_t view) const {
  const ViewRecord& v = ds_.view(view);
  return d.class_id == v.class_id && d.alpha == v.alpha;
}

std::vector<uint32_t> TeachFolder::demonstrations_per_view() const {
  std::vector<uint32_t> n(ds_.view_count(), 0);
  for (const Demonstration& d : ds_.demonstrations())
    for (size_t i = 0; i < n.size(); ++i)
      if (of_view(d, i)) {
        ++n[i];
        break;
      }
  return n;
}

TeachFolder::Undone TeachFolder::undo() {
  const int view = current_view();
  if (view < 0) return Undone::kNothing;
  if (ds_.demonstration_count() > 0 && of_view(ds_.demonstrations().back(), size_t(view))) {
    const Demonstration d = ds_.demonstrations().back();
    const std::string cls = ds_.class_name(d.class_id);
    ds_.remove_last_demonstration();
    try {
      commit();
    } catch (...) {
      ds_.add_demonstration(cls, d.alpha, d.pose, d.reference, d.object_mean);
      throw;
    }
    return Undone::kDemonstration;
  }
  // The view has no demonstration: the view itself. Its frame is kept until the index no
  // longer lists it, then its file goes.
  const std::string cls = ds_.class_name(ds_.view(size_t(view)).class_id);
  const double alpha = ds_.view(size_t(view)).alpha;
  Frame frame = ds_.view(size_t(view)).frame;
  const std::string file = files_.back();
  ds_.remove_last_view();
  files_.pop_back();
  try {
    commit();
  } catch (...) {
    ds_.add_view(cls, alpha, std::move(frame));
    files_.push_back(file);
    throw;
  }
  ::unlink((folder_ + "/" + file).c_str());
  return Undone::kView;
}

Dataset load_dataset(const std::string& folder, std::vector<std::string>* files) {
  require(!folder.empty(), "dataset folder is empty");
  const std::string index = folder + "/dataset.json";
  nlohmann::json j;
  try {
    j = json::parse_strict(read_file(index));
  } catch (const nlohmann::json::exception& e) {
    fail(Status::kCorrupt, index + ": " + e.what());
  } catch (const json::DuplicateKey& e) {
    fail(Status::kCorrupt, index + ": " + e.what());
  }
  auto corrupt = [&](const std::string& why) { fail(Status::kCorrupt, index + ": " + why); };
  if (!j.is_object() || !j["format"].is_string() || j["format"].get<std::string>() != "grasp-dataset")
    corrupt("not a grasp dataset index (no \"format\": \"grasp-dataset\")");
  if (!j["version"].is_number_unsigned()) corrupt("no format version");
  if (j["version"].get<uint64_t>() > 1)
    fail(Status::kVersion, index + ": dataset format " + j["version"].dump() + " is newer than this library's 1");
  if (!j["views"].is_array() || !j["demonstrations"].is_array()) corrupt("views or demonstrations missing");
  // A member of a JSON object, or null when absent (operator[] on a const object must not be
  // given a missing key).
  static const nlohmann::json kAbsent;
  auto field = [](const nlohmann::json& o, const char* key) -> const nlohmann::json& {
    const auto it = o.find(key);
    return it == o.end() ? kAbsent : *it;
  };
  Dataset ds;
  try {
    // The classes, in their order (docs/dataset-format.md): every record's class must be one of
    // them and each of them some record's. Without the list, classes are numbered in order of
    // first appearance.
    const nlohmann::json& classes = field(j, "classes");
    const bool declared = !classes.is_null();
    if (declared) {
      if (!classes.is_array()) corrupt("\"classes\" must be an array of class names");
      if (classes.size() > kMaxClasses)
        corrupt("\"classes\" lists " + std::to_string(classes.size()) + " classes, more than the " +
                std::to_string(kMaxClasses) + " a dataset may have");
      for (size_t c = 0; c < classes.size(); ++c) {
        if (!classes[c].is_string()) corrupt("classes[" + std::to_string(c) + "] is not a string");
        const std::string& name = classes[c].get_ref<const std::string&>();
        if (ds.find_class(name) >= 0) corrupt("\"classes\" lists '" + name + "' twice");
        try {
          ds.add_class(name);
        } catch (const Error& e) {
          corrupt("classes[" + std::to_string(c) + "]: " + e.what());
        }
      }
    }
    std::vector<bool> used(ds.class_count(), false);
    auto known_class = [&](const nlohmann::json& name, const std::string& where) {
      const std::string& n = name.get_ref<const std::string&>();
      if (!declared) return n;
      const int id = ds.find_class(n);
      if (id < 0) corrupt(where + ": class '" + n + "' is not in \"classes\"");
      used[size_t(id)] = true;
      return n;
    };
    if (const nlohmann::json& camera = field(j, "camera"); !camera.is_null()) {
      try {
        ds.set_camera(camera_from_json(camera));
      } catch (const Error& e) {
        corrupt(std::string("\"camera\": ") + e.what());
      }
    }
    size_t vi = 0;
    for (const auto& v : j["views"]) {
      const std::string where = "view " + std::to_string(vi++);
      if (!v.is_object() || !field(v, "class").is_string() || !field(v, "alpha").is_number() || !field(v, "file").is_string())
        corrupt(where + " needs class, alpha and file");
      const std::string file = field(v, "file").get<std::string>();
      if (file.find("..") != std::string::npos || file.empty() || file[0] == '/')
        corrupt(where + ": file " + file + " is outside the dataset");
      const std::string name = known_class(field(v, "class"), where);
      ds.add_view(name, field(v, "alpha").get<double>(), read_pcd(folder + "/" + file, Coords::kBase));
      if (files) files->push_back(file);
    }
    size_t k = 0;
    for (const auto& d : j["demonstrations"]) {
      const std::string where = index + ": demonstration " + std::to_string(k++);
      if (!d.is_object() || !field(d, "class").is_string() || !field(d, "alpha").is_number() || !field(d, "reference").is_string() ||
          !field(d, "pose").is_array() || field(d, "pose").size() != 16)
        fail(Status::kCorrupt, where + " needs class, alpha, reference and a 16-number pose");
      Eigen::Matrix4d pose;
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) {
          const auto& x = field(d, "pose")[size_t(r * 4 + c)];
          if (!x.is_number()) fail(Status::kCorrupt, where + ": pose entries must be numbers");
          pose(r, c) = x.get<double>();
        }
      const std::string ref_name = field(d, "reference").get<std::string>();
      DemoReference ref = DemoReference::kView;
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      if (ref_name == "mean") {
        ref = DemoReference::kMean;
        const auto& m = field(d, "object_mean");
        if (!m.is_array() || m.size() != 3 || !m[0].is_number() || !m[1].is_number() || !m[2].is_number())
          fail(Status::kCorrupt, where + ": reference \"mean\" needs object_mean [x, y, z]");
        mean = Eigen::Vector3d(m[0].get<double>(), m[1].get<double>(), m[2].get<double>());
      } else if (ref_name != "view") {
        fail(Status::kCorrupt, where + ": reference must be \"view\" or \"mean\"");
      }
      const std::string name = known_class(field(d, "class"), "demonstration " + std::to_string(k - 1));
      try {
        ds.add_demonstration(name, field(d, "alpha").get<double>(), pose, ref, mean);
      } catch (const Error& e) {
        fail(Status::kCorrupt, where + ": " + e.what());
      }
    }
    for (size_t c = 0; c < used.size(); ++c)
      if (!used[c]) corrupt("class '" + ds.class_name(c) + "' of \"classes\" has no view or demonstration");
  } catch (const nlohmann::json::exception& e) {
    fail(Status::kCorrupt, index + ": malformed index: " + e.what());
  } catch (const Error& e) {
    // A value the dataset refuses (bad pose, long name) is a corrupt file here.
    if (e.status() == Status::kInvalidArgument) fail(Status::kCorrupt, folder + ": " + e.what());
    throw;
  }
  return ds;
}

}  // namespace grasp
