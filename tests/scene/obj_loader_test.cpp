// Tests of src/scene/obj_loader.cpp: every face form, negative indices, ear clipping of
// concave polygons, the lexical rules (CRLF, comments, continuations), part and material
// names, every error with its line and column, and the models shipped in scenes/models/.
#include "scene/obj_loader.h"
#include "scene/source_file.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <numbers>
#include <string>
#include <variant>
#include <vector>

#include "harness/test.h"
#include "store_budget.h"

namespace {

using rt::MeshData;
using rt::ParseError;
using rt::Point3;
using rt::Vec3;

MeshData parse_ok(const std::string& text) {
  auto result = rt::parse_obj(text, "test.obj");
  if (const auto* err = std::get_if<ParseError>(&result)) {
    test::report_failure(__FILE__, __LINE__, "unexpected error: " + err->to_string());
    throw test::RequireFailed{};
  }
  return std::get<MeshData>(std::move(result));
}

using Indices = std::array<std::uint32_t, 3>;

const std::string kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

TEST(ObjLoader, EveryFaceForm) {
  const std::string text = kTriangle +
                           "vt 0 0\nvt 1 0\nvt 0 1\n"
                           "vn 0 0 1\nvn 0 0 2\nvn 0 0 3\n"
                           "f 1 2 3\n"
                           "f 1/1 2/2 3/3\n"
                           "f 1//3 2//2 3//1\n"
                           "f 1/1/1 2/2/2 3/3/3\n"
                           "f\t1/3/2   2/2/3  3/1/1  \n";
  const MeshData m = parse_ok(text);
  REQUIRE(m.triangles.size() == 5);
  CHECK_EQ(m.positions.size(), std::size_t{3});
  CHECK_EQ(m.normals.size(), std::size_t{3});
  const std::uint32_t none = rt::kNoNormal;
  for (const auto& t : m.triangles) CHECK(t.v == (Indices{0, 1, 2}));
  CHECK(m.triangles[0].n == (Indices{none, none, none}));
  CHECK(m.triangles[1].n == (Indices{none, none, none}));
  CHECK(m.triangles[2].n == (Indices{2, 1, 0}));
  CHECK(m.triangles[3].n == (Indices{0, 1, 2}));
  CHECK(m.triangles[4].n == (Indices{1, 2, 0}));
  CHECK(m.normals[1] == (Vec3{0, 0, 2}));
}

TEST(ObjLoader, NegativeIndicesCountBackFromTheLastSoFar) {
  const MeshData m = parse_ok(kTriangle +
                              "vn 0 0 1\n"
                              "f -3 -2 -1\n"
                              "v 1 1 0\n"
                              "f -4//-1 -2//1 -1//-1\n");  // -1 is now vertex 4
  REQUIRE(m.triangles.size() == 2);
  CHECK(m.triangles[0].v == (Indices{0, 1, 2}));
  CHECK(m.triangles[1].v == (Indices{0, 2, 3}));
  CHECK(m.triangles[1].n == (Indices{0, 0, 0}));
}

// Twice the vector area of a triangle, and the sum over a mesh's triangles.
Vec3 area2(const MeshData& m, const rt::MeshTriangle& t) {
  const Point3 &a = m.positions[t.v[0]], &b = m.positions[t.v[1]], &c = m.positions[t.v[2]];
  return rt::cross(b - a, c - a);
}

// A polygon's OBJ text: its vertices, then one face over all of them.
std::string polygon_text(const std::vector<Point3>& ring) {
  std::string text;
  for (const Point3& p : ring) {
    text +=
        "v " + std::to_string(p.x) + " " + std::to_string(p.y) + " " + std::to_string(p.z) + "\n";
  }
  text += "f";
  for (std::size_t i = 1; i <= ring.size(); ++i) text += " " + std::to_string(i);
  return text + "\n";
}

// Ear clipping: n corners give n-2 triangles, all wound as the polygon (the vector areas
// add up to the polygon's, with no triangle flipped) — which holds only if no triangle
// lies outside the polygon or overlaps another.
void check_triangulation(const std::vector<Point3>& ring, const char* name) {
  TEST_CONTEXT("polygon \"" << name << "\"");
  const MeshData m = parse_ok(polygon_text(ring));
  CHECK_EQ(m.triangles.size(), ring.size() - 2);
  if (m.triangles.size() != ring.size() - 2) return;
  // The polygon's vector area (Newell), from the parsed positions.
  Vec3 polygon;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    polygon += rt::cross(m.positions[i], m.positions[(i + 1) % ring.size()]);
  }
  Vec3 sum;
  double abs_sum = 0.0;
  for (const auto& t : m.triangles) {
    const Vec3 a = area2(m, t);
    CHECK(rt::dot(a, polygon) >= 0.0);  // no triangle flipped
    sum += a;
    abs_sum += rt::length(a);
  }
  // Same total area, and no cancellation (overlapping or outside triangles would need it).
  CHECK_NEAR(rt::length(sum - polygon), 0.0, 1e-9 * rt::length(polygon));
  CHECK_NEAR(abs_sum, rt::length(polygon), 1e-9 * rt::length(polygon));
}

