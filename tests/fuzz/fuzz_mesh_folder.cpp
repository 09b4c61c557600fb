// Fuzz target: the simulator's mesh folder (assimp's OBJ, PLY and STL readers behind it, and
// masses.csv), through the C ABI: the input's first byte picks the format, the rest up to a
// kSeparator line is the mesh file, what follows it masses.csv; grasp_sim_mesh_folder_open and
// load. Every failure is a documented status; an OBJ's mtllib is never followed.
#include <grasp/sim.h>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string folder = [] {
    const std::string f = grasp_fuzz::scratch_folder() + "/meshes";
    ::mkdir(f.c_str(), 0700);
    return f;
  }();
  if (size == 0) return 0;
  static const char* const kExtensions[] = {"obj", "ply", "stl"};
  const char* extension = kExtensions[data[0] % 3];
  const std::vector<std::string> parts = grasp_fuzz::split_parts(data + 1, size - 1);
  for (const char* e : kExtensions) std::remove((folder + "/object." + e).c_str());
  grasp_fuzz::write_file(folder + "/object." + extension, parts[0].data(), parts[0].size());
  const std::string masses = folder + "/masses.csv";
  std::remove(masses.c_str());
  if (parts.size() > 1) grasp_fuzz::write_file(masses, parts[1].data(), parts[1].size());

  grasp_sim_mesh_folder* meshes = nullptr;
  const int rc = grasp_sim_mesh_folder_open(&meshes, folder.c_str());
  grasp_fuzz::check_status(rc, "grasp_sim_mesh_folder_open");
  if (rc != GRASP_OK) return 0;
  grasp_sim_object* object = nullptr;
  const int lrc = grasp_sim_mesh_folder_load(meshes, "object", &object);
  grasp_fuzz::check_status(lrc, "grasp_sim_mesh_folder_load");
  grasp_sim_object_destroy(object);
  grasp_sim_mesh_folder_close(meshes);
  return 0;
}
