// `explain` against the product and against its own printed numbers: its hit is trace's to
// the last bit, its intermediates recompute, its terms sum to its colour, its glyph is the
// ramp's; goldens of one cell per scene in scenes/ (tests/golden/explain-NAME.txt).
//
// To regenerate the goldens after an intended change (see golden.h):
//     RAYTERM_UPDATE_GOLDEN=1 ctest --test-dir build -R app
#include "app/explain.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "app/cli.h"
#include "app/trace.h"
#include "geometry/ellipsoid.h"
#include "geometry/mesh.h"
#include "geometry/quadric.h"
#include "geometry/truncated_cone.h"
#include "golden.h"
#include "harness/test.h"
#include "scene/nff_loader.h"
#include "scene/parser.h"
#include "terminal/glyph_ramp.h"
#include "test_scenes.h"

namespace fs = std::filesystem;

namespace {

std::vector<fs::path> scene_files() { return golden::files_in(RAYTERM_SCENES_DIR, ".scene"); }

rt::Scene load(const fs::path& file) { return test_scenes::load(file.string()); }

rt::ExplainRequest centre_cell(const std::string& label) {
  rt::ExplainRequest r;
  r.scene_label = label;
  r.col = 40;
  r.row = 12;
  return r;
}

double term(const rt::Working& w, const std::string& name) {
  for (const rt::WorkingTerm& t : w.terms)
    if (t.name == name) return t.value;
  return std::nan("");
}

// The schoolbook roots recomputed from the printed a, b, c (or alpha, beta, gamma).
void check_quadratic(const rt::Working& w, const char* a_name, const char* b_name,
                     const char* c_name) {
  const double a = term(w, a_name), b = term(w, b_name), c = term(w, c_name);
  if (std::isnan(a)) return;
  const double delta = b * b - 4.0 * a * c;
  CHECK_EQ(term(w, "discriminant"), delta);
  if (delta < 0.0 || a == 0.0 || w.roots.size() < 2) return;
  const double lo = (-b - std::sqrt(delta)) / (2.0 * a);
  const double hi = (-b + std::sqrt(delta)) / (2.0 * a);
  CHECK_EQ(w.roots[0].t, std::fmin(lo, hi));
  CHECK_EQ(w.roots[1].t, std::fmax(lo, hi));
}

}  // namespace

TEST(Explain, HitIsTraceBitForBit) {
  for (const fs::path& file : scene_files()) {
    const rt::Scene scene = load(file);
    for (const auto& [col, row] : {std::pair{40, 12}, std::pair{30, 16}, std::pair{52, 8}}) {
      rt::ExplainRequest r = centre_cell(file.filename().string());
      r.col = col;
      r.row = row;
      const rt::Explanation e = rt::explain_cell(scene, r);
      const std::string trace = rt::trace_json(scene, e.ray, {});
      const std::string json = rt::explain_json(e);
      if (!e.hit) {
        CHECK_EQ(trace, std::string("{\"hit\": false}"));
        CHECK(json.find("\"hit\": null") != std::string::npos);
        continue;
      }
      // trace: {"hit": true, "t": …, "normal": […]}; explain: "hit": {"t": …, …}.
      const std::string tail = trace.substr(trace.find("\"t\""));
      CHECK(json.find("\"hit\": {" + tail) != std::string::npos);
    }
  }
}

TEST(Explain, IntermediatesRecompute) {
  for (const fs::path& file : scene_files()) {
    const rt::Scene scene = load(file);
    const rt::Explanation e = rt::explain_cell(scene, centre_cell(file.filename().string()));
    for (const rt::ObjectExplained& o : e.objects) {
      check_quadratic(o.working, "a", "b", "c");
      check_quadratic(o.working, "alpha", "beta", "gamma");
      // At most one root is accepted, and only when the product hits too.
      const auto accepted = std::count_if(o.working.roots.begin(), o.working.roots.end(),
                                          [](const rt::WorkingRoot& r) { return r.accepted; });
      CHECK(accepted <= 1);
      if (accepted == 1) CHECK(o.hit.has_value());
    }
    // The Phong terms, summed in shade()'s order, are the colour to the last bit.
    if (e.hit) {
      rt::Color sum;
      for (const rt::LightExplained& l : e.lights) {
        sum += l.terms.ambient;
        if (l.terms.behind || l.terms.blocked || l.kind == rt::LightKind::Ambient) continue;
        sum += l.terms.diffuse;
        if (l.terms.r_dot_e > 0.0) sum += l.terms.specular;
      }
      CHECK_EQ(sum, e.color.linear);
    }
    // The glyph is the ramp's for the printed luminance, in the printed bin.
    CHECK_EQ(e.color.glyph, rt::glyph_for_luminance(e.color.luminance));
    CHECK_EQ(e.color.luminance, rt::luminance(e.color.linear));
    const int bin = std::min(static_cast<int>(e.color.lightness * 11), 10);
    CHECK_EQ(e.color.bin, bin);
  }
}

