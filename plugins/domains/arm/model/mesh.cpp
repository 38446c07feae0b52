#include "mesh.hpp"

#include "arm_model.hpp"
#include "input_file.hpp"

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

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

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// What a mesh file holds, counted without building it.
struct MeshCount {
  uint64_t triangles = 0;
  uint64_t vertices = 0;
};

// Wavefront OBJ: a face line of k vertices is k - 2 triangles; `v` lines are vertices.
MeshCount count_obj(std::istream& in) {
  MeshCount n;
  std::string line;
  while (std::getline(in, line)) {
    std::size_t i = line.find_first_not_of(" \t");
    if (i == std::string::npos || i + 1 >= line.size()) continue;
    const char kind = line[i];
    const char next = line[i + 1];
    if (next != ' ' && next != '\t') continue;  // vt, vn, vp, ... are no vertices
    if (kind == 'v') {
      ++n.vertices;
    } else if (kind == 'f') {
      uint64_t corners = 0;
      bool in_token = false;
      for (std::size_t k = i + 1; k < line.size(); ++k) {
        const bool blank = line[k] == ' ' || line[k] == '\t' || line[k] == '\r';
        if (!blank && !in_token) ++corners;
        in_token = !blank;
      }
      if (corners >= 3) n.triangles += corners - 2;
    }
  }
  return n;
}

// ASCII STL: one `facet` per triangle, three `vertex` each.
MeshCount count_ascii_stl(std::istream& in) {
  MeshCount n;
  std::string word;
  while (in >> word) {
    if (word == "facet")
      ++n.triangles;
    else if (word == "vertex")
      ++n.vertices;
  }
  return n;
}

// PLY: the header declares its element counts ("element face N"); a face may be a polygon, so
// the triangles are at least N.
std::optional<MeshCount> count_ply(std::istream& in) {
  MeshCount n;
  std::string line;
  for (int lines = 0; lines < 10000 && std::getline(in, line); ++lines) {
    std::istringstream words(line);
    std::string first, name;
    uint64_t count = 0;
    words >> first;
    if (first == "end_header") return n;
    if (first == "element" && (words >> name >> count)) {
      if (name == "face") n.triangles = count;
      if (name == "vertex") n.vertices = count;
    }
  }
  return std::nullopt;  // no header assimp would read either
}

// The formats whose size can be counted cheaply are counted; any other format assimp reads is
// bounded by its file size, since its importer builds the whole scene before a count is known.
constexpr uint64_t kMaxUncountedMeshBytes = uint64_t(32) << 20;

// Refuses a mesh too large to import, before assimp builds it in memory.
void check_mesh_size(const std::string& path, const std::string& where) {
  auto too_many = [&](uint64_t count, const char* what, uint64_t most) {
    throw ModelError(where, "mesh '" + path + "' has " + std::to_string(count) + " " + what +
                                ", more than the " + std::to_string(most) +
                                " a collision mesh may have (simplify it)");
  };
  // A binary STL says how many triangles it holds.
  if (const std::optional<uint64_t> count = binary_stl_triangles(path)) {
    if (*count > kMaxMeshTriangles) too_many(*count, "triangles", kMaxMeshTriangles);
    return;
  }
  const std::string ext = lower_extension(path);
  std::ifstream in(path, std::ios::binary);
  std::optional<MeshCount> count;
  if (ext == ".obj") {
    count = count_obj(in);
  } else if (ext == ".stl") {
    char head[5] = {0};
    in.read(head, 5);
    in.seekg(0);
    if (std::string(head, 5) == "solid") count = count_ascii_stl(in);
  } else if (ext == ".ply") {
    count = count_ply(in);
  }
  if (count) {
    if (count->triangles > kMaxMeshTriangles)
      too_many(count->triangles, "triangles", kMaxMeshTriangles);
    if (count->vertices > kMaxMeshVertices) too_many(count->vertices, "vertices", kMaxMeshVertices);
    return;
  }
  std::error_code ec;
  const uint64_t bytes = std::filesystem::file_size(path, ec);
  if (!ec && bytes > kMaxUncountedMeshBytes)
    throw ModelError(where, "mesh '" + path + "' holds " + std::to_string(bytes >> 20) +
                                " MiB, more than the " +
                                std::to_string(kMaxUncountedMeshBytes >> 20) +
                                " MiB a mesh in this format may hold (its triangles cannot be "
                                "counted before import; simplify it or give an STL, OBJ or PLY)");
}

}  // namespace

TriangleMesh read_mesh(const std::string& path, const Eigen::Vector3d& scale,
                       const std::string& where) {
  // Checked before assimp opens it: a FIFO would block the import forever.
  const std::string problem = input_file_problem(path);
  if (!problem.empty()) throw ModelError(where, "cannot read mesh '" + path + "': " + problem);
  // Too many triangles are refused before the import builds them in memory.
  check_mesh_size(path, where);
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
                                " triangles once imported, more than the " +
                                std::to_string(kMaxMeshTriangles) +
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
