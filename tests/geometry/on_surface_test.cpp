// Rays whose origin lies on a quadric (offset.h: origin_on_surface): the origin itself is
// never a hit, a tangent or leaving ray misses, and an entering ray finds the chord's other
// end -b/a, however close. Every expected t is computed by hand in the comments.
#include <array>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "geometry/cone.h"
#include "geometry/cylinder.h"
#include "geometry/ellipsoid.h"
#include "geometry/quadric.h"
#include "geometry/sphere.h"
#include "harness/test.h"

namespace {

using rt::Point3;
using rt::Ray;
using rt::Vec3;

struct Case {
  const char* name;
  std::shared_ptr<const rt::Shape> shape;
  Ray ray;
  std::optional<double> t;  // the expected hit, or none
  double tolerance = 0;     // relative
};

void check(const Case& c) {
  TEST_CONTEXT(c.name);
  const auto hit = c.shape->intersect(c.ray, rt::Interval::positive());
  CHECK_EQ(hit.has_value(), c.t.has_value());
  if (hit && c.t) CHECK_NEAR(hit->t, *c.t, c.tolerance * *c.t);
}

// x² + y² + z² - 25 = 0, as ten coefficients times `scale`.
std::array<double, 10> sphere5(double scale) {
  return {scale, scale, scale, 0, 0, 0, 0, 0, 0, -25 * scale};
}

}  // namespace

TEST(OnSurface, HandComputedTable) {
  const auto sphere = std::make_shared<rt::Sphere>(Point3{}, 5.0);
  const auto ellipsoid = std::make_shared<rt::Ellipsoid>(Point3{}, Vec3{5, 1, 1});
  const auto quadric = std::make_shared<rt::Quadric>(sphere5(1));
  // The side x² + z² = 4 for 0 <= y <= 10.
  const auto cylinder = std::make_shared<rt::Cylinder>(Point3{}, Point3{0, 10, 0}, 2.0);
  // Apex (0,3,0), base radius 3 at y = 0: a 45° cone, radius 3 - y at height y.
  const auto cone = std::make_shared<rt::Cone>(Point3{}, Point3{0, 3, 0}, 3.0);
  const Point3 o{5, 0, 0};  // on the sphere, the ellipsoid and the quadric
  const Case cases[] = {
      // f = (5,0,0) ⊥ V: b = 0, a double root at the origin: no hit (it was t ≈ 4.5e-11).
      {"sphere, tangent", sphere, {o, {0, 1, 0}}, std::nullopt},
      // V = (1e-6, 1, 0): b = 2 f·V = 1e-5 > 0, the other root -b/a < 0: leaving.
      {"sphere, leaving at 1e-6", sphere, {o, {1e-6, 1, 0}}, std::nullopt},
      // V = (-1e-6, 1, 0): a = 1 + 1e-12, b = -1e-5, t = -b/a = 1e-5/(1 + 1e-12) (the chord
      // 2 r sin θ; it was t ≈ 6.7e-10).
      {"sphere, grazing in at 1e-6", sphere, {o, {-1e-6, 1, 0}}, 1e-5 / (1 + 1e-12), 1e-9},
      {"sphere, grazing in at 1e-8", sphere, {o, {-1e-8, 1, 0}}, 1e-7 / (1 + 1e-16), 1e-7},
      // Straight through the centre: t = 2r = 10.
      {"sphere, head on", sphere, {o, {-1, 0, 0}}, 10.0, 1e-15},
      // F = x²/25 + y² + z² - 1 about O = (5,0,0): a = 1 + 1e-12/25, b = 2 (1/5)(-1e-6).
      {"ellipsoid, tangent", ellipsoid, {o, {0, 0, 1}}, std::nullopt},
      {"ellipsoid, leaving", ellipsoid, {o, {1e-6, 1, 0}}, std::nullopt},
      {"ellipsoid, grazing in", ellipsoid, {o, {-1e-6, 1, 0}}, 4e-7 / (1 + 4e-14), 1e-9},
      // The quadric of the sphere's coefficients: the same roots.
      {"quadric, tangent", quadric, {o, {0, 1, 0}}, std::nullopt},
      {"quadric, leaving", quadric, {o, {1e-6, 1, 0}}, std::nullopt},
      {"quadric, grazing in", quadric, {o, {-1e-6, 1, 0}}, 1e-5 / (1 + 1e-12), 1e-9},
      // The side at (2, 5, 0): MU = (2,0,0); V = (-1e-8, 0, 1): α = 1 + 1e-16, β = -4e-8,
      // t = 4e-8/(1 + 1e-16) at the same height.
      {"cylinder, tangent", cylinder, {{2, 5, 0}, {0, 0, 1}}, std::nullopt},
      {"cylinder, leaving", cylinder, {{2, 5, 0}, {1e-8, 0, 1}}, std::nullopt},
      {"cylinder, grazing in", cylinder, {{2, 5, 0}, {-1e-8, 0, 1}}, 4e-8 / (1 + 1e-16), 1e-7},
      // Across the disc y = 5 of radius 2: t = 4.
      {"cylinder, across", cylinder, {{2, 5, 0}, {-1, 0, 0}}, 4.0, 1e-15},
      // The cone at (1, 2, 0), radius 1 at y = 2: across the circle to (-1, 2, 0), t = 2.
      {"cone, tangent", cone, {{1, 2, 0}, {0, 0, 1}}, std::nullopt},
      {"cone, leaving", cone, {{1, 2, 0}, {1, 0, 0}}, std::nullopt},
      {"cone, across", cone, {{1, 2, 0}, {-1, 0, 0}}, 2.0, 1e-15},
      // V = (-1e-6, 0, 1) at height 2: the circle x² + z² = 1, chord t = 2e-6/(1 + 1e-12).
      {"cone, grazing in", cone, {{1, 2, 0}, {-1e-6, 0, 1}}, 2e-6 / (1 + 1e-12), 1e-9},
  };
  for (const Case& c : cases) check(c);
}