TEST(ObjLoader, EarClippingPreservesAreaOfConcavePolygons) {
  // An L, counter-clockwise seen from +z.
  check_triangulation({{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}}, "L");
  // The same L clockwise, in the xz plane (dominant axis y, negative orientation).
  check_triangulation({{0, 0, 0}, {0, 0, 2}, {1, 0, 2}, {1, 0, 1}, {2, 0, 1}, {2, 0, 0}},
                      "L in xz, clockwise");
  // A ten-pointed star, tilted out of every coordinate plane.
  std::vector<Point3> star;
  for (int i = 0; i < 20; ++i) {
    const double a = i * std::numbers::pi / 10.0, r = (i % 2) ? 0.4 : 1.0;
    const double x = r * std::cos(a), y = r * std::sin(a);
    star.push_back({x, 0.6 * y, 0.8 * y + 0.3 * x});
  }
  check_triangulation(star, "tilted star");
  // A comb: deep notches, so most corners are not ears.
  check_triangulation({{0, 0, 0},
                       {5, 0, 0},
                       {5, 3, 0},
                       {4, 3, 0},
                       {4, 1, 0},
                       {3, 1, 0},
                       {3, 3, 0},
                       {2, 3, 0},
                       {2, 1, 0},
                       {1, 1, 0},
                       {1, 3, 0},
                       {0, 3, 0}},
                      "comb");
  // Convex with collinear corners.
  check_triangulation({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0}}, "collinear");
  check_triangulation({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, "square");
}

// A strictly convex polygon is cut as ear clipping would cut it (the first corner of the
// ring is always an ear), in linear time: a fan about the last corner, then the last three.
TEST(ObjLoader, ConvexPolygonsAreFannedAsEarClippingWould) {
  std::vector<Point3> hexagon;
  for (int i = 0; i < 6; ++i) {
    const double a = i * std::numbers::pi / 3.0;
    hexagon.push_back({std::cos(a), std::sin(a), 0});
  }
  const MeshData m = parse_ok(polygon_text(hexagon));
  const std::uint32_t want[4][3] = {{5, 0, 1}, {5, 1, 2}, {5, 2, 3}, {3, 4, 5}};
  REQUIRE(m.triangles.size() == 4u);
  for (int t = 0; t < 4; ++t) {
    TEST_CONTEXT("triangle " << t);
    for (int k = 0; k < 3; ++k) CHECK_EQ(m.triangles[t].v[k], want[t][k]);
  }
  // 10^5 corners on the parabola y = x^2 (exact in doubles), a fraction of a second; ear
  // clipping took minutes.
  std::vector<Point3> parabola;
  for (int i = 0; i < 100000; ++i) parabola.push_back({double(i), double(i) * i, 0});
  check_triangulation(parabola, "10^5 corners");
}

TEST(ObjLoader, DegeneratePolygonStillGivesNMinusTwoTriangles) {
  const MeshData m = parse_ok("v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\nf 1 2 3 4\n");
  CHECK_EQ(m.triangles.size(), std::size_t{2});  // all zero-area: the Mesh skips them
}

