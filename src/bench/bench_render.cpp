// `rayterm bench` (render): run time against error for each sampling preset, and `rayterm
// bench scaling`: frame time of one view of a mesh at growing triangle counts.
//
// The error of a frame is measured against a reference rendered in the same run with dense
// uniform supersampling (spp 64 unless --ref-spp says otherwise): per sample-point, the
// luminance of the linear colour, sRGB-encoded, in units of 0..255; the RMS and the maximum
// of the difference. Times are medians over --runs renders, one thread unless --threads.
// Figures only: the benchmark never passes or fails.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "app/cli.h"
#include "app/default_scene.h"
#include "bench/bench.h"
#include "bench/bench_meshes.h"
#include "bench/plot.h"
#include "geometry/mesh.h"
#include "geometry/plane.h"
#include "geometry/sphere.h"
#include "platform/resources.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "scene/parser.h"
#include "terminal/glyph_ramp.h"
#include "terminal/srgb.h"

namespace rt {

namespace {

using Clock = std::chrono::steady_clock;
using Millis = std::chrono::duration<double, std::milli>;

// ---- Built-in scenes ---------------------------------------------------------------------

Material make_material(const std::string& name, const Color& color, double specular) {
  Material m;
  m.name = name;
  m.color = color;
  m.ambient = 0.15;
  m.diffuse = 0.8;
  m.specular = specular;
  m.shininess = 40;
  return m;
}

void add_lights(Scene& scene) {
  Light ambient;
  ambient.kind = LightKind::Ambient;
  ambient.intensity = 0.2;
  scene.lights.push_back(ambient);
  Light lamp;
  lamp.kind = LightKind::Point;
  lamp.position = {-4, 7, 6};
  scene.lights.push_back(lamp);
}

// The stage both generated scenes stand on: the camera, the ground plane (material 1) and
// the lights; `object` becomes material 2.
Scene stage(const Point3& eye, const Point3& at, const Material& object) {
  Scene scene;
  scene.camera.eye = eye;
  scene.camera.at = at;
  scene.camera.fov_degrees = 40;
  scene.background = {0.02, 0.02, 0.05};
  scene.materials.push_back(make_material("ground", {0.35, 0.5, 0.35}, 0.0));
  scene.materials.push_back(object);
  SceneNode ground;
  ground.name = "ground";
  ground.shape = std::make_shared<Plane>(Point3{0, 0, 0}, Vec3{0, 1, 0});
  ground.material = 1;
  scene.nodes.push_back(ground);
  add_lights(scene);
  return scene;
}

// A ground plane and an n x n grid of spheres of varied sizes, seen from above at an angle.
Scene many_spheres(int n) {
  Scene scene =
      stage({0, 0.6 * n, 1.1 * n}, {0, 0, 0}, make_material("ball", {0.9, 0.4, 0.3}, 0.4));
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      // A fixed, irregular radius from the indices: no random numbers needed.
      const double r = 0.2 + 0.15 * (((i * 7 + j * 13) % 5) / 4.0);
      SceneNode ball;
      ball.name = "ball" + std::to_string(i * n + j);
      ball.shape = std::make_shared<Sphere>(Point3{i - 0.5 * (n - 1), r, j - 0.5 * (n - 1)}, r);
      ball.material = 2;
      scene.nodes.push_back(ball);
    }
  }
  scene.update();
  return scene;
}

// One mesh on a ground plane in the lamp's light, the camera framing it.
Scene mesh_scene(MeshData data) {
  Scene scene = stage({0, 1.2, 4.2}, {0, 0.9, 0}, make_material("clay", {0.8, 0.7, 0.6}, 0.3));
  SceneNode mesh;
  mesh.name = "mesh";
  mesh.shape = std::make_shared<Mesh>(std::move(data), MeshShading::Flat);
  mesh.parent_from_local = Transform::translate({0, 1.1, 0});
  mesh.material = 2;
  scene.nodes.push_back(mesh);
  scene.update();
  return scene;
}

