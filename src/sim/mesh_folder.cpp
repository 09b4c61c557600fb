#include "sim/mesh_folder.h"

#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>

#include "core/dataset.h"
#include "core/error.h"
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

// DIR/masses.csv as name → kg (empty when there is no such file).
std::map<std::string, double> read_masses(const std::string& dir) {
  std::map<std::string, double> out;
  const std::string path = dir + "/masses.csv";
  if (!is_file(path)) return out;
  std::ifstream in(path);
  if (!in) fail(Status::kIo, "cannot read " + path);
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#' || line.rfind("name,", 0) == 0) continue;
    const size_t comma = line.find(',');
    char* end = nullptr;
    const std::string value = comma == std::string::npos ? "" : line.substr(comma + 1);
    const double kg = value.empty() ? -1 : std::strtod(value.c_str(), &end);
    if (comma == 0 || comma == std::string::npos || !end || *end != '\0' || !(kg >= 0 && kg <= 1000))
      fail(Status::kIo, path + ":" + std::to_string(line_no) +
                            ": not \"name,mass_kg\" with a mass in [0, 1000] kg: \"" + line + "\"");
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
