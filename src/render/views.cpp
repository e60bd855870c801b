#include "render/views.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "render/phong.h"
#include "render/worker_pool.h"

namespace rt {

std::string_view view_name(View view) {
  for (const ViewName& v : kViewNames)
    if (v.view == view) return v.name;
  return "?";
}

View next_view(View view) {
  constexpr size_t n = std::size(kViewNames);
  for (size_t k = 0; k < n; ++k)
    if (kViewNames[k].view == view) return kViewNames[(k + 1) % n].view;
  return View::Shaded;
}

namespace {

// A colour chosen in the perceptual encoding (gamma 2), in linear RGB.
Color from_perceptual(const Color& p) {
  const auto lin = [](double x) {
    const double c = std::clamp(x, 0.0, 1.0);
    return c * c;
  };
  return {lin(p.x), lin(p.y), lin(p.z)};
}

constexpr double kInfinity = std::numeric_limits<double>::infinity();

}  // namespace

Color normal_color(const Vec3& n) {
  return from_perceptual({0.5 * (n.x + 1.0), 0.5 * (n.y + 1.0), 0.5 * (n.z + 1.0)});
}

Color depth_color(double distance, double near, double far) {
  // g = 1 at near, kDepthFar at far, linear in the distance between them.
  const double s = far > near ? std::clamp((distance - near) / (far - near), 0.0, 1.0) : 0.0;
  const double g = 1.0 - (1.0 - kDepthFar) * s;
  return from_perceptual({g, g, g});
}

Color object_color(int node) {
  if (node < 0) return {};
  // Hues a golden angle apart never repeat and stay far apart for the first few dozen.
  const double hue = std::fmod(node * 0.6180339887498949, 1.0) * 6.0;
  const int sector = static_cast<int>(hue);
  const double f = hue - sector;
  const double v = 1.0, lo = 0.3;  // value and the smallest channel (saturation 0.7)
  const double up = lo + (v - lo) * f, down = v - (v - lo) * f;
  const Color table[6] = {{v, up, lo},   {down, v, lo}, {lo, v, up},
                          {lo, down, v}, {up, lo, v},   {v, lo, down}};
  return from_perceptual(table[sector % 6]);
}

Color cost_color(std::uint64_t cost, std::uint64_t max_cost) {
  if (max_cost == 0) return {};
  // Stops at s = 0, 1/4, 1/2, 3/4, 1: black, blue, red, yellow, white.
  static constexpr Color kStops[5] = {{0, 0, 0}, {0, 0, 1}, {1, 0, 0}, {1, 1, 0}, {1, 1, 1}};
  const double s = std::min(1.0, static_cast<double>(cost) / static_cast<double>(max_cost));
  const int k = std::min(3, static_cast<int>(s * 4.0));
  const double f = s * 4.0 - k;
  return from_perceptual((1.0 - f) * kStops[k] + f * kStops[k + 1]);
}

namespace {

// The shadow view's lights, in the perceptual encoding: warm white, green, pink, sky blue.
constexpr Color kLightsPerceptual[4] = {
    {1.0, 0.85, 0.55}, {0.35, 1.0, 0.45}, {1.0, 0.4, 0.85}, {0.4, 0.8, 1.0}};

}  // namespace

Color light_color(int source) { return from_perceptual(kLightsPerceptual[source % 4]); }

Color shadow_color(std::uint64_t lit, bool blocked, int sources) {
  if (lit == 0) return from_perceptual(blocked ? Color{0.12, 0.16, 0.5} : Color{0.12, 0.12, 0.12});
  // Each light reaching the point adds 1/n of its colour, n the lights (at most 64 counted).
  const double weight = 1.0 / std::clamp(sources, 1, 64);
  Color p;
  for (int i = 0; i < 64; ++i) {
    if ((lit >> i) & 1u) p += weight * kLightsPerceptual[i % 4];
  }
  return from_perceptual(p);
}

std::uint64_t ray_cost(const TraceCounters& c) {
  std::uint64_t tests = 0;
  for (const std::uint64_t k : c.tests) tests += k;
  return c.nodes_visited + tests + c.mesh_triangles;
}

CameraSpec outside_camera(const CameraSpec& user) {
  const Camera cam(user);
  const Vec3 to_target = user.at - user.eye;
  const double reach = length(to_target);
  // Back (along w), above (v) and a little to the right (u), so the ray is seen from the side.
  CameraSpec second;
  second.eye = user.eye + reach * (0.25 * cam.w() + 0.35 * cam.v() + 0.45 * cam.u());
  second.at = user.eye + 0.5 * to_target;
  second.up = cam.v();
  second.projection = CameraSpec::Projection::FieldOfView;
  second.fov_degrees = 50.0;
  second.distance = 1.0;
  return second;
}

namespace {

// What one ray through a sample-point's centre found, for every view but shaded.
struct Probe {
  double distance = kInfinity;  // |t·V| from the eye to the hit
  Vec3 normal;                  // the shading normal, turned toward the eye
  std::uint64_t cost = 0;       // ray_cost of the closest-hit query
  std::uint64_t lit = 0;        // shadow: the lights that reach the hit (bit per light)
  bool blocked = false;         // shadow: a light facing the hit was blocked
  Color shaded;                 // outside: the Phong colour
};

// The frame's constants, shared by every row.
struct Prober {
  const Scene& scene;
  const Camera& camera;
  const Window& win;
  View view;
  bool shadows;
  Interval t_range;

