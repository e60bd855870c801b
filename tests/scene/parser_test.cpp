// Tests of src/scene/parser.cpp: every error message with its line and column, then every
// keyword, the defaults and the transform conventions.
#include "scene/parser.h"

#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "geometry/cone.h"
#include "geometry/cylinder.h"
#include "geometry/ellipsoid.h"
#include "geometry/plane.h"
#include "geometry/quadric.h"
#include "geometry/sphere.h"
#include "geometry/triangle.h"
#include "harness/test.h"
#include "scene/keywords.h"
#include "scene/statement.h"

namespace {

using rt::Point3;
using rt::Vec3;

constexpr double kTol = 1e-12;

// The error text of a scene that must not parse, or "parsed" when it does.
std::string error_of(const std::string& text) {
  const auto result = rt::parse_scene(text, "t.scene");
  if (const auto* e = std::get_if<rt::ParseError>(&result)) return e->to_string();
  return "parsed";
}

// A scene that must parse.
rt::Scene parse(const std::string& text) {
  auto result = rt::parse_scene(text, "t.scene");
  if (const auto* e = std::get_if<rt::ParseError>(&result)) {
    test::report_failure(__FILE__, __LINE__, "unexpected error: " + e->to_string());
    throw test::RequireFailed{};
  }
  return std::get<rt::Scene>(std::move(result));
}

void check_point(const Point3& got, const Point3& want, int line) {
  if (length(got - want) > 1e-9) {
    test::report_failure(__FILE__, line,
                         "point " + test::to_text(got) + " != " + test::to_text(want));
  }
}

template <typename T>
const T& shape_of(const rt::Scene& scene, int node) {
  const auto* shape = dynamic_cast<const T*>(scene.nodes[node].shape.get());
  REQUIRE(shape != nullptr);
  return *shape;
}

// --------------------------------------------------------------------------------------
// Every error message, with its exact line and column.

struct ErrorCase {
  const char* text;
  const char* expected;
};

#define SPHERE_KEYS "(expected name, center, radius, material, translate, scale, rotate or about)"

const ErrorCase kErrors[] = {
    // Unknown key (unknown keywords: ParserErrors.UnknownKeywordListsTheTable).
    {"sphere center 0 0 0 radius 1 colour 1",
     "t.scene:1:30: error: sphere: unknown key 'colour' " SPHERE_KEYS},
    {"sphere radius 1 colour 1 0 0 center 0 0 0",
     "t.scene:1:17: error: sphere: unknown key 'colour' " SPHERE_KEYS},
    {"sphere 1 center 0 0 0 radius 1", "t.scene:1:8: error: sphere: unknown key '1' " SPHERE_KEYS},
    {"light point position 1 2 3 direction 0 0 1",
     "t.scene:1:28: error: light point: unknown key 'direction' (expected position, color or "
     "intensity)"},
    {"camera eye 0 0 5 translate 1 0 0",
     "t.scene:1:18: error: camera: unknown key 'translate' (expected eye, at, up, fov, window or "
     "distance)"},
    {"cylinder base 0 0 0 top 0 1 0 radius 1 opn",
     "t.scene:1:40: error: cylinder: unknown key 'opn' (expected name, base, top, radius, "
     "material, open, translate, scale, rotate or about)"},
    {"group\nend now", "t.scene:2:5: error: end: unknown key 'now' (end takes no keys)"},
    {"light", "t.scene:1:1: error: light: missing kind (expected ambient, point or directional)"},
    {"light spot position 0 0 0",
     "t.scene:1:7: error: light: unknown kind 'spot' (expected ambient, point or directional)"},

    // Missing and repeated keys.
    {"sphere center 0 0 0", "t.scene:1:1: error: sphere: missing key 'radius'"},
    {"  sphere radius 1", "t.scene:1:3: error: sphere: missing key 'center'"},
    {"plane normal 0 1 0", "t.scene:1:1: error: plane: missing key 'point'"},
    {"light point color 1 1 1", "t.scene:1:1: error: light point: missing key 'position'"},
    {"light directional intensity 1",
     "t.scene:1:1: error: light directional: missing key 'direction'"},
    {"quadric", "t.scene:1:1: error: quadric: missing key 'coefficients'"},
    {"material color 1 1 1", "t.scene:1:1: error: material: missing key 'name'"},
    {"triangle v 0 0 0 v 1 0 0", "t.scene:1:1: error: triangle: 'v' must be given 3 times, got 2"},
    {"sphere center 0 0 0 radius 1 radius 2", "t.scene:1:30: error: sphere: repeated key 'radius'"},
    {"sphere name a name b center 0 0 0 radius 1",
     "t.scene:1:15: error: sphere: repeated key 'name'"},
    {"material snow name ice", "t.scene:1:15: error: material: repeated key 'name'"},
    {"cylinder base 0 0 0 top 0 1 0 radius 1 open open",
     "t.scene:1:45: error: cylinder: repeated key 'open'"},
    {"triangle v 0 0 0 v 1 0 0 v 0 1 0 v 1 1 0",
     "t.scene:1:34: error: triangle: 'v' may be given at most 3 times"},

    // Wrong number of values.
    {"sphere center 1 2 radius 1", "t.scene:1:8: error: sphere: 'center' takes 3 numbers, got 2"},
    {"sphere center 0 0 0 1 radius 1",
     "t.scene:1:8: error: sphere: 'center' takes 3 numbers, got 4"},
    {"sphere center 0 0 0 radius", "t.scene:1:21: error: sphere: 'radius' takes 1 number, got 0"},
    {"sphere center 0 0 0 radius 1 scale 1 2",
     "t.scene:1:30: error: sphere: 'scale' takes 1 or 3 numbers, got 2"},
    {"sphere center 0 0 0 radius 1 translate 1 2",
     "t.scene:1:30: error: sphere: 'translate' takes 3 numbers, got 2"},
    {"sphere center 0 0 0 radius 1 rotate 0 1 0",
     "t.scene:1:30: error: sphere: 'rotate' takes 4 numbers, got 3"},
    {"cylinder base 0 0 0 top 0 1 0 radius 1 open 1",
     "t.scene:1:40: error: cylinder: 'open' takes no values, got 1"},
    {"sphere center 0 0 0 radius 1 material",
     "t.scene:1:30: error: sphere: 'material' takes 1 word, got 0"},
    {"background 0 0", "t.scene:1:1: error: background: 'background' takes 3 numbers, got 2"},
    {"quadric coefficients 1 1 1",
     "t.scene:1:9: error: quadric: 'coefficients' takes 10 numbers, got 3"},
    {"camera window 2", "t.scene:1:8: error: camera: 'window' takes 2 numbers, got 1"},

    // Values that are not finite numbers.
    {"sphere center 0 x1 0 radius 1", "t.scene:1:17: error: sphere: 'x1' is not a number"},
    {"sphere center 0 0 0 radius abc", "t.scene:1:28: error: sphere: 'abc' is not a number"},
    {"sphere center nan 0 0 radius 1", "t.scene:1:15: error: sphere: 'nan' is not a finite number"},
    {"sphere center 0 0 0 radius inf", "t.scene:1:28: error: sphere: 'inf' is not a finite number"},
    {"sphere center 0 0 1e999 radius 1",
     "t.scene:1:19: error: sphere: '1e999' is not a finite number"},
    {"camera fov -inf", "t.scene:1:12: error: camera: '-inf' is not a finite number"},
    {"background 0 0 1,5", "t.scene:1:16: error: background: '1,5' is not a number"},

    // Out-of-range values.
    {"sphere center 0 0 0 radius 0",
     "t.scene:1:28: error: sphere: 'radius' must be positive, got 0"},
    {"sphere center 0 0 0 radius -1",
     "t.scene:1:28: error: sphere: 'radius' must be positive, got -1"},
    {"ellipsoid center 0 0 0 radii 1 0 1",
     "t.scene:1:32: error: ellipsoid: 'radii' must be positive, got 0"},
    {"ellipsoid center 0 0 0 radii 1 1 -2",
     "t.scene:1:34: error: ellipsoid: 'radii' must be positive, got -2"},
    {"cylinder base 0 0 0 top 0 1 0 radius -0.5",
     "t.scene:1:38: error: cylinder: 'radius' must be positive, got -0.5"},
    {"cone base 0 0 0 apex 0 1 0 radius 0",
     "t.scene:1:35: error: cone: 'radius' must be positive, got 0"},
    // Radii are squared: below 1e-30 they are refused, not left to underflow.
    {"ellipsoid center 0 0 0 radii 1 1e-150 1",
     "t.scene:1:32: error: ellipsoid: 'radii' 1e-150 is below 1e-30, the smallest allowed"},
    {"camera window 2 0", "t.scene:1:17: error: camera: 'window' must be positive, got 0"},
    {"camera distance 0", "t.scene:1:17: error: camera: 'distance' must be positive, got 0"},
    {"camera fov 0",
     "t.scene:1:12: error: camera: 'fov' must be between 0 and 180 degrees (exclusive), got 0"},
    {"camera fov 180",
     "t.scene:1:12: error: camera: 'fov' must be between 0 and 180 degrees (exclusive), got 180"},
    {"background 0 -0.1 0",
     "t.scene:1:14: error: background: 'background' must not be negative, got -0.1"},
    {"material snow ambient -1",
     "t.scene:1:23: error: material: 'ambient' must not be negative, got -1"},
    {"light ambient intensity -2",
     "t.scene:1:25: error: light ambient: 'intensity' must not be negative, got -2"},
    {"light point position 0 0 0 color 1 -1 1",
     "t.scene:1:36: error: light point: 'color' must not be negative, got -1"},
    {"sphere center 0 0 0 radius 1 scale 0",
     "t.scene:1:36: error: sphere: 'scale' must not be zero"},
    {"sphere center 0 0 0 radius 1 scale 1e-31",
     "t.scene:1:36: error: sphere: 'scale' factor 1e-31 is below 1e-30, the smallest allowed"},
    {"sphere center 0 0 0 radius 1 scale 1 -1e-40 1",
     "t.scene:1:38: error: sphere: 'scale' factor -1e-40 is below 1e-30, the smallest allowed"},
    {"sphere center 0 0 0 radius 1 scale 1e300",
     "t.scene:1:36: error: sphere: '1e300' is beyond ±1e30, the largest number a scene may use"},
    {"sphere center 0 -2e30 0 radius 1",
     "t.scene:1:17: error: sphere: '-2e30' is beyond ±1e30, the largest number a scene may use"},
    {"sphere center 0 0 0 radius 1 scale 1 0 1",
     "t.scene:1:38: error: sphere: 'scale' must not be zero"},
    // Each number within bounds, their product not: within a line, and with its groups.
    {"sphere center 0 0 0 radius 1 scale 1e-20 scale 1e-20",
     "t.scene:1:1: error: sphere: with its groups' transforms, its transform scales by about "
     "1e-40, below 1e-30 (keep the composed scales above it)"},
    {"group scale 1e-20\n  sphere center 0 0 0 radius 1 scale 1e-20\nend",
     "t.scene:2:3: error: sphere: with its groups' transforms, its transform scales by about "
     "1e-40, below 1e-30 (keep the composed scales above it)"},
    {"group translate 1e30 0 0\n  sphere center 0 0 0 radius 1 translate 1e30 0 0\nend",
     "t.scene:2:3: error: sphere: with its groups' transforms, its transform reaches 2e+30, "
     "beyond ±1e30 (keep the composed scales and moves within it)"},
    {"group scale 1e20\n  group scale 1e20\n    sphere center 0 0 0 radius 1\n  end\nend",
     "t.scene:2:3: error: group: with its groups' transforms, its transform reaches 1e+40, "
     "beyond ±1e30 (keep the composed scales and moves within it)"},

    // Zero-length vectors and axes, degenerate shapes.
    {"plane point 0 0 0 normal 0 0 0",
     "t.scene:1:19: error: plane: 'normal' must not be the zero vector"},
    {"light directional direction 0 0 0",
     "t.scene:1:19: error: light directional: 'direction' must not be the zero vector"},
    {"camera up 0 0 0", "t.scene:1:8: error: camera: 'up' must not be the zero vector"},
    {"sphere center 0 0 0 radius 1 rotate 0 0 0 45",
     "t.scene:1:30: error: sphere: 'rotate' axis must not be the zero vector (rotate AX AY AZ "
     "DEG)"},
    {"cylinder base 0 1 0 top 0 1 0 radius 1",
     "t.scene:1:21: error: cylinder: 'base' and 'top' are the same point (zero-length axis)"},
    {"cone base 1 1 1 apex 1 1 1 radius 1",
     "t.scene:1:17: error: cone: 'base' and 'apex' are the same point (zero-length axis)"},
    {"triangle v 0 0 0 v 1 1 1 v 2 2 2",
     "t.scene:1:1: error: triangle: the three vertices are collinear (zero area)"},
    {"triangle v 0 0 0 v 1 0 0 v 1 0 0",
     "t.scene:1:1: error: triangle: the three vertices are collinear (zero area)"},
    {"quadric coefficients 0 0 0 0 0 0 0 0 0 1",
     "t.scene:1:9: error: quadric: coefficients A to I are all zero (no surface)"},

    // Vectors too short to normalise: 1/m overflows for a subnormal largest component m, so
    // every direction keeps to the same floor as the scale factors (math/vec3.h).
    {"plane point 0 0 0 normal 0 1e-311 0",
     "t.scene:1:19: error: plane: 'normal' is too short to normalise (its largest component is "
     "below 1e-30)"},
    {"plane point 0 0 0 normal 1e-31 -1e-31 0",
     "t.scene:1:19: error: plane: 'normal' is too short to normalise (its largest component is "
     "below 1e-30)"},
    {"light directional direction 0 1e-311 0",
     "t.scene:1:19: error: light directional: 'direction' is too short to normalise (its "
     "largest component is below 1e-30)"},
    {"camera up 0 1e-311 0",
     "t.scene:1:8: error: camera: 'up' is too short to normalise (its largest component is "
     "below 1e-30)"},
    {"camera eye 0 0 1e-310",
     "t.scene:1:8: error: camera: the view direction (eye - at) is too short to normalise (its "
     "largest component is below 1e-30)"},
    {"camera eye 1e-310 0 0 at 0 0 0",
     "t.scene:1:23: error: camera: the view direction (eye - at) is too short to normalise (its "
     "largest component is below 1e-30)"},
    {"sphere center 0 0 0 radius 1 rotate 0 1e-312 0 30",
     "t.scene:1:30: error: sphere: 'rotate' axis is too short to normalise (its largest "
     "component is below 1e-30)"},
    {"group rotate 1e-40 0 0 90\nend",
     "t.scene:1:7: error: group: 'rotate' axis is too short to normalise (its largest component "
     "is below 1e-30)"},
    {"cylinder base 0 0 0 top 0 1e-310 0 radius 1",
     "t.scene:1:21: error: cylinder: the axis from 'base' to 'top' is too short to normalise "
     "(its largest component is below 1e-30)"},
    {"cone base 0 0 0 apex 0 1e-310 0 radius 1",
     "t.scene:1:17: error: cone: the axis from 'base' to 'apex' is too short to normalise (its "
     "largest component is below 1e-30)"},
    {"triangle v 0 0 0 v 1e-310 0 0 v 0 1e-310 0",
     "t.scene:1:18: error: triangle: the edge from the first vertex to this one is too short to "
     "normalise (its largest component is below 1e-30)"},
    {"triangle v 0 0 0 v 1 0 0 v 0 1e-31 0",
     "t.scene:1:26: error: triangle: the edge from the first vertex to this one is too short to "
     "normalise (its largest component is below 1e-30)"},
    {"sphere center 0 0 0 radius 1e-310",
     "t.scene:1:28: error: sphere: 'radius' 1e-310 is below 1e-30, the smallest allowed"},
    {"ellipsoid center 0 0 0 radii 1 1e-31 1",
     "t.scene:1:32: error: ellipsoid: 'radii' 1e-31 is below 1e-30, the smallest allowed"},
    {"cylinder base 0 0 0 top 0 1 0 radius 1e-300",
     "t.scene:1:38: error: cylinder: 'radius' 1e-300 is below 1e-30, the smallest allowed"},
    {"camera window 1e-40 1",
     "t.scene:1:15: error: camera: 'window' 1e-40 is below 1e-30, the smallest allowed"},
    // Bounds beyond the range the top-level BVH stores, with or without transforms.
    {"sphere center 1e30 0 0 radius 1e30",
     "t.scene:1:1: error: sphere: with its transforms, its bounds reach 2e+30, beyond ±1e30 "
     "(keep the object and its moves within it)"},
    {"group translate 1e29 0 0\n  sphere center 0 0 0 radius 1e30\nend",
     "t.scene:2:3: error: sphere: with its transforms, its bounds reach 1.1e+30, beyond ±1e30 "
     "(keep the object and its moves within it)"},

    // The camera's frame.
    {"camera eye 0 5 0",
     "t.scene:1:1: error: camera: 'up' is parallel to the view direction (eye - at)"},
    {"camera eye 0 0 5 up 0 0 -2",
     "t.scene:1:18: error: camera: 'up' is parallel to the view direction (eye - at)"},
    {"camera eye 1 2 3 at 1 2 3",
     "t.scene:1:18: error: camera: 'eye' and 'at' are the same point (no view direction)"},
    {"camera eye 0 0 0",
     "t.scene:1:8: error: camera: 'eye' and 'at' are the same point (no view direction)"},
    {"camera fov 40 window 2 1",
     "t.scene:1:15: error: camera: give either 'fov DEG' or 'window W H', not both"},

    // Transforms.
    {"sphere center 0 0 0 radius 1 about 1 2 3",
     "t.scene:1:30: error: sphere: 'about' must directly follow the values of a 'rotate'"},
    {"group rotate 0 1 0 90 about 0 0 0 about 1 1 1\nend",
     "t.scene:1:35: error: group: 'about' must directly follow the values of a 'rotate'"},
    {"sphere center 0 0 0 rotate 0 1 0 90 radius 1 about 0 0 0",
     "t.scene:1:46: error: sphere: 'about' must directly follow the values of a 'rotate'"},

    // Names.
    {"sphere center 0 0 0 radius 1 material x",
     "t.scene:1:39: error: sphere: undefined material 'x' (define it first with 'material x …')"},
    {"sphere center 0 0 0 radius 1 material snow\nmaterial snow",
     "t.scene:1:39: error: sphere: undefined material 'snow' (define it first with 'material "
     "snow …')"},
    {"sphere name a center 0 0 0 radius 1\nsphere name a center 0 0 1 radius 1",
     "t.scene:2:13: error: sphere: repeated name 'a' (first on line 1)"},
    {"sphere name a/b center 0 0 0 radius 1",
     "t.scene:1:13: error: sphere: name 'a/b' must not contain '/'"},
    {"group name g\nend\ncone name g base 0 0 0 apex 0 1 0 radius 1",
     "t.scene:3:11: error: cone: repeated name 'g' (first on line 1)"},
    {"group name g\n  sphere name a center 0 0 0 radius 1\n  sphere name a center 0 0 0 radius 1",
     "t.scene:3:15: error: sphere: repeated name 'a' (first on line 2)"},
    {"material snow\nmaterial snow color 1 1 1",
     "t.scene:2:10: error: material: repeated material name 'snow' (first on line 1)"},
    {"material name snow\nmaterial name snow",
     "t.scene:2:15: error: material: repeated material name 'snow' (first on line 1)"},
    {"material default",
     "t.scene:1:10: error: material: repeated material name 'default' (a built-in material)"},

    // Groups.
    {"end", "t.scene:1:1: error: end: 'end' without an open 'group'"},
    {"group\nend\n  end", "t.scene:3:3: error: end: 'end' without an open 'group'"},
    {"group name snowman\n  sphere center 0 0 0 radius 1\n",
     "t.scene:1:1: error: group: missing 'end' for group 'snowman'"},
    {"group name a\n  group name b\n  end\n",
     "t.scene:1:1: error: group: missing 'end' for group 'a'"},
    {"group name a\n  group name b\nend\n",  // the 'end' closes b, the innermost
     "t.scene:1:1: error: group: missing 'end' for group 'a'"},
    {"group name a\n  group name b\n  sphere center 0 0 0 radius 1\n",
     "t.scene:2:3: error: group: missing 'end' for group 'b'"},
    {"group\n", "t.scene:1:1: error: group: missing 'end' for this group"},

    // Lines that may appear once.
    {"camera fov 40\ncamera fov 50",
     "t.scene:2:1: error: camera: only one camera line is allowed (the first is on line 1)"},
    {"background 0 0 0\n\nbackground 1 1 1",
     "t.scene:3:1: error: background: only one background line is allowed (the first is on line "
     "1)"},

    // Line endings and separators do not move the columns.
    {"sphere center 0 0 0 radius 1\r\nsphere center 1 2 radius 1\r\n",
     "t.scene:2:8: error: sphere: 'center' takes 3 numbers, got 2"},
    {"sphere\tcenter 0 0 0\tradius\t-1",
     "t.scene:1:28: error: sphere: 'radius' must be positive, got -1"},
    {"sphere center 0 0 0 # radius 1", "t.scene:1:1: error: sphere: missing key 'radius'"},
};

TEST(ParserErrors, EveryMessageWithLineAndColumn) {
  for (const ErrorCase& c : kErrors) {
    TEST_CONTEXT("scene:\n" << c.text << "\n");
    CHECK_EQ(error_of(c.text), std::string(c.expected));
  }
}

// An unknown keyword is answered with every keyword of the table, in its order, once each.
TEST(ParserErrors, UnknownKeywordListsTheTable) {
  std::vector<std::string_view> keywords;
  for (const rt::KeywordRow& row : rt::keyword_table()) {
    if (keywords.empty() || keywords.back() != row.keyword) keywords.push_back(row.keyword);
  }
  const std::string list = "(expected " + rt::or_list(keywords) + ")";
  CHECK(list.starts_with("(expected camera, background, material, light, plane, sphere"));
  CHECK(list.ends_with(", group or end)"));
  CHECK_EQ(error_of("sphre center 0 0 0 radius 1"),
           "t.scene:1:1: error: unknown keyword 'sphre' " + list);
  CHECK_EQ(error_of("\n  # a comment\n  cube size 1"),
           "t.scene:3:3: error: unknown keyword 'cube' " + list);
}

TEST(ParserErrors, UnreadableFile) {
  {
    const auto result = rt::load_scene_file("/nonexistent/dir/x.scene");
    const auto* e = std::get_if<rt::ParseError>(&result);
    REQUIRE(e != nullptr);
    CHECK_EQ(e->to_string(), std::string("/nonexistent/dir/x.scene:1:1: error: cannot open file: "
                                         "No such file or directory"));
  }
  {
    const auto result = rt::load_scene_file("/");
    const auto* e = std::get_if<rt::ParseError>(&result);
    REQUIRE(e != nullptr);
    CHECK_EQ(e->to_string(), std::string("/:1:1: error: cannot read file: Is a directory"));
  }
}

TEST(ParserFiles, LoadsAFileAndNamesItInErrors) {
  const std::string path = "scene_parser_test_tmp.scene";
  std::FILE* f = std::fopen(path.c_str(), "wb");
  REQUIRE(f != nullptr);
  const std::string text = "sphere center 0 0 0 radius 1\nsphere center 0 0 0 radius 0\n";
  std::fwrite(text.data(), 1, text.size(), f);
  std::fclose(f);
  const auto result = rt::load_scene_file(path);
  std::remove(path.c_str());
  const auto* e = std::get_if<rt::ParseError>(&result);
  REQUIRE(e != nullptr);
  CHECK_EQ(e->to_string(), path + ":2:28: error: sphere: 'radius' must be positive, got 0");
}

// --------------------------------------------------------------------------------------
// Every keyword, with its values.

TEST(Parser, DefaultsOfAnEmptyScene) {
  const rt::Scene scene = parse("# nothing but a comment\n\n");
  CHECK_EQ(scene.camera.eye, (Point3{0, 0, 5}));
  CHECK_EQ(scene.camera.at, (Point3{0, 0, 0}));
  CHECK_EQ(scene.camera.up, (Vec3{0, 1, 0}));
  CHECK(scene.camera.projection == rt::CameraSpec::Projection::FieldOfView);
  CHECK_EQ(scene.camera.fov_degrees, 45.0);
  CHECK_EQ(scene.camera.distance, 1.0);
  CHECK_EQ(scene.background, (rt::Color{0, 0, 0}));
  REQUIRE(scene.materials.size() == 1u);
  CHECK_EQ(scene.materials[0].name, std::string("default"));
  CHECK(scene.nodes.empty());
  // No light line: an ambient light and one directional light.
  REQUIRE(scene.lights.size() == 2u);
  CHECK(scene.lights[0].kind == rt::LightKind::Ambient);
  CHECK_NEAR(scene.lights[0].intensity, 0.1, kTol);
  CHECK(scene.lights[1].kind == rt::LightKind::Directional);
  CHECK_NEAR(scene.lights[1].intensity, 1.0, kTol);
  const double c = -1.0 / std::sqrt(3.0);
  check_point(scene.lights[1].direction, {c, c, c}, __LINE__);
}

TEST(Parser, OnlyASphere) {
  const rt::Scene scene = parse("sphere center 0 0 -3 radius 1");
  REQUIRE(scene.nodes.size() == 1u);
  CHECK_EQ(scene.nodes[0].name, std::string("sphere1"));
  CHECK_EQ(scene.nodes[0].material, 0);
  CHECK_EQ(scene.nodes[0].parent, -1);
  CHECK(scene.nodes[0].parent_from_local.is_identity());
  CHECK_EQ(scene.primitives().size(), 1u);
  CHECK_EQ(scene.lights.size(), 2u);
}

TEST(Parser, Camera) {
  const rt::Scene a = parse("camera eye 0 1.6 6  at 0 1.2 0  up 0 1 0  fov 40");
  CHECK_EQ(a.camera.eye, (Point3{0, 1.6, 6}));
  CHECK_EQ(a.camera.at, (Point3{0, 1.2, 0}));
  CHECK_EQ(a.camera.fov_degrees, 40.0);
  CHECK(a.camera.projection == rt::CameraSpec::Projection::FieldOfView);

  // Keys in any order; window with distance.
  const rt::Scene b = parse("camera distance 1.5 window 2 1.5 up 0 2 0 eye 1 2 3");
  CHECK(b.camera.projection == rt::CameraSpec::Projection::Window);
  CHECK_EQ(b.camera.window_width, 2.0);
  CHECK_EQ(b.camera.window_height, 1.5);
  CHECK_EQ(b.camera.distance, 1.5);
  CHECK_EQ(b.camera.up, (Vec3{0, 2, 0}));
  CHECK_EQ(b.camera.eye, (Point3{1, 2, 3}));

  // fov with distance.
  const rt::Scene c = parse("camera fov 60 distance 2");
  CHECK_EQ(c.camera.fov_degrees, 60.0);
  CHECK_EQ(c.camera.distance, 2.0);
}

TEST(Parser, BackgroundAndMaterials) {
  const rt::Scene scene = parse(
      "background 0.05 0.05 0.1\n"
      "material snow color 0.95 0.95 1  ambient 0.2 diffuse 0.8 specular 0.3 shininess 30\n"
      "material name coal color 0 0 0\n"
      "material carrot\n"
      "sphere center 0 0 0 radius 1 material coal\n"
      "sphere center 0 0 0 radius 1 material default\n"
      "sphere center 0 0 0 radius 1 material snow\n");
  CHECK_EQ(scene.background, (rt::Color{0.05, 0.05, 0.1}));
  REQUIRE(scene.materials.size() == 4u);
  const rt::Material& snow = scene.materials[1];
  CHECK_EQ(snow.name, std::string("snow"));
  CHECK_EQ(snow.color, (rt::Color{0.95, 0.95, 1}));
  CHECK_EQ(snow.ambient, 0.2);
  CHECK_EQ(snow.diffuse, 0.8);
  CHECK_EQ(snow.specular, 0.3);
  CHECK_EQ(snow.shininess, 30.0);
  CHECK_EQ(scene.materials[2].name, std::string("coal"));
  CHECK_EQ(scene.materials[2].color, (rt::Color{0, 0, 0}));
  // Unset keys keep the default material's values.
  const rt::Material defaults;
  CHECK_EQ(scene.materials[3].name, std::string("carrot"));
  CHECK_EQ(scene.materials[3].color, defaults.color);
  CHECK_EQ(scene.materials[3].shininess, defaults.shininess);
  REQUIRE(scene.nodes.size() == 3u);
  CHECK_EQ(scene.nodes[0].material, 2);
  CHECK_EQ(scene.nodes[1].material, 0);
  CHECK_EQ(scene.nodes[2].material, 1);
}

TEST(Parser, Lights) {
  const rt::Scene scene = parse(
      "light ambient color 1 0.5 1 intensity 0.2\n"
      "light point position 4 6 5  color 1 1 0.9  intensity 1\n"
      "light directional direction 0 -2 0  intensity 0.5\n"
      "light point position 1 2 3\n");
  REQUIRE(scene.lights.size() == 4u);  // no default lights once any is given
  CHECK(scene.lights[0].kind == rt::LightKind::Ambient);
  CHECK_EQ(scene.lights[0].color, (rt::Color{1, 0.5, 1}));
  CHECK_EQ(scene.lights[0].intensity, 0.2);
  CHECK(scene.lights[1].kind == rt::LightKind::Point);
  CHECK_EQ(scene.lights[1].position, (Point3{4, 6, 5}));
  CHECK_EQ(scene.lights[1].color, (rt::Color{1, 1, 0.9}));
  CHECK(scene.lights[2].kind == rt::LightKind::Directional);
  CHECK_EQ(scene.lights[2].direction, (Vec3{0, -1, 0}));  // unit length
  CHECK_EQ(scene.lights[2].color, (rt::Color{1, 1, 1}));
  CHECK_EQ(scene.lights[2].intensity, 0.5);
  CHECK_EQ(scene.lights[3].intensity, 1.0);
}

TEST(Parser, EveryShape) {
  const rt::Scene scene = parse(
      "plane name ground point 0 -1 0 normal 0 2 0\n"
      "sphere name body center 0 0.8 0 radius 0.8\n"
      "ellipsoid name egg center 2 1 0 radii 0.5 1 0.25\n"
      "quadric name q coefficients 1 1 -1 0 0 0 0 0 0 -0.2\n"
      "triangle name t v 0 0 0  v 1 0 0  v 0 1 0\n"
      "cylinder name hat base 0 2.6 0 top 0 3.2 0 radius 0.3\n"
      "cylinder name pipe base 0 0 0 top 1 0 0 radius 0.1 open\n"
      "cone name nose base 0 2.1 0.3 apex 0 2.1 0.75 radius 0.08\n"
      "cone name funnel open base 0 0 0 apex 0 1 0 radius 1\n");
  REQUIRE(scene.nodes.size() == 9u);
  const auto& plane = shape_of<rt::Plane>(scene, 0);
  CHECK_EQ(plane.point(), (Point3{0, -1, 0}));
  CHECK_EQ(plane.unit_normal(), (Vec3{0, 1, 0}));
  const auto& body = shape_of<rt::Sphere>(scene, 1);
  CHECK_EQ(body.centre(), (Point3{0, 0.8, 0}));
  CHECK_EQ(body.radius(), 0.8);
  const auto& egg = shape_of<rt::Ellipsoid>(scene, 2);
  CHECK_EQ(egg.centre(), (Point3{2, 1, 0}));
  CHECK_EQ(egg.radii(), (Vec3{0.5, 1, 0.25}));
  const auto& q = shape_of<rt::Quadric>(scene, 3);
  CHECK_EQ(q.coefficients()[2], -1.0);
  CHECK_EQ(q.coefficients()[9], -0.2);
  const auto& t = shape_of<rt::Triangle>(scene, 4);
  CHECK_EQ(t.vertex(1), (Point3{1, 0, 0}));
  CHECK_EQ(t.vertex(2), (Point3{0, 1, 0}));
  CHECK(shape_of<rt::Cylinder>(scene, 5).capped());
  check_point(shape_of<rt::Cylinder>(scene, 5).centre(), {0, 2.9, 0}, __LINE__);
  CHECK(!shape_of<rt::Cylinder>(scene, 6).capped());
  check_point(shape_of<rt::Cone>(scene, 7).centre(), {0, 2.1, 0.525}, __LINE__);
  CHECK_EQ(std::string(scene.nodes[8].shape->kind_name()), std::string("cone"));
  CHECK_EQ(scene.find("funnel"), 8);
  CHECK_EQ(scene.primitives().size(), 9u);
}

// Components up to the 1e30 cap square to 1e60 at most: huge directions normalise exactly.
TEST(Parser, HugeDirectionsNormalise) {
  const rt::Scene scene = parse(
      "camera eye 1e30 0 0 at -1e30 0 0 up 0 1e30 1e30\n"
      "light directional direction -1e30 0 1e30\n"
      "plane point 0 0 0 normal 1e30 1e30 0\n"
      "sphere center 0 0 0 radius 1 rotate 1e30 0 0 90\n"
      "triangle v -1e30 -1e30 0 v 1e30 -1e30 0 v 0 1e30 0\n"
      "cylinder base 0 -1e29 0 top 0 1e29 0 radius 1e29\n");
  const double h = std::sqrt(0.5);
  CHECK_NEAR(scene.lights[0].direction.x, -h, kTol);
  CHECK_NEAR(scene.lights[0].direction.z, h, kTol);
  const Vec3 n = shape_of<rt::Plane>(scene, 0).unit_normal();
  CHECK_NEAR(n.x, h, kTol);
  CHECK_NEAR(n.y, h, kTol);
  // rotate 1e30 0 0 90 is a quarter turn about x: y goes to z.
  check_point(scene.primitives()[1].world_from_object.apply_point({0, 1, 0}), {0, 0, 1},
              __LINE__);
  const Vec3 tn = shape_of<rt::Triangle>(scene, 2).normal({0, 0, 0});
  CHECK_NEAR(tn.z, 1.0, kTol);
  CHECK(rt::is_finite(shape_of<rt::Cylinder>(scene, 3).centre()));
}

TEST(Parser, CommentsBlankLinesCrlfAndTabs) {
  const rt::Scene scene = parse(
      "# a snowman\r\n"
      "\r\n"
      "material\tsnow\tcolor 1 1 1   # trailing comment\r\n"
      "   \t  \r\n"
      "sphere\tname body\t\tcenter 0 0.8 0 radius 0.8 material snow\r\n");
  REQUIRE(scene.nodes.size() == 1u);
  CHECK_EQ(scene.nodes[0].name, std::string("body"));
  CHECK_EQ(scene.nodes[0].material, 1);
  CHECK_EQ(shape_of<rt::Sphere>(scene, 0).radius(), 0.8);
}

TEST(Parser, NamesMayReuseKeyWords) {
  // A name is exactly the next word, even when it reads like a key.
  const rt::Scene scene = parse("cylinder name top base 0 0 0 top 0 1 0 radius 1");
  CHECK_EQ(scene.nodes[0].name, std::string("top"));
}

TEST(Parser, AMaterialNamedLikeAKeyUsesTheKeyedForm) {
  const rt::Scene scene = parse("material name color color 1 0 0\n");
  REQUIRE(scene.materials.size() == 2u);
  CHECK_EQ(scene.materials[1].name, std::string("color"));
  CHECK_EQ(scene.materials[1].color, (rt::Color{1, 0, 0}));
}

TEST(Parser, GeneratedNamesAreUniqueAmongSiblings) {
  const rt::Scene scene = parse(
      "sphere center 0 0 0 radius 1\n"
      "sphere name sphere1 center 0 0 0 radius 1\n"
      "group\n"
      "  sphere center 0 0 0 radius 1\n"
      "  sphere name a center 0 0 0 radius 1\n"
      "end\n"
      "group name g\n"
      "  sphere name a center 0 0 0 radius 1\n"  // same name, another group: allowed
      "end\n");
  CHECK_EQ(scene.nodes[0].name, std::string("sphere2"));  // sphere1 is taken by a sibling
  CHECK_EQ(scene.nodes[1].name, std::string("sphere1"));
  CHECK_EQ(scene.nodes[2].name, std::string("group1"));
  CHECK_EQ(scene.path_name(3), std::string("group1/sphere3"));
  CHECK_EQ(scene.path_name(4), std::string("group1/a"));
  CHECK_EQ(scene.path_name(6), std::string("g/a"));
}

// --------------------------------------------------------------------------------------
// The tree and the transform conventions.

TEST(Parser, GroupTreeAndPathNames) {
  const rt::Scene scene = parse(
      "group name snowman\n"
      "  sphere name body center 0 0.8 0 radius 0.8\n"
      "  group name head\n"
      "    sphere name ball center 0 2 0 radius 0.4\n"
      "    cone name nose base 0 2 0.3 apex 0 2 0.7 radius 0.08\n"
      "  end\n"
      "end\n"
      "plane name ground point 0 0 0 normal 0 1 0\n");
  REQUIRE(scene.nodes.size() == 6u);
  CHECK(scene.nodes[0].is_group());
  CHECK_EQ(scene.nodes[0].parent, -1);
  CHECK_EQ(scene.nodes[0].children, (std::vector<int>{1, 2}));
  CHECK_EQ(scene.nodes[2].children, (std::vector<int>{3, 4}));
  CHECK_EQ(scene.nodes[4].parent, 2);
  CHECK_EQ(scene.nodes[5].parent, -1);
  CHECK_EQ(scene.path_name(4), std::string("snowman/head/nose"));
  CHECK_EQ(scene.find("snowman/head/nose"), 4);
  CHECK_EQ(scene.find("ground"), 5);
  CHECK_EQ(scene.primitives().size(), 4u);
}

TEST(Parser, TransformsApplyInTheOrderWritten) {
  const rt::Scene scene = parse(
      "sphere name a center 0 0 0 radius 1 scale 2 translate 0 0 -10\n"
      "sphere name b center 0 0 0 radius 1 translate 0 0 -10 scale 2\n"
      "sphere name c center 0 0 0 radius 1 scale 1 2 3\n");
  // a: scaled, then moved; b: moved, then scaled (the move doubles too).
  check_point(scene.world_from_node(0).apply_point({1, 0, 0}), {2, 0, -10}, __LINE__);
  check_point(scene.world_from_node(1).apply_point({1, 0, 0}), {2, 0, -20}, __LINE__);
  check_point(scene.world_from_node(2).apply_point({1, 1, 1}), {1, 2, 3}, __LINE__);
}

TEST(Parser, RotateIsRightHandedInDegrees) {
  const rt::Scene scene = parse(
      "sphere center 0 0 0 radius 1 rotate 0 1 0 90\n"
      "sphere center 0 0 0 radius 1 rotate 0 0 1 90\n"
      "sphere center 0 0 0 radius 1 rotate 0 5 0 90\n");  // the axis need not be unit
  // About +y by 90 degrees, +x turns into -z; about +z, +x turns into +y.
  check_point(scene.world_from_node(0).apply_point({1, 0, 0}), {0, 0, -1}, __LINE__);
  check_point(scene.world_from_node(1).apply_point({1, 0, 0}), {0, 1, 0}, __LINE__);
  check_point(scene.world_from_node(2).apply_point({1, 0, 0}), {0, 0, -1}, __LINE__);
}

TEST(Parser, RotateAboutAPointKeepsItFixed) {
  const rt::Scene scene = parse("sphere center 0 0 0 radius 1 rotate 0 0 1 90 about 1 0 0");
  const rt::Transform m = scene.world_from_node(0);
  check_point(m.apply_point({1, 0, 0}), {1, 0, 0}, __LINE__);
  check_point(m.apply_point({1, 0, 5}), {1, 0, 5}, __LINE__);  // the whole axis stays
  check_point(m.apply_point({2, 0, 0}), {1, 1, 0}, __LINE__);
  check_point(m.apply_point({0, 0, 0}), {1, -1, 0}, __LINE__);
}

TEST(Parser, SeveralRotationsAndAbouts) {
  // Two quarter turns about +y, each about its own point.
  const rt::Scene scene = parse(
      "sphere center 0 0 0 radius 1 rotate 0 1 0 90 about 1 0 0 rotate 0 1 0 90 translate 0 1 0");
  // (0,0,0) -> about (1,0,0) by 90: (1,0,1)... then about the origin by 90: (1,0,-1), up 1.
  const rt::Transform m = scene.world_from_node(0);
  check_point(m.apply_point({0, 0, 0}), {1, 1, -1}, __LINE__);
}

TEST(Parser, GroupTransformAppliesAfterThePartsOwn) {
  const rt::Scene scene = parse(
      "group name g translate 0 0 -10\n"
      "  sphere name s center 0 0 0 radius 1 scale 2\n"
      "end\n"
      "group name h rotate 0 1 0 90\n"
      "  sphere name s center 0 0 0 radius 1 translate 1 0 0\n"
      "end\n");
  // world = group · part: scale first, then the group's move (not (2, 0, -20)).
  check_point(scene.world_from_node(1).apply_point({1, 0, 0}), {2, 0, -10}, __LINE__);
  // Moved to +x, then turned with the group: ends at -z.
  check_point(scene.world_from_node(3).apply_point({0, 0, 0}), {0, 0, -1}, __LINE__);
  // The primitive carries the same world transform.
  REQUIRE(scene.primitives().size() == 2u);
  check_point(scene.primitives()[0].world_from_object.apply_point({1, 0, 0}), {2, 0, -10},
              __LINE__);
}

TEST(Parser, TheIssuesExampleParses) {
  const rt::Scene scene = parse(
      "camera eye 0 1.6 6  at 0 1.2 0  up 0 1 0  fov 40        # or: window 2 1.5 distance 1\n"
      "background 0.05 0.05 0.1\n"
      "material snow color 0.95 0.95 1  ambient 0.2 diffuse 0.8 specular 0.3 shininess 30\n"
      "material floor color 0.5 0.5 0.5\n"
      "material black color 0 0 0\n"
      "material carrot color 1 0.5 0\n"
      "light ambient color 1 1 1 intensity 0.2\n"
      "light point position 4 6 5  color 1 1 1  intensity 1\n"
      "light directional direction -1 -2 -1  color 1 1 1  intensity 0.5\n"
      "plane name ground point 0 0 0 normal 0 1 0 material floor\n"
      "group name snowman rotate 0 1 0 20 about 0 0 0\n"
      "  sphere name body center 0 0.8 0 radius 0.8 material snow\n"
      "  ellipsoid name egg center 2 1 0 radii 0.5 1 0.5 material snow\n"
      "  quadric name q coefficients 1 1 -1 0 0 0 0 0 0 -0.2 material snow\n"
      "  triangle name t v 0 0 0  v 1 0 0  v 0 1 0 material snow\n"
      "  cylinder name hat base 0 2.6 0 top 0 3.2 0 radius 0.3 material black\n"
      "  cone name nose base 0 2.1 0.3 apex 0 2.1 0.75 radius 0.08 material carrot\n"
      "end\n");
  CHECK_EQ(scene.nodes.size(), 8u);
  CHECK_EQ(scene.lights.size(), 3u);
  CHECK_EQ(scene.path_name(scene.find("snowman/nose")), std::string("snowman/nose"));
}

}  // namespace