// The stacks that give about `triangles` triangles (4·stacks²).
int stacks_for(long long triangles) {
  return std::max(2, static_cast<int>(std::lround(std::sqrt(triangles / 4.0))));
}

// ---- Measuring ---------------------------------------------------------------------------

// Braille plots where the locale says UTF-8, else ASCII (`--plot` overrides).
PlotCharset default_plot_charset() {
  return plot_charset_from_locale(std::getenv("LC_ALL"), std::getenv("LC_CTYPE"),
                                  std::getenv("LANG"));
}

struct Options {
  std::vector<std::string> scenes;  // files; empty: the built-in set
  bool csv = false;
  int runs = 5;
  int threads = 1;
  Size size{100, 30};  // cells, blocks: 1x2 samples per cell
  int ref_spp = 64;
  PlotCharset plot = default_plot_charset();
};

std::optional<Options> parse_options(const std::vector<std::string>& args, bool& help) {
  Options o;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const bool has_value = i + 1 < args.size();
    if (a == "--help" || a == "-h") {
      help = true;
    } else if (a == "--csv") {
      o.csv = true;
    } else if ((a == "--runs" || a == "--threads" || a == "--ref-spp") && has_value) {
      const int v = std::atoi(args[++i].c_str());
      if (v < 1) return std::nullopt;
      (a == "--runs" ? o.runs : a == "--threads" ? o.threads : o.ref_spp) = v;
    } else if (a == "--plot" && has_value) {
      const std::string& v = args[++i];
      if (v != "braille" && v != "ascii") return std::nullopt;
      o.plot = v == "braille" ? PlotCharset::Braille : PlotCharset::Ascii;
    } else if (a == "--size" && has_value) {
      const auto s = parse_size(args[++i]);
      if (!s) return std::nullopt;
      o.size = *s;
    } else if (!a.starts_with("-")) {
      o.scenes.push_back(a);
    } else {
      return std::nullopt;
    }
  }
  return o;
}

RenderSettings base_settings(const Options& o) {
  RenderSettings s;
  s.columns = o.size.columns;
  s.rows = o.size.rows;
  s.samples_x = 1;  // blocks: two samples per cell, one above the other
  s.samples_y = 2;
  s.threads = o.threads;
  return s;
}

struct Timing {
  Millis median{0};
  Image image;
  RenderStats stats;
};

