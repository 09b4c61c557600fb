#include "sim_objects.h"

#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>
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

namespace {
bool is_file(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}
std::string stem(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  const size_t dot = base.find_last_of('.');
  return dot == std::string::npos ? base : base.substr(0, dot);
}
}  // namespace

std::vector<SimObject> objects_from_list(const std::string& list) {
  std::vector<SimObject> out;
  if (list == "builtin" || list == "training") {
    for (const auto& n : builtin_names("training")) out.push_back(builtin_object(n));
    return out;
  }
  if (list == "novel") {
    for (const auto& n : builtin_names("novel")) out.push_back(builtin_object(n));
    return out;
  }
  std::stringstream ss(list);
  for (std::string item; std::getline(ss, item, ',');) {
    if (item.empty()) continue;
    if (is_file(item)) out.push_back(mesh_object(item, stem(item)));
    else out.push_back(builtin_object(item));
  }
  if (out.empty()) throw UsageError("--objects lists no object");
  return out;
}

std::vector<SimObject> objects_from_mesh_dir(const std::string& dir) {
  std::vector<std::string> names;
  DIR* d = ::opendir(dir.c_str());
  if (!d) throw Failure("cannot read folder " + dir);
  while (dirent* e = ::readdir(d)) {
    const std::string n = e->d_name;
    if (n[0] != '.') names.push_back(n);
  }
  ::closedir(d);
  std::sort(names.begin(), names.end());
  std::vector<SimObject> out;
  for (const auto& n : names) {
    const std::string scan = dir + "/" + n + "/textured.obj";
    if (is_file(scan)) {
      out.push_back(mesh_object(scan, n, n.find("power_drill") != std::string::npos));
    } else if (is_file(dir + "/" + n)) {
      const std::string ext = n.size() > 4 ? n.substr(n.size() - 4) : "";
      if (ext == ".obj" || ext == ".ply" || ext == ".stl") out.push_back(mesh_object(dir + "/" + n, stem(n)));
    }
  }
  if (out.empty()) throw Failure("no meshes (NAME/textured.obj, *.obj, *.ply, *.stl) in " + dir);
  return out;
}

}  // namespace cli