TEST(ObjLoader, LexicalRules) {
  // CRLF, comments (whole-line and trailing), blank lines, tabs, continuations (with
  // blanks after the backslash, and a continued CRLF line), a byte order mark.
  const std::string text =
      "\xEF\xBB\xBF# a comment\r\n"
      "\r\n"
      "v 0 0 0 # origin\r\n"
      "v 1 0 \\\r\n"
      "  0\r\n"
      "   \t\r\n"
      "v 0 1 0\n"
      "v 1 1 0\n"
      "f 1 2 \\  \n"
      "3 \\\n"
      "\n"
      "f 2 4 3";  // no final newline
  const MeshData m = parse_ok(text);
  REQUIRE(m.positions.size() == 4);
  CHECK(m.positions[1] == (Point3{1, 0, 0}));
  REQUIRE(m.triangles.size() == 2);
  CHECK(m.triangles[0].v == (Indices{0, 1, 2}));
  CHECK(m.triangles[1].v == (Indices{1, 3, 2}));
}

TEST(ObjLoader, PartAndMaterialNames) {
  const MeshData m = parse_ok(kTriangle +
                              "f 1 2 3\n"
                              "o box\n"
                              "usemtl red\n"
                              "f 1 2 3\n"
                              "g lid top\n"
                              "usemtl blue\n"
                              "f 1 2 3\n"
                              "o box\n"
                              "usemtl red\n"
                              "f 1 2 3\n"
                              "s 1\nmtllib box.mtl\nl 1 2\np 1\n");
  CHECK(m.part_names == (std::vector<std::string>{"", "box", "lid top"}));
  CHECK(m.material_names == (std::vector<std::string>{"", "red", "blue"}));
  REQUIRE(m.triangles.size() == 4);
  const std::array<std::pair<std::uint32_t, std::uint32_t>, 4> expected{
      {{0, 0}, {1, 1}, {2, 2}, {1, 1}}};
  for (std::size_t i = 0; i < 4; ++i) {
    CHECK_EQ(m.triangles[i].part, expected[i].first);
    CHECK_EQ(m.triangles[i].material, expected[i].second);
  }
}

TEST(ObjLoader, ExtraVertexValuesAndSignsAreAccepted) {
  const MeshData m = parse_ok("v +1 -2 3e0 1.0\nv 1 2 3 0.5 0.5 0.5\nv .5 -.5 1E-3\n");
  REQUIRE(m.positions.size() == 3);
  CHECK(m.positions[0] == (Point3{1, -2, 3}));
  CHECK(m.positions[2] == (Point3{0.5, -0.5, 1e-3}));
}

struct ErrorCase {
  const char* text;
  int line;
  int column;
  const char* message;
};