// The implicit shapes' printed grad F is the product's normal, and a mesh's working names
// the product's triangle, with a positive s1 + s2 + s3 (twice its area); the quadratic
// recomputes for the NFF scenes' cones too. Several cells of every scene, .scene and SPD.
void check_object_working(const rt::ObjectExplained& o) {
  check_quadratic(o.working, "a", "b", "c");
  check_quadratic(o.working, "alpha", "beta", "gamma");
  if (!o.hit) return;
  const double gx = term(o.working, "grad F(P).x");
  if (!std::isnan(gx)) {
    const rt::Vec3 n =
        rt::normalize({gx, term(o.working, "grad F(P).y"), term(o.working, "grad F(P).z")});
    CHECK(rt::length(n - o.hit->normal) < 1e-9);
  }
  if (o.kind == "mesh") {
    CHECK_EQ(term(o.working, "triangle"), static_cast<double>(o.hit->face));
    CHECK(term(o.working, "s1") + term(o.working, "s2") + term(o.working, "s3") > 0.0);
  }
}

TEST(Explain, ShapeWorkingsRecompute) {
  std::vector<std::pair<std::string, rt::Scene>> scenes;
  for (const fs::path& file : scene_files()) scenes.emplace_back(file.stem().string(), load(file));
  for (const fs::path& file : golden::files_in(fs::path(RAYTERM_SCENES_DIR) / "spd", ".nff")) {
    auto loaded = rt::load_nff(file.string());
    REQUIRE(std::holds_alternative<rt::NffScene>(loaded));
    scenes.emplace_back(file.stem().string(), std::move(std::get<rt::NffScene>(loaded).scene));
  }
  for (const auto& [name, scene] : scenes) {
    TEST_CONTEXT(name);
    for (const auto& [col, row] : {std::pair{40, 12}, std::pair{30, 16}, std::pair{53, 12}}) {
      rt::ExplainRequest r = centre_cell(name);
      r.col = col;
      r.row = row;
      for (const rt::ObjectExplained& o : rt::explain_cell(scene, r).objects)
        check_object_working(o);
    }
  }
}

TEST(Explain, SphereByHand) {
  // A unit sphere at (0,0,-10) seen from the default camera (eye 0 0 5 toward the origin):
  // the centre cell's ray is close to -z, f = O - C = (0, 0, 15), so c = 225 - 1 = 224.
  const rt::Scene s = test_scenes::parse("sphere name ball center 0 0 -10 radius 1\n");
  rt::ExplainRequest r = centre_cell("test.scene");
  r.columns = 81;
  r.rows = 25;
  const rt::Explanation e = rt::explain_cell(s, r);
  REQUIRE(e.objects.size() == 1u);
  const rt::Working& w = e.objects[0].working;
  // The middle cell of an odd grid: x_j = y_j = 0, V = -d w = (0, 0, -1), a = 1, b = -30.
  CHECK_EQ(e.window_point.x, 0.0);
  CHECK_EQ(term(w, "a"), 1.0);
  CHECK_EQ(term(w, "b"), -30.0);
  CHECK_EQ(term(w, "c"), 224.0);
  CHECK_EQ(term(w, "discriminant"), 4.0);
  REQUIRE(w.roots.size() == 2u);
  CHECK_EQ(w.roots[0].t, 14.0);
  CHECK(w.roots[0].accepted);
  CHECK_EQ(w.roots[1].t, 16.0);
  CHECK_EQ(w.roots[1].rejected_because, std::string("a nearer root was accepted"));
  REQUIRE(e.hit.has_value());
  CHECK_EQ(e.hit->hit.t, 14.0);
}

