// `trace` against hand computation, on the embedded snowman and on small scenes.
#include "app/trace.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "app/default_scene.h"
#include "harness/test.h"
#include "json_value.h"
#include "scene/fifo_feed.h"
#include "scene/parser.h"
#include "scene/source_file.h"
#include "test_scenes.h"

using test_scenes::parse;

TEST(Trace, SphereHeadOn) {
  // A unit sphere at (0,0,-10); the ray from the origin along -z hits it at z = -9, t = 9.
  const rt::Scene s = parse("sphere name ball center 0 0 -10 radius 1\n");
  CHECK_EQ(rt::trace_json(s, {{0, 0, 0}, {0, 0, -1}}, {}),
           std::string("{\"hit\": true, \"t\": 9, \"object\": \"ball\", \"point\": [0, 0, -9], "
                       "\"normal\": [0, 0, 1]}"));
  // V = (0, 0, -2): the same point at t = 4.5 (t is for V as given).
  CHECK(rt::trace_json(s, {{0, 0, 0}, {0, 0, -2}}, {}).find("\"t\": 4.5,") != std::string::npos);
  CHECK_EQ(rt::trace_json(s, {{0, 0, 0}, {0, 1, 0}}, {}), std::string("{\"hit\": false}"));
}

TEST(Trace, NamesIncludeGroups) {
  const rt::Scene s = parse(
      "group name outer\n group name inner\n  sphere name ball center 0 0 -5 radius 1\n end\n"
      "end\n");
  CHECK(rt::trace_json(s, {{0, 0, 0}, {0, 0, -1}}, {}).find("\"object\": \"outer/inner/ball\"") !=
        std::string::npos);
}

TEST(Trace, SnowmanNose) {
  // The nose points toward the camera; a ray straight along -z into the carrot's tip region
  // must name snowman/nose.
  const rt::Scene s = test_scenes::snowman();
  const int nose = s.find("snowman/nose");
  REQUIRE(nose >= 0);
  const rt::Point3 c = s.world_centre(nose);
  const std::string json = rt::trace_json(s, {{c.x, c.y, c.z + 5}, {0, 0, -1}}, {});
  CHECK(json.find("\"object\": \"snowman/nose\"") != std::string::npos);
}

TEST(Trace, ShadowRayReport) {
  // Ground plane y = 0, a sphere above it at y = 2. From the hit at the origin toward a
  // light straight above, the sphere blocks; toward a light off to the side, nothing does.
  const rt::Scene s = parse(
      "plane name ground point 0 0 0 normal 0 1 0\n"
      "sphere name ball center 0 2 0 radius 0.5\n");
  const rt::Ray down{{0, 1, 3}, {0, -1, -3}};  // reaches (0, 0, 0) at t = 1
  const std::string blocked = rt::trace_json(s, down, {rt::Point3{0, 10, 0}});
  CHECK(blocked.find("\"blocked\": true, \"by\": \"ball\"") != std::string::npos);
  const std::string open = rt::trace_json(s, down, {rt::Point3{10, 10, 0}});
  CHECK(open.find("\"blocked\": false") != std::string::npos);
  // A light under the ground is behind the surface seen from above: no shadow ray.
  const std::string behind = rt::trace_json(s, down, {rt::Point3{0, -5, 0}});
  CHECK(behind.find("\"shadow\": {\"behind\": true}}") != std::string::npos);
}

TEST(Trace, JsonNumbersHave17Digits) {
  CHECK_EQ(rt::json_number(0.1), std::string("0.10000000000000001"));
  CHECK_EQ(rt::json_number(9), std::string("9"));
  CHECK_EQ(rt::json_number(1.0 / 0.0), std::string("null"));
}

TEST(Trace, MeshFacesNameTheirObjPart) {
  // scenes/models/cube.obj puts each face of [-1, 1]³ in a `g` group of its own.
  auto r = rt::parse_scene("mesh name box file models/cube.obj\n",
                           std::string(RAYTERM_SCENES_DIR) + "/t.scene");
  REQUIRE(std::holds_alternative<rt::Scene>(r));
  const rt::Scene& s = std::get<rt::Scene>(r);
  const std::string front = rt::trace_json(s, {{0.2, 0.3, 5}, {0, 0, -1}}, {});
  CHECK(front.find("\"t\": 4, \"object\": \"box/front\"") != std::string::npos);
  const std::string right = rt::trace_json(s, {{5, 0.2, 0.1}, {-1, 0, 0}}, {});
  CHECK(right.find("\"object\": \"box/right\"") != std::string::npos);
}