TEST(ObjLoader, ErrorsNameLineAndColumn) {
  const std::array<ErrorCase, 23> cases{{
      {"v 1 2 x\n", 1, 7, "bad number 'x'"},
      {"v 1 2 x\r\n", 1, 7, "bad number 'x'"},
      {"v 1 2 3x\n", 1, 7, "bad number '3x'"},
      {"v 1 2\n", 1, 1, "a vertex needs 3 numbers (v x y z), got 2"},
      {"v 1 2 inf\n", 1, 7, "number 'inf' is not finite"},
      {"v 1 nan 2\n", 1, 5, "number 'nan' is not finite"},
      {"v 1e999 2 3\n", 1, 3, "number '1e999' is not finite"},
      {"v 1 -2e30 3\n", 1, 5, "coordinate '-2e30' is beyond ±1e30, the largest a mesh may use"},
      {"v 1 2 1e31 0.5\n", 1, 7, "coordinate '1e31' is beyond ±1e30, the largest a mesh may use"},
      {"vn 0 1\n", 1, 1, "a normal needs 3 numbers (vn x y z), got 2"},
      {"vt\n", 1, 1, "a texture coordinate needs 1 to 3 numbers (vt u [v [w]]), got 0"},
      {"# ok\n\nbogus 1 2\n", 3, 1, "unknown statement 'bogus'"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", 4, 7,
       "face index 0 is not valid (indices start at 1)"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", 4, 7,
       "vertex index 4 is out of range (3 defined so far)"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 1 2\n", 4, 3,
       "vertex index -4 is out of range (3 defined so far)"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", 4, 1, "a face needs at least 3 vertices, got 2"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//1 2//1 3//1\n", 4, 6,
       "normal index 1 is out of range (0 defined so far)"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/5 3/1\n", 5, 9,
       "texture coordinate index 5 is out of range (1 defined so far)"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/x/1 2 3\n", 4, 5,
       "bad texture coordinate index 'x' in '1/x/1'"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1/1/1 2 3\n", 4, 3,
       "bad face corner '1/1/1/1' (expected v, v/vt, v//vn or v/vt/vn)"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf a 2 3\n", 4, 3, "bad vertex index 'a' in 'a'"},
      // A continued statement reports the physical line and column of the bad word.
      {"v 1 \\\n  2 y\n", 2, 5, "bad number 'y'"},
      {"v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 \\\r\n  99\r\n", 5, 3,
       "vertex index 99 is out of range (3 defined so far)"},
  }};
  for (const ErrorCase& c : cases) {
    TEST_CONTEXT("obj " << test::to_text(c.text));
    // Validated before it is stored or not (the store budget), a file gives the same error.
    CHECK_EQ(store_budget::load_bytes("m.obj", c.text, store_budget::kAlways),
             store_budget::load_bytes("m.obj", c.text, store_budget::kNever));
    const auto result = rt::parse_obj(c.text, "m.obj");
    const auto* err = std::get_if<ParseError>(&result);
    CHECK(err != nullptr);
    if (!err) continue;
    CHECK_EQ(err->where.file, std::string("m.obj"));
    CHECK_EQ(err->where.line, c.line);
    CHECK_EQ(err->where.column, c.column);
    CHECK_EQ(err->message, std::string(c.message));
  }
  const auto result = rt::parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", "m.obj");
  REQUIRE(std::holds_alternative<ParseError>(result));
  CHECK_EQ(std::get<ParseError>(result).to_string(),
           std::string("m.obj:4:7: error: face index 0 is not valid (indices start at 1)"));
}

TEST(ObjLoader, MissingFileIsAnErrorAtOneOne) {
  const auto result = rt::load_obj("/nonexistent/dir/model.obj");
  REQUIRE(std::holds_alternative<ParseError>(result));
  const ParseError& err = std::get<ParseError>(result);
  CHECK_EQ(err.where.file, std::string("/nonexistent/dir/model.obj"));
  CHECK_EQ(err.where.line, 1);
  CHECK_EQ(err.where.column, 1);
  CHECK(err.message.find("No such file") != std::string::npos);
}

TEST(ObjLoader, DirectoryIsAnErrorAtOneOne) {
  const auto result = rt::load_obj("/");
  REQUIRE(std::holds_alternative<ParseError>(result));
  CHECK_EQ(std::get<ParseError>(result).to_string(),
           std::string("/:1:1: error: cannot read mesh file '/': Is a directory"));
}

// scenes/models/, found from this source file's path.
std::string model(const char* name) {
  return (std::filesystem::path(__FILE__).parent_path() / ".." / ".." / "scenes" / "models" / name)
      .string();
}

// Closed: every directed edge appears once and its reverse once.
bool closed(const MeshData& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) ++edges[{t.v[k], t.v[(k + 1) % 3]}];
  for (const auto& [e, count] : edges) {
    if (count != 1 || edges.count({e.second, e.first}) != 1) return false;
  }
  return true;
}

// The outward volume by the divergence theorem: V = Σ (a · (b × c)) / 6.
double volume(const MeshData& m) {
  double v = 0.0;
  for (const auto& t : m.triangles) {
    v += rt::dot(m.positions[t.v[0]], rt::cross(m.positions[t.v[1]], m.positions[t.v[2]]));
  }
  return v / 6.0;
}

