// Tests of src/geometry/sphere.cpp: the stable form of a t² + b t + c = 0 for |P - C|² = r².
#include "geometry/sphere.h"

#include <array>
#include <vector>

#include "geometry/hit_case.h"
#include "harness/test.h"

namespace {

using geotest::HitCase;
using geotest::kInf;
using rt::Interval;
using rt::Point3;
using rt::Sphere;
using rt::Vec3;

constexpr Interval kAll{0.0, kInf};

// C = (0, 0, -5), r = 1, seen from the origin down -z.
constexpr Point3 kCentre{0, 0, -5};
constexpr double kRadius = 1.0;

// Every row is exact in binary, so the same table holds at any power-of-two scale.
const std::vector<HitCase>& table() {
  static const std::vector<HitCase> cases{
      // f = (0,0,5), a = 1, b = -10, c = 24: Δ = 100 - 96 = 4, t = (10 ± 2)/2 = 4 or 6.
      {"head on", {{0, 0, 0}, {0, 0, -1}}, kAll, true, 4.0, {0, 0, -4}, {0, 0, 1}},
      // V = 2·(0,0,-1): t halves.
      {"V not unit", {{0, 0, 0}, {0, 0, -2}}, kAll, true, 2.0, {0, 0, -4}, {0, 0, 1}},
      // x = 0.6: (z + 5)² = 1 - 0.36 = 0.64, near z = -4.2, t = 4.2, n = (0.6, 0, 0.8).
      {"off centre", {{0.6, 0, 0}, {0, 0, -1}}, kAll, true, 4.2, {0.6, 0, -4.2}, {0.6, 0, 0.8}},
      // x = 1: l = (1,0,0), l·l = r², a double root at t = 5: a tangent ray is a hit.
      {"tangent", {{1, 0, 0}, {0, 0, -1}}, kAll, true, 5.0, {1, 0, -5}, {1, 0, 0}},
      {"tangent along y", {{0, -7, -4}, {0, 1, 0}}, kAll, true, 7.0, {0, 0, -4}, {0, 0, 1}},
      {"just past tangent", {{1.0000001, 0, 0}, {0, 0, -1}}, kAll, false},
      {"clear miss", {{2, 0, 0}, {0, 0, -1}}, kAll, false},
      {"pointing away", {{0, 0, 0}, {0, 0, 1}}, kAll, false},
      // From the centre every direction reaches the surface at t = r/|V|.
      {"from the centre", {{0, 0, -5}, {1, 0, 0}}, kAll, true, 1.0, {1, 0, -5}, {1, 0, 0}},
      // From z = -5.5 along +z: roots t = -0.5 (behind) and 1.5; the normal stays outward.
      {"from inside", {{0, 0, -5.5}, {0, 0, 1}}, kAll, true, 1.5, {0, 0, -4}, {0, 0, 1}},
      // t_min = 4.5 skips the near root t = 4: the far side at t = 6, n = (0,0,-1).
      {"t_min skips near root", {{0, 0, 0}, {0, 0, -1}}, {4.5, kInf}, true, 6.0, {0, 0, -6},
       {0, 0, -1}},
      {"t_max before the sphere", {{0, 0, 0}, {0, 0, -1}}, {0, 3.9}, false},
      {"range between the roots", {{0, 0, 0}, {0, 0, -1}}, {4.5, 5.9}, false},
      // Starting on the surface: roots t = 0 and 2. The root t = 0 lies below the documented
      // scale-relative t_min (geometry/offset.h), so even [0, inf) reports the far side.
      {"on the surface, t_min = 0", {{0, 0, -4}, {0, 0, -1}}, kAll, true, 2.0, {0, 0, -6},
       {0, 0, -1}},
      {"on the surface, t_min > 0", {{0, 0, -4}, {0, 0, -1}}, {1e-9, kInf}, true, 2.0,
       {0, 0, -6}, {0, 0, -1}},
      // Parallel to the x axis through the centre: x = -1 at t = 4.
      {"along x", {{-5, 0, -5}, {1, 0, 0}}, kAll, true, 4.0, {-1, 0, -5}, {-1, 0, 0}},
  };
  return cases;
}

TEST(Sphere, HandComputedTable) { CHECK_CASES(Sphere(kCentre, kRadius), table()); }

// The same table with every length scaled by 2^±20 and 2^±40: nothing in the sphere's
// arithmetic may depend on the absolute size of the scene.
TEST(Sphere, HandComputedTableAtEveryScale) {
  for (const double s : geotest::kScales) {
    std::vector<HitCase> cases;
    for (const HitCase& c : table()) cases.push_back(geotest::scaled(c, s));
    CHECK_CASES(Sphere(s * kCentre, s * kRadius), cases, 1e-12, s);
  }
}

// A sphere far from the ray origin, in a direction that is not an axis. O = 0, V = d (unit),
// C = D d + 0.6 u with u ⟂ d: the line passes 0.6 from C, so t = D - sqrt(1 - 0.36) = D - 0.8.
// The textbook Δ = b² - 4ac is off by about ε·4D², which at D = 1e8 exceeds Δ = 2.56.
void check_far(double distance, double t_tolerance) {
  const Vec3 d = rt::normalize(Vec3{1, 2, 2});
  const Vec3 u = rt::normalize(Vec3{2, -1, 0});
  const Sphere sphere(distance * d + 0.6 * u, 1.0);
  const auto hit = sphere.intersect({{0, 0, 0}, d}, kAll);
  REQUIRE(hit.has_value());
  CHECK_NEAR(hit->t, distance - 0.8, t_tolerance);
  // P - C = -0.8 d - 0.6 u.
  CHECK(geotest::near(hit->normal, -0.8 * d - 0.6 * u, 1e-6));
}

TEST(Sphere, FarAwayKeepsPrecision) {
  // The brief's bound is 1e-9 relative (1e-3 here); the stable form does about 1e-10.
  check_far(1e6, 1e-8);
  // Issue 5's bound: a millionth of the radius at 1e8 radii.
  check_far(1e8, 1e-6);
}

TEST(Sphere, TinyAndHugeRadii) {
  // r = 1e-6 at distance 1: x = 0.6r, so the hit is 0.8r before the centre.
  const Sphere tiny({0, 0, -1}, 1e-6);
  const auto a = tiny.intersect({{0.6e-6, 0, 0}, {0, 0, -1}}, kAll);
  REQUIRE(a.has_value());
  CHECK(geotest::near(a->t, 1.0 - 0.8e-6, 1e-15));
  CHECK(geotest::near(a->normal, Vec3{0.6, 0, 0.8}, 1e-9));
  // r = 1e6 at distance 2e6: t = 2e6 - 0.8e6.
  const Sphere huge({0, 0, -2e6}, 1e6);
  const auto b = huge.intersect({{0.6e6, 0, 0}, {0, 0, -1}}, kAll);
  REQUIRE(b.has_value());
  CHECK(geotest::near(b->t, 1.2e6, 1e-15));
  CHECK(geotest::near(b->normal, Vec3{0.6, 0, 0.8}, 1e-12));
  // A miss by one part in a million of the radius is still a miss.
  CHECK(!tiny.intersect({{1.000001e-6, 0, 0}, {0, 0, -1}}, kAll));
}

TEST(Sphere, NormalFunction) {
  const Sphere sphere({1, 2, 3}, 2);
  CHECK(geotest::near(sphere.normal({3, 2, 3}), Vec3{1, 0, 0}, 1e-15));
  CHECK(geotest::near(sphere.normal({1, 0, 3}), Vec3{0, -1, 0}, 1e-15));
  const double k = 1 / std::sqrt(3.0);
  CHECK(geotest::near(sphere.normal(Point3{1, 2, 3} + 2 * k * Vec3{1, 1, 1}), Vec3{k, k, k},
                      1e-15));
}

TEST(Sphere, Bounds) {
  const Sphere sphere({1, -2, 3}, 0.5);
  CHECK_EQ(sphere.bounds().lo, (Point3{0.5, -2.5, 2.5}));
  CHECK_EQ(sphere.bounds().hi, (Point3{1.5, -1.5, 3.5}));
}

// Property: on random spheres, points sampled on the surface are hit at t = 1 by rays aimed
// at them from outside (from the point's own hemisphere) and from inside, with the outward
// normal (P - C)/r; the points lie in the bounds.
TEST(Sphere, SampledPointsAreHitAtTheirT) {
  geotest::Sampler rng(1234);
  for (int i = 0; i < 2000; ++i) {
    const double r = std::pow(10.0, rng.uniform(-4, 4));
    const Point3 c = std::pow(10.0, rng.uniform(-2, 3)) * rng.unit_vector();
    const Sphere sphere(c, r);
    const Vec3 n = rng.unit_vector();
    const Point3 p = c + r * n;
    CHECK(geotest::contains(sphere.bounds(), p, 1e-12 * (r + rt::length(c))));

    const rt::Ray outside = geotest::ray_to(rng, p, n, r * rng.uniform(0.01, 100));
    const auto hit = sphere.intersect(outside, kAll);
    REQUIRE(hit.has_value());
    CHECK(geotest::near(hit->t, 1.0, 1e-9));
    CHECK(geotest::near(hit->normal, n, 1e-7));

    const Point3 o = c + 0.9 * r * rng.unit_vector() * rng.uniform(0, 1);
    const auto from_inside = sphere.intersect({o, p - o}, kAll);
    REQUIRE(from_inside.has_value());
    CHECK(geotest::near(from_inside->t, 1.0, 1e-9));
    CHECK(geotest::near(from_inside->normal, n, 1e-7));
  }
}

// The cheap discriminant a r² - |f × V|² (sphere.cpp) against a long-double reference: seeded
// rays from 1 to 1e6 radii away, aimed within 1.5 r of the centre (hits and misses), agree on
// hit or miss (rays within 1e-6 of tangent left out) and on t within 1e-14, and hit_t() gives
// intersect()'s t to the bit.
TEST(Sphere, RandomRaysAgreeWithLongDoubleReference) {
  using LD = long double;
  geotest::Sampler rng(77);
  int hits = 0, misses = 0;
  for (int i = 0; i < 20000; ++i) {
    const double r = std::pow(10.0, rng.uniform(-3, 3));
    const Point3 c = r * std::pow(10.0, rng.uniform(-1, 2)) * rng.unit_vector();
    const Point3 target = c + 1.5 * r * rng.uniform(0, 1) * rng.unit_vector();
    const Point3 o = target + r * std::pow(10.0, rng.uniform(0, 6)) * rng.unit_vector();
    const rt::Ray ray{o, (target - o) * rng.uniform(0.5, 2.0)};
    const Sphere sphere(c, r);
    // The reference: the same quadratic in long double, then two Newton steps.
    const LD f[3] = {LD(o.x) - c.x, LD(o.y) - c.y, LD(o.z) - c.z};
    const LD v[3] = {ray.direction.x, ray.direction.y, ray.direction.z};
    const LD a = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    const LD b = -(f[0] * v[0] + f[1] * v[1] + f[2] * v[2]);
    const LD x[3] = {f[1] * v[2] - f[2] * v[1], f[2] * v[0] - f[0] * v[2],
                     f[0] * v[1] - f[1] * v[0]};
    const LD delta = a * LD(r) * r - (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    if (std::fabs(static_cast<double>(delta / (a * r * r))) < 1e-6) continue;
    const auto hit = sphere.intersect(ray, kAll);
    CHECK_EQ(hit.has_value(), delta > 0);
    if (!hit || !(delta > 0)) {
      misses += !hit;
      continue;
    }
    LD t = (b - std::sqrt(delta)) / a;
    if (t < 0) t = (b + std::sqrt(delta)) / a;
    for (int step = 0; step < 2; ++step) {
      LD p[3], pp = 0, pv = 0;
      for (int k = 0; k < 3; ++k) p[k] = f[k] + t * v[k];
      for (int k = 0; k < 3; ++k) pp += p[k] * p[k], pv += p[k] * v[k];
      t -= (pp - LD(r) * r) / (2 * pv);
    }
    CHECK(geotest::near(hit->t, static_cast<double>(t), 1e-14));
    const auto t_only = sphere.hit_t(ray, kAll);
    REQUIRE(t_only.has_value());
    CHECK_EQ(*t_only, hit->t);
    ++hits;
  }
  CHECK(hits > 5000);
  CHECK(misses > 1000);
}

}  // namespace

// The fast refinement's bound (sphere_root.h) at its edge: condition (D), h² > a L² / 64,
// holds while the closest approach d stays under r sqrt(63/65) ≈ 0.98450 r (then h² ≈
// a (r² - d²) and L² ≈ d² + r²). Rays aimed at d = r sqrt(63/65) (1 + k 1e-9), k = -4..4,
// from 2 to 2e6 radii away at radii 1e-3..1e3, take either path; both must give the long-double
// root within 8 ε / sin θ (sin θ = sqrt(1 - d²/r²) ≈ 0.176, the root's conditioning), and
// hit_t() intersect()'s t to the bit.
TEST(Sphere, RefinementBoundEdge) {
  using LD = long double;
  geotest::Sampler rng(2026);
  int hits = 0;
  for (int i = 0; i < 4000; ++i) {
    const double r = std::pow(10.0, rng.uniform(-3, 3));
    const Point3 c = r * rng.uniform(0, 10) * rng.unit_vector();
    const Vec3 dir = rng.unit_vector();
    // A unit vector perpendicular to dir, for the offset of the closest approach.
    const Vec3 side = rt::normalize(rt::cross(dir, rng.unit_vector()));
    const double d = r * std::sqrt(63.0 / 65.0) * (1.0 + 1e-9 * (i % 9 - 4));
    const double far = r * 2.0 * std::pow(10.0, rng.uniform(0, 6));
    const rt::Ray ray{c + d * side - far * dir, dir * rng.uniform(0.5, 2.0)};
    const Sphere sphere(c, r);
    const auto hit = sphere.intersect(ray, kAll);
    REQUIRE(hit.has_value());
    // The reference: the closest-approach form in long double, then two Newton steps.
    const LD f[3] = {LD(ray.origin.x) - c.x, LD(ray.origin.y) - c.y, LD(ray.origin.z) - c.z};
    const LD v[3] = {ray.direction.x, ray.direction.y, ray.direction.z};
    const LD a = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    const LD x[3] = {f[1] * v[2] - f[2] * v[1], f[2] * v[0] - f[0] * v[2],
                     f[0] * v[1] - f[1] * v[0]};
    const LD delta = a * LD(r) * r - (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    LD t = (-(f[0] * v[0] + f[1] * v[1] + f[2] * v[2]) - std::sqrt(delta)) / a;
    for (int step = 0; step < 2; ++step) {
      LD p[3], pp = 0, pv = 0;
      for (int k = 0; k < 3; ++k) p[k] = f[k] + t * v[k];
      for (int k = 0; k < 3; ++k) pp += p[k] * p[k], pv += p[k] * v[k];
      t -= (pp - LD(r) * r) / (2 * pv);
    }
    TEST_CONTEXT("ray " + std::to_string(i));
    CHECK(geotest::near(hit->t, static_cast<double>(t), 8.0 * 2.2e-16 / 0.176, 0.0));
    const auto t_only = sphere.hit_t(ray, kAll);
    REQUIRE(t_only.has_value());
    CHECK_EQ(*t_only, hit->t);
    ++hits;
  }
  CHECK_EQ(hits, 4000);
}
