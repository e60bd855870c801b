// Tests of src/geometry/triangle.cpp: the plane hit, then the same-sign inside test.
#include "geometry/triangle.h"

#include <algorithm>
#include <array>

#include "geometry/hit_case.h"
#include "harness/test.h"

namespace {

using geotest::HitCase;
using geotest::kInf;
using rt::Interval;
using rt::Point3;
using rt::Triangle;
using rt::Vec3;

constexpr Interval kAll{0.0, kInf};

// P1 P2 P3 counter-clockwise seen from +z: n = (1,0,0) x (0,1,0) = (0,0,1).
const Triangle kUnit{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
constexpr Vec3 kUp{0, 0, 1};

TEST(Triangle, NormalFollowsVertexOrder) {
  CHECK_EQ(kUnit.normal({0.2, 0.2, 0}), kUp);
  const Triangle reversed{{0, 0, 0}, {0, 1, 0}, {1, 0, 0}};
  CHECK_EQ(reversed.normal({0.2, 0.2, 0}), (Vec3{0, 0, -1}));
  // (P2-P1) x (P3-P1) = (-1,1,0) x (-1,0,1) = (1,1,1).
  const Triangle tilted{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const double k = 1.0 / std::sqrt(3.0);
  CHECK(geotest::near(tilted.normal({}), Vec3{k, k, k}, 1e-15));
}

TEST(Triangle, HandComputedTable) {
  const Vec3 down{0, 0, -1};
  const std::array<HitCase, 13> cases{{
      // The plane z = 0 from z = 1 straight down: t = 1.
      {"inside", {{0.25, 0.25, 1}, down}, kAll, true, 1.0, {0.25, 0.25, 0}, kUp},
      // From behind the normal is not flipped.
      {"inside, from behind", {{0.25, 0.25, -2}, {0, 0, 1}}, kAll, true, 2.0, {0.25, 0.25, 0},
       kUp},
      // O = (0,0,2), V = (0.1,0.2,-1): t = 2, P = (0.2, 0.4, 0).
      {"slanted", {{0, 0, 2}, {0.1, 0.2, -1}}, kAll, true, 2.0, {0.2, 0.4, 0}, kUp},
      // Edges and vertices are inside (one si, or two, is exactly zero).
      {"on edge P1P2", {{0.5, 0, 1}, down}, kAll, true, 1.0, {0.5, 0, 0}, kUp},
      {"on edge P2P3", {{0.5, 0.5, 1}, down}, kAll, true, 1.0, {0.5, 0.5, 0}, kUp},
      {"on vertex P3", {{0, 1, 1}, down}, kAll, true, 1.0, {0, 1, 0}, kUp},
      {"just outside P1P2", {{0.5, -1e-9, 1}, down}, kAll, false},
      {"just outside P2P3", {{0.5, 0.5 + 1e-9, 1}, down}, kAll, false},
      {"past the hypotenuse", {{0.75, 0.75, 1}, down}, kAll, false},
      {"left of P1P3", {{-0.25, 0.5, 1}, down}, kAll, false},
      {"parallel above", {{0, 0, 1}, {1, 0, 0}}, kAll, false},
      {"in the plane, through it", {{-1, 0.25, 0}, {1, 0, 0}}, kAll, false},
      {"t_min past the hit", {{0.25, 0.25, 1}, down}, {1.5, kInf}, false},
  }};
  CHECK_CASES(kUnit, cases);
}

TEST(Triangle, TiltedHandComputed) {
  // Plane x + y + z = 1; O = 0, V = (1,1,1): t = 1/3, P = (1/3, 1/3, 1/3), the centroid.
  const Triangle tilted{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const double k = 1.0 / std::sqrt(3.0);
  const double third = 1.0 / 3.0;
  const std::array<HitCase, 2> cases{{
      {"centroid", {{0, 0, 0}, {1, 1, 1}}, kAll, true, third, {third, third, third}, {k, k, k}},
      // Aimed at (1,1,-1), which is in the plane but outside the triangle.
      {"outside in-plane", {{0, 0, 0}, {1, 1, -1}}, kAll, false},
  }};
  CHECK_CASES(tilted, cases);
}

TEST(Triangle, Bounds) {
  const Triangle t{{1, -2, 3}, {-4, 5, 0}, {2, 2, -6}};
  const rt::Aabb box = t.bounds();
  CHECK_EQ(box.lo, (Point3{-4, -2, -6}));
  CHECK_EQ(box.hi, (Point3{2, 5, 3}));
}

// Property: points sampled by barycentric coordinates on random triangles are hit at t = 1
// from either side, and lie in the bounds.
TEST(Triangle, SampledPointsAreHitAtTheirT) {
  geotest::Sampler rng(7);
  for (int i = 0; i < 300; ++i) {
    const Point3 p1 = 10.0 * rng.unit_vector(), p2 = 10.0 * rng.unit_vector(),
                 p3 = 10.0 * rng.unit_vector();
    if (rt::length(rt::cross(p2 - p1, p3 - p1)) < 1.0) continue;  // no slivers here
    const Triangle tri{p1, p2, p3};
    // Barycentric coordinates kept away from the edges, where rounding decides.
    double b1 = rng.uniform(0, 1), b2 = rng.uniform(0, 1);
    if (b1 + b2 > 1) b1 = 1 - b1, b2 = 1 - b2;
    const double b3 = 1 - b1 - b2;
    if (std::min({b1, b2, b3}) < 0.01) continue;
    const Point3 p = b1 * p1 + b2 * p2 + b3 * p3;
    const Vec3 side = (i % 2 == 0) ? tri.normal(p) : -tri.normal(p);
    const rt::Ray ray = geotest::ray_to(rng, p, side, rng.uniform(0.5, 20));
    const auto hit = tri.intersect(ray, kAll);
    REQUIRE(hit.has_value());
    CHECK_NEAR(hit->t, 1.0, 1e-12);
    CHECK(geotest::near(hit->point, p, 1e-12));
    CHECK(geotest::contains(tri.bounds(), p, 0.0));
  }
}

}  // namespace