Timing time_render(const Scene& scene, const RenderSettings& s, int runs) {
  const Camera camera(scene.camera);
  Timing out;
  std::vector<double> ms;
  for (int r = 0; r < runs; ++r) {
    const auto t0 = Clock::now();
    out.image = render(scene, camera, s, &out.stats);
    ms.push_back(Millis(Clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  out.median = Millis(ms[ms.size() / 2]);
  return out;
}

// Luminance in sRGB units 0..255.
double srgb_luma(const Color& c) { return 255.0 * srgb_encode(std::clamp(luminance(c), 0.0, 1.0)); }

struct Error {
  double rms = 0, max = 0;
};

Error frame_error(const Image& a, const Image& ref) {
  Error e;
  double sum = 0;
  for (size_t i = 0; i < a.color.size(); ++i) {
    const double d = std::fabs(srgb_luma(a.color[i]) - srgb_luma(ref.color[i]));
    sum += d * d;
    e.max = std::max(e.max, d);
  }
  e.rms = a.color.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(a.color.size()));
  return e;
}

struct Preset {
  const char* name;
  char mark;  // the plot's symbol
  bool adaptive;
  int spp, adaptive_max;
};

constexpr Preset kPresets[] = {
    {"fast", '1', false, 1, 1}, {"balanced", '2', true, 1, 4}, {"best", '3', true, 1, 16},
    {"spp4", '4', false, 4, 4}, {"spp16", '5', false, 16, 16},
};

struct Row {
  std::string scene;
  const Preset* preset;
  double ms, mrays, per_cell;
  Error error;
  bool pareto = false;
};

// Pareto-best: no other point of the scene is at least as fast and at least as accurate
// while strictly better in one of the two.
void mark_pareto(std::vector<Row>& rows) {
  for (Row& r : rows) {
    r.pareto = true;
    for (const Row& o : rows) {
      if (&o == &r || o.scene != r.scene) continue;
      if (o.ms <= r.ms && o.error.rms <= r.error.rms && (o.ms < r.ms || o.error.rms < r.error.rms))
        r.pareto = false;
    }
  }
}

// Time (x, log scale) against RMS error (y): one mark per preset, the Pareto-best points
// joined in order of time. One chart per scene.
void plot(const std::vector<Row>& rows, const std::string& scene, PlotCharset charset) {
  double t_lo = 1e300, t_hi = 0, e_hi = 0;
  std::vector<Series> series;
  Series front{"Pareto front", 0, true, {}};
  for (const Preset& p : kPresets) {
    for (const Row& r : rows) {
      if (r.scene != scene || r.preset != &p) continue;
      t_lo = std::min(t_lo, r.ms);
      t_hi = std::max(t_hi, r.ms);
      e_hi = std::max(e_hi, r.error.rms);
      series.push_back({p.name, p.mark, false, {{r.ms, r.error.rms}}});
      if (r.pareto) front.points.push_back({r.ms, r.error.rms});
    }
  }
  if (t_hi <= 0) return;
  std::sort(front.points.begin(), front.points.end(),
            [](const PlotPoint& a, const PlotPoint& b) { return a.x < b.x; });
  series.push_back(front);
  Chart chart;
  chart.title = "\n" + scene + ": error against time";
  chart.x = nice_axis(t_lo, t_hi, true, false, "ms per frame (log)");
  chart.y = nice_axis(0, e_hi, false, true, "RMS error (sRGB levels 0..255)");
  chart.columns = 60;
  chart.rows = 12;
  for (const std::string& line : render_chart(chart, series, charset))
    std::printf("%s\n", line.c_str());
}

// Series against triangles, log-log, as `bench scaling` plots them.
void plot_scaling(const std::vector<Series>& series, const char* y_title, PlotCharset charset) {
  double x_lo = 1e300, x_hi = 0, y_lo = 1e300, y_hi = 0;
  for (const Series& s : series) {
    for (const PlotPoint& p : s.points) {
      x_lo = std::min(x_lo, p.x), x_hi = std::max(x_hi, p.x);
      y_lo = std::min(y_lo, p.y), y_hi = std::max(y_hi, p.y);
    }
  }
  if (x_hi <= 0 || y_hi <= 0) return;
  Chart chart;
  chart.x = nice_axis(x_lo, x_hi, true, false, "triangles (log)");
  chart.y = nice_axis(y_lo, y_hi, true, false, y_title);
  chart.columns = 48;
  chart.rows = 8;
  std::printf("\n");
  for (const std::string& line : render_chart(chart, series, charset))
    std::printf("%s\n", line.c_str());
}

struct NamedScene {
  std::string name;
  Scene scene;
};

std::vector<NamedScene> load_scenes(const Options& o, bool& ok) {
  std::vector<NamedScene> out;
  ok = true;
  if (o.scenes.empty()) {
    auto snowman = parse_scene(kDefaultSceneText, kDefaultSceneName);
    out.push_back({"snowman", std::get<Scene>(std::move(snowman))});
    out.push_back({"spheres-400", many_spheres(20)});
    out.push_back({"mesh-1M", mesh_scene(bumpy_sphere(stacks_for(1'000'000)))});
    return out;
  }
  for (const std::string& path : o.scenes) {
    auto loaded = load_scene_file(path);
    if (const auto* e = std::get_if<ParseError>(&loaded)) {
      std::fprintf(stderr, "%s\n", e->to_string().c_str());
      ok = false;
      return {};
    }
    const size_t slash = path.find_last_of('/');
    out.push_back({slash == std::string::npos ? path : path.substr(slash + 1),
                   std::get<Scene>(std::move(loaded))});
  }
  return out;
}

void usage_render() {
  std::printf(
      "usage: rayterm bench [render] [SCENE...] [--csv] [--runs N] [--threads N]\n"
      "                     [--size COLSxROWS] [--ref-spp N] [--plot braille|ascii]\n\n"
      "For each scene (default: the snowman, 400 spheres, a 1M-triangle mesh) and preset\n"
      "(fast, balanced, best, spp4, spp16): the median ms per frame over N runs (default 5)\n"
      "on 1 thread, rays per second (primary and shadow), samples per cell, and the error\n"
      "against a uniform --ref-spp (64) reference: RMS and max of the luminance difference\n"
      "in sRGB units 0..255. Blocks at 100x30 cells by default (1x2 samples per cell).\n"
      "Then a plot per scene, error against time (log): braille dots when the locale is\n"
      "UTF-8, ASCII otherwise, or as --plot says.\n");
}

// Whole mebibytes, rounded down; 0 when the system cannot tell.
long peak_rss_mb() {
  return static_cast<long>(peak_resident_bytes().value_or(0) / (1024 * 1024));
}

}  // namespace

int bench_render(const std::vector<std::string>& args) {
  bool help = false;
  const std::optional<Options> options = parse_options(args, help);
  if (help) {
    usage_render();
    return 0;
  }
  if (!options) {
    std::fprintf(stderr, "rayterm: error: bad bench options (see rayterm bench render --help)\n");
    return 2;
  }
  bool ok = true;
  const std::vector<NamedScene> scenes = load_scenes(*options, ok);
  if (!ok) return 2;
  std::vector<Row> rows;
  for (const NamedScene& ns : scenes) {
    RenderSettings ref_settings = base_settings(*options);
    ref_settings.spp = options->ref_spp;
    ref_settings.threads = 0;  // the reference is not timed: use every core
    const Image reference = time_render(ns.scene, ref_settings, 1).image;
    for (const Preset& p : kPresets) {
      RenderSettings s = base_settings(*options);
      s.spp = p.spp;
      s.adaptive = p.adaptive;
      s.adaptive_max = p.adaptive_max;
      const Timing t = time_render(ns.scene, s, options->runs);
      const double rays = static_cast<double>(t.stats.primary_rays + t.stats.shading.shadow_rays);
      const double cells = static_cast<double>(s.columns) * s.rows;
      rows.push_back({ns.name, &p, t.median.count(), rays / (t.median.count() * 1e3),
                      static_cast<double>(t.stats.primary_rays) / cells,
                      frame_error(t.image, reference)});
    }
  }
  mark_pareto(rows);
  if (options->csv) {
    std::printf(
        "scene,preset,ms_per_frame,mrays_per_s,samples_per_cell,rms_error,max_error,"
        "pareto\n");
    for (const Row& r : rows)
      std::printf("%s,%s,%.3f,%.3f,%.3f,%.3f,%.3f,%d\n", r.scene.c_str(), r.preset->name, r.ms,
                  r.mrays, r.per_cell, r.error.rms, r.error.max, r.pareto ? 1 : 0);
    return 0;
  }
  std::printf("%d x %d cells (blocks), %d thread(s), median of %d runs, reference spp %d\n\n",
              options->size.columns, options->size.rows, options->threads, options->runs,
              options->ref_spp);
  std::printf("%-14s %-9s %10s %9s %9s %9s %9s %s\n", "scene", "preset", "ms/frame", "Mrays/s",
              "spp/cell", "rms", "max", "pareto");
  for (const Row& r : rows)
    std::printf("%-14s %-9s %10.2f %9.2f %9.2f %9.2f %9.2f %s\n", r.scene.c_str(), r.preset->name,
                r.ms, r.mrays, r.per_cell, r.error.rms, r.error.max, r.pareto ? "*" : "");
  for (const NamedScene& ns : scenes) plot(rows, ns.name, options->plot);
  return 0;
}

int bench_scaling(const std::vector<std::string>& args) {
  bool help = false;
  std::optional<Options> options = parse_options(args, help);
  if (help) {
    std::printf(
        "usage: rayterm bench scaling [--runs N] [--threads N] [--size COLSxROWS]\n"
        "                             [--plot braille|ascii]\n\n"
        "Frame time of the same view of a bumpy sphere at 10k, 100k and 1M triangles (fast\n"
        "preset, blocks, 1 thread), its build time and the process's peak memory; then\n"
        "primary rays per second, one thread, 200x120 rays, on a mesh of a few thousand\n"
        "triangles, on a 327,680-triangle icosphere and on 10,000 long thin overlapping\n"
        "triangles (the targets of issues 6 and 14). Frame time and peak memory are\n"
        "plotted against triangles, log-log.\n");
    return 0;
  }
  if (!options) {
    std::fprintf(stderr, "rayterm: error: bad bench options (see rayterm bench scaling --help)\n");
    return 2;
  }
  std::printf("%-10s %10s %10s %10s %12s %10s\n", "triangles", "build ms", "ms/frame", "vs 10k",
              "nodes/ray", "peak MB");
  double first = 0;
  Series frame{"ms per frame", 'f', true, {}}, memory{"peak MB", 'm', true, {}};
  for (const long long n : {10'000LL, 100'000LL, 1'000'000LL}) {
    const auto t0 = Clock::now();
    MeshData data = bumpy_sphere(stacks_for(n));
    const std::size_t triangles = data.triangles.size();
    const Scene scene = mesh_scene(std::move(data));
    const double build = Millis(Clock::now() - t0).count();
    const Timing t = time_render(scene, base_settings(*options), options->runs);
    if (first == 0) first = t.median.count();
    const double rays = static_cast<double>(t.stats.primary_rays + t.stats.shading.shadow_rays);
    const double nodes = static_cast<double>(t.stats.primary_trace.nodes_visited +
                                             t.stats.shading.shadow_trace.nodes_visited);
    std::printf("%-10zu %10.1f %10.2f %9.2fx %12.1f %10ld\n", triangles, build, t.median.count(),
                t.median.count() / first, nodes / rays, peak_rss_mb());
    const double x = static_cast<double>(triangles);
    frame.points.push_back({x, t.median.count()});
    memory.points.push_back({x, static_cast<double>(std::max(peak_rss_mb(), 1L))});
  }
  plot_scaling({frame}, "ms per frame (log)", options->plot);
  plot_scaling({memory}, "peak MB (log)", options->plot);

  // Primary rays only (closest hit, no shading) through a 200 x 120 grid, one thread.
  std::printf("\n%-26s %10s %12s\n", "primary rays, 200x120", "triangles", "Mrays/s");
  const auto rays_per_second = [&](const char* name, MeshData data) {
    const Mesh mesh(std::move(data), MeshShading::Flat);
    const std::vector<Ray> rays = mesh_bench_rays();
    std::vector<double> ms;
    std::size_t hits = 0;
    for (int r = 0; r < std::max(options->runs, 5); ++r) {
      hits = 0;
      const auto t0 = Clock::now();
      for (const Ray& ray : rays) hits += mesh.intersect(ray, Interval::positive()).has_value();
      ms.push_back(Millis(Clock::now() - t0).count());
    }
    std::sort(ms.begin(), ms.end());
    std::printf("%-26s %10zu %12.2f   (%zu of %zu rays hit)\n", name, mesh.triangle_count(),
                static_cast<double>(rays.size()) / (ms[ms.size() / 2] * 1e3), hits, rays.size());
  };
  rays_per_second("bumpy sphere", bumpy_sphere(30));
  rays_per_second("icosphere, 7 subdivisions", icosphere(7));
  rays_per_second("thin overlapping", thin_triangles(10'000));
  return 0;
}

}  // namespace rt
