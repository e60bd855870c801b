#include "render/renderer.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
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

// For the scene's flat walk: which primitives a sample-point's rays can meet. A box wholly in
// front of the eye is seen inside the rectangle of its eight corners' projections on the
// window, so rays through a sample-point outside that rectangle, widened by one sample on
// every side, miss it by a sample's width, far beyond any rounding of the ray or of the slab
// test. A primitive without a box, or with a corner not clearly in front (within 89.9999
// degrees of the view axis), or with any value not finite, is a candidate everywhere.
class PrimaryCull {
 public:
  PrimaryCull(const Scene& scene, const Camera& camera, const Window& win) : columns_(win.columns) {
    for (std::size_t i = 0; i < scene.primitives().size(); ++i) {
      const Primitive& p = scene.primitives()[i];
      std::optional<Rect> rect;
      if (p.has_box) rect = seen_in(p.world_bounds, camera, win);
      rects_.push_back(rect.value_or(Rect{}));
      if (!rect) always_ |= std::uint64_t{1} << i;
    }
    // Per row, the primitives whose rectangle spans it.
    by_row_.assign(static_cast<std::size_t>(std::max(win.rows, 0)), 0);
    for (std::size_t i = 0; i < rects_.size(); ++i) {
      if ((always_ >> i) & 1u) continue;
      for (int row = std::max(rects_[i].r0, 0); row <= std::min(rects_[i].r1, win.rows - 1);
           ++row) {
        by_row_[static_cast<std::size_t>(row)] |= std::uint64_t{1} << i;
      }
    }
  }

  // The candidate mask of Scene::intersect's flat walk for the rays of (col, row), and in
  // `last` the last column of the row from col on that has the same mask: the next column
  // where a rectangle begins or ends is where it may change.
  std::uint64_t candidates(int col, int row, int& last) const {
    std::uint64_t mask = always_;
    last = columns_ - 1;
    for (std::uint64_t m = by_row_[static_cast<std::size_t>(row)]; m != 0; m &= m - 1) {
      const int i = std::countr_zero(m);
      const Rect& r = rects_[static_cast<std::size_t>(i)];
      if (col >= r.c0 && col <= r.c1) {
        mask |= std::uint64_t{1} << i;
        last = std::min(last, r.c1);
      } else if (col < r.c0) {
        last = std::min(last, r.c0 - 1);
      }
    }
    return mask;
  }
  std::uint64_t candidates(int col, int row) const {
    int last = 0;
    return candidates(col, row, last);
  }

 private:
  struct Rect {
    int c0 = 0, c1 = -1, r0 = 0, r1 = -1;  // sample-points, inclusive
  };

  // The widened rectangle of sample-points in which `box` can be seen, if it is in front.
  static std::optional<Rect> seen_in(const Aabb& box, const Camera& camera, const Window& win) {
    double s_lo = Aabb::kInf, s_hi = -Aabb::kInf, q_lo = Aabb::kInf, q_hi = -Aabb::kInf;
    for (int k = 0; k < 8; ++k) {
      const Point3 corner{(k & 1) ? box.hi.x : box.lo.x, (k & 2) ? box.hi.y : box.lo.y,
                          (k & 4) ? box.hi.z : box.lo.z};
      // Camera coordinates (a, b, z); the ray through window point (x_j, y_j) meets the
      // corner where x_j = a·d/(-z), y_j = b·d/(-z).
      const Vec3 rel = corner - camera.eye();
      const double a = dot(rel, camera.u()), b = dot(rel, camera.v()), z = dot(rel, camera.w());
      if (!(z < -1e-6 * (std::fabs(a) + std::fabs(b) + std::fabs(z)))) return std::nullopt;
      const double x_j = a * win.distance / -z, y_j = b * win.distance / -z;
      // The continuous sample coordinates col + ox and row + oy of that window point.
      const double s = (x_j + 0.5 * win.width) / win.dx, q = (0.5 * win.height - y_j) / win.dy;
      s_lo = std::fmin(s_lo, s);
      s_hi = std::fmax(s_hi, s);
      q_lo = std::fmin(q_lo, q);
      q_hi = std::fmax(q_hi, q);
    }
    if (!std::isfinite(s_lo) || !std::isfinite(s_hi) || !std::isfinite(q_lo) ||
        !std::isfinite(q_hi)) {
      return std::nullopt;
    }
    // Clamped before the conversion to int, so any finite value converts safely.
    const auto cell = [](double x, int count) {
      return static_cast<int>(std::floor(std::clamp(x, -2.0, count + 2.0)));
    };
    return Rect{cell(s_lo, win.columns) - 1, cell(s_hi, win.columns) + 1, cell(q_lo, win.rows) - 1,
                cell(q_hi, win.rows) + 1};
  }

