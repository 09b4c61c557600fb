// Objects for the simulator from a command line: built-in names, mesh files, a folder of YCB
// scans. Shared by `grasp simulate` and `grasp demo`.
#pragma once

#include <grasp/sim.h>

#include <memory>
#include <string>
#include <vector>

namespace cli {

struct SimObjectDeleter {
  void operator()(grasp_sim_object* o) const { grasp_sim_object_destroy(o); }
};
using SimObject = std::unique_ptr<grasp_sim_object, SimObjectDeleter>;

// A built-in object by name (grasp_sim_builtin_info lists them).
SimObject builtin_object(const std::string& name);

// A mesh file (OBJ, PLY, STL, ...), rested on the table; `stand_up` rotates it +90° about x
// first (the YCB drill lies on its side).
SimObject mesh_object(const std::string& path, const std::string& name, bool stand_up = false);

// The built-in objects of one set: "training" (the paper's six) or "novel" (its eight).
std::vector<std::string> builtin_names(const std::string& set);

// "builtin" → the six training objects; otherwise a comma-separated list of built-in names
// and mesh paths.
std::vector<SimObject> objects_from_list(const std::string& list);

// Every <DIR>/<name>/textured.obj (or <DIR>/<name>.obj|.ply|.stl): YCB's layout. Names are the
// folder names. 035_power_drill is stood up.
std::vector<SimObject> objects_from_mesh_dir(const std::string& dir);

}  // namespace cli