// --------------------------------------------------------------------------------------
// `mesh`: an OBJ file relative to the scene file, usemtl -> face materials, one warning for
// the degenerate triangles, errors at the `file` value or inside the OBJ.

namespace {

void write_file(const std::string& path, const std::string& text) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  REQUIRE(f != nullptr);
  std::fwrite(text.data(), 1, text.size(), f);
  std::fclose(f);
}

}  // namespace

TEST(ParserMesh, LoadsRelativeToTheSceneMapsUsemtlAndWarnsOnce) {
  // A tetrahedron: two faces with `usemtl red` (a scene material), one with an unknown
  // name, one with none; plus two zero-area triangles.
  write_file("parser_mesh_tmp.obj",
             "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 2 0 0\n"
             "f 1 3 2\nusemtl red\nf 1 2 4\nf 2 3 4\nusemtl nosuch\nf 1 4 3\n"
             "f 1 2 5\nf 2 5 1\n");
  const std::string scene_text =
      "material red color 1 0 0\nmaterial grey color 0.5 0.5 0.5\n"
      "mesh name tet file parser_mesh_tmp.obj material grey smooth off\n";
  std::vector<rt::ParseError> warnings;
  const auto result = rt::parse_scene(scene_text, "./parser_mesh_tmp.scene", &warnings);
  std::remove("parser_mesh_tmp.obj");
  const auto* scene = std::get_if<rt::Scene>(&result);
  REQUIRE(scene != nullptr);
  const rt::SceneNode& node = scene->nodes.back();
  CHECK_EQ(node.name, std::string("tet"));
  CHECK_EQ(std::string(node.shape->kind_name()), std::string("mesh"));
  const int red = 1, grey = 2;
  CHECK_EQ(node.material, grey);
  REQUIRE(node.face_materials.size() == 6u);
  const int expected[] = {grey, red, red, grey, grey, grey};
  for (int i = 0; i < 6; ++i) CHECK_EQ(node.face_materials[i], expected[i]);
  // The unknown name at its usemtl, then the degenerate triangles.
  REQUIRE(warnings.size() == 2u);
  CHECK_EQ(warnings[0].to_string(),
           std::string("./parser_mesh_tmp.obj:10:1: error: usemtl 'nosuch': no material of that "
                       "name in the scene or its material files, so its faces get the default "
                       "one"));
  CHECK_EQ(warnings[1].to_string(),
           std::string("./parser_mesh_tmp.scene:3:20: error: mesh: 2 degenerate triangles "
                       "skipped (zero area)"));
}

