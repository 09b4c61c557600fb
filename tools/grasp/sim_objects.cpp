#include "sim_objects.h"

#include <sys/stat.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>

#include "cli.h"

namespace cli {

SimObject builtin_object(const std::string& name) {
  grasp_sim_object* o = nullptr;
  check(grasp_sim_object_create_builtin(&o, name.c_str()), "no built-in object \"" + name + "\"");
  return SimObject(o);
}

SimObject mesh_object(const std::string& path, const std::string& name, bool stand_up) {
  const double identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  const double up[16] = {1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1};  // +90° about x
  grasp_sim_object* o = nullptr;
  check(grasp_sim_object_load(&o, path.c_str(), name.c_str(), stand_up ? up : identity, GRASP_SIM_LOAD_RECENTER),
        "cannot load mesh " + path);
  return SimObject(o);
}

std::vector<std::string> builtin_names(const std::string& set) {
  uint32_t n = 0;
  check(grasp_sim_builtin_count(&n), "built-in objects");
  std::vector<std::string> out;
  for (uint32_t i = 0; i < n; ++i) {
    grasp_sim_builtin_info info = GRASP_SIM_BUILTIN_INFO_INIT;
    check(grasp_sim_builtin_info_get(i, &info), "built-in objects");
    if ((set == "training") == (info.set == GRASP_SIM_SET_TRAINING)) out.push_back(info.name);
  }
  return out;
}

std::vector<std::string> split_list(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream ss(list);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

std::vector<std::string> object_names(const std::vector<SimObject>& objects) {
  std::vector<std::string> out;
  for (const auto& o : objects) {
    const char* n = nullptr;
    check(grasp_sim_object_name(o.get(), &n), "object name");
    out.push_back(n);
  }
  return out;
}

namespace {

// A mesh file named on the command line is stood up as a folder's is (sim.h,
// grasp_sim_mesh_folder): the YCB drill's scan lies on its side.
bool stands_up(const std::string& name) { return name.find("power_drill") != std::string::npos; }

bool is_file(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

// The last path component of `path` without its extension, and the folders above it.
std::vector<std::string> components(const std::string& path) {
  std::vector<std::string> out;
  std::stringstream ss(path);
  for (std::string c; std::getline(ss, c, '/');)
    if (!c.empty() && c != ".") out.push_back(c);
  return out;
}

std::string without_extension(const std::string& base) {
  const size_t dot = base.find_last_of('.');
  return dot == std::string::npos || dot == 0 ? base : base.substr(0, dot);
}

}  // namespace

std::string mesh_name(const std::string& path) {
  std::string full = path;  // absolute where it resolves, so that ./textured.obj has folders
  if (char* r = ::realpath(path.c_str(), nullptr)) {
    full = r;
    std::free(r);
  }
  const std::vector<std::string> c = components(full);
  if (c.empty()) return path;
  static const std::set<std::string> generic = {"textured", "nontextured", "model", "mesh"};
  static const std::set<std::string> scan_folders = {"google_16k", "google_64k", "google_512k", "poisson", "tsdf"};
  const std::string stem = without_extension(c.back());
  if (!generic.count(stem) || c.size() < 2) return stem;
  size_t i = c.size() - 2;
  if (scan_folders.count(c[i]) && i > 0) --i;
  return c[i] == ".." ? stem : c[i];
}

std::vector<SimObject> objects_from_list(const std::string& list) {
  std::vector<SimObject> out;
  if (list == "builtin" || list == "training" || list == "novel") {
    for (const auto& n : builtin_names(list == "novel" ? "novel" : "training")) out.push_back(builtin_object(n));
    return out;
  }
  // name → (explicitly given, the item that gave it)
  std::map<std::string, std::pair<bool, std::string>> seen;
  for (const std::string& item : split_list(list)) {
    const size_t eq = item.find('=');
    const bool named = eq != std::string::npos;
    const std::string path = named ? item.substr(eq + 1) : item;
    if (named && (eq == 0 || path.empty())) throw UsageError("--objects: \"" + item + "\" is not NAME=PATH");
    const bool file = is_file(path);
    if (!file && (named || path.find('/') != std::string::npos))
      throw UsageError("--objects: no mesh file " + path + (named ? " (in \"" + item + "\")" : ""));
    const std::string name = named ? item.substr(0, eq) : file ? mesh_name(path) : path;
    const auto it = seen.find(name);
    if (it != seen.end() && !(named && it->second.first))
      throw UsageError("--objects: \"" + it->second.second + "\" and \"" + item + "\" would both be named \"" + name +
                       "\" (one class); name them with NAME=PATH, or give both NAME=PATH with one NAME to make "
                       "them one class on purpose");
    seen[name] = {named, item};
    if (file) out.push_back(mesh_object(path, name, stands_up(name)));
    else out.push_back(builtin_object(path));
  }
  if (out.empty()) throw UsageError("--objects lists no object");
  return out;
}

std::vector<SimObject> objects_from_mesh_dir(const std::string& dir, const std::string& select) {
  grasp_sim_mesh_folder* raw = nullptr;
  check(grasp_sim_mesh_folder_open(&raw, dir.c_str()), "mesh folder " + dir);
  const std::unique_ptr<grasp_sim_mesh_folder, void (*)(grasp_sim_mesh_folder*)> folder(raw, grasp_sim_mesh_folder_close);
  uint32_t n = 0;
  check(grasp_sim_mesh_folder_count(folder.get(), &n), "mesh folder " + dir);
  std::vector<std::string> order, chosen;
  for (uint32_t i = 0; i < n; ++i) {
    const char* name = nullptr;
    check(grasp_sim_mesh_folder_name(folder.get(), i, &name), "mesh folder " + dir);
    order.push_back(name);
  }
  if (!select.empty()) {
    std::string available;
    for (const auto& name : order) available += (available.empty() ? "" : ", ") + name;
    for (const auto& name : split_list(select)) {
      if (std::find(order.begin(), order.end(), name) == order.end())
        throw UsageError("no mesh \"" + name + "\" in " + dir + "; there are: " + available);
      if (std::find(chosen.begin(), chosen.end(), name) != chosen.end()) throw UsageError("\"" + name + "\" is named twice");
      chosen.push_back(name);
    }
    if (chosen.empty()) throw UsageError("the list of meshes to take from " + dir + " is empty");
    order = chosen;
  }
  std::vector<SimObject> out;
  for (const auto& name : order) {
    grasp_sim_object* o = nullptr;
    check(grasp_sim_mesh_folder_load(folder.get(), name.c_str(), &o), "cannot load mesh " + name + " of " + dir);
    out.push_back(SimObject(o));
  }
  return out;
}

}  // namespace cli
