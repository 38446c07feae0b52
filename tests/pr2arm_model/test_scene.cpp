// Scene files: the fixture shelf, bounds of every shape kind, and each malformed input as a
// ModelError naming FILE:LINE and the key.
#include <catch2/catch.hpp>

#include <arm_model.hpp>
#include <support/temp_dir.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>

using namespace mra::arm;

namespace {

const std::string kFixtures = MRA_PR2ARM_FIXTURES;

// A binary STL of the unit cube [0,1]^3: 12 triangles.
std::string cube_stl() {
  std::string out(80, '\0');
  auto put_u32 = [&](std::uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
  auto put_f = [&](float v) { out.append(reinterpret_cast<const char*>(&v), 4); };
  const int quads[6][4][3] = {
      {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}},
      {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}}, {{0, 1, 0}, {1, 1, 0}, {1, 1, 1}, {0, 1, 1}},
      {{0, 0, 0}, {0, 1, 0}, {0, 1, 1}, {0, 0, 1}}, {{1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {1, 0, 1}}};
  put_u32(12);
  for (const auto& q : quads)
    for (const auto& tri : {std::array<int, 3>{0, 1, 2}, std::array<int, 3>{0, 2, 3}}) {
      for (int k = 0; k < 3; ++k) put_f(0);  // normal: readers recompute it
      for (int k = 0; k < 3; ++k)
        for (int c = 0; c < 3; ++c) put_f(static_cast<float>(q[tri[k]][c]));
      out.append(2, '\0');
    }
  return out;
}

std::pair<std::string, std::string> scene_error(const std::string& path) {
  try {
    load_scene(path);
  } catch (const ModelError& e) {
    return {e.where(), e.what()};
  }
  FAIL("no ModelError for " << path);
  return {};
}

}  // namespace

TEST_CASE("scene: the fixture shelf loads with its bounds", "[pr2arm_model]") {
  const Scene scene = load_scene(kFixtures + "/shelf.yaml", "base_footprint");
  CHECK(scene.name == "shelf");
  REQUIRE(scene.shapes.size() == 7);
  CHECK(scene.shapes[0].name == "back");
  CHECK(scene.shapes[0].kind == Shape::Kind::box);
  CHECK(scene.shapes[0].size.isApprox(Eigen::Vector3d(0.02, 0.9, 1.4)));
  const Eigen::AlignedBox3d b = scene.bounds();
  CHECK(b.min().isApprox(Eigen::Vector3d(0.70, -0.66, 0.0), 1e-12));
  CHECK(b.max().isApprox(Eigen::Vector3d(1.06, 0.26, 1.41), 1e-12));
}

TEST_CASE("scene: every shape kind, rpy and mesh scale", "[pr2arm_model]") {
  mra::test::TempDir dir("pr2arm_scene_");
  std::filesystem::create_directories(dir.path() / "meshes");
  dir.write("meshes/cube.stl", cube_stl());
  const std::string path = dir.write("s.yaml", R"(name: kinds
objects:
  - name: pipe
    cylinder: {radius: 0.05, length: 2.0}
    position: [0.7, 0.0, 1.2]
    rpy: [1.5707963267948966, 0, 0]
  - name: ball
    sphere: 0.10
    position: [0.6, -0.3, 0.9]
  - name: part
    mesh: meshes/cube.stl
    scale: [0.5, 2, 1]
    position: [0.8, 0.2, 0.7]
)");
  const Scene scene = load_scene(path);
  REQUIRE(scene.shapes.size() == 3);
  CHECK(scene.frame.empty());
  CHECK(scene.shapes[2].mesh_path == dir.file("meshes/cube.stl"));
  // The pipe lies along y after the roll: y from -1 to 1, x and z within its radius.
  Scene pipe;
  pipe.shapes = {scene.shapes[0]};
  CHECK(pipe.bounds().min().isApprox(Eigen::Vector3d(0.65, -1.0, 1.15), 1e-9));
  CHECK(pipe.bounds().max().isApprox(Eigen::Vector3d(0.75, 1.0, 1.25), 1e-9));
  Scene part;
  part.shapes = {scene.shapes[2]};
  CHECK(part.bounds().min().isApprox(Eigen::Vector3d(0.8, 0.2, 0.7), 1e-6));
  CHECK(part.bounds().max().isApprox(Eigen::Vector3d(1.3, 2.2, 1.7), 1e-6));
  const Eigen::AlignedBox3d all = scene.bounds();
  CHECK(all.min().x() == Approx(0.5));  // the ball
  CHECK(all.max().y() == Approx(2.2));  // the part
}

// Whether `where` is FILE:LINE, with or without the column the YAML parser gives (":COL").
inline bool at_line(const std::string& where, const std::string& file, int line) {
  const std::string head = file + ":" + std::to_string(line);
  if (where.compare(0, head.size(), head) != 0) return false;
  if (where.size() == head.size()) return true;
  return where[head.size()] == ':' && where.size() > head.size() + 1 &&
         where.find_first_not_of("0123456789", head.size() + 1) == std::string::npos;
}