  std::vector<Rect> rects_;            // by primitive
  std::vector<std::uint64_t> by_row_;  // the rectangles spanning each row, as mask bits
  std::uint64_t always_ = 0;           // primitives tested by every ray
  int columns_ = 0;                    // sample-points across
};

// What each thread needs: the frame's constants and its own counters.
struct Tracer {
  const Scene& scene;
  const Camera& camera;
  const Window& win;
  ShadeOptions shade_options;
  Interval t_range;
  // The flat walk's per-frame constants, when the scene has few primitives.
  const SharedOrigin* eye = nullptr;
  const PrimaryCull* cull = nullptr;

  // The colour seen through window offsets (ox, oy) of sample-point (col, row), whose
  // candidates for the flat walk (when there is one) are `candidates`.
  Color sample(int col, int row, double ox, double oy, std::uint64_t candidates, int& node,
               RenderStats& st) const {
    const Ray ray = camera.ray_through(win, col, row, ox, oy);
    ++st.primary_rays;
    const std::optional<SceneHit> hit =
        eye ? scene.intersect(ray, t_range, *eye, candidates, &st.primary_trace)
            : scene.intersect(ray, t_range, &st.primary_trace);
    if (!hit) {
      node = -1;
      return scene.background;
    }
    node = hit->node;
    return shade(scene, ray, *hit, shade_options, st.shading);
  }

  // The mean over a pattern, and the node of its central stratum.
  Color pattern_mean(int col, int row, const Pattern& p, std::uint64_t candidates, int& node,
                     RenderStats& st) const {
    if (p.count() == 1) return sample(col, row, 0.5, 0.5, candidates, node, st);
    Color sum, first;
    bool uniform = true;
    for (int k = 0; k < p.count(); ++k) {
      int seen = -1;
      const Color c = sample(col, row, p.ox(k), p.oy(k), candidates, seen, st);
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
  // A scene of few primitives takes the flat walk, its constants computed once here.
  std::optional<SharedOrigin> eye;
  std::optional<PrimaryCull> cull;
  std::vector<std::optional<SharedEnd>> light_ends;
  if (scene.flat_walk()) {
    eye = scene.shared_origin(camera.eye());
    cull.emplace(scene, camera, win);
    for (const Light& light : scene.lights) {
      light_ends.push_back(light.kind == LightKind::Point
                               ? std::optional<SharedEnd>(scene.shared_end(light.position))
                               : std::nullopt);
    }
  }
  const Tracer tracer{
      scene,
      camera,
      win,
      ShadeOptions{settings.shadows, light_ends},
      Interval{std::nextafter(kPrimaryTMin, 1.0), std::numeric_limits<double>::infinity()},
      eye ? &*eye : nullptr,
      cull ? &*cull : nullptr};
  const int threads = std::min(render_threads(settings), std::max(win.rows, 1));
  std::vector<RenderStats> per(static_cast<size_t>(threads));

  // Pass 1: the spp pattern at every sample-point.
  const Pattern base = make_pattern(settings.spp);
  const int used = for_each_row(
      win.rows, threads,
      [&](int row, RenderStats& st) {
        // The flat walk's candidates, found again only where the row's run of them ends.
        std::uint64_t candidates = 0;
        int run_last = -1;
        for (int col = 0; col < win.columns; ++col) {
          if (cull && col > run_last) candidates = cull->candidates(col, row, run_last);
          const size_t i = image.index(col, row);
          // One ray a sample-point (no --spp): the ray itself, without the pattern's loop.
          image.color[i] = base.count() == 1
                               ? tracer.sample(col, row, 0.5, 0.5, candidates, image.node[i], st)
                               : tracer.pattern_mean(col, row, base, candidates, image.node[i], st);
        }
      },
      per);

  // Pass 2 (adaptive): decide from the finished first pass, so no row reads a neighbour
  // another thread is changing: its colours as perceptual values (enc) and its nodes, which
  // this pass leaves as they are. No copy of the image is made: at 4096x256 sextants it is
  // 176 MB.
  const Pattern dense = make_pattern(settings.adaptive_max);
  if (settings.adaptive && dense.count() > base.count()) {
    const Image& first = image;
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
            const std::uint64_t candidates = cull ? cull->candidates(col, row) : 0;
            image.color[i] = tracer.pattern_mean(col, row, dense, candidates, node, st);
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
