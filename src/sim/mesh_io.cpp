#include "sim/mesh_io.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cstdio>
#include <memory>

#include "core/error.h"

namespace grasp::sim {
namespace {

void collect(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent, TriangleMesh& out,
             const Rgb& color) {
  const aiMatrix4x4 t = parent * node->mTransformation;
  for (unsigned i = 0; i < node->mNumMeshes; ++i) {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[i]];
    const uint32_t base = static_cast<uint32_t>(out.vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = t * mesh->mVertices[v];
      out.vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines after triangulation
      out.triangles.push_back({base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
      out.colors.push_back(color);
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) collect(scene, node->mChildren[c], t, out, color);
}

}  // namespace

TriangleMesh load_mesh(const std::string& path, const MeshLoadOptions& options) {
  require(std::abs(options.correction.linear().determinant()) > 1e-12,
          "the mesh pose correction is not invertible");
  Assimp::Importer importer;
  // Drop normals/UVs/materials we do not use; keep the file's vertices as they are otherwise.
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, aiComponent_NORMALS | aiComponent_TEXCOORDS |
                                                          aiComponent_COLORS | aiComponent_MATERIALS);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_RemoveComponent |
                aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr)
    fail(Status::kIo, "cannot read mesh \"" + path + "\": " + importer.GetErrorString());
  TriangleMesh mesh;
  collect(scene, scene->mRootNode, aiMatrix4x4(), mesh, options.color);
  if (mesh.empty()) fail(Status::kIo, "mesh \"" + path + "\" holds no triangles");
  for (auto& v : mesh.vertices) v = options.correction * v;
  if (options.recenter) {
    const Eigen::AlignedBox3d b = mesh.bounds();
    const Eigen::Vector3d shift(-b.center().x(), -b.center().y(), -b.min().z());
    for (auto& v : mesh.vertices) v += shift;
  }
  return mesh;
}

void save_obj(const TriangleMesh& mesh, const std::string& path) {
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "w"), &std::fclose);
  if (!f) fail(Status::kIo, "cannot open \"" + path + "\" for writing");
  std::fprintf(f.get(), "# written by grasp_sim: %zu vertices, %zu triangles, metres\n", mesh.vertices.size(),
               mesh.triangles.size());
  for (const auto& v : mesh.vertices) std::fprintf(f.get(), "v %.9g %.9g %.9g\n", v.x(), v.y(), v.z());
  for (const auto& t : mesh.triangles) std::fprintf(f.get(), "f %u %u %u\n", t[0] + 1, t[1] + 1, t[2] + 1);
  if (std::ferror(f.get())) fail(Status::kIo, "cannot write \"" + path + "\"");
  FILE* raw = f.release();
  if (std::fclose(raw) != 0) fail(Status::kIo, "cannot write \"" + path + "\"");
}

}  // namespace grasp::sim
