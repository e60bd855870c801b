// Tests of a mesh that stands in keeping only the positions its faces name (ReadLimits::
// stands_in, obj_loader.cpp): the scene it gives, accepted or refused, is the one a full load
// gives, and the positions no face names are never held.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "geometry/mesh.h"
#include "harness/test.h"
#include "scene/obj_loader.h"
#include "scene/parser.h"
#include "scene/source_file.h"

namespace {

namespace fs = std::filesystem;

fs::path folder() {
  const fs::path dir = fs::temp_directory_path() / "rayterm_stand_in_positions";
  fs::create_directories(dir);
  return dir;
}

// An OBJ of `n` positions on a line, of which the faces name a few: by positive and negative
// indices, through a `\`-continued line, one face degenerate (its corners on one line), and a
// second material. Positions no face names lie far out, so that a bound made of them shows.
std::string sparse_obj(int n) {
  std::string obj;
  for (int k = 0; k < n; ++k) obj += "v " + std::to_string(k) + " " + std::to_string(k % 7) + " 0\n";
  obj += "v 1e6 1e6 1e6\n";  // named by no face
  obj += "vn 0 0 1\n";
  obj += "f 1//1 5//1 9//1\n";
  obj += "f -2 -5 \\\n -9\n";  // the 2nd, 5th and 9th from the last defined
  obj += "usemtl other\nf 3 4 10 \\\n 11\n";
  obj += "f 1 2 3\n";  // (0,0,0) (1,1,0) (2,2,0): zero area
  for (int k = 0; k < n; ++k) obj += "v 5e5 " + std::to_string(k) + " 7\n";  // after the faces
  return obj;
}

// The scene `text` at dir/s.scene under `budget`: "error …", or for each node its kind,
// counts and bounds, then the warnings.
std::string load(const fs::path& dir, const std::string& text, std::uint64_t budget) {
  rt::MeshReading reading;
  reading.store_budget_bytes = budget;
  std::vector<rt::ParseError> warnings;
  const auto parsed = rt::parse_scene(text, (dir / "s.scene").string(), &warnings, {}, reading);
  if (const auto* e = std::get_if<rt::ParseError>(&parsed)) return "error " + e->to_string();
  std::ostringstream out;
  out.precision(17);
  for (const rt::SceneNode& node : std::get<rt::Scene>(parsed).nodes) {
    if (!node.shape) continue;
    const rt::Aabb b = node.shape->bounds();
    out << node.shape->kind_name() << ' ' << node.shape->triangle_count() << ' '
        << node.shape->vertex_count() << ' ' << b.lo.x << ' ' << b.lo.y << ' ' << b.lo.z << ' '
        << b.hi.x << ' ' << b.hi.y << ' ' << b.hi.z << " material " << node.material << " faces";
    for (int m : node.face_materials) out << ' ' << m;
    if (const auto* mesh = dynamic_cast<const rt::Mesh*>(node.shape.get())) {
      out << " degenerate " << mesh->degenerate_count();
    }
    out << '\n';
  }
  for (const rt::ParseError& w : warnings) out << "warning " << w.to_string() << '\n';
  return out.str();
}

}  // namespace

// Kept (no budget) or standing in (every mesh after the first), the scene and its warnings
// are the same, and so is the first error of a scene refused after the mesh or inside it.
TEST(StandInPositions, SameSceneAndErrorsAsHeld) {
  const fs::path dir = folder();
  std::ofstream(dir / "first.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  std::ofstream(dir / "sparse.obj") << sparse_obj(300);
  // A face naming a vertex defined only later, and one naming a vertex 0 past the end.
  std::ofstream(dir / "forward.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\nv 1 1 1\n";
  std::ofstream(dir / "negative.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -3\nf -1 -2 -4\n";
  const std::string head = "material other color 1 0 0\nmesh file first.obj\n";
  const std::string scenes[] = {
      head + "mesh file sparse.obj\nmesh file sparse.obj smooth off\n",
      head + "mesh file sparse.obj\nbogus\n",
      head + "mesh file forward.obj\n",
      head + "mesh file negative.obj\n",
  };
  for (const std::string& scene : scenes) {
    const std::string held = load(dir, scene, UINT64_MAX);
    CHECK_EQ(load(dir, scene, 0), held);
  }
  // Every position counts, named or not; the bounds are the faces' only.
  CHECK(load(dir, scenes[0], 0).find("mesh 5 601 ") != std::string::npos);
  CHECK(load(dir, scenes[0], 0).find("1000000") == std::string::npos);
}

// A reader told that its mesh stands in keeps the positions faces name, in order, and says
// how many it let go; the triangles it sinks index the kept ones.
TEST(StandInPositions, UnnamedPositionsAreNotHeld) {
  const fs::path dir = folder();
  const std::string path = (dir / "sparse.obj").string();
  std::ofstream(path) << sparse_obj(1000);
  rt::ReadLimits limits;
  std::vector<rt::Point3> corners;
  limits.triangle_sink = [&corners](rt::MeshData& mesh, const rt::MeshTriangle& t) {
    for (int k = 0; k < 3; ++k) corners.push_back(mesh.positions[t.v[k]]);
  };
  std::uint64_t asked = 0;
  limits.stands_in = [&asked](std::uint64_t bytes) {
    asked = bytes;
    return true;
  };
  std::size_t left_out = 0;
  limits.positions_left_out = [&left_out](std::size_t n) { left_out += n; };
  auto opened = rt::SourceStream::open(path, "mesh file", limits);
  REQUIRE(std::holds_alternative<rt::SourceStream>(opened));
  const auto model = rt::load_obj(std::get<rt::SourceStream>(opened), path);
  REQUIRE(std::holds_alternative<rt::ObjModel>(model));
  const rt::MeshData& mesh = std::get<rt::ObjModel>(model).mesh;
  // Named: 1 2 3 4 5 9 10 11 and, from the end of the first 1001, 992 996 999.
  CHECK_EQ(mesh.positions.size(), std::size_t{11});
  CHECK_EQ(left_out, std::size_t{2001 - 11});
  CHECK(mesh.normals.empty());
  CHECK(asked >= std::uint64_t{2001} * sizeof(rt::Point3));
  // The same triangles, corner by corner, as a reader that holds every position sinks them.
  limits.stands_in = nullptr;
  std::vector<rt::Point3> held;
  limits.triangle_sink = [&held](rt::MeshData& all, const rt::MeshTriangle& t) {
    for (int k = 0; k < 3; ++k) held.push_back(all.positions[t.v[k]]);
  };
  auto again = rt::SourceStream::open(path, "mesh file", limits);
  REQUIRE(std::holds_alternative<rt::SourceStream>(again));
  const auto whole = rt::load_obj(std::get<rt::SourceStream>(again), path);
  REQUIRE(std::holds_alternative<rt::ObjModel>(whole));
  CHECK_EQ(std::get<rt::ObjModel>(whole).mesh.positions.size(), std::size_t{2001});
  const std::vector<rt::Point3>& expected = held;
  CHECK_EQ(expected.size(), std::size_t{15});
  REQUIRE(corners.size() == expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) CHECK(corners[i] == expected[i]);
}
