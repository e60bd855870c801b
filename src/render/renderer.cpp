#include "render/renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <thread>
#include <vector>

#include "render/worker_pool.h"

namespace rt {

void apply_quality(RenderSettings& settings, Quality quality) {
  switch (quality) {
    case Quality::Fast:
      settings.spp = 1;
      settings.adaptive = false;
      break;
    case Quality::Balanced:
      settings.adaptive = true;
      settings.adaptive_max = 4;
      break;
    case Quality::Best:
      settings.adaptive = true;
      settings.adaptive_max = 16;
      break;
  }
}

Window render_window(const Camera& camera, const RenderSettings& s) {
  const double sample_aspect = s.cell_aspect * s.samples_x / s.samples_y;
  return camera.window(s.columns * s.samples_x, s.rows * s.samples_y, sample_aspect);
}

int render_threads(const RenderSettings& settings) {
  int n = settings.threads;
  if (n <= 0) n = static_cast<int>(std::thread::hardware_concurrency());
  return std::clamp(n, 1, 256);
}

namespace {

// The stratified pattern of n samples: an nx x ny grid of stratum centres, nx the largest
// divisor of n with nx <= sqrt(n), and which stratum is nearest the centre.
struct Pattern {
  int nx = 1, ny = 1;
  int central = 0;  // index (j·nx + i) of the stratum nearest (0.5, 0.5)
  double ox(int k) const { return (k % nx + 0.5) / nx; }
  double oy(int k) const { return (k / nx + 0.5) / ny; }
  int count() const { return nx * ny; }
};

Pattern make_pattern(int n) {
  n = std::max(n, 1);
  Pattern p;
  for (int d = 1; d * d <= n; ++d) {
    if (n % d == 0) p.nx = d;
  }
  p.ny = n / p.nx;
  // The first stratum whose centre is nearest (0.5, 0.5): for odd sizes the middle one.
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < p.count(); ++k) {
    const double d = (p.ox(k) - 0.5) * (p.ox(k) - 0.5) + (p.oy(k) - 0.5) * (p.oy(k) - 0.5);
    if (d < best) {
      best = d;
      p.central = k;
    }
  }
  return p;
}

// The perceptual encoding the contrast test compares in: sqrt of the clamped linear value,
// a gamma of 2, close to sRGB's curve and far cheaper than its pow (the test runs on every
// pair of neighbours).
double perceptual(double linear) { return std::sqrt(std::clamp(linear, 0.0, 1.0)); }

// What each thread needs: the frame's constants and its own counters.
struct Tracer {
  const Scene& scene;
  const Camera& camera;
  const Window& win;
  ShadeOptions shade_options;
  Interval t_range;

  // The colour seen through window offsets (ox, oy) of sample-point (col, row).
  Color sample(int col, int row, double ox, double oy, int& node, RenderStats& st) const {
    const Ray ray = camera.ray_through(win, col, row, ox, oy);
    ++st.primary_rays;
    const std::optional<SceneHit> hit = scene.intersect(ray, t_range, &st.primary_trace);
    if (!hit) {
      node = -1;
      return scene.background;
    }
    node = hit->node;
    return shade(scene, ray, *hit, shade_options, st.shading);
  }