TEST(ObjLoader, ShippedModelsLoadClosedAndOutward) {
  struct Model {
    const char* file;
    std::size_t triangles;
    double volume;     // of the ideal shape
    double tolerance;  // relative, for the tessellation
  };
  const double pi = std::numbers::pi;
  const std::array<Model, 3> models{{
      {"icosphere.obj", 1280, 4.0 / 3.0 * pi, 0.03},                      // inscribed: 2.5% short
      {"torus.obj", 2 * 36 * 18, 2 * pi * pi * 1.0 * 0.35 * 0.35, 0.03},  // R = 1, r = 0.35
      {"cube.obj", 12, 8.0, 1e-12},
  }};
  for (const Model& md : models) {
    const auto result = rt::load_obj(model(md.file));
    if (const auto* err = std::get_if<ParseError>(&result)) {
      test::report_failure(__FILE__, __LINE__, err->to_string());
      continue;
    }
    const MeshData& m = std::get<MeshData>(result);
    CHECK_EQ(m.triangles.size(), md.triangles);
    CHECK(closed(m));
    CHECK_NEAR(volume(m) / md.volume, 1.0, md.tolerance);
  }
  const auto cube = rt::load_obj(model("cube.obj"));
  REQUIRE(std::holds_alternative<MeshData>(cube));
  const MeshData& m = std::get<MeshData>(cube);
  CHECK_EQ(m.part_names.size(), std::size_t{8});      // "", "cube", six faces
  CHECK_EQ(m.material_names.size(), std::size_t{4});  // "", red, green, blue
}

// tests/scene/data/, found from this source file's path.
std::string data(const char* name) {
  return (std::filesystem::path(__FILE__).parent_path() / "data" / name).string();
}

rt::ObjModel load_model(const std::string& path) {
  auto text = rt::read_source_file(path);
  REQUIRE(std::holds_alternative<std::string>(text));
  auto result = rt::parse_obj_model(std::get<std::string>(text), path);
  if (const auto* err = std::get_if<ParseError>(&result)) {
    test::report_failure(__FILE__, __LINE__, "unexpected error: " + err->to_string());
    throw test::RequireFailed{};
  }
  return std::get<rt::ObjModel>(std::move(result));
}

TEST(ObjLoader, MaterialFilesAndEveryStatement) {
  const std::string obj = data("statements.obj");
  const rt::ObjModel m = load_model(obj);
  // usemtl alone is the default (index 0); names keep their spaces.
  CHECK(m.mesh.material_names == (std::vector<std::string>{"", "warm red", "plain", "no such"}));
  REQUIRE(m.mesh.triangles.size() == 5);
  const std::array<std::uint32_t, 5> used{0, 1, 0, 2, 3};
  for (std::size_t i = 0; i < 5; ++i) CHECK_EQ(m.mesh.triangles[i].material, used[i]);
  REQUIRE(m.materials.size() == 4);
  REQUIRE(m.materials[1].has_value());
  CHECK(m.materials[1]->kd == (rt::Color{0.9, 0.2, 0.1}));
  CHECK(m.materials[1]->ka == (rt::Color{0.3, 0.3, 0.3}));
  CHECK(m.materials[1]->ks == (rt::Color{0.5, 0.5, 0.2}));
  CHECK(m.materials[1]->ns == 20.0);
  REQUIRE(m.materials[2].has_value());
  CHECK(m.materials[2]->kd == (rt::Color{0.5, 0.5, 0.5}));  // one number: a grey
  CHECK(!m.materials[2]->ks.has_value());
  CHECK(!m.materials[0].has_value());
  CHECK(!m.materials[3].has_value());
  CHECK_EQ(m.first_use[3].line, 20);
  // One warning per kind, at its first use: the OBJ's skipped statements, the missing file
  // (at its name on the mtllib line), and the .mtl statements not rendered.
  const std::string mtl = data("my materials.mtl");
  const std::vector<std::string> expected{
      obj + ":3:18: error: cannot open material file '" + data("nowhere.mtl") +
          "': No such file or directory (its materials are left out)",
      obj + ":8:1: error: 's' ignored: rayterm draws the faces (f) of a model (said once per "
            "kind)",
      obj + ":10:1: error: 'l' ignored: rayterm draws the faces (f) of a model (said once per "
            "kind)",
      obj + ":11:1: error: 'p' ignored: rayterm draws the faces (f) of a model (said once per "
            "kind)",
      obj + ":12:1: error: 'vp' ignored: rayterm draws the faces (f) of a model (said once per "
            "kind)",
  };
  std::vector<std::string> got;
  for (const ParseError& w : m.warnings) got.push_back(w.to_string());
  // The .mtl warnings come first (read at the mtllib lines): illum, d, map_Kd, Tr, Ni.
  REQUIRE(got.size() == 10);
  CHECK_EQ(got[0], mtl + ":7:1: error: 'illum' ignored: rayterm renders Kd, Ka, Ks and Ns "
                         "(said once per kind)");
  CHECK_EQ(got[2], mtl + ":9:1: error: 'map_Kd' ignored: rayterm renders Kd, Ka, Ks and Ns "
                         "(said once per kind)");
  CHECK_EQ(got[4], mtl + ":12:1: error: 'Ni' ignored: rayterm renders Kd, Ka, Ks and Ns "
                         "(said once per kind)");
  for (std::size_t i = 0; i < expected.size(); ++i) CHECK_EQ(got[5 + i], expected[i]);
}