TEST(ParserMesh, Errors) {
  const auto missing = rt::parse_scene("mesh file nowhere.obj\n", "dir/a.scene");
  const auto* e = std::get_if<rt::ParseError>(&missing);
  REQUIRE(e != nullptr);
  CHECK_EQ(e->to_string(), std::string("dir/a.scene:1:11: error: mesh: cannot open mesh file "
                                       "'dir/nowhere.obj': No such file or directory"));
  // A directory is reported at the `file` value too, in read_source_file's words.
  const auto directory = rt::parse_scene("mesh file /\n", "dir/a.scene");
  e = std::get_if<rt::ParseError>(&directory);
  REQUIRE(e != nullptr);
  CHECK_EQ(e->to_string(),
           std::string("dir/a.scene:1:11: error: mesh: cannot read mesh file '/': Is a directory"));
  write_file("parser_mesh_bad_tmp.obj", "v 0 0 0\nv 1 0 0\nf 1 2 7\n");
  const auto bad = rt::parse_scene("mesh file parser_mesh_bad_tmp.obj\n", "b.scene");
  std::remove("parser_mesh_bad_tmp.obj");
  e = std::get_if<rt::ParseError>(&bad);
  REQUIRE(e != nullptr);
  CHECK(e->to_string().rfind("parser_mesh_bad_tmp.obj:3:", 0) == 0);
  const auto smooth = rt::parse_scene("mesh file x.obj smooth maybe\n", "c.scene");
  e = std::get_if<rt::ParseError>(&smooth);
  REQUIRE(e != nullptr);
  CHECK_EQ(e->to_string(),
           std::string("c.scene:1:24: error: mesh: 'smooth' takes 'on' or 'off', got 'maybe'"));
}