  // The mean over a pattern, and the node of its central stratum.
  Color pattern_mean(int col, int row, const Pattern& p, int& node, RenderStats& st) const {
    if (p.count() == 1) return sample(col, row, 0.5, 0.5, node, st);
    Color sum, first;
    bool uniform = true;
    for (int k = 0; k < p.count(); ++k) {
      int seen = -1;
      const Color c = sample(col, row, p.ox(k), p.oy(k), seen, st);
      if (k == 0) first = c;
      uniform = uniform && c == first;
      sum += c;
      if (k == p.central) node = seen;
    }
    // Samples that all agree give exactly their colour (a rounded mean of equal values need
    // not be), so a flat region looks the same at every sampling rate.
    return uniform ? first : (1.0 / p.count()) * sum;
  }
};

// Runs row_task(row, stats) for every row on up to `threads` workers of the shared pool,
// rows handed out in order; worker w adds to per[w]. Returns the number of workers used.
// Each row starts with an empty shadow cache, so the work a row does (and counts) is the same
// whichever worker takes it and whatever it did before.
template <typename RowTask>
int for_each_row(int rows, int threads, RowTask&& row_task, std::vector<RenderStats>& per) {
  return WorkerPool::shared().run(rows, threads, [&](int row, int worker) {
    RenderStats& st = per[worker];
    st.shading.shadow_trace.shadow_cache = {};
    row_task(row, st);
  });
}

void add(RenderStats& total, const RenderStats& part) {
  total.primary_rays += part.primary_rays;
  total.refined_points += part.refined_points;
  total.shading += part.shading;
  total.primary_trace += part.primary_trace;
}

// Whether a perceptual difference exceeds kAdaptiveContrast in some channel.
bool contrast(const Color& d) {
  return std::fabs(d.x) > kAdaptiveContrast || std::fabs(d.y) > kAdaptiveContrast ||
         std::fabs(d.z) > kAdaptiveContrast;
}

// Whether the first pass's perceptual values (`enc`) change abruptly at sample-point i along
// one axis, its neighbours before (a) and after (b) either missing at the image's border.
// A smooth gradient is not refined: the mean of a linear ramp over a sample-point is its
// centre value, so only the second difference a - 2 i + b counts (a step between i and b
// gives b - i, and refines both). At the border the first difference stands in for it.
bool abrupt(const std::vector<Color>& enc, size_t i, std::optional<size_t> a,
            std::optional<size_t> b) {
  if (a && b) return contrast(enc[*a] - 2.0 * enc[i] + enc[*b]);
  if (a) return contrast(enc[*a] - enc[i]);
  if (b) return contrast(enc[*b] - enc[i]);
  return false;
}

}  // namespace

Image render(const Scene& scene, const Camera& camera, const RenderSettings& settings,
             RenderStats* stats) {
  const auto start = std::chrono::steady_clock::now();
  const Window win = render_window(camera, settings);
  Image image(win.columns, win.rows);
  // t > 0 strictly: the smallest positive double above kPrimaryTMin.
  const Tracer tracer{scene, camera, win, ShadeOptions{settings.shadows},
                      Interval{std::nextafter(kPrimaryTMin, 1.0),
                               std::numeric_limits<double>::infinity()}};
  const int threads = std::min(render_threads(settings), std::max(win.rows, 1));
  std::vector<RenderStats> per(static_cast<size_t>(threads));

  // Pass 1: the spp pattern at every sample-point.
  const Pattern base = make_pattern(settings.spp);
  const int used = for_each_row(
      win.rows, threads,
      [&](int row, RenderStats& st) {
        for (int col = 0; col < win.columns; ++col) {
          const size_t i = image.index(col, row);
          image.color[i] = tracer.pattern_mean(col, row, base, image.node[i], st);
        }
      },
      per);

  // Pass 2 (adaptive): decide from the finished first pass, write into a copy, so no row
  // reads a neighbour another thread is changing.
  const Pattern dense = make_pattern(settings.adaptive_max);
  if (settings.adaptive && dense.count() > base.count()) {
    const Image first = image;
    std::vector<Color> enc(first.color.size());
    for (size_t i = 0; i < enc.size(); ++i) {
      const Color& c = first.color[i];
      enc[i] = {perceptual(c.x), perceptual(c.y), perceptual(c.z)};
    }
    for_each_row(
        win.rows, threads,
        [&](int row, RenderStats& st) {
          for (int col = 0; col < win.columns; ++col) {
            const size_t i = first.index(col, row);
            const auto at = [&](bool inside, int c, int r) {
              return inside ? std::optional<size_t>(first.index(c, r)) : std::nullopt;
            };
            const std::optional<size_t> left = at(col > 0, col - 1, row);
            const std::optional<size_t> right = at(col + 1 < win.columns, col + 1, row);
            const std::optional<size_t> up = at(row > 0, col, row - 1);
            const std::optional<size_t> down = at(row + 1 < win.rows, col, row + 1);
            const auto other_node = [&](std::optional<size_t> j) {
              return j && first.node[*j] != first.node[i];
            };
            const bool refine = other_node(left) || other_node(right) || other_node(up) ||
                                other_node(down) || abrupt(enc, i, left, right) ||
                                abrupt(enc, i, up, down);
            if (!refine) continue;
            ++st.refined_points;
            int node = -1;  // the first pass's node stays: picking sees the same ids
            image.color[i] = tracer.pattern_mean(col, row, dense, node, st);
          }
        },
        per);
  }

  if (stats) {
    RenderStats total;
    for (const RenderStats& part : per) add(total, part);
    total.sample_points = static_cast<std::uint64_t>(win.columns) * win.rows;
    total.threads = used;  // fewer than asked only if the system refused threads
    total.elapsed = std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::steady_clock::now() - start);
    *stats = total;
  }
  return image;
}

}  // namespace rt
