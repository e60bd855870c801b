// `rayterm bench intersect [--rays N]`: for each quadric shape, the handout's textbook
// formulation (direct a, b, c from the ray origin and the schoolbook (-b - sqrt Δ)/2a) against
// the product's stable shape, both its t-only query (hit_t, what a shadow ray asks) and its
// full closest hit (intersect: t, point, normal): nanoseconds per ray, their ratios to the
// textbook's, and the worst and mean relative error of t (the two queries' t are the same)
// over rays from 1e1 to 1e8 sizes away (the stress suite's distance categories). The
// reference is a long-double Newton polish of the implicit function F(O + tV) = 0, F written
// about the shape's centre. A textbook miss where the reference hits counts as error 1.
// The textbook versions live here only, as the baseline; the product never uses them.
// Fairness: both sides are timed by the same loop over the same rays, each ray costing one
// call that the compiler cannot inline (a textbook function kept out of line, a shape's
// virtual query), and no std::function inside the timed loop.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "bench/bench.h"
#include "geometry/cone.h"
#include "geometry/cylinder.h"
#include "geometry/ellipsoid.h"
#include "geometry/quadric.h"
#include "geometry/sphere.h"

namespace rt {
namespace {

using LD = long double;

// Schoolbook: the nearer root (-b - sqrt Δ)/2a, else the farther, with t > 0.
inline std::optional<double> schoolbook(double a, double b, double c) {
  const double delta = b * b - 4 * a * c;
  if (delta < 0 || a == 0) return std::nullopt;
  const double t0 = (-b - std::sqrt(delta)) / (2 * a), t1 = (-b + std::sqrt(delta)) / (2 * a);
  if (t0 > 0) return t0;
  if (t1 > 0) return t1;
  return std::nullopt;
}

// The handout's formulas, each about the ray origin.
[[gnu::noinline]] std::optional<double> textbook_sphere(const Ray& r, const Point3& c,
                                                        double radius) {
  const Vec3 w = r.origin - c;
  return schoolbook(dot(r.direction, r.direction), 2 * dot(w, r.direction),
                    dot(w, w) - radius * radius);
}
[[gnu::noinline]] std::optional<double> textbook_ellipsoid(const Ray& r, const Point3& c,
                                                           const Vec3& s) {
  const Vec3 o = r.origin - c;
  const Vec3 w{o.x / s.x, o.y / s.y, o.z / s.z};
  const Vec3 v{r.direction.x / s.x, r.direction.y / s.y, r.direction.z / s.z};
  return schoolbook(dot(v, v), 2 * dot(w, v), dot(w, w) - 1);
}
// Cylinder side (the ray always meets it inside its height in this bench).
[[gnu::noinline]] std::optional<double> textbook_cylinder(const Ray& r, const Point3& b,
                                                          const Vec3& d, double R) {
  const Vec3 u = r.origin - b;
  const Vec3 mu = u - dot(u, d) * d, mv = r.direction - dot(r.direction, d) * d;
  return schoolbook(dot(mv, mv), 2 * dot(mu, mv), dot(mu, mu) - R * R);
}
// Cone side, the nappe toward the base.
[[gnu::noinline]] std::optional<double> textbook_cone(const Ray& r, const Point3& apex,
                                                      const Vec3& v, double k) {
  const Vec3& V = r.direction;
  const Vec3 w = r.origin - apex;
  const double vv = dot(V, v), wv = dot(w, v);
  return schoolbook(vv * vv - k * dot(V, V), 2 * (vv * wv - k * dot(V, w)),
                    wv * wv - k * dot(w, w));
}
// A sphere written as a quadric: x² + y² + z² - 2c·P + |c|² - r².
[[gnu::noinline]] std::optional<double> textbook_quadric(const Ray& r,
                                                         const std::array<double, 10>& k) {
  const auto q = [&](const Vec3& p) {
    return Vec3{k[0] * p.x + k[3] * p.y + k[5] * p.z, k[3] * p.x + k[1] * p.y + k[4] * p.z,
                k[5] * p.x + k[4] * p.y + k[2] * p.z};
  };
  const Vec3 g{k[6], k[7], k[8]};
  const Vec3& O = r.origin;
  return schoolbook(dot(r.direction, q(r.direction)), 2 * dot(r.direction, q(O) + g),
                    dot(O, q(O)) + 2 * dot(g, O) + k[9]);
}

struct Case {
  Ray ray;
  LD t_ref;
};

// F(O + tV) in long double, written about the shape's centre: the reference's function.
using Implicit = std::function<LD(const LD o[3], const LD v[3], LD t)>;

struct Stats {
  double ns = 0, worst = 0, mean = 0;
};

// ns/ray: the cases in chunks of 256, each chunk timed 7 times and its fastest run kept, so
// that a run the scheduler interrupted (the machine is shared) does not count. `fn` is a
// lambda, inlined here: what it calls is the one out-of-line call per ray.
template <class Fn>
Stats measure(Fn fn, const std::vector<Case>& cases) {
  Stats s;
  volatile double sink = 0;
  constexpr std::size_t kChunk = 256;
  double total = 0;
  for (std::size_t begin = 0; begin < cases.size(); begin += kChunk) {
    const std::size_t end = std::min(cases.size(), begin + kChunk);
    double fastest = 0;
    for (int rep = 0; rep < 7; ++rep) {
      const auto start = std::chrono::steady_clock::now();
      for (std::size_t i = begin; i < end; ++i) {
        const auto t = fn(cases[i].ray);
        sink = sink + (t ? *t : 0.0);
      }
      const double ns = std::chrono::duration<double, std::nano>(
                            std::chrono::steady_clock::now() - start).count();
      if (rep == 0 || ns < fastest) fastest = ns;
    }
    total += fastest;
  }
  s.ns = total / static_cast<double>(std::max<std::size_t>(1, cases.size()));
  for (const Case& c : cases) {
    const auto t = fn(c.ray);
    const double e = t ? static_cast<double>(std::fabs((*t - c.t_ref) / c.t_ref)) : 1.0;
    s.worst = std::fmax(s.worst, e);
    s.mean += e / static_cast<double>(cases.size());
  }
  return s;
}

// Where the bench's shapes sit: the centre C, the round shapes' axis, radius and half height.
struct Geometry {
  Point3 C;
  Vec3 axis;
  double R, H;
};

// The bench's rays for one shape, from 1e1 to 1e8 sizes away (seed 5), each with its
// reference t: a long-double Newton polish of F(O + tV) = 0 from the stable root.
std::vector<Case> make_cases(const std::string& shape, const Shape& stable, const Implicit& f,
                             const Geometry& g, int per_distance) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Case> cases;
  for (double d = 1e1; d <= 1e8; d *= 10) {
    for (int i = 0; i < per_distance; ++i) {
      // Aim at a point well inside the shape (within 0.3 of its size from its middle).
      const Point3 mid = shape == "cone" ? g.C + 0.6 * g.H * g.axis : g.C;
      const Point3 target = mid + 0.3 * g.R * Vec3{u(rng), u(rng), u(rng)};
      Vec3 dir{u(rng), u(rng), u(rng)};
      if (shape == "cylinder" || shape == "cone") dir = dir - dot(dir, g.axis) * g.axis;
      if (!(length(dir) > 0.1)) continue;
      dir = normalize(dir);
      const Ray ray{target - d * dir, dir};
      const auto hit = stable.intersect(ray, Interval::positive());
      if (!hit) continue;
      // Newton polish in long double from the stable root (dF/dt by a centred difference).
      const LD o[3] = {ray.origin.x, ray.origin.y, ray.origin.z};
      const LD v[3] = {ray.direction.x, ray.direction.y, ray.direction.z};
      LD tr = hit->t;
      for (int it = 0; it < 4; ++it) {
        const LD h = 1e-6L * (1 + std::fabs(tr) * 1e-12L);
        const LD df = (f(o, v, tr + h) - f(o, v, tr - h)) / (2 * h);
        if (df == 0) break;
        tr -= f(o, v, tr) / df;
      }
      cases.push_back({ray, tr});
    }
  }
  return cases;
}

// One table row: the textbook, the t-only query and the full closest hit on the same rays.
template <class Textbook>
void print_row(const char* name, Textbook textbook, const Shape& stable, const Implicit& f,
               const Geometry& g, int per_distance) {
  const std::vector<Case> cases = make_cases(name, stable, f, g, per_distance);
  const Interval all = Interval::positive();
  const Stats a = measure(textbook, cases);
  const Stats t = measure([&](const Ray& r) { return stable.hit_t(r, all); }, cases);
  const Stats b = measure(
      [&](const Ray& r) -> std::optional<double> {
        const auto h = stable.intersect(r, all);
        return h ? std::optional<double>(h->t) : std::nullopt;
      },
      cases);
  std::printf("| %-9s | %15.1f | %13.1f | %11.1f | %16.2fx | %14.2fx | %14.2e | %13.2e |"
              " %12.2e | %11.2e |\n",
              name, a.ns, t.ns, b.ns, t.ns / a.ns, b.ns / a.ns, a.worst, a.mean, b.worst, b.mean);
}

}  // namespace

