#include "sim/mesh_io.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/DefaultIOSystem.h>
#include <assimp/Importer.hpp>
#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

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
// on a header whose element count is not a number or that never ends (a 60-byte file would
// hang the host). The header must end (end_header) within its first 64 KiB, and every element line
// be "element NAME COUNT" with COUNT a decimal number. Files not starting "ply" are not PLY.
void check_ply_header(const std::string& path) {
  FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) fail(Status::kIo, "cannot read mesh \"" + path + "\": " + std::strerror(errno));
  std::string head(64 * 1024, '\0');
  head.resize(std::fread(&head[0], 1, head.size(), f));
  std::fclose(f);
  if (head.compare(0, 3, "ply") != 0 || (head.size() > 3 && head[3] != '\n' && head[3] != '\r')) return;
  const auto refuse = [&](const std::string& why) { fail(Status::kIo, "cannot read mesh \"" + path + "\": " + why); };
  for (size_t start = 0;;) {
    const size_t stop = head.find('\n', start);
    if (stop == std::string::npos) refuse("its PLY header has no end_header within 64 KiB");
    std::string line = head.substr(start, stop - start);
    start = stop + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line == "end_header") return;
    if (line.rfind("element ", 0) == 0) {
      const size_t space = line.find_last_of(' ');
      const std::string count = line.substr(space + 1);
      if (space <= 8 || count.empty() || count.size() > 18 || count.find_first_not_of("0123456789") != std::string::npos)
        refuse("its PLY header's element line does not end in a count");
    }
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
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_RemoveComponent |
                aiProcess_SortByPType);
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
