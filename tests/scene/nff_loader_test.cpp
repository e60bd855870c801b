// Tests of src/scene/nff_loader.cpp: each statement on small hand-written files, the view's
// mapping to the camera, the lights' intensities, the warnings, and a table of malformed
// files with their exact messages and locations.
#include "scene/nff_loader.h"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "geometry/mesh.h"
#include "harness/test.h"
#include "scene/limits.h"
#include "store_budget.h"

namespace {

using rt::NffScene;
using rt::ParseError;
using rt::Point3;
using rt::Vec3;

NffScene parse_ok(const std::string& text) {
  auto result = rt::parse_nff(text, "t.nff");
  if (const auto* err = std::get_if<ParseError>(&result)) {
    test::report_failure(__FILE__, __LINE__, "unexpected error: " + err->to_string());
    throw test::RequireFailed{};
  }
  return std::get<NffScene>(std::move(result));
}

const std::string kView =
    "v\nfrom 0 -10 0\nat 0 0 0\nup 0 0 1\nangle 40\nhither 0.5\nresolution 320 200\n";

TEST(NffLoader, ViewBackgroundAndLights) {
  const NffScene nff = parse_ok("b 0.1 0.2 0.3\n" + kView + "l 1 2 3\nl 4 5 6 0.5 0.25 1\n");
  const rt::CameraSpec& c = nff.scene.camera;
  CHECK_EQ(c.eye, (Point3{0, -10, 0}));
  CHECK_EQ(c.at, (Point3{0, 0, 0}));
  CHECK_EQ(c.up, (Vec3{0, 0, 1}));
  CHECK_EQ(c.fov_degrees, 40.0);
  CHECK_EQ(nff.hither, 0.5);
  CHECK_EQ(nff.resolution_x, 320);
  CHECK_EQ(nff.resolution_y, 200);
  CHECK_EQ(nff.scene.background, (rt::Color{0.1, 0.2, 0.3}));
  // An ambient light, then each `l` at 1/sqrt(2), white unless coloured.
  REQUIRE(nff.scene.lights.size() == 3u);
  CHECK(nff.scene.lights[0].kind == rt::LightKind::Ambient);
  CHECK_EQ(nff.scene.lights[1].position, (Point3{1, 2, 3}));
  CHECK_EQ(nff.scene.lights[1].color, (rt::Color{1, 1, 1}));
  CHECK_NEAR(nff.scene.lights[1].intensity, std::sqrt(0.5), 1e-15);
  CHECK_EQ(nff.scene.lights[2].color, (rt::Color{0.5, 0.25, 1}));
  CHECK(nff.warnings.empty());
}

TEST(NffLoader, MaterialsSpheresAndCones) {
  const NffScene nff = parse_ok(kView +
                                "f 1 0.5 0 0.7 0.3 20 0 1\ns 1 2 3 0.5\n"
                                "f 0 0 1 0.6 0 1 0.5 1.5\nc\n0 0 0 1\n0 0 2 0.5\n"
                                "c 5 0 0 1 5 0 2 1\nf 1 1 1 1 0 1 0.9 1.1\n");
  const rt::Scene& s = nff.scene;
  REQUIRE(s.materials.size() == 4u);
  CHECK_EQ(s.materials[1].color, (rt::Color{1, 0.5, 0}));
  CHECK_EQ(s.materials[1].diffuse, 0.7);
  CHECK_EQ(s.materials[1].specular, 0.3);
  CHECK_EQ(s.materials[1].shininess, 20.0);
  REQUIRE(s.nodes.size() == 3u);
  CHECK_EQ(s.nodes[0].name, std::string("sphere1"));
  CHECK_EQ(s.nodes[0].material, 1);
  CHECK_EQ(s.nodes[1].name, std::string("cone1"));
  CHECK_EQ(s.nodes[2].material, 2);
  CHECK_EQ(nff.primitives, 3);
  // The sphere is hit where expected; the frustum's side at z = 1 has radius 0.75.
  const auto sphere = s.intersect({{1, 2, 10}, {0, 0, -1}}, rt::Interval::positive());
  REQUIRE(sphere.has_value());
  CHECK_NEAR(sphere->hit.t, 6.5, 1e-12);
  const auto cone = s.intersect({{-5, 0, 1.5}, {1, 0, 0}}, rt::Interval::positive());
  REQUIRE(cone.has_value());
  CHECK_EQ(cone->node, 1);
  CHECK_NEAR(cone->hit.t, 5 - 0.625, 1e-12);
  // Transmission is warned about once, at its first use.
  REQUIRE(nff.warnings.size() == 1u);
  CHECK_EQ(nff.warnings[0].where.line, 10);
  CHECK_EQ(nff.warnings[0].where.column, 17);
  CHECK_EQ(nff.warnings[0].message,
           std::string("transmission (T) and the index of refraction are not rendered"));
}

TEST(NffLoader, PolygonsAndPatches) {
  // A concave L (4 triangles), then a triangle patch with normals, another material.
  const NffScene nff = parse_ok(
      "p 6\n0 0 0\n2 0 0\n2 1 0\n1 1 0\n1 2 0\n0 2 0\n"
      "f 1 0 0 1 0 1 0 1\npp 3\n0 0 1 0 0 1\n1 0 1 0 1 1\n0 1 1 1 0 1\n");
  REQUIRE(nff.scene.nodes.size() == 1u);
  const auto* mesh = dynamic_cast<const rt::Mesh*>(nff.scene.nodes[0].shape.get());
  REQUIRE(mesh != nullptr);
  CHECK_EQ(mesh->triangle_count(), 5u);
  CHECK_EQ(nff.primitives, 2);
  CHECK(nff.scene.nodes[0].face_materials == (std::vector<int>{0, 0, 0, 0, 1}));
  // Inside the notch (1.5, 1.5) nothing; inside the L, the plane z = 0.
  CHECK(!nff.scene.intersect({{1.5, 1.5, -1}, {0, 0, 1}}, {0, 2}).has_value());
  CHECK(nff.scene.intersect({{0.5, 1.5, -1}, {0, 0, 1}}, {0, 2}).has_value());
  // The patch's shading normal at its centroid: the mean of the three unit corner normals,
  // (0,0,1), (0,1,1)/√2 and (1,0,1)/√2.
  const auto hit = nff.scene.intersect({{1.0 / 3, 1.0 / 3, 5}, {0, 0, -1}}, {0, 4.5});
  REQUIRE(hit.has_value());
  const double r = std::sqrt(0.5);
  CHECK(rt::length(hit->hit.shading_normal - rt::normalize(Vec3{r, r, 1 + 2 * r})) < 1e-12);
}

// A part sink (load_nff's `parts`) is given each material, sphere and cone once, in file order,
// with its name (and a leaf the file's material), whether or not the file was validated first;
// the file's scene keeps only the default material and the polygons' node, and the counts and
// hashes are those of a load without one.
TEST(NffLoader, APartSinkTakesEachSphereAndConeOnce) {
  const std::string path = (std::filesystem::temp_directory_path() / "rayterm_parts.nff").string();
  std::ofstream(path, std::ios::binary)
      << "f 1 0 0 1 0 0 0 1\ns 0 0 0 1\nf 0 1 0 1 0 0 0 1\nc 0 0 0 1 0 2 0 0\n"
         "p 3\n0 0 0\n1 0 0\n0 1 0\ns 5 0 0 2\n";
  const auto load = [&](std::uint64_t budget, const rt::PartSink* parts) {
    rt::ReadLimits limits = rt::read_limits(path);
    limits.store_budget_bytes = budget;
    auto opened = rt::SourceStream::open(path, "file", limits);
    REQUIRE(std::holds_alternative<rt::SourceStream>(opened));
    auto loaded = rt::load_nff(std::get<rt::SourceStream>(opened), 1, path, true, nullptr, parts);
    REQUIRE(std::holds_alternative<NffScene>(loaded));
    return std::get<NffScene>(std::move(loaded));
  };
  const NffScene whole = load(store_budget::kNever, nullptr);
  REQUIRE(whole.scene.nodes.size() == 4u);
  for (const std::uint64_t budget : {store_budget::kAlways, store_budget::kNever}) {
    TEST_CONTEXT("budget " << budget);
    std::vector<std::string> taken;
    rt::PartSink parts;
    parts.material = [&](rt::Material&& m) {
      taken.push_back(m.name + " " + std::to_string(m.color.x));
    };
    parts.leaf = [&](rt::SceneNode&& node) {
      taken.push_back(node.name + " " + std::to_string(node.material) + " " +
                      std::to_string(node.shape->bounds().hi.x));
    };
    const NffScene nff = load(budget, &parts);
    CHECK(taken == (std::vector<std::string>{"f1 1.000000", "sphere1 1 1.000000",
                                             "f2 0.000000", "cone1 2 1.000000",
                                             "sphere2 2 7.000000"}));
    REQUIRE(nff.scene.materials.size() == 1u);
    CHECK_EQ(nff.materials, 3u);
    CHECK_EQ(nff.materials_hash, whole.materials_hash);
    REQUIRE(nff.scene.nodes.size() == 1u);
    CHECK_EQ(nff.polygons_node, 0);
    CHECK_EQ(nff.scene.nodes[0].name, std::string("polygons"));
    CHECK_EQ(nff.primitives, 4);
    CHECK_EQ(nff.leaves, 3u);
    CHECK_EQ(nff.leaves_hash, whole.leaves_hash);
  }
  std::filesystem::remove(path);
}

// Comments, blank lines and CRLF endings; no `v`: the default camera, and the default sun.
TEST(NffLoader, LexicalRulesAndDefaults) {
  const NffScene nff = parse_ok("# a comment\r\n\r\ns 0 0 0 1 # trailing\r\n");
  CHECK_EQ(nff.scene.nodes.size(), 1u);
  CHECK_EQ(nff.scene.lights.size(), 2u);
  CHECK(nff.scene.lights[1].kind == rt::LightKind::Directional);
}

struct BadCase {
  const char* text;
  const char* message;  // the whole of to_string()
};

TEST(NffLoader, MalformedFiles) {
  const BadCase cases[] = {
      {"x 1 2\n",
       "t.nff:1:1: error: unknown NFF statement 'x' (expected v, b, l, f, c, s, p or pp)"},
      {"from 0 0 0\n", "t.nff:1:1: error: 'from' is part of a view: it must follow 'v'"},
      {"s 1 2 3\n", "t.nff:1:1: error: 's' takes 4 numbers (x y z radius), got 3"},
      {"s 1 2 3 4 5\n", "t.nff:1:11: error: 's' takes 4 numbers (x y z radius), got 5"},
      {"s 1 2 y 4\n", "t.nff:1:7: error: 'y' is not a number"},
      {"s 1 2 nan 4\n", "t.nff:1:7: error: 'nan' is not a finite number"},
      {"s 1 2 1e31 4\n",
       "t.nff:1:7: error: '1e31' is beyond ±1e30, the largest number a scene may use"},
      {"s 0 0 0 -1\n", "t.nff:1:9: error: the radius of 's' must be positive"},
      {"b 1 1\n", "t.nff:1:1: error: 'b' takes 3 numbers (r g b), got 2"},
      {"l 1 2 3 4\n", "t.nff:1:9: error: 'l' takes 3 or 6 numbers (x y z [r g b]), got 4"},
      {"f 1 1 1 1 0 1 0\n",
       "t.nff:1:1: error: 'f' takes 8 numbers (r g b Kd Ks Shine T ior), got 7"},
      {"v 1\n", "t.nff:1:3: error: 'v' takes no values on its line, got 1"},
      {"v\nfrom 0 0 0\nat 0 0 1\nup 0 1 0\n",
       "t.nff:1:1: error: the view 'v' lacks its 'angle' line"},
      {"v\nfrom 0 0 0\nfrom 0 0 1\n", "t.nff:3:1: error: repeated 'from' in the view"},
      {"v\nfrom 0 0 0\nat 0 0 0\nup 0 1 0\nangle 30\n",
       "t.nff:1:1: error: the view's 'from' and 'at' are the same point"},
      {"v\nfrom 0 0 0\nat 0 1 0\nup 0 2 0\nangle 30\n",
       "t.nff:1:1: error: the view's 'up' is parallel to its line of sight"},
      {"v\nangle 180\n", "t.nff:2:7: error: 'angle' must be between 0 and 180 degrees (exclusive)"},
      {"v\nresolution 512 0.5\n",
       "t.nff:2:16: error: 'resolution' takes whole numbers from 1 to 65536"},
      {"v\nfrom 0 0 0\nat 0 0 1\nup 0 1 0\nangle 30\nv\n",
       "t.nff:6:1: error: a second view 'v' (the first is on line 1)"},
      {"c\n0 0 0 1\n", "t.nff:1:1: error: 'c' needs two lines (x y z radius), the file ends"},
      {"c\n0 0 0 1\n0 0 1\n",
       "t.nff:3:1: error: an end of 'c' takes 4 numbers (x y z radius), got 3"},
      {"c 0 0 0 1 0 0 1\n",
       "t.nff:1:1: error: 'c' takes 8 numbers (two ends: x y z radius), got 7"},
      {"c 0 0 0 1 0 0 0 1\n", "t.nff:1:1: error: the two ends of 'c' are the same point"},
      {"c 0 0 0 0 0 0 1 0\n", "t.nff:1:1: error: 'c' needs a radius above 0 at one end at least"},
      // Every direction normalisable or refused (a fuzz find: an axis of 11e-310 asserted).
      {"c 0 0 0 1 0 11e-310 0 0.5\n",
       "t.nff:1:1: error: the axis of 'c' (apex - base) is too short to normalise (its largest "
       "component is below 1e-30)"},
      {"c\n0 0 0 1\n1e-31 -1e-31 0 0\n",
       "t.nff:1:1: error: the axis of 'c' (apex - base) is too short to normalise (its largest "
       "component is below 1e-30)"},
      {"c 0 0 0 1e-310 0 1 0 1\n",
       "t.nff:1:1: error: a radius of 'c' is below 1e-30, the smallest allowed (other than 0)"},
      {"c 0 0 0 0 0 1 0 -1e-31\n",
       "t.nff:1:1: error: a radius of 'c' is below 1e-30, the smallest allowed (other than 0)"},
      {"s 0 0 0 1e-310\n", "t.nff:1:9: error: the radius of 's' is below 1e-30, the smallest allowed"},
      {"v\nfrom 0 0 0\nat 1e-310 0 0\nup 0 1 0\nangle 30\n",
       "t.nff:1:1: error: the view's line of sight (at - from) is too short to normalise (its "
       "largest component is below 1e-30)"},
      {"v\nfrom 0 0 0\nat 1 0 0\nup 0 1e-310 0\nangle 30\n",
       "t.nff:4:1: error: 'up' is too short to normalise (its largest component is below 1e-30)"},
      {"c 0 0 0 -1 0 0 1 1\n", "t.nff:1:1: error: the radii of 'c' must not have opposite signs"},
      {"p\n", "t.nff:1:1: error: 'p' takes 1 number (the vertex count), got 0"},
      {"p 2\n0 0 0\n1 0 0\n", "t.nff:1:3: error: 'p' needs a whole number of vertices, 3 or more"},
      {"p 3.5\n", "t.nff:1:3: error: 'p' needs a whole number of vertices, 3 or more"},
      {"p 4\n0 0 0\n1 0 0\n",
       "t.nff:1:3: error: 'p' announces 4 vertices, but only 2 lines follow"},
      {"p 3\n0 0 0\n1 0 0\ns 0 0 0 1\n",
       "t.nff:4:1: error: 'p' on line 1 announces 3 vertices, found 2"},
      {"p 3\n0 0 0\n1 0\n0 1 0\n",
       "t.nff:3:1: error: a vertex of 'p' takes 3 numbers (x y z), got 2"},
      {"pp 3\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0\n",
       "t.nff:4:1: error: a vertex of 'pp' takes 6 numbers (x y z nx ny nz), got 3"},
      {"p 1000000000\n",
       "t.nff:1:3: error: 'p' announces 1000000000 vertices, but only 0 lines follow"},
      {"p 1e30\n0 0 0\n", "t.nff:1:3: error: 'p' announces 1e30 vertices, but only 1 line follows"},
  };
  for (const BadCase& c : cases) {
    TEST_CONTEXT("file \"" << c.text << "\"");
    // Validated before it is stored or not (the store budget), a file gives the same error.
    CHECK_EQ(store_budget::load_bytes("t.nff", c.text, store_budget::kAlways),
             store_budget::load_bytes("t.nff", c.text, store_budget::kNever));
    auto result = rt::parse_nff(c.text, "t.nff");
    const auto* err = std::get_if<ParseError>(&result);
    REQUIRE(err != nullptr);
    CHECK_EQ(err->to_string(), std::string(c.message));
  }
}

}  // namespace

namespace {

// An NFF file's `l` lines count against the scene's cap on lights, in the storing pass and
// the validating one alike (1.6M of them took 184 MB before a later error was found).
TEST(NffLoader, LightsPastTheCapAreRefused) {
  std::string text;
  for (std::size_t i = 0; i < rt::kMaxLights; ++i) text += "l 1 1 1\n";
  CHECK_EQ(parse_ok(text).scene.lights.size(), rt::kMaxLights + 1);  // and the ambient
  text += "l 2 2 2\n";
  const std::string expected = "t.nff:" + std::to_string(rt::kMaxLights + 1) +
                               ":1: error: more than 100000 lights, the most a scene holds";
  auto stored = rt::parse_nff(text, "t.nff");
  REQUIRE(std::holds_alternative<ParseError>(stored));
  CHECK_EQ(std::get<ParseError>(stored).to_string(), expected);
  const std::string validated =
      store_budget::load_bytes("t.nff", text, store_budget::kAlways);
  CHECK(validated.find(":100001:1: error: more than 100000 lights") != std::string::npos);
  CHECK_EQ(validated, store_budget::load_bytes("t.nff", text, store_budget::kNever));
}

}  // namespace
