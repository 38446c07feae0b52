// Triangle meshes read with assimp, for scene objects and robot link geometry. Internal.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace mra::arm {

// A collision mesh's most triangles (each becomes an element of the checker's tree) and its
// largest coordinate once scaled, in metres.
constexpr size_t kMaxMeshTriangles = 1000000;
constexpr size_t kMaxMeshVertices = 3 * kMaxMeshTriangles;
constexpr double kMaxMeshCoordinate = 1e6;

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;  // scaled, in the mesh's own frame
  std::vector<std::array<int, 3>> triangles;
  Eigen::AlignedBox3d bounds() const;
};

// Reads every mesh of the file at `path` (binary or ASCII STL, or any format assimp knows),
// scaled per axis. Throws ModelError(where, ...) when it is no regular file, cannot be read,
// holds no triangle, more than kMaxMeshTriangles (counted before the import where the format
// allows, else bounded by file size), or a vertex that is not finite or farther
// than kMaxMeshCoordinate once scaled.
TriangleMesh read_mesh(const std::string& path, const Eigen::Vector3d& scale,
                       const std::string& where);

}  // namespace mra::arm