TEST(ObjLoader, MtlMapsOntoPhong) {
  rt::MtlMaterial mtl;
  mtl.name = "m";
  mtl.kd = rt::Color{0.9, 0.2, 0.1};
  mtl.ka = rt::Color{0.3, 0.6, 0.0};  // mean 0.3
  mtl.ks = rt::Color{0.5, 0.5, 0.2};  // mean 0.4
  mtl.ns = 20;
  rt::Material base;
  base.diffuse = 0.7;
  const rt::Material m = rt::to_material(mtl, base);
  CHECK_EQ(m.name, std::string("m"));
  CHECK(m.color == (rt::Color{0.9, 0.2, 0.1}));
  CHECK_EQ(m.diffuse, 1.0);
  CHECK_NEAR(m.ambient, 0.3, 1e-15);
  CHECK_NEAR(m.specular, 0.4, 1e-15);
  CHECK_EQ(m.shininess, 20.0);
  // What a block does not give stays the base's.
  const rt::Material plain = rt::to_material({"p", {}, {}, {}, {}}, base);
  CHECK_EQ(plain.diffuse, 0.7);
  CHECK(plain.color == base.color);
}

TEST(ObjLoader, VertexColoursOnePerPosition) {
  const MeshData m = parse_ok("v 0 0 0\nv 1 0 0 0.5 0.25 1\nv 0 1 0 1 0 0 -1\n");
  REQUIRE(m.colors.size() == 3);
  CHECK(m.colors[0] == (rt::Color{1, 1, 1}));  // before the first coloured vertex: white
  CHECK(m.colors[1] == (rt::Color{0.5, 0.25, 1}));
  CHECK(m.colors[2] == (rt::Color{0, 0, 0}));  // x y z w r g b; negative counts as 0
  CHECK(parse_ok(kTriangle).colors.empty());
}

TEST(ObjLoader, ByteOrderMarks) {
  CHECK_EQ(load_model(data("bom8.obj")).mesh.triangles.size(), std::size_t{1});
  const auto text = rt::read_source_file(data("bom16le.obj"));
  REQUIRE(std::holds_alternative<ParseError>(text));
  CHECK_EQ(std::get<ParseError>(text).to_string(),
           data("bom16le.obj") +
               ":1:1: error: the file is in UTF-16 (little-endian) (by its byte-order mark): "
               "rayterm reads UTF-8 text; convert it, e.g. with iconv -t UTF-8");
}

}  // namespace

// Statements the parser refuses make no room: a bare `v` is two bytes, a Point3 24.
TEST(ObjCounter, CountsOnlyVerticesWithThreeNumbers) {
  rt::ObjCounter counter(100);
  counter.add("v\nv 1\nv 1 2\nvn\nvn 1 2\nv 1 2 3\nvn 0 0 1\nv 1 2 3 1\nf 1 2\n");
  counter.finish();
  CHECK_EQ(counter.positions, std::size_t{2});
  CHECK_EQ(counter.normals, std::size_t{1});
  CHECK_EQ(counter.triangles, std::size_t{0});
}

