// Tests of src/geometry/ellipsoid.cpp: the unit-sphere map (P - C) ⊘ radii and the gradient
// normal.
#include "geometry/ellipsoid.h"

#include <array>
#include <vector>

#include "geometry/hit_case.h"
#include "geometry/sphere.h"
#include "harness/test.h"

namespace {

using geotest::HitCase;
using geotest::kInf;
using rt::Ellipsoid;
using rt::Interval;
using rt::Point3;
using rt::Vec3;

constexpr Interval kAll{0.0, kInf};

// The handout's example: centre (0, 0, -10); radii (2, 1, 1).
constexpr Point3 kCentre{0, 0, -10};
constexpr Vec3 kRadii{2, 1, 1};

const std::vector<HitCase>& table() {
  // At (1.2, 0.8, -10): (1.2/2)² + 0.8² = 0.36 + 0.64 = 1; ∇F ∝ (1.2/4, 0.8/1, 0).
  static const double k = 1.0 / std::sqrt(0.3 * 0.3 + 0.8 * 0.8);
  static const std::vector<HitCase> cases{
      // Down -z from the origin: z = -9, t = 9.
      {"down -z", {{0, 0, 0}, {0, 0, -1}}, kAll, true, 9.0, {0, 0, -9}, {0, 0, 1}},
      {"down -z, |V| = 3", {{0, 0, 0}, {0, 0, -3}}, kAll, true, 3.0, {0, 0, -9}, {0, 0, 1}},
      // Along +x at the centre's height: x = -a = -2 at t = 3.
      {"along x", {{-5, 0, -10}, {1, 0, 0}}, kAll, true, 3.0, {-2, 0, -10}, {-1, 0, 0}},
      {"off axis", {{1.2, 5, -10}, {0, -1, 0}}, kAll, true, 4.2, {1.2, 0.8, -10},
       {0.3 * k, 0.8 * k, 0}},
      // x = a: O' = (1, 5, 0), l = (1, 0, 0), a double root at y = 0.
      {"tangent at the long end", {{2, 5, -10}, {0, -1, 0}}, kAll, true, 5.0, {2, 0, -10},
       {1, 0, 0}},
      {"just past the long end", {{2.000001, 5, -10}, {0, -1, 0}}, kAll, false},
      {"above", {{0, 1.5, 0}, {0, 0, -1}}, kAll, false},
      {"from the centre, up", {{0, 0, -10}, {0, 1, 0}}, kAll, true, 1.0, {0, 1, -10}, {0, 1, 0}},
      {"from the centre, along x", {{0, 0, -10}, {1, 0, 0}}, kAll, true, 2.0, {2, 0, -10},
       {1, 0, 0}},
      // t_min = 4 skips x = -2 (t = 3): x = 2 at t = 7, the normal is (1, 0, 0).
      {"t_min skips near root", {{-5, 0, -10}, {1, 0, 0}}, {4, kInf}, true, 7.0, {2, 0, -10},
       {1, 0, 0}},
  };
  return cases;
}

TEST(Ellipsoid, HandComputedTable) { CHECK_CASES(Ellipsoid(kCentre, kRadii), table()); }

TEST(Ellipsoid, HandComputedTableAtEveryScale) {
  for (const double s : geotest::kScales) {
    std::vector<HitCase> cases;
    for (const HitCase& c : table()) cases.push_back(geotest::scaled(c, s));
    CHECK_CASES(Ellipsoid(s * kCentre, s * kRadii), cases, 1e-12, s);
  }
}

// Radii in the ratio 1e4 : 1 : 1e2. At x = 0.6a: y/b = 0.8, y = 0.008, t = 1 - 0.008;
// ∇F ∝ (x/a², y/b², 0) = (60/1e4, 0.008/1e-4, 0) = (0.006, 80, 0).
TEST(Ellipsoid, ExtremeRadiiRatio) {
  const Ellipsoid flat({0, 0, 0}, {100, 0.01, 1});
  const auto hit = flat.intersect({{60, 1, 0}, {0, -1, 0}}, kAll);
  REQUIRE(hit.has_value());
  CHECK_NEAR(hit->t, 0.992, 1e-14);
  CHECK(geotest::near(hit->normal, rt::normalize(Vec3{0.006, 80, 0}), 1e-14));
  CHECK(geotest::near(flat.normal(hit->point), hit->normal, 1e-12));
}

// Equal radii make a sphere: both shapes must agree on every ray.
TEST(Ellipsoid, EqualRadiiAgreeWithSphere) {
  geotest::Sampler rng(99);
  const Ellipsoid ellipsoid({1, 2, 3}, {1.5, 1.5, 1.5});
  const rt::Sphere sphere({1, 2, 3}, 1.5);
  int hits = 0;
  for (int i = 0; i < 1000; ++i) {
    // From 4 away toward a point within 2 of the centre: about half of the rays hit.
    const Point3 o = Point3{1, 2, 3} + 4.0 * rng.unit_vector();
    const rt::Ray ray{o, Point3{1, 2, 3} + 2.0 * rng.unit_vector() - o};
    const auto a = ellipsoid.intersect(ray, kAll);
    const auto b = sphere.intersect(ray, kAll);
    REQUIRE(a.has_value() == b.has_value());
    if (!a) continue;
    ++hits;
    CHECK(geotest::near(a->t, b->t, 1e-12));
    CHECK(geotest::near(a->normal, b->normal, 1e-12));
  }
  CHECK(hits > 300);
}

TEST(Ellipsoid, NormalIsTheGradient) {
  const Ellipsoid e(kCentre, kRadii);
  CHECK(geotest::near(e.normal({2, 0, -10}), Vec3{1, 0, 0}, 1e-15));
  CHECK(geotest::near(e.normal({0, -1, -10}), Vec3{0, -1, 0}, 1e-15));
  const double k = 1.0 / std::sqrt(0.3 * 0.3 + 0.8 * 0.8);
  CHECK(geotest::near(e.normal({1.2, 0.8, -10}), Vec3{0.3 * k, 0.8 * k, 0}, 1e-15));
}

TEST(Ellipsoid, Bounds) {
  const Ellipsoid e(kCentre, kRadii);
  CHECK_EQ(e.bounds().lo, (Point3{-2, -1, -11}));
  CHECK_EQ(e.bounds().hi, (Point3{2, 1, -9}));
}

// Property: points P = C + radii ⊙ u (u on the unit sphere) are hit at t = 1 from outside and
// from inside, with n = normalize(u ⊘ radii); they lie in the bounds.
TEST(Ellipsoid, SampledPointsAreHitAtTheirT) {
  geotest::Sampler rng(4321);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 radii{std::pow(10.0, rng.uniform(-2, 2)), std::pow(10.0, rng.uniform(-2, 2)),
                     std::pow(10.0, rng.uniform(-2, 2))};
    const Point3 c = 10.0 * rng.unit_vector();
    const Ellipsoid e(c, radii);
    const Vec3 u = rng.unit_vector();
    const Point3 p = c + rt::hadamard(radii, u);
    const Vec3 n = rt::normalize(Vec3{u.x / radii.x, u.y / radii.y, u.z / radii.z});
    CHECK(geotest::contains(e.bounds(), p, 1e-12 * (10 + max_component(radii))));

    const double size = max_component(radii);
    const auto hit = e.intersect(geotest::ray_to(rng, p, n, size * rng.uniform(0.1, 10)), kAll);
    REQUIRE(hit.has_value());
    CHECK(geotest::near(hit->t, 1.0, 1e-9));
    CHECK(geotest::near(hit->normal, n, 1e-6));

    const Point3 o = c + rng.uniform(0, 0.9) * rt::hadamard(radii, rng.unit_vector());
    const auto from_inside = e.intersect({o, p - o}, kAll);
    REQUIRE(from_inside.has_value());
    CHECK(geotest::near(from_inside->t, 1.0, 1e-9));
  }
}

}  // namespace