  Probe probe(int col, int row, int& node, ShadeCounters& counters) const {
    const Ray ray = camera.ray_through(win, col, row);
    Probe p;
    TraceCounters work;
    const std::optional<SceneHit> hit = scene.intersect(ray, t_range, &work);
    p.cost = ray_cost(work);
    node = hit ? hit->node : -1;
    if (!hit) {
      p.shaded = scene.background;
      return p;
    }
    p.distance = hit->hit.t * length(ray.direction);
    // As shade() turns them: both normals toward the eye, the shading one never away.
    const Vec3 e = -normalize(ray.direction);
    const Vec3 n_geometric = dot(hit->hit.normal, e) < 0.0 ? -hit->hit.normal : hit->hit.normal;
    p.normal =
        dot(hit->hit.shading_normal, e) < 0.0 ? -hit->hit.shading_normal : hit->hit.shading_normal;
    if (dot(p.normal, e) < 0.0) p.normal = n_geometric;
    if (view == View::Shadow) reach_lights(ray, *hit, n_geometric, p);
    if (view == View::Outside) p.shaded = shade(scene, ray, *hit, ShadeOptions{shadows}, counters);
    return p;
  }

  // Which lights reach the hit, by shade()'s rules: a light behind the surface does not, and
  // (with shadows) neither does one whose shadow ray is blocked.
  void reach_lights(const Ray& ray, const SceneHit& hit, const Vec3& n_geometric, Probe& p) const {
    int source = 0;
    for (const Light& light : scene.lights) {
      if (light.kind == LightKind::Ambient) continue;
      const int bit = source++;
      const bool directional = light.kind == LightKind::Directional;
      const Vec3 l = normalize(directional ? -light.direction : light.position - hit.hit.point);
      if (dot(p.normal, l) <= 0.0 || dot(n_geometric, l) <= 0.0) continue;
      if (shadows) {
        const ShadowRay s =
            make_shadow_ray(ray, hit, directional ? -light.direction : light.position, directional);
        if (scene.occluded(s.ray, s.range)) {
          p.blocked = true;
          continue;
        }
      }
      if (bit < 64) p.lit |= std::uint64_t{1} << bit;
    }
  }
};

int count_sources(const Scene& scene) {
  int n = 0;
  for (const Light& light : scene.lights) n += light.kind != LightKind::Ambient ? 1 : 0;
  return n;
}

std::string format(const char* pattern, double a, double b) {
  char buf[96];
  std::snprintf(buf, sizeof buf, pattern, a, b);
  return buf;
}

// The scale of the view (depth range, cost maximum) and its status-line summary.
ViewInfo describe(const Scene& scene, View view, const std::vector<Probe>& probes) {
  ViewInfo info;
  double near = kInfinity, far = 0.0;
  for (const Probe& p : probes) {
    if (p.distance < kInfinity) {
      near = std::min(near, p.distance);
      far = std::max(far, p.distance);
    }
    info.max_cost = std::max(info.max_cost, p.cost);
  }
  if (near < kInfinity) {
    info.near = near;
    info.far = far;
  }
  info.sources = count_sources(scene);
  switch (view) {
    case View::Shaded:
      break;
    case View::Normal:
      info.summary = "normal: (N+1)/2 as x red, y green, z blue";
      break;
    case View::Depth:
      info.summary = format("depth %.3f (white) to %.3f (dark)", info.near, info.far);
      break;
    case View::Object:
      info.summary = "object: a colour per object";
      break;
    case View::Shadow:
      info.summary = std::to_string(info.sources) + (info.sources == 1 ? " light" : " lights") +
                     ": lit in its colour, blue in shadow";
      break;
    case View::Cost:
      info.summary =
          "cost 0 (black) to " + std::to_string(info.max_cost) + " (white) nodes+tests per ray";
      break;
    case View::Outside:
      info.summary = "outside: eye+window yellow, ray red, normal cyan";
      break;
  }
  return info;
}

Color view_color(View view, const Probe& p, int node, const ViewInfo& info) {
  const bool hit = p.distance < kInfinity;
  switch (view) {
    case View::Normal:
      return hit ? normal_color(p.normal) : Color{};
    case View::Depth:
      return hit ? depth_color(p.distance, info.near, info.far) : Color{};
    case View::Object:
      return object_color(node);
    case View::Shadow:
      return hit ? shadow_color(p.lit, p.blocked, info.sources) : Color{};
    case View::Cost:
      return cost_color(p.cost, info.max_cost);
    case View::Shaded:
    case View::Outside:
      return p.shaded;
  }
  return {};
}

}  // namespace

namespace {

// A line of the outside view, from a to b in world space.
struct Segment {
  Point3 a, b;
  Color color;
};

// The handout's first figure as segments: the user's eye, its window and frustum edges, the
// chosen cell's ray to its hit, and the hit's normal.
std::vector<Segment> figure(const Scene& scene, const Camera& user, const Window& cells, int col,
                            int row, const Interval& t_range) {
  const Point3& eye = user.eye();
  const double reach = length(user.spec().at - eye);
  const auto world = [&](const Vec3& c) {
    return eye + c.x * user.u() + c.y * user.v() + c.z * user.w();
  };
  std::vector<Segment> out;
  // The eye: a small cross in the camera's u and v.
  const double arm = 0.04 * reach;
  out.push_back({eye - arm * user.u(), eye + arm * user.u(), kEyeLineColor});
  out.push_back({eye - arm * user.v(), eye + arm * user.v(), kEyeLineColor});
  // The window at z = -d, Wj x Hj, and the edges from the eye to its corners.
  const double hw = 0.5 * cells.width, hh = 0.5 * cells.height, d = cells.distance;
  const Point3 corner[4] = {world({-hw, hh, -d}), world({hw, hh, -d}), world({hw, -hh, -d}),
                            world({-hw, -hh, -d})};
  for (int k = 0; k < 4; ++k) {
    out.push_back({corner[k], corner[(k + 1) % 4], kEyeLineColor});
    out.push_back({eye, corner[k], kEyeLineColor});
  }
  // The cell's ray, to its hit (or twice the target's distance), and the normal there.
  const Ray ray = user.ray_through(cells, col, row);
  const std::optional<SceneHit> hit = scene.intersect(ray, t_range);
  if (!hit) {
    out.push_back({eye, ray.at(2.0 * reach / length(ray.direction)), kRayLineColor});
    return out;
  }
  const Point3& p = hit->hit.point;
  const Vec3 n = dot(hit->hit.normal, ray.direction) > 0.0 ? -hit->hit.normal : hit->hit.normal;
  out.push_back({eye, p, kRayLineColor});
  out.push_back({p, p + (0.12 * reach) * n, kNormalLineColor});
  return out;
}

// Draws a segment into the image where it is not hidden: stepped at under half a sample in
// the image, each step's point projected through the second camera's window and kept where
// it is no farther than that sample's hit (a 1% margin, so lines on a surface show).
void draw(Image& image, const std::vector<Probe>& probes, const Camera& cam, const Window& win,
          const Segment& s) {
  struct Projected {
    bool ok = false;
    double col = 0, row = 0, distance = 0;
  };
  const auto project = [&](const Point3& p) {
    const Vec3 d = p - cam.eye();
    const double x = dot(d, cam.u()), y = dot(d, cam.v()), z = dot(d, cam.w());
    Projected out;
    if (!(z < -1e-9 * length(d))) return out;  // behind the eye or beside it
    // x_j = -d·x/z, y_j = -d·y/z on the window, then its sample coordinates.
    out.col = (-win.distance * x / z + 0.5 * win.width) / win.dx;
    out.row = (0.5 * win.height + win.distance * y / z) / win.dy;
    out.distance = length(d);
    out.ok = true;
    return out;
  };
  const Projected a = project(s.a), b = project(s.b);
  const int cap = 4 * (win.columns + win.rows);
  int steps = cap;
  if (a.ok && b.ok) {
    // In double until it is known to fit an int: an end near the eye's plane projects far.
    const double span = 2.0 * std::max(std::fabs(b.col - a.col), std::fabs(b.row - a.row));
    if (span < cap) steps = 1 + static_cast<int>(span);
  }
  for (int k = 0; k <= steps; ++k) {
    const double f = static_cast<double>(k) / steps;
    const Projected q = project(s.a + f * (s.b - s.a));
    if (!q.ok || !(q.col >= 0 && q.row >= 0 && q.col < win.columns && q.row < win.rows))
      continue;  // off the window (or NaN)
    const size_t i = image.index(static_cast<int>(q.col), static_cast<int>(q.row));
    if (q.distance <= probes[i].distance * 1.01) image.color[i] = s.color;
  }
}

}  // namespace

Image render_view(const Scene& scene, const Camera& camera, const RenderSettings& settings,
                  const ViewRequest& request, ViewInfo* info, RenderStats* stats) {
  if (request.view == View::Shaded) {
    if (info) *info = ViewInfo{};
    return render(scene, camera, settings, stats);
  }
  const auto start = std::chrono::steady_clock::now();
  const bool outside = request.view == View::Outside;
  const Camera seen_from(outside ? request.outside.value_or(outside_camera(camera.spec()))
                                 : camera.spec());
  const Window win = render_window(seen_from, settings);
  const Interval t_range{std::nextafter(kPrimaryTMin, 1.0), kInfinity};
  const Prober prober{scene, seen_from, win, request.view, settings.shadows, t_range};
  Image image(win.columns, win.rows);
  std::vector<Probe> probes(image.color.size());
  const int threads = std::min(render_threads(settings), std::max(win.rows, 1));
  std::vector<ShadeCounters> per(static_cast<size_t>(threads));
  // Pass 1: one ray per sample-point, each written at its own index.
  // Each row starts with an empty shadow cache, as render()'s rows do, so the counts a row
  // adds are the same whichever worker takes it.
  const int used = WorkerPool::shared().run(win.rows, threads, [&](int row, int worker) {
    per[static_cast<size_t>(worker)].shadow_trace.shadow_cache = {};
    for (int col = 0; col < win.columns; ++col) {
      const size_t i = image.index(col, row);
      probes[i] = prober.probe(col, row, image.node[i], per[static_cast<size_t>(worker)]);
    }
  });
  // Pass 2: the scale from the whole frame, then the colours.
  const ViewInfo described = describe(scene, request.view, probes);
  for (size_t i = 0; i < probes.size(); ++i)
    image.color[i] = view_color(request.view, probes[i], image.node[i], described);
  if (outside) {
    RenderSettings one = settings;
    one.samples_x = one.samples_y = 1;
    const Window cells = render_window(camera, one);
    const int col = std::clamp(request.ray_column, 0, std::max(cells.columns - 1, 0));
    const int row = std::clamp(request.ray_row, 0, std::max(cells.rows - 1, 0));
    for (const Segment& s : figure(scene, camera, cells, col, row, t_range))
      draw(image, probes, seen_from, win, s);
  }
  if (info) *info = described;
  if (stats) {
    RenderStats total;
    for (const ShadeCounters& c : per) total.shading += c;
    total.primary_rays = total.sample_points = probes.size();
    total.threads = used;
    total.elapsed = std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::steady_clock::now() - start);
    *stats = total;
  }
  return image;
}

}  // namespace rt