int bench_intersect(const std::vector<std::string>& args) {
  int per_distance = 2000;
  for (std::size_t i = 0; i + 1 < args.size(); ++i) {
    if (args[i] == "--rays") per_distance = std::max(1, std::atoi(args[i + 1].c_str()) / 8);
  }
  // Unit-size shapes at the origin frame's centre C, seen from 1e1 … 1e8 away.
  const Point3 C{0.3, -0.2, 0.1};
  const Vec3 radii{1.0, 0.5, 0.8};
  const Vec3 axis = normalize(Vec3{0, 1, 0.2});
  const double R = 0.7, H = 2.0, k = H * H / (H * H + R * R);
  const Point3 apex = C, base = C + H * axis;
  const std::array<double, 10> quadric{1, 1, 1, 0, 0, 0, -C.x, -C.y, -C.z,
                                       dot(C, C) - 1.0};
  const Sphere sphere(C, 1.0);
  const Ellipsoid ellipsoid(C, radii);
  const Cylinder cylinder(C - H * axis, C + H * axis, R, false);
  const Cone cone(base, apex, R, false);
  const Quadric quad(quadric);
  const LD lc[3] = {C.x, C.y, C.z}, la[3] = {axis.x, axis.y, axis.z};
  const auto sph = [lc](const LD o[3], const LD v[3], LD t) {
    LD s = -1;
    for (int i = 0; i < 3; ++i) s += (o[i] + t * v[i] - lc[i]) * (o[i] + t * v[i] - lc[i]);
    return s;
  };
  const LD lr[3] = {radii.x, radii.y, radii.z};
  const auto ell = [lc, lr](const LD o[3], const LD v[3], LD t) {
    LD s = -1;
    for (int i = 0; i < 3; ++i) {
      const LD u = (o[i] + t * v[i] - lc[i]) / lr[i];
      s += u * u;
    }
    return s;
  };
  const auto cyl = [lc, la, R](const LD o[3], const LD v[3], LD t) {
    LD u[3], h = 0, s = 0;
    for (int i = 0; i < 3; ++i) h += (u[i] = o[i] + t * v[i] - lc[i]) * la[i];
    for (int i = 0; i < 3; ++i) s += (u[i] - h * la[i]) * (u[i] - h * la[i]);
    return s - LD(R) * R;
  };
  const auto con = [lc, la, k](const LD o[3], const LD v[3], LD t) {
    LD u[3], h = 0, s = 0;
    for (int i = 0; i < 3; ++i) h += (u[i] = o[i] + t * v[i] - lc[i]) * la[i];
    for (int i = 0; i < 3; ++i) s += u[i] * u[i];
    return h * h - LD(k) * s;
  };
  const auto textbook_sph = [&](const Ray& r) { return textbook_sphere(r, C, 1.0); };
  const auto textbook_ell = [&](const Ray& r) { return textbook_ellipsoid(r, C, radii); };
  const Point3 bottom = C - H * axis;
  const auto textbook_cyl = [&](const Ray& r) { return textbook_cylinder(r, bottom, axis, R); };
  const auto textbook_con = [&](const Ray& r) { return textbook_cone(r, apex, axis, k); };
  const auto textbook_quad = [&](const Ray& r) { return textbook_quadric(r, quadric); };

  std::printf("rayterm bench intersect: %d rays per shape, distances 1e1..1e8 sizes, seed 5\n",
              8 * per_distance);
  std::printf("| shape     | textbook ns/ray | t-only ns/ray | full ns/ray | t-only / textbook |"
              " full / textbook | textbook worst | textbook mean | stable worst | stable mean |\n");
  std::printf("|-----------|----------------:|--------------:|------------:|------------------:|"
              "----------------:|---------------:|--------------:|-------------:|------------:|\n");
  const Geometry g{C, axis, R, H};
  print_row("sphere", textbook_sph, sphere, sph, g, per_distance);
  print_row("ellipsoid", textbook_ell, ellipsoid, ell, g, per_distance);
  print_row("cylinder", textbook_cyl, cylinder, cyl, g, per_distance);
  print_row("cone", textbook_con, cone, con, g, per_distance);
  print_row("quadric", textbook_quad, quad, sph, g, per_distance);
  return 0;
}

}  // namespace rt
