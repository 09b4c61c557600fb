#include "sim/mesh_folder.h"

#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>

#include "core/dataset.h"
#include "core/error.h"
#include "core/file_io.h"
#include "sim/mesh_io.h"

namespace grasp::sim {

namespace {

bool is_file(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

bool stands_up(const std::string& name) { return name.find("power_drill") != std::string::npos; }

// The mesh of YCB folder DIR/NAME: textured.obj, or the 16k scan's; "" when neither is there.
std::string ycb_scan(const std::string& folder) {
  for (const char* rel : {"/textured.obj", "/google_16k/textured.obj"})
    if (is_file(folder + rel)) return folder + rel;
  return "";
}

// The masses a masses.csv may give, kg: a tenth of a gram to a tonne.
constexpr double kMinMass = 1e-4, kMaxMass = 1000;
// The largest masses.csv read: one line per mesh of a large folder.
constexpr uint64_t kMaxMassesBytes = uint64_t(1) << 20;

// `line` as a message quotes it: at most 80 bytes, control characters shown as '?'.
std::string quoted(const std::string& line) {
  std::string q = line.substr(0, 80);
  for (char& c : q)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  return "\"" + q + (line.size() > 80 ? "...\" (" + std::to_string(line.size()) + " bytes)" : "\"");
}

// DIR/masses.csv as name → kg (empty when there is no such file). Anything else at that path
// (a FIFO, a device, a folder) is refused, as is a mass that is not a plain decimal number of
// kilograms in [kMinMass, kMaxMass] (0 is no mass: a mesh left out weighs its volume).
std::map<std::string, double> read_masses(const std::string& dir) {
  std::map<std::string, double> out;
  const std::string path = dir + "/masses.csv";
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return out;
    fail(Status::kIo, "cannot read " + path + ": " + std::strerror(errno));
  }
  std::string text;
  try {
    text = read_file(path, kMaxMassesBytes);  // a regular file, bounded, checked before reading
  } catch (const Error& e) {
    fail(Status::kIo, e.what());
  }
  int line_no = 0;
  for (size_t start = 0; start < text.size();) {
    const size_t stop = std::min(text.find('\n', start), text.size());
    std::string line = text.substr(start, stop - start);
    start = stop + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#' || line.rfind("name,", 0) == 0) continue;
    const auto bad = [&](const std::string& why) {
      fail(Status::kIo, path + ":" + std::to_string(line_no) + ": " + why + ": " + quoted(line));
    };
    const size_t comma = line.find(',');
    if (comma == 0 || comma == std::string::npos) bad("not \"name,mass_kg\"");
    const std::string value = line.substr(comma + 1);
    // A plain decimal number: strtod alone would read "0x10" as 16 and "inf" as infinite.
    const bool decimal = !value.empty() && value.find_first_not_of("0123456789.eE+-") == std::string::npos &&
                         (std::isdigit(static_cast<unsigned char>(value[0])) || value[0] == '.');
    char* end = nullptr;
    const double kg = decimal ? std::strtod(value.c_str(), &end) : -1;
    if (!decimal || !end || *end != '\0') bad("the mass is not a decimal number of kilograms");
    if (kg == 0) bad("0 kg is no mass (leave the line out: the mesh then weighs its volume at the assumed density)");
    if (!(kg >= kMinMass && kg <= kMaxMass)) bad("the mass is outside [0.0001, 1000] kg");
    out[line.substr(0, comma)] = kg;
  }
  return out;
}

}  // namespace

std::vector<MeshFolderEntry> read_mesh_folder(const std::string& dir) {
  std::vector<std::string> names;
  const std::unique_ptr<DIR, int (*)(DIR*)> d(::opendir(dir.c_str()), ::closedir);
  if (!d) fail(Status::kIo, "cannot read folder " + dir + ": " + std::strerror(errno));
  for (;;) {
    errno = 0;  // readdir returns NULL at the end and on an error, which only errno tells apart
    const dirent* e = ::readdir(d.get());
    if (!e) {
      if (errno != 0) fail(Status::kIo, "cannot list folder " + dir + ": " + std::strerror(errno));
      break;
    }
    const std::string n = e->d_name;
    if (n[0] != '.') names.push_back(n);
  }
  std::sort(names.begin(), names.end());
  std::vector<MeshFolderEntry> out;
  for (const auto& n : names) {
    MeshFolderEntry e;
    e.path = ycb_scan(dir + "/" + n);
    e.name = n;
    if (e.path.empty() && is_file(dir + "/" + n)) {
      const std::string ext = n.size() > 4 ? n.substr(n.size() - 4) : "";
      if (ext == ".obj" || ext == ".ply" || ext == ".stl") e.path = dir + "/" + n, e.name = n.substr(0, n.size() - 4);
    }
    if (e.path.empty()) continue;
    if (e.name.size() > kMaxNameLength)
      fail(Status::kIo, "mesh name \"" + e.name + "\" in " + dir + " is longer than " +
                            std::to_string(kMaxNameLength) + " bytes (a class name)");
    for (const auto& o : out)
      if (o.name == e.name) fail(Status::kIo, "two meshes named \"" + e.name + "\" in " + dir + ": " + o.path + " and " + e.path);
    e.stand_up = stands_up(e.name);
    out.push_back(std::move(e));
  }
  if (out.empty())
    fail(Status::kIo, "no meshes (NAME/textured.obj, NAME/google_16k/textured.obj, *.obj, *.ply, *.stl) in " + dir);
  for (const auto& listed : read_masses(dir)) {
    const std::string& name = listed.first;  // (a structured binding cannot be captured in C++17)
    const auto e = std::find_if(out.begin(), out.end(), [&](const MeshFolderEntry& m) { return m.name == name; });
    if (e == out.end())  // a typo would leave that object's mass unknown without a word
      fail(Status::kIo, dir + "/masses.csv names \"" + name + "\", which is no mesh of the folder");
    e->mass = listed.second;
  }
  return out;
}

const MeshFolderEntry& find_mesh(const std::vector<MeshFolderEntry>& folder, const std::string& name,
                                 const std::string& dir) {
  std::string available;
  for (const auto& e : folder) {
    if (e.name == name) return e;
    available += (available.empty() ? "" : ", ") + e.name;
  }
  fail(Status::kInvalidArgument, "no mesh \"" + name + "\" in " + dir + "; there are: " + available);
}

std::shared_ptr<ObjectModel> load_mesh_entry(const MeshFolderEntry& entry) {
  MeshLoadOptions o;
  if (entry.stand_up) o.correction.matrix() << 1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1;  // +90° about x
  o.recenter = true;
  return with_mass(make_mesh_object(entry.name, load_mesh(entry.path, o)), entry.mass);
}

}  // namespace grasp::sim