// A case worked by hand: a shape and a ray; the terms its working must print (by name, to
// the last bit), its roots in order, and its note when given. The product must hit exactly
// when a root is accepted, at that root's t.
struct ExpectedRoot {
  double t;
  bool accepted;
  const char* rejected_because = nullptr;  // checked when given
  double tolerance = 0.0;                  // 0: to the last bit
};
struct HandCase {
  const char* name;
  std::shared_ptr<const rt::Shape> shape;
  rt::Ray ray;
  std::vector<std::pair<const char*, double>> terms;
  std::vector<ExpectedRoot> roots;
  const char* note = nullptr;  // checked when given
};

std::vector<HandCase> hand_cases() {
  // Radii 2 1 1 about the origin.
  const auto ellipsoid = std::make_shared<rt::Ellipsoid>(rt::Point3{0, 0, 0}, rt::Vec3{2, 1, 1});
  // The scene's hyperboloid x^2 - y^2 + z^2 - 0.25 = 0, and the paraboloid z = x^2 + y^2
  // (A = B = 1, I = -0.5).
  const auto hyperboloid =
      std::make_shared<rt::Quadric>(std::array<double, 10>{1, -1, 1, 0, 0, 0, 0, 0, 0, -0.25});
  const auto paraboloid =
      std::make_shared<rt::Quadric>(std::array<double, 10>{1, 1, 0, 0, 0, 0, 0, 0, -0.5, 0});
  // Base (0,0,0) radius 2, top (0,0,2) radius 1: s = -0.5, H = 2, rho(h) = 2 - h/2. A ray
  // along +x at height h has MV = (1,0,0), MW0 = (-5,0,0), so alpha = 1, beta = -10 and
  // gamma = 25 - rho(h)^2.
  const auto cone =
      std::make_shared<rt::TruncatedCone>(rt::Point3{0, 0, 0}, 2.0, rt::Point3{0, 0, 2}, 1.0);
  // One triangle (-1,-1,0) (1,-1,0) (0,1,0), N = (0,0,1).
  rt::MeshData triangle;
  triangle.positions = {{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}};
  triangle.triangles.push_back({});
  triangle.triangles[0].v = {0, 1, 2};
  const auto mesh = std::make_shared<rt::Mesh>(triangle);
  const double r3 = std::sqrt(3.0) / 2.0;
  // clang-format off
  return {
      // Along +x from (-5, 0, 0): O' = (-2.5, 0, 0), V' = (0.5, 0, 0), so a = 0.25,
      // b = -2.5, c = 6.25 - 1 = 5.25, Δ = 6.25 - 5.25 = 1 and t = (2.5 -+ 1) / 0.5 = 3, 7;
      // at P(3) = (-2, 0, 0), grad F = 2 (-2/4, 0, 0) = (-1, 0, 0).
      {"ellipsoid hit", ellipsoid, {{-5, 0, 0}, {1, 0, 0}},
       {{"r_x", 2.0}, {"a", 0.25}, {"b", -2.5}, {"c", 5.25}, {"discriminant", 1.0},
        {"grad F(P).x", -1.0}, {"grad F(P).y", 0.0}},
       {{3.0, true}, {7.0, false}}},
      // One unit up it grazes nothing: O' = (-2.5, 1.5, 0), c = 7.5, Δ = 6.25 - 7.5.
      {"ellipsoid miss", ellipsoid, {{-5, 1.5, 0}, {1, 0, 0}},
       {{"discriminant", -1.25}}, {},
       "discriminant < 0: the ray misses the ellipsoid"},
      // Along +x from (-5, 0, 0): a = 1, b = 2 V.(Q O) = -10, c = F(O) = 24.75,
      // Δ = 100 - 99 = 1, t = 4.5, 5.5; at (-0.5, 0, 0) grad F = 2 Q P = (-1, 0, 0).
      {"hyperboloid along x", hyperboloid, {{-5, 0, 0}, {1, 0, 0}},
       {{"B", -1.0}, {"J", -0.25}, {"a", 1.0}, {"b", -10.0}, {"c", 24.75},
        {"discriminant", 1.0}, {"grad F(P).x", -1.0}},
       {{4.5, true}, {5.5, false}}},
      // Along +y from (1, -5, 0): a = -1 < 0, b = 10, c = 1 - 25 - 0.25 = -24.25, Δ = 3; the
      // schoolbook t1 = (-b - sqrt 3) / 2a is the larger root, so the smaller is offered
      // first: 5 - sqrt(3)/2, accepted.
      {"hyperboloid along y, a < 0", hyperboloid, {{1, -5, 0}, {0, 1, 0}},
       {{"a", -1.0}, {"discriminant", 3.0}},
       {{5.0 - r3, true, nullptr, 1e-15}, {5.0 + r3, false, nullptr, 1e-15}}},
      // Along -z from (0, 0, 5): a = 0, the linear b t + c = 0 with b = 2 V.g = 1, c = -5:
      // t = 5.
      {"paraboloid, linear", paraboloid, {{0, 0, 5}, {0, 0, -1}}, {{"a", 0.0}, {"b", 1.0}},
       {{5.0, true}}},
      // h = 1: gamma = 22.75, Δ = 9, t = 3.5, 6.5, both on the frustum; the nearer accepted.
      {"cone side", cone, {{-5, 0, 1}, {1, 0, 0}},
       {{"s", -0.5}, {"alpha", 1.0}, {"beta", -10.0}, {"gamma", 22.75}, {"discriminant", 9.0},
        {"h(t1)", 1.0}},
       {{3.5, true}, {6.5, false}}},
      // h = 3, past the top: gamma = 25 - 0.25, Δ = 1, t = 4.5, 5.5, both rejected.
      {"cone past the top", cone, {{-5, 0, 3}, {1, 0, 0}}, {},
       {{4.5, false, "past the top (h > H)"}, {5.5, false, "past the top (h > H)"}}},
      // h = -1, below the base: gamma = 25 - 6.25, Δ = 25, t = 2.5, 7.5, both rejected.
      {"cone below the base", cone, {{-5, 0, -1}, {1, 0, 0}}, {},
       {{2.5, false, "below the base (h < 0)"}, {7.5, false, "below the base (h < 0)"}}},
      // Along -z from (0,0,5): N.V = -1, t = -(N.(O - P1)) / (N.V) = 5, P = 0;
      // w1 = (-1,-1,0), w2 = (1,-1,0), w3 = (0,1,0): s1 = 2, s2 = 1, s3 = 1, summing to
      // twice the area 2.
      {"mesh triangle", mesh, {{0, 0, 5}, {0, 0, -1}},
       {{"triangle", 0.0}, {"N.V", -1.0}, {"s1", 2.0}, {"s2", 1.0}, {"s3", 1.0}},
       {{5.0, true}}},
      // Beside the triangle the BVH finds nothing, and the working says so.
      {"mesh miss", mesh, {{3, 0, 5}, {0, 0, -1}}, {}, {}, "the BVH found no triangle in range"},
  };
  // clang-format on
}

