// Shared helpers of the geometry tests: {ray, expected hit} tables, near-equality of vectors,
// and seeded sampling of directions for the property tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <span>
#include <string>

#include "geometry/shape.h"
#include "harness/test.h"

namespace geotest {

using rt::Interval;
using rt::Point3;
using rt::Ray;
using rt::Vec3;

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// One row of an intersection table. `hit == false` rows ignore the remaining fields.
struct HitCase {
  const char* name;
  Ray ray;
  Interval range;
  bool hit;
  double t = 0.0;
  Point3 point{};
  Vec3 normal{};
  std::uint32_t face = 0;
};

// |a - b| <= tol·max(floor, |b|): relative, with an absolute floor near zero. `floor` is the
// length scale of the case, so that tiny scenes are not compared with an absolute 1e-12.
inline bool near(double a, double b, double tol, double floor = 1.0) {
  return std::fabs(a - b) <= tol * std::max(floor, std::fabs(b));
}
inline bool near(const Vec3& a, const Vec3& b, double tol, double floor = 1.0) {
  return rt::length(a - b) <= tol * std::max(floor, rt::length(b));
}

inline std::string text(const Vec3& v) { return ::test::to_text(v); }

// Checks every row: hit or miss, and for hits t, the point, the unit outward normal, the
// shading normal and the face. The checks' line is this helper's, so the contexts name the
// table's line (and scale), the row, and what the shape returned.
// `scale` is the length scale of the scene (points are compared relative to it).
inline void check_cases(const rt::Shape& shape, std::span<const HitCase> cases,
                        const char* file, int line, double tol = 1e-12, double scale = 1.0) {
  TEST_CONTEXT("CHECK_CASES at " << file << ":" << line << ", scale " << scale);
  for (const HitCase& c : cases) {
    TEST_CONTEXT("case \"" << c.name << "\"");
    const std::optional<rt::Hit> hit = shape.intersect(c.ray, c.range);
    TEST_CONTEXT((hit ? "hit at t = " + ::test::to_text(hit->t) + ", point " + text(hit->point) +
                            ", normal " + text(hit->normal)
                      : std::string("no hit")));
    CHECK_EQ(hit.has_value(), c.hit);
    if (!hit || !c.hit) continue;
    CHECK(near(hit->t, c.t, tol));
    CHECK(near(hit->point, c.point, tol, scale));
    CHECK(near(hit->normal, c.normal, tol));
    CHECK(near(rt::length(hit->normal), 1.0, 1e-14));
    CHECK(hit->shading_normal == hit->normal);
    CHECK_EQ(hit->face, c.face);
  }
}

#define CHECK_CASES(shape, cases, ...) \
  ::geotest::check_cases((shape), (cases), __FILE__, __LINE__ __VA_OPT__(, ) __VA_ARGS__)

// The powers of two (about 1e-12, 1e-6, 1e6, 1e12) at which the scaled tables are rerun.
inline constexpr double kScales[] = {0x1p-40, 0x1p-20, 0x1p20, 0x1p40};

// The same case with every length multiplied by `s`: origin and direction both scale, so t,
// the normal and the face are unchanged and the point scales.
// Scaling by a power of two is exact, so an exact case (a tangent ray) stays exact.
inline HitCase scaled(const HitCase& c, double s) {
  HitCase out = c;
  out.ray = {s * c.ray.origin, s * c.ray.direction};
  out.point = s * c.point;
  return out;
}

// Seeded sampling. std::uniform_real_distribution is used only through these helpers, and
// every test fixes its own seed, so a failure reproduces.
class Sampler {
 public:
  explicit Sampler(std::uint32_t seed) : engine_(seed) {}

  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(engine_);
  }
  // A unit vector uniformly on the sphere (rejection from the cube).
  Vec3 unit_vector() {
    for (;;) {
      const Vec3 v{uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)};
      const double l2 = rt::length_squared(v);
      if (l2 > 1e-6 && l2 <= 1.0) return v / std::sqrt(l2);
    }
  }
  // A unit vector in the hemisphere around unit `n`, at least `min_cos` away from grazing.
  Vec3 toward(const Vec3& n, double min_cos) {
    for (;;) {
      const Vec3 v = unit_vector();
      const double c = rt::dot(v, n);
      if (c >= min_cos) return v;
      if (-c >= min_cos) return -v;
    }
  }

 private:
  std::mt19937 engine_;
};

// A ray from a point at `distance` from `p`, in the hemisphere of `n`, aimed at `p` so that
// P(1) = p: V = p - O.
inline Ray ray_to(Sampler& rng, const Point3& p, const Vec3& n, double distance) {
  const Point3 o = p + distance * rng.toward(n, 0.2);
  return {o, p - o};
}

// Two unit vectors that make an orthonormal basis with the unit vector `d`.
struct Basis {
  Vec3 u, w;
};
inline Basis orthonormal_basis(const Vec3& d) {
  const Vec3 other = std::fabs(d.x) < 0.6 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  const Vec3 u = rt::normalize(rt::cross(d, other));
  return {u, rt::cross(d, u)};
}

// Whether `p` lies in `box`, allowing `slack` for the rounding of sampled points.
inline bool contains(const rt::Aabb& box, const Point3& p, double slack) {
  for (int i = 0; i < 3; ++i)
    if (p[i] < box.lo[i] - slack || p[i] > box.hi[i] + slack) return false;
  return true;
}

}  // namespace geotest
