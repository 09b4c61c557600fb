// A folder of meshes as the simulator reads one (`grasp simulate|demo --mesh-dir`, the C ABI's
// grasp_sim_mesh_folder_*, Python's grasp.sim.mesh_folder, grasp.sweep's `mesh_dir`): one
// object per mesh, named by its file or YCB folder, with the masses the folder lists.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sim/object.h"

namespace grasp::sim {

struct MeshFolderEntry {
  std::string name;       // the class name: NAME of DIR/NAME/textured.obj or DIR/NAME.obj
  std::string path;       // the mesh file
  bool stand_up = false;  // rotated +90° about x before resting (the YCB drill lies on its side)
  double mass = 0;        // kg from DIR/masses.csv; 0: not listed
};

// The meshes of `dir`, in name order: every DIR/NAME/textured.obj (or
// DIR/NAME/google_16k/textured.obj, a YCB scan as downloaded) and DIR/NAME.obj|.ply|.stl.
// Meshes named *power_drill* are stood up. DIR/masses.csv ("name,mass_kg" lines; '#' comments
// and a "name,..." header skipped) gives the objects it names their masses.
// Throws Error(kIo) when the folder cannot be read or listed, holds no mesh, two meshes of
// one name or a name longer than kMaxNameLength, or has a masses.csv line it cannot read
// (naming the file and line) or one naming no mesh of the folder.
std::vector<MeshFolderEntry> read_mesh_folder(const std::string& dir);

// The entry of `name`; Error(kInvalidArgument) listing the folder's names when there is none.
const MeshFolderEntry& find_mesh(const std::vector<MeshFolderEntry>& folder, const std::string& name,
                                 const std::string& dir);

// The entry's object: its mesh loaded (stood up if it says so), rested on z = 0 with its
// footprint centred, generic grasp hints, its mass. Throws Error(kIo) for an unreadable mesh.
std::shared_ptr<ObjectModel> load_mesh_entry(const MeshFolderEntry& entry);

}  // namespace grasp::sim