// The counting pass sees the statements the parser sees, however the text is split into
// pieces: comments, CRLF, `\` continuations (a face across three lines), a byte-order mark
// and a last line without its newline; faces of n corners make n - 2 triangles.
TEST(ObjCounter, CountsAtEverySplit) {
  const std::string text =
      "\xEF\xBB\xBFv 0 0 0\r\nv 1 0 0 # a comment\nv 1 1 0\nv 0 1 0\nvn 0 0 1\n"
      "# f 1 2 3 in a comment\nf 1 2 3\nf 1 2 \\\n 3 \\\n4\n\nvt 0 0\nf 1//1 2//1 3//1 4//1 1\n"
      "v 2 2 2";
  for (std::size_t split = 0; split <= text.size(); ++split) {
    TEST_CONTEXT("split at " << split);
    rt::ObjCounter counter(100);
    counter.add(std::string_view(text).substr(0, split));
    counter.add(std::string_view(text).substr(split));
    counter.finish();
    CHECK_EQ(counter.positions, std::size_t{5});
    CHECK_EQ(counter.normals, std::size_t{1});
    CHECK_EQ(counter.triangles, std::size_t{1 + 2 + 3});
    CHECK(!counter.over_cap);
  }
  // With a cap of 2 triangles, the second face passes it: at its `f`, line 8 column 1.
  rt::ObjCounter capped(2);
  capped.add(text);
  capped.finish();
  REQUIRE(capped.over_cap.has_value());
  CHECK_EQ(capped.over_cap->line, 8);
  CHECK_EQ(capped.over_cap->column, 1);
  // The parser takes the counts as they are and gives the same mesh.
  const auto model = rt::parse_obj_model(text, "c.obj");
  REQUIRE(std::holds_alternative<rt::ObjModel>(model));
  CHECK_EQ(std::get<rt::ObjModel>(model).mesh.triangles.size(), std::size_t{6});
  CHECK_EQ(std::get<rt::ObjModel>(model).mesh.positions.size(), std::size_t{5});
}

// The counting pass marks the vertices that faces of more than kMaxConcaveFaceCorners corners
// name, as the parser resolves their indices (negative ones against the positions so far),
// leaving out indices the parser refuses and the vertices of smaller faces.
TEST(ObjCounter, MarksTheVerticesOfBigFaces) {
  std::string text;
  for (int k = 0; k < 5000; ++k) text += "v 0 0 0\n";
  text += "f 1 2 3\n";  // a small face marks nothing
  std::string face = "f";
  for (int k = 0; k < 2000; ++k) face += " " + std::to_string(2 * k + 10);  // 10, 12, … 4008
  face += " -1 -2/1 4999//3 0 5001 x -5001";  // 4999, 4998, 4998; the last four refused
  for (int k = 0; k < 2100; ++k) face += " 4010";
  text += face + "\nv 1 1 1\nf 5001 1 2\n";
  for (const std::size_t split : {std::size_t{0}, std::size_t{40013}, text.size() / 2}) {
    TEST_CONTEXT("split at " << split);
    rt::ObjCounter counter(100'000);
    counter.add(std::string_view(text).substr(0, split));
    counter.add(std::string_view(text).substr(split));
    counter.finish();
    std::vector<std::size_t> marked;
    for (std::size_t v = 0; v < counter.big_face_vertices.size() * 64; ++v) {
      if ((counter.big_face_vertices[v / 64] >> (v % 64)) & 1) marked.push_back(v);
    }
    std::vector<std::size_t> expected;
    for (int k = 0; k < 2000; ++k) expected.push_back(2 * k + 9);
    expected.push_back(4009);
    expected.push_back(4998);
    expected.push_back(4999);
    CHECK_EQ(marked, expected);
  }
  rt::ObjCounter small(100);
  small.add("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  small.finish();
  CHECK(small.big_face_vertices.empty());
  // A big face of short lines joined by `\`: marked as on one line.
  std::string joined;
  for (int k = 0; k < 5000; ++k) joined += "v 0 0 0\n";
  joined += "f";
  for (int k = 1; k <= 4100; ++k) joined += " " + std::to_string(k) + (k % 3 ? "" : " \\\n");
  rt::ObjCounter continued(100'000);
  continued.add(joined + "\n");
  continued.finish();
  REQUIRE(continued.big_face_vertices.size() == 5000 / 64 + 1);
  CHECK_EQ(continued.big_face_vertices[0], ~std::uint64_t{0});
  CHECK_EQ(continued.big_face_vertices[4096 / 64], std::uint64_t{0xf});  // 4096 to 4099
  CHECK_EQ(continued.big_face_vertices[4160 / 64], std::uint64_t{0});
}