TEST_CASE("scene: malformed files are ModelErrors naming FILE:LINE and the key", "[pr2arm_model]") {
  mra::test::TempDir dir("pr2arm_scene_");
  struct Case {
    const char* label;
    const char* text;
    int line;
    const char* says;
  };
  const Case cases[] = {
      {"unknown key",
       "name: s\nobjects:\n  - name: a\n    box: [1, 1, 1]\n    colour: red\n"
       "    position: [0, 0, 0]\n",
       5, "unknown key 'objects[0].colour'"},
      {"negative size",
       "name: s\nobjects:\n  - name: a\n    box: [1, -1, 1]\n"
       "    position: [0, 0, 0]\n",
       4, "must be positive"},
      {"zero radius", "name: s\nobjects:\n  - name: a\n    sphere: 0\n    position: [0, 0, 0]\n", 4,
       "must be positive"},
      {"sphere radius past 1e6 m",
       "name: s\nobjects:\n  - name: a\n    sphere: 1e300\n    position: [0, 0, 0]\n", 4,
       "key 'objects[0].sphere': must be finite and at most 1e6 in size, got 1e300"},
      {"sphere radius that overflows",
       "name: s\nobjects:\n  - name: a\n    sphere: 1e400\n    position: [0, 0, 0]\n", 4,
       "expected a finite number"},
      {"cylinder radius past 1e6 m",
       "name: s\nobjects:\n  - name: a\n    cylinder: {radius: 2e6, length: 1}\n"
       "    position: [0, 0, 0]\n",
       4, "key 'objects[0].cylinder.radius': must be finite and at most 1e6"},
      {"cylinder length past 1e6 m",
       "name: s\nobjects:\n  - name: a\n    cylinder: {radius: 1, length: 1e7}\n"
       "    position: [0, 0, 0]\n",
       4, "key 'objects[0].cylinder.length': must be finite and at most 1e6"},
      {"box side past 1e6 m",
       "name: s\nobjects:\n  - name: a\n    box: [1, 1e9, 1]\n    position: [0, 0, 0]\n", 4,
       "key 'objects[0].box[1]': must be finite and at most 1e6"},
      {"position past 1e6 m",
       "name: s\nobjects:\n  - name: a\n    sphere: 1\n    position: [0, 0, -1e300]\n", 5,
       "key 'objects[0].position[2]': must be finite and at most 1e6"},
      {"missing name", "name: s\nobjects:\n  - box: [1, 1, 1]\n    position: [0, 0, 0]\n", 3,
       "missing required key 'objects[0].name'"},
      {"two shapes",
       "name: s\nobjects:\n  - name: a\n    box: [1, 1, 1]\n    sphere: 0.2\n"
       "    position: [0, 0, 0]\n",
       3, "exactly one of box, cylinder, sphere, mesh (has 2)"},
      {"no shape", "name: s\nobjects:\n  - name: a\n    position: [0, 0, 0]\n", 3,
       "exactly one of"},
      {"duplicate name",
       "name: s\nobjects:\n  - {name: a, sphere: 1, position: [0, 0, 0]}\n"
       "  - {name: a, sphere: 1, position: [0, 0, 0]}\n",
       4, "named twice"},
      {"missing objects", "name: s\n", 1, "missing required key 'objects'"},
      {"missing scene name", "objects: []\n", 1, "missing required key 'name'"},
      {"unknown top key", "name: s\nobjects: []\nshapes: []\n", 3, "unknown key 'shapes'"},
      {"bad position", "name: s\nobjects:\n  - {name: a, sphere: 1, position: [0, 0]}\n", 3,
       "list of 3 numbers"},
      {"cylinder key",
       "name: s\nobjects:\n  - name: a\n    cylinder: {radius: 1, height: 2}\n"
       "    position: [0, 0, 0]\n",
       4, "unknown key 'objects[0].cylinder.height'"},
      {"missing mesh",
       "name: s\nobjects:\n  - name: a\n    mesh: nope.stl\n"
       "    position: [0, 0, 0]\n",
       4, "cannot read mesh"},
      {"yaml syntax", "name: s\nobjects: [\n", 3, "invalid YAML"},
  };
  for (const Case& c : cases) {
    INFO(c.label);
    const std::string path = dir.write("bad.yaml", c.text);
    auto [where, what] = scene_error(path);
    CHECK(at_line(where, path, c.line));
    CHECK_THAT(what, Catch::Contains(c.says));
  }
  SECTION("frame other than the robot's base") {
    const std::string path = dir.write("f.yaml", "name: s\nframe: odom\nobjects: []\n");
    CHECK(load_scene(path).frame == "odom");
    try {
      load_scene(path, "base_footprint");
      FAIL("no error");
    } catch (const ModelError& e) {
      CHECK(at_line(e.where(), path, 2));
      CHECK_THAT(e.what(), Catch::Contains("base_footprint"));
    }
  }
  SECTION("missing file") {
    auto [where, what] = scene_error(dir.file("none.yaml"));
    CHECK(where == dir.file("none.yaml"));
  }
}
