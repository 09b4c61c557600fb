// Reading triangle meshes (OBJ, PLY, STL, and whatever else Assimp reads) and writing OBJ.
#pragma once

#include <string>

#include "sim/mesh.h"

namespace grasp::sim {

struct MeshLoadOptions {
  // Applied to every vertex after reading, in the file's units: e.g. a rotation that stands
  // up a scan lying on its side (the YCB drill), or a scale. Must be invertible.
  Eigen::Affine3d correction = Eigen::Affine3d::Identity();
  // After the correction, translate so that the mesh rests on z = 0 with the centre of its
  // x–y bounds at the origin (the object-frame convention of object.h).
  bool recenter = true;
  Rgb color{170, 170, 170};  // colour of every triangle (textures are not read)
};

// Reads every mesh of the file's scene (node transforms applied), triangulated. Throws
// Error(kIo) when the file cannot be read or holds no triangles.
TriangleMesh load_mesh(const std::string& path, const MeshLoadOptions& options = {});

// Writes the mesh as a Wavefront OBJ (vertices and faces only). Throws Error(kIo).
void save_obj(const TriangleMesh& mesh, const std::string& path);

}  // namespace grasp::sim