TEST(Trace, RaysFileErrorsWithLineAndColumn) {
  struct Case {
    const char* text;
    const char* error;  // empty: parses
  };
  const Case cases[] = {
      {"# rays\n0 0 5 0 0 -1\n\n1 2 3 4 5 6  # a comment\r\n", ""},
      {"0 0 5 0 0\n", "r.txt:1:1: error: a ray takes 6 numbers (OX OY OZ DX DY DZ), got 5"},
      {"0 0 5 0 0 -1\n  0 0 5 0 x -1\n", "r.txt:2:11: error: 'x' is not a number"},
      {"0 0 5 0 0 1e999\n", "r.txt:1:11: error: '1e999' is not a finite number"},
      {"0 0 5 0x1 0 -1\n", "r.txt:1:7: error: '0x1' is not a number"},
      {"1 2 3 0 0 0\n", "r.txt:1:7: error: the ray's direction is zero"},
  };
  for (const Case& c : cases) {
    TEST_CONTEXT("rays " << test::to_text(c.text));
    const auto r = rt::parse_rays(c.text, "r.txt");
    if (*c.error == '\0') {
      REQUIRE(std::holds_alternative<std::vector<rt::Ray>>(r));
      CHECK_EQ(std::get<std::vector<rt::Ray>>(r).size(), size_t{2});
    } else {
      const auto* e = std::get_if<rt::ParseError>(&r);
      CHECK(e != nullptr);
      if (e) CHECK_EQ(e->to_string(), std::string(c.error));
    }
  }
}

TEST(Trace, FromASurface) {
  // A ray whose origin lies on a quadric: the origin is never the hit. On the radius-5 sphere
  // at (5, 0, 0): tangent, no hit; grazing in at 1e-6, the chord's other end
  // t = 1e-5/(1 + 1e-12) at (5 - 1e-11, 1e-5, 0) (not t ~ 1e-10, the origin's rounding).
  const rt::Scene s = parse(
      "sphere name ball center 0 0 0 radius 5\n"
      "cylinder name post base 20 -5 0 top 20 5 0 radius 2\n");
  CHECK_EQ(rt::trace_json(s, {{5, 0, 0}, {0, 1, 0}}, {}), std::string("{\"hit\": false}"));
  CHECK_EQ(rt::trace_json(s, {{5, 0, 0}, {1e-6, 1, 0}}, {}), std::string("{\"hit\": false}"));
  const std::string in = rt::trace_json(s, {{5, 0, 0}, {-1e-6, 1, 0}}, {});
  CHECK(in.find("\"t\": 9.99999999998999") != std::string::npos);
  CHECK(in.find("\"object\": \"ball\"") != std::string::npos);
  // On the post's side at (22, 0, 0), leaving at 1e-8: nothing; across it: t = 4.
  CHECK_EQ(rt::trace_json(s, {{22, 0, 0}, {1e-8, 0, 1}}, {}), std::string("{\"hit\": false}"));
  CHECK(rt::trace_json(s, {{22, 0, 0}, {-1, 0, 0}}, {}).find("\"t\": 4, \"object\": \"post\"") !=
        std::string::npos);
}

TEST(Trace, QuadricOfTinyCoefficients) {
  // x² + y² + z² - 1 = 0 times 1e-300 is the unit sphere: from (0, 0, 10) down -z, t = 9.
  const rt::Scene s =
      parse("quadric name q coefficients 1e-300 1e-300 1e-300 0 0 0 0 0 0 -1e-300\n");
  CHECK(rt::trace_json(s, {{0, 0, 10}, {0, 0, -1}}, {}).find("\"t\": 9, \"object\": \"q\"") !=
        std::string::npos);
}

namespace {

// The number after "KEY": in a trace's JSON (NaN when absent or null).
double json_field(const std::string& json, const std::string& key) {
  const std::optional<json::Value> v = json::parse(json);
  const json::Value* field = v ? v->member(key) : nullptr;
  const auto* n = field ? std::get_if<json::Number>(&field->v) : nullptr;
  return n ? n->value : std::nan("");
}

// The point of a trace's JSON, (NaN, NaN, NaN) when absent.
rt::Point3 json_point(const std::string& json) {
  const std::optional<json::Value> v = json::parse(json);
  const json::Value* field = v ? v->member("point") : nullptr;
  const auto* xyz = field ? std::get_if<json::Array>(&field->v) : nullptr;
  rt::Point3 p{std::nan(""), std::nan(""), std::nan("")};
  for (std::size_t i = 0; xyz && i < 3 && i < xyz->size(); ++i) {
    if (const auto* n = std::get_if<json::Number>(&(*xyz)[i].v)) p[static_cast<int>(i)] = n->value;
  }
  return p;
}

std::string json_object(const std::string& json) {
  const std::optional<json::Value> v = json::parse(json);
  const json::Value* field = v ? v->member("object") : nullptr;
  const auto* name = field ? std::get_if<std::string>(&field->v) : nullptr;
  return name ? *name : "(none)";
}

}  // namespace