// The same rays at scales 1e-150 … 1e150 (powers of two apart from them: exact): t is
// independent of the scale, since origin and direction scale together.
TEST(OnSurface, EveryScale) {
  for (int e = -498; e <= 498; e += 83) {
    const double s = std::ldexp(1.0, e);
    TEST_CONTEXT("scale 2^" << e);
    const Point3 o{5 * s, 0, 0};
    check({"sphere",
           std::make_shared<rt::Sphere>(Point3{}, 5 * s),
           {o, {-1e-6 * s, s, 0}},
           1e-5 / (1 + 1e-12),
           1e-9});
    check({"ellipsoid",
           std::make_shared<rt::Ellipsoid>(Point3{}, s * Vec3{5, 1, 1}),
           {o, {-1e-6 * s, s, 0}},
           4e-7 / (1 + 4e-14),
           1e-9});
    check({"ellipsoid, tangent",
           std::make_shared<rt::Ellipsoid>(Point3{}, s * Vec3{5, 1, 1}),
           {o, {0, s, 0}},
           std::nullopt});
  }
}

// Coefficients of 1e-300 or 1e300 describe the same sphere (a positive multiple of F): the
// same hits as the unit coefficients, where a·c would underflow or overflow.
TEST(Quadric, TinyAndHugeCoefficients) {
  const rt::Quadric unit(sphere5(1));
  for (const double scale : {1e-300, 1e-200, 1e200, 1e300}) {
    TEST_CONTEXT("coefficients times " << scale);
    const rt::Quadric q(sphere5(scale));
    for (const Ray& ray : {Ray{{0, 0, 10}, {0, 0, -1}}, Ray{{3, 0, 10}, {0, 0, -1}},
                           Ray{{0, 0, 0}, {0.6, 0, 0.8}}, Ray{{5, 0, 0}, {-1e-6, 1, 0}}}) {
      const auto want = unit.intersect(ray, rt::Interval::positive());
      const auto got = q.intersect(ray, rt::Interval::positive());
      REQUIRE(want.has_value() && got.has_value());
      CHECK_NEAR(got->t, want->t, 1e-15 * want->t);
      CHECK_NEAR(rt::dot(got->normal, want->normal), 1.0, 1e-15);
    }
    CHECK(!q.intersect({{0, 0, 10}, {0, 1, 0}}, rt::Interval::positive()));
    CHECK_EQ(q.centre(), (Point3{0, 0, 0}));
  }
}