// The ranges every hand case is tested with: all of t > 0.
constexpr rt::Interval kAhead{1e-9, 1e300};

void check_hand_case(const HandCase& c) {
  TEST_CONTEXT(c.name);
  const rt::Working w = c.shape->working(c.ray, kAhead);
  for (const auto& [name, value] : c.terms) {
    TEST_CONTEXT(name);
    CHECK_EQ(term(w, name), value);
  }
  REQUIRE(w.roots.size() == c.roots.size());
  const ExpectedRoot* accepted = nullptr;
  for (std::size_t i = 0; i < c.roots.size(); ++i) {
    const ExpectedRoot& want = c.roots[i];
    CHECK_NEAR(w.roots[i].t, want.t, want.tolerance);
    CHECK_EQ(w.roots[i].accepted, want.accepted);
    if (want.rejected_because)
      CHECK_EQ(w.roots[i].rejected_because, std::string(want.rejected_because));
    if (want.accepted) accepted = &want;
  }
  if (c.note) CHECK_EQ(w.note, std::string(c.note));
  const std::optional<rt::Hit> product = c.shape->intersect(c.ray, kAhead);
  REQUIRE(product.has_value() == (accepted != nullptr));
  if (accepted) CHECK_NEAR(product->t, accepted->t, accepted->tolerance);
}