TEST(Trace, TinyAndHugeDirectionsHitWhatTheirUnitVectorHits) {
  // Each shape on the z axis, seen from (0, 0, 10) along d = (0.01, -0.02, -1). The direction
  // s·d hits the same object at the same point, t scaled by 1/s (t is for V as given), for s
  // from 1e-300 (V·V underflows to 0 unscaled: the sphere's 1/(V·V) would be inf) to 1e150.
  const char* const shapes[] = {
      "sphere name s center 0 0 0 radius 1\n",
      "ellipsoid name s center 0 0 0 radii 1 2 0.5\n",
      "quadric name s coefficients 1 1 1 0 0 0 0 0 0 -1\n",
      "cylinder name s base 0 -1 0 top 0 1 0 radius 0.5\n",
      "cone name s base 0 -1 0 apex 0 1 0 radius 1\n",
      "triangle name s v -1 -1 0 v 1 -1 0 v 0 1 0\n",
      "plane name s point 0 0 -1 normal 0 0 1\n",
  };
  const rt::Point3 eye{0, 0, 10};
  const rt::Vec3 d{0.01, -0.02, -1};
  for (const char* shape : shapes) {
    const rt::Scene scene = parse(shape);
    const std::string unit = rt::trace_json(scene, {eye, d}, {});
    TEST_CONTEXT(shape << unit);
    REQUIRE(json_object(unit) == "s");
    const double t = json_field(unit, "t");
    for (const double s : {1e-300, 1e-200, 1e-160, 1e150}) {
      const std::string json = rt::trace_json(scene, {eye, s * d}, {});
      TEST_CONTEXT("s = " << s << ": " << json);
      CHECK_EQ(json_object(json), std::string("s"));
      CHECK_NEAR(json_field(json, "t") * s, t, 1e-12 * t);
      CHECK(length(json_point(json) - json_point(unit)) < 1e-12);
    }
    // A subnormal direction hits too; its t (about 1e312) has no JSON number: null.
    const std::string subnormal = rt::trace_json(scene, {eye, 1e-312 * d}, {});
    CHECK_EQ(json_object(subnormal), std::string("s"));
    CHECK(subnormal.find("\"t\": null") != std::string::npos);
  }
}

namespace {

// `trace --rays` of `text` through trace_rays, read from a regular file or from a FIFO: the
// pieces written, in order, and the error.
struct TracedRays {
  std::vector<std::string> pieces;
  std::optional<rt::ParseError> error;
};

TracedRays trace_rays_of(const rt::Scene& scene, const std::string& text, bool pipe) {
  const std::string path =
      (std::filesystem::temp_directory_path() / (pipe ? "rayterm-rays.fifo" : "rayterm-rays.txt"))
          .string();
  pid_t feeder = 0;
  if (pipe) {
    REQUIRE(rt_test::make_fifo(path));
    feeder = rt_test::feed_fifo(path, text);
  } else {
    std::ofstream(path, std::ios::binary) << text;
  }
  TracedRays traced;
  auto opened = rt::SourceStream::open(path);
  REQUIRE(std::holds_alternative<rt::SourceStream>(opened));
  traced.error = rt::trace_rays(scene, std::get<rt::SourceStream>(opened), "r.txt", {},
                                [&](std::string_view piece) {
                                  traced.pieces.emplace_back(piece);
                                  return true;
                                });
  if (pipe) rt_test::wait_for(feeder);
  std::filesystem::remove(path);
  return traced;
}

}  // namespace

TEST(Trace, RaysFileIsTracedAsItIsReadInBoundedPieces) {
  // 6,000 rays give about 300 KB of JSON: written in pieces of about kTraceOutputBytes (each
  // less than that and one line more), never held whole; the lines are trace_json's, in order.
  const rt::Scene s = parse("sphere name ball center 0 0 0 radius 1\n");
  std::string text;
  std::string expected;
  for (int i = 0; i < 6000; ++i) {
    const double x = (i % 7) * 0.25;
    text += std::to_string(x) + " 0 5 0 0 -1\n";
    expected += rt::trace_json(s, {{x, 0, 5}, {0, 0, -1}}, {}) + "\n";
  }
  for (const bool pipe : {false, true}) {
    TEST_CONTEXT((pipe ? "a FIFO" : "a regular file"));
    const TracedRays traced = trace_rays_of(s, text, pipe);
    CHECK(!traced.error);
    CHECK(traced.pieces.size() > 3);
    std::string all;
    for (const std::string& piece : traced.pieces) {
      CHECK(piece.size() < rt::kTraceOutputBytes + 200);
      all += piece;
    }
    CHECK(all == expected);
  }
}

TEST(Trace, RaysFileRefusedAtItsEndWritesNothing) {
  // Validated whole before the first ray is traced: a bad last line is its error and nothing
  // else, from a regular file as from a pipe (its bytes kept for the second reading).
  const rt::Scene s = parse("sphere name ball center 0 0 0 radius 1\n");
  std::string text;
  for (int i = 0; i < 6000; ++i) text += "0 0 5 0 0 -1\n";
  text += "bogus\n";
  for (const bool pipe : {false, true}) {
    TEST_CONTEXT((pipe ? "a FIFO" : "a regular file"));
    const TracedRays traced = trace_rays_of(s, text, pipe);
    REQUIRE(traced.error.has_value());
    CHECK_EQ(traced.error->to_string(),
             std::string("r.txt:6001:1: error: a ray takes 6 numbers (OX OY OZ DX DY DZ), got 1"));
    CHECK_EQ(traced.pieces.size(), size_t{0});
  }
}
