#include "sim/mesh_io.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/DefaultIOSystem.h>
#include <assimp/Importer.hpp>
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"

namespace grasp::sim {
namespace {

// Assimp opens files through this: the mesh file itself and nothing else. An OBJ's `mtllib`
// (which may name any path, ../../etc/passwd) is then not found — the importer goes on without
// materials, which the simulator does not use — and no other file is ever read.
class OnlyTheMeshFile final : public Assimp::DefaultIOSystem {
 public:
  explicit OnlyTheMeshFile(std::string path) : path_(std::move(path)) {}
  bool Exists(const char* file) const override { return file && path_ == file && DefaultIOSystem::Exists(file); }
  Assimp::IOStream* Open(const char* file, const char* mode) override {
    if (!file || path_ != file || !mode || mode[0] != 'r') return nullptr;
    return DefaultIOSystem::Open(file, mode);
  }

 private:
  std::string path_;
};

// The importer's error, as a message may quote it: at most 160 bytes, control characters as
// '?' (a parse error can carry the offending text, a line of the file).
std::string sanitized(const char* error) {
  std::string e = error ? std::string(error).substr(0, 160) : std::string();
  for (char& c : e)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  return e;
}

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

// A PLY file's header checked before the importer reads it: Debian's assimp 5.2 loops forever
// on headers it does not understand (an element count that is not a number, a header that never
// ends, a garbled keyword: 40-byte files hang the host). A .ply file, or any file starting with
// "ply", must open with the PLY header grammar, line by line, within its first 64 KiB: "ply",
// "format ascii|binary_little_endian|binary_big_endian 1.0", then "comment ...", "obj_info ...",
// "element NAME COUNT" (COUNT decimal), "property TYPE NAME", "property list TYPE TYPE NAME",
// up to "end_header".
void check_ply_header(const std::string& path) {
  FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) fail(Status::kIo, "cannot read mesh \"" + path + "\": " + std::strerror(errno));
  std::string head(64 * 1024, '\0');
  head.resize(std::fread(&head[0], 1, head.size(), f));
  std::fclose(f);
  const bool ply_name = path.size() >= 4 && (path.compare(path.size() - 4, 4, ".ply") == 0 ||
                                             path.compare(path.size() - 4, 4, ".PLY") == 0);
  if (!ply_name && head.compare(0, 3, "ply") != 0) return;
  const auto refuse = [&](const std::string& why) { fail(Status::kIo, "cannot read mesh \"" + path + "\": " + why); };
  static const std::set<std::string> kTypes = {"char",  "uchar", "short",   "ushort",  "int",     "uint",
                                               "float", "double", "int8",   "uint8",   "int16",   "uint16",
                                               "int32", "uint32", "float32", "float64"};
  const auto word = [](const std::string& w) {
    return !w.empty() && std::all_of(w.begin(), w.end(), [](char c) { return std::isgraph(static_cast<unsigned char>(c)); });
  };
  for (size_t start = 0, n = 0;; ++n) {
    const size_t stop = head.find('\n', start);
    if (stop == std::string::npos) refuse("its PLY header has no end_header within 64 KiB");
    std::string line = head.substr(start, stop - start);
    start = stop + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream in(line);
    std::vector<std::string> w;
    for (std::string t; in >> t;) w.push_back(t);
    bool ok = false;
    if (n == 0) ok = line == "ply";
    else if (n == 1)
      ok = w.size() == 3 && w[0] == "format" && w[2] == "1.0" &&
           (w[1] == "ascii" || w[1] == "binary_little_endian" || w[1] == "binary_big_endian");
    else if (line == "end_header") return;
    else if (!w.empty() && (w[0] == "comment" || w[0] == "obj_info")) ok = true;
    else if (w.size() == 3 && w[0] == "element")
      ok = word(w[1]) && w[2].size() <= 18 && w[2].find_first_not_of("0123456789") == std::string::npos;
    else if (w.size() == 3 && w[0] == "property") ok = kTypes.count(w[1]) && word(w[2]);
    else if (w.size() == 5 && w[0] == "property" && w[1] == "list") ok = kTypes.count(w[2]) && kTypes.count(w[3]) && word(w[4]);
    if (!ok) refuse("its PLY header's line " + std::to_string(n + 1) + " is not PLY header syntax");
  }
}

}  // namespace

TriangleMesh load_mesh(const std::string& path, const MeshLoadOptions& options) {
  require(std::abs(options.correction.linear().determinant()) > 1e-12,
          "the mesh pose correction is not invertible");
  // A regular file only: a FIFO would block the importer's open, a device never end.
  struct stat st;
  if (::stat(path.c_str(), &st) != 0)
    fail(Status::kIo, "cannot read mesh \"" + path + "\": " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) fail(Status::kIo, "cannot read mesh \"" + path + "\": not a regular file");
  check_ply_header(path);
  Assimp::Importer importer;
  importer.SetIOHandler(new OnlyTheMeshFile(path));  // the importer owns it
  // Drop normals/UVs/materials we do not use; keep the file's vertices as they are otherwise.
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, aiComponent_NORMALS | aiComponent_TEXCOORDS |
                                                          aiComponent_COLORS | aiComponent_MATERIALS);
  // Read and validated first, post-processed after: assimp's post-processing steps assert (and
  // abort the host) on scenes its importers build from malformed files — a face indexing past
  // the vertices (refused by the validation), a face of no vertices (refused here), a mesh whose
  // primitive types claim polygons it does not have (Triangulate's assert: recomputed here from
  // the faces themselves).
  const aiScene* scene = importer.ReadFile(path, aiProcess_ValidateDataStructure);
  if (scene == nullptr || scene->mRootNode == nullptr)
    fail(Status::kIo, "cannot read mesh \"" + path + "\": " + sanitized(importer.GetErrorString()));
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    aiMesh* mesh = scene->mMeshes[m];
    unsigned types = 0;
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const unsigned n = mesh->mFaces[f].mNumIndices;
      if (n == 0) fail(Status::kIo, "cannot read mesh \"" + path + "\": face " + std::to_string(f) + " has no vertices");
      types |= n == 1 ? aiPrimitiveType_POINT : n == 2 ? aiPrimitiveType_LINE : n == 3 ? aiPrimitiveType_TRIANGLE
                                                                                    : aiPrimitiveType_POLYGON;
    }
    mesh->mPrimitiveTypes = types;
  }
  scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                       aiProcess_RemoveComponent | aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr)
    fail(Status::kIo, "cannot read mesh \"" + path + "\": " + sanitized(importer.GetErrorString()));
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