TEST(Explain, HandWorkedCases) {
  for (const HandCase& c : hand_cases()) check_hand_case(c);
}

TEST(Explain, MissStillShowsWindowAndObjects) {
  const rt::Scene s = test_scenes::parse("sphere name ball center 0 0 -10 radius 1\n");
  rt::ExplainRequest r = centre_cell("test.scene");
  r.col = 0;
  r.row = 0;
  const rt::Explanation e = rt::explain_cell(s, r);
  CHECK(!e.hit.has_value());
  const std::string text = rt::explain_text(e);
  CHECK(text.find("none: the ray hits nothing") != std::string::npos);
  CHECK(text.find("Wj = ") != std::string::npos);
  CHECK(text.find("[1] ball (sphere)") != std::string::npos);
  CHECK(rt::explain_json(e).find("\"hit\": null") != std::string::npos);
}

TEST(Explain, BadPixelIsAUsageError) {
  using Args = std::vector<std::string>;
  const auto error = [](const Args& args) {
    const auto parsed = rt::parse_command_line(args);
    const auto* e = std::get_if<rt::UsageError>(&parsed);
    return e ? e->message : std::string();
  };
  CHECK_EQ(error({"explain", "a.scene", "--pixel", "80", "0"}),
           std::string("'--pixel' lies outside '--size'"));
  CHECK_EQ(error({"explain", "a.scene", "--size", "10x5", "--pixel", "3", "5"}),
           std::string("'--pixel' lies outside '--size'"));
  CHECK_EQ(error({"explain", "a.scene"}), std::string("explain takes '--pixel COL ROW'"));
  CHECK_EQ(error({"explain", "a.scene", "--pixel", "-1", "0"}),
           std::string("'--pixel' takes two whole numbers COL ROW, 0 or more"));
  CHECK_EQ(error({"explain", "a.scene", "--pixel", "79", "23", "--json"}), std::string());
}

// One cell per scene that shows what the scene teaches: its shape hit, a shadow, a rotated
// part. Every scene in scenes/ must have a row.
struct GoldenCell {
  const char* scene;
  int col, row;
};
constexpr GoldenCell kGoldenCells[] = {
    {"cone", 30, 10},       {"cylinder", 30, 10},       {"ellipsoid", 36, 12},
    {"lights-shadows", 40, 12}, {"mesh", 40, 12},       {"plane-triangle", 40, 12},
    {"quaternion", 40, 16}, {"snowman", 40, 12},        {"sphere", 40, 12},
};

TEST(Explain, GoldenTextPerScene) {
  for (const fs::path& file : scene_files()) {
    const GoldenCell* cell = nullptr;
    for (const GoldenCell& c : kGoldenCells)
      if (file.stem() == c.scene) cell = &c;
    CHECK(cell != nullptr);
    if (!cell) continue;
    rt::ExplainRequest r = centre_cell(file.filename().string());
    r.col = cell->col;
    r.row = cell->row;
    const std::string text = rt::explain_text(rt::explain_cell(load(file), r));
    golden::check(fs::path(RAYTERM_GOLDEN_DIR) / ("explain-" + file.stem().string() + ".txt"),
                  text, __FILE__, __LINE__);
  }
}

// A second cell of the ellipsoid scene, on its hyperboloid: the general quadric's working.
TEST(Explain, GoldenTextQuadric) {
  const fs::path file = fs::path(RAYTERM_SCENES_DIR) / "ellipsoid.scene";
  rt::ExplainRequest r = centre_cell(file.filename().string());
  r.col = 53;
  r.row = 12;
  const rt::Explanation e = rt::explain_cell(load(file), r);
  CHECK_EQ(e.hit_name, std::string("hyperboloid"));
  golden::check(fs::path(RAYTERM_GOLDEN_DIR) / "explain-ellipsoid-quadric.txt", rt::explain_text(e),
                __FILE__, __LINE__);
}
