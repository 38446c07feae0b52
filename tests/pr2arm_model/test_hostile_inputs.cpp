// Files a stranger hands the arm's loaders: each is refused with one ModelError naming the file
// and what is wrong, before a parser or the collision checker sees it, quickly.
#include <sys/stat.h>

#include <catch2/catch.hpp>

#include <arm_model.hpp>
#include <mesh.hpp>
#include <support/temp_dir.hpp>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

using mra::arm::ArmModel;
using mra::arm::ModelError;
using mra::arm::RobotSpec;

namespace {

// Two triangles of an ASCII STL; `v` is the first vertex's text.
std::string ascii_stl(const std::string& v) {
  return "solid t\n facet normal 0 0 1\n  outer loop\n   vertex " + v +
         "\n   vertex 1 0 0\n   vertex 0 1 0\n  endloop\n endfacet\n"
         " facet normal 0 0 1\n  outer loop\n   vertex 1 0 0\n   vertex 1 1 0\n"
         "   vertex 0 1 0\n  endloop\n endfacet\nendsolid t\n";
}

// A binary STL header claiming `count` triangles, the file sized to match (sparse).
std::string claimed_binary_stl(const mra::test::TempDir& dir, uint32_t count) {
  const std::string path = dir.file("huge.stl");
  {
    std::ofstream out(path, std::ios::binary);
    char header[84] = {0};
    std::memcpy(header + 80, &count, 4);
    out.write(header, sizeof header);
  }
  std::filesystem::resize_file(path, 84 + uint64_t(count) * 50);
  return path;
}

// A Wavefront OBJ of one triangle's vertices and `faces` faces, written as `name`.
std::string obj_of(const mra::test::TempDir& dir, const std::string& name, size_t faces,
                   size_t extra_vertices = 0, const std::string& face = "f 1 2 3\n") {
  std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  text.reserve(text.size() + faces * face.size() + extra_vertices * 8);
  for (size_t i = 0; i < extra_vertices; ++i) text += "v 0 0 1\n";
  for (size_t i = 0; i < faces; ++i) text += face;
  return dir.write(name, text);
}

// A file of `bytes` zero bytes (sparse).
std::string sized_file(const mra::test::TempDir& dir, const std::string& name, uint64_t bytes) {
  const std::string path = dir.file(name);
  std::ofstream(path, std::ios::binary).put('<');
  std::filesystem::resize_file(path, bytes);
  return path;
}

std::string scene_with_mesh(const mra::test::TempDir& dir, const std::string& mesh,
                            const std::string& scale = "[1, 1, 1]") {
  return dir.write("scene.yaml", "name: s\nobjects:\n  - name: m\n    mesh: " + mesh +
                                     "\n    scale: " + scale + "\n    position: [0, 0, 0]\n");
}

}  // namespace

