#include "mesh.hpp"

#include "arm_model.hpp"
#include "input_file.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

namespace mra::arm {

Eigen::AlignedBox3d TriangleMesh::bounds() const {
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& v : vertices) box.extend(v);
  return box;
}

namespace {

// The triangle count of a binary STL (80-byte header, uint32 count, 50 bytes per triangle) whose
// size matches it; nullopt for anything else.
std::optional<uint64_t> binary_stl_triangles(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char header[84];
  if (!in.read(header, sizeof header)) return std::nullopt;
  uint32_t count = 0;
  std::memcpy(&count, header + 80, 4);  // little-endian on every machine this builds for
  std::error_code ec;
  const uint64_t size = std::filesystem::file_size(path, ec);
  if (ec || size != 84 + uint64_t(count) * 50) return std::nullopt;
  return count;
}

}  // namespace

TriangleMesh read_mesh(const std::string& path, const Eigen::Vector3d& scale,
                       const std::string& where) {
  // Checked before assimp opens it: a FIFO would block the import forever.
  const std::string problem = input_file_problem(path);
  if (!problem.empty()) throw ModelError(where, "cannot read mesh '" + path + "': " + problem);
  // A binary STL says how many triangles it holds: too many are refused before the import
  // builds them in memory.
  if (const std::optional<uint64_t> count = binary_stl_triangles(path);
      count && *count > kMaxMeshTriangles)
    throw ModelError(where, "mesh '" + path + "' has " + std::to_string(*count) +
                                " triangles, more than the " + std::to_string(kMaxMeshTriangles) +
                                " a collision mesh may have (simplify it)");
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(scale[i]) || std::abs(scale[i]) > kMaxMeshCoordinate) {
      char text[32];
      std::snprintf(text, sizeof text, "%g", scale[i]);
      throw ModelError(where,
                       "mesh '" + path + "': scale " + text + " is not finite or larger than 1e6");
    }
  Assimp::Importer importer;
  // Node transforms are baked in so a multi-node file (a COLLADA scene) lands where it is drawn.
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                  aiProcess_PreTransformVertices);
  if (!scene)
    throw ModelError(where, "cannot read mesh '" + path + "': " + importer.GetErrorString());
  TriangleMesh mesh;
  size_t faces = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) faces += scene->mMeshes[m]->mNumFaces;
  if (faces > kMaxMeshTriangles)
    throw ModelError(where, "mesh '" + path + "' has " + std::to_string(faces) +
                                " triangles, more than the " + std::to_string(kMaxMeshTriangles) +
                                " a collision mesh may have (simplify it)");
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* in = scene->mMeshes[m];
    const int first = static_cast<int>(mesh.vertices.size());
    for (unsigned v = 0; v < in->mNumVertices; ++v) {
      const Eigen::Vector3d p =
          Eigen::Vector3d(in->mVertices[v].x, in->mVertices[v].y, in->mVertices[v].z)
              .cwiseProduct(scale);
      // A NaN or a huge vertex corrupts the collision checker's tree build: refused here.
      if (!p.allFinite() || p.cwiseAbs().maxCoeff() > kMaxMeshCoordinate)
        throw ModelError(where, "mesh '" + path + "': vertex " + std::to_string(v) +
                                    (p.hasNaN() ? " is not a number"
                                                : " is not finite or farther than 1e6 from the "
                                                  "origin once scaled"));
      mesh.vertices.push_back(p);
    }
    for (unsigned f = 0; f < in->mNumFaces; ++f) {
      const aiFace& face = in->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by triangulation
      mesh.triangles.push_back({first + static_cast<int>(face.mIndices[0]),
                                first + static_cast<int>(face.mIndices[1]),
                                first + static_cast<int>(face.mIndices[2])});
    }
  }
  if (mesh.triangles.empty()) throw ModelError(where, "mesh '" + path + "' has no triangle");
  return mesh;
}

}  // namespace mra::arm
