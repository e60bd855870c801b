// `explain` against the product and against its own printed numbers: its hit is trace's to
// the last bit, its intermediates recompute, its terms sum to its colour, its glyph is the
// ramp's; goldens of one cell per scene in scenes/ (tests/golden/explain-NAME.txt).
//
// To regenerate the goldens after an intended change (see golden.h):
//     RAYTERM_UPDATE_GOLDEN=1 ctest --test-dir build -R app
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

#include "app/cli.h"
#include "app/explain.h"
#include "app/trace.h"
#include "golden.h"
#include "harness/test.h"
#include "scene/parser.h"
#include "terminal/glyph_ramp.h"

namespace fs = std::filesystem;

namespace {

std::vector<fs::path> scene_files() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(RAYTERM_SCENES_DIR)) {
    if (entry.path().extension() == ".scene") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

rt::Scene load(const fs::path& file) {
  auto loaded = rt::load_scene_file(file.string());
  if (const auto* e = std::get_if<rt::ParseError>(&loaded)) {
    test::report_failure(__FILE__, __LINE__, e->to_string());
    return {};
  }
  return std::get<rt::Scene>(std::move(loaded));
}

rt::Scene parse(const std::string& text) {
  auto r = rt::parse_scene(text, "test.scene");
  if (auto* e = std::get_if<rt::ParseError>(&r)) {
    test::report_failure(__FILE__, __LINE__, e->to_string());
    return {};
  }
  return std::get<rt::Scene>(std::move(r));
}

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

TEST(Explain, SphereByHand) {
  // A unit sphere at (0,0,-10) seen from the default camera (eye 0 0 5 toward the origin):
  // the centre cell's ray is close to -z, f = O - C = (0, 0, 15), so c = 225 - 1 = 224.
  const rt::Scene s = parse("sphere name ball center 0 0 -10 radius 1\n");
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

TEST(Explain, MissStillShowsWindowAndObjects) {
  const rt::Scene s = parse("sphere name ball center 0 0 -10 radius 1\n");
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