TEST_CASE("arm inputs: hostile files are refused naming the file, before any parser sees them",
          "[pr2arm_model][untrusted]") {
  mra::test::TempDir dir("arm_hostile_");
  const std::string fifo = dir.file("pipe");
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  std::filesystem::create_directories(dir.file("folder"));
  struct Case {
    std::string what;
    std::function<void()> load;
    std::string where;  // the file the error names ("" : not checked)
    std::string says;
  };
  auto mesh = [](const std::string& path, double scale = 1.0) {
    return [path, scale] { mra::arm::read_mesh(path, Eigen::Vector3d::Constant(scale), path); };
  };
  auto scene = [](const std::string& path) { return [path] { mra::arm::load_scene(path); }; };
  auto urdf = [](const std::string& path) {
    return [path] {
      RobotSpec spec;
      spec.urdf_path = path;
      ArmModel::load(spec);
    };
  };
  const std::string nan_mesh = dir.write("nan.stl", ascii_stl("nan 0 0"));
  const std::string good_mesh = dir.write("good.stl", ascii_stl("0 0 0"));
  std::string deep = "<robot name='r'>";
  for (int i = 0; i < 60000; ++i) deep += "<link name='a'>";
  deep += "</robot>";
  const std::string deep_urdf = dir.write("deep.urdf", deep);
  std::string boxes = "name: s\nobjects:\n";
  for (int i = 0; i < 20001; ++i)
    boxes += "  - {name: b" + std::to_string(i) + ", box: [1, 1, 1], position: [0, 0, 0]}\n";
  const std::string many_boxes = dir.write("boxes.yaml", boxes);
  const std::vector<Case> cases = {
      {"a mesh with NaN vertices", mesh(nan_mesh), nan_mesh, "is not a number"},
      {"a mesh scaled by 1e300", mesh(good_mesh, 1e300), good_mesh,
       "scale 1e+300 is not finite or larger than 1e6"},
      {"a scene mesh scaled by 1e300", scene(scene_with_mesh(dir, good_mesh, "[1e300, 1, 1]")), "",
       "must be finite and at most 1e6"},
      {"a mesh that is a FIFO", mesh(fifo), fifo, "is a FIFO"},
      {"a mesh that is a directory", mesh(dir.file("folder")), dir.file("folder"),
       "is a directory"},
      {"a binary STL of 2 million triangles", mesh(claimed_binary_stl(dir, 2000000)),
       dir.file("huge.stl"), "2000000 triangles, more than the 1000000"},
      {"an OBJ of 1,100,000 triangles", mesh(obj_of(dir, "huge.obj", 1100000)),
       dir.file("huge.obj"), "1100000 triangles, more than the 1000000"},
      {"an OBJ of 400,000 hexagons (4 triangles each)",
       mesh(obj_of(dir, "hex.obj", 400000, 3, "f 1 2 3 4 5 6\n")), dir.file("hex.obj"),
       "1600000 triangles, more than the 1000000"},
      {"an OBJ of 3,000,001 vertices", mesh(obj_of(dir, "points.obj", 1, 2999998)),
       dir.file("points.obj"), "3000001 vertices, more than the 3000000"},
      {"an ASCII STL of 1,000,001 facets",
       mesh(dir.write(
           "huge_ascii.stl",
           [] {
             std::string t = "solid t\n";
             for (int i = 0; i < 1000001; ++i)
               t += "facet normal 0 0 1 outer loop vertex 0 0 0 vertex 1 0 0 vertex 0 1 0 endloop "
                    "endfacet\n";
             return t + "endsolid t\n";
           }())),
       dir.file("huge_ascii.stl"), "1000001 triangles, more than the 1000000"},
      {"a PLY declaring 2,000,000 faces",
       mesh(dir.write("huge.ply",
                      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                      "property float y\nproperty float z\nelement face 2000000\n"
                      "property list uchar int vertex_indices\nend_header\n0 0 0\n")),
       dir.file("huge.ply"), "2000000 triangles, more than the 1000000"},
      {"a COLLADA file of 33 MiB", mesh(sized_file(dir, "huge.dae", uint64_t(33) << 20)),
       dir.file("huge.dae"), "33 MiB, more than the 32 MiB a mesh in this format may hold"},
      {"a URDF of 60,000 nested elements", urdf(deep_urdf), deep_urdf, "nest deeper than 64"},
      {"a URDF that is a FIFO", urdf(fifo), fifo, "is a FIFO"},
      {"a URDF that is /dev/zero", urdf("/dev/zero"), "/dev/zero", "is a device"},
      {"a URDF that is a directory", urdf(dir.file("folder")), dir.file("folder"),
       "is a directory"},
      {"a scene that is a FIFO", scene(fifo), fifo, "is a FIFO"},
      {"a scene that is /dev/zero", scene("/dev/zero"), "/dev/zero", "is a device"},
      {"a scene that is a directory", scene(dir.file("folder")), dir.file("folder"),
       "is a directory"},
      {"a scene of 20,001 boxes", scene(many_boxes), "", "more than the 20000"},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    const auto t0 = std::chrono::steady_clock::now();
    std::string where, what;
    bool refused = false;
    try {
      c.load();
    } catch (const ModelError& e) {
      refused = true;
      where = e.where();
      what = e.what();
    }
    INFO(where << ": " << what);
    CHECK(refused);  // every case is tried, so a run without the checks shows each one
    if (!c.where.empty()) CHECK(where.rfind(c.where, 0) == 0);
    CHECK_THAT(what, Catch::Contains(c.says));
    CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 10);
  }
}
