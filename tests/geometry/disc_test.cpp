// Tests of src/geometry/disc.cpp: t = (C - O)·n / (V·n), inside when |M q| <= R + slack.
#include "geometry/disc.h"

#include <optional>

#include "harness/test.h"

namespace {

using rt::Disc;
using rt::Point3;
using rt::Ray;
using rt::Vec3;

// One row: a disc, a ray, the slack, and the t expected (nothing for a miss).
struct DiscCase {
  const char* name;
  Disc disc;
  Ray ray;
  double slack;
  std::optional<double> t;
};

constexpr double kTiny = 0x1p-40, kHuge = 0x1p40;
// The unit disc in the plane z = 0; every number below is exact in binary.
constexpr Disc kUnit{{0, 0, 0}, {0, 0, 1}, 1.0};

// clang-format off
const DiscCase kCases[] = {
    // (C - O)·n = -2, V·n = -1: t = 2, q = (0.5, 0, 0).
    {"straight down", kUnit, {{0.5, 0, 2}, {0, 0, -1}}, 0.0, 2.0},
    {"straight down, |V| = 4", kUnit, {{0.5, 0, 2}, {0, 0, -4}}, 0.0, 0.5},
    {"through the centre", kUnit, {{0, 0, 3}, {0, 0, -1}}, 0.0, 3.0},
    {"from below, n away from the ray", kUnit, {{0, 0.25, -1}, {0, 0, 1}}, 0.0, 1.0},
    // The plane behind the origin: t = -1 is still reported (the range is the caller's).
    {"behind the origin", kUnit, {{0, 0, 1}, {0, 0, 1}}, 0.0, -1.0},
    // V·n = 0: no crossing, in the plane or beside it.
    {"parallel, above", kUnit, {{-5, 0, 1}, {1, 0, 0}}, 0.0, std::nullopt},
    {"parallel, in the plane", kUnit, {{-5, 0, 0}, {1, 0, 0}}, 0.0, std::nullopt},
    // Through the rim: q = (1, 0, 0) at t = 1, |M q| = R exactly, which counts.
    {"through the rim", kUnit, {{1, 0, 1}, {0, 0, -1}}, 0.0, 1.0},
    // A slant through the rim: O = (-1, 0, 1), V = (1, 0, -0.5): t = 2, q = (1, 0, 0).
    {"slanted through the rim", kUnit, {{-1, 0, 1}, {1, 0, -0.5}}, 0.0, 2.0},
    {"just past the rim", kUnit, {{1 + 0x1p-20, 0, 1}, {0, 0, -1}}, 0.0, std::nullopt},
    {"just past the rim, within slack", kUnit, {{1 + 0x1p-20, 0, 1}, {0, 0, -1}}, 0x1p-19,
     1.0},
    // A tilted frame: C = (1,2,3), n = -y, R = 0.5. (C - O)·n = 3, V·n = 2: t = 1.5 at
    // (1.25, 2, 3), 0.25 from the centre.
    {"off the origin, normal -y", {{1, 2, 3}, {0, -1, 0}, 0.5}, {{1.25, 5, 3}, {0, -2, 0}}, 0.0,
     1.5},
    {"off the origin, outside", {{1, 2, 3}, {0, -1, 0}, 0.5}, {{1.75, 5, 3}, {0, -2, 0}}, 0.0,
     std::nullopt},
    // Tiny and huge radii: the test is relative to R, with no absolute tolerance in it.
    {"tiny, inside", {{0, 0, 0}, {0, 0, 1}, kTiny}, {{kTiny / 2, 0, kTiny}, {0, 0, -1}}, 0.0,
     kTiny},
    {"tiny, on the rim", {{0, 0, 0}, {0, 0, 1}, kTiny}, {{0, kTiny, 1}, {0, 0, -1}}, 0.0, 1.0},
    {"tiny, outside", {{0, 0, 0}, {0, 0, 1}, kTiny}, {{2 * kTiny, 0, 1}, {0, 0, -1}}, 0.0,
     std::nullopt},
    {"huge, inside", {{0, 0, 0}, {0, 0, 1}, kHuge}, {{kHuge / 2, 0, kHuge}, {0, 0, -1}}, 0.0,
     kHuge},
    {"huge, on the rim", {{0, 0, 0}, {0, 0, 1}, kHuge}, {{0, -kHuge, 1}, {0, 0, -1}}, 0.0, 1.0},
    {"huge, outside", {{0, 0, 0}, {0, 0, 1}, kHuge}, {{2 * kHuge, 0, 1}, {0, 0, -1}}, 0.0,
     std::nullopt},
    // An origin in the disc's plane crosses it only at the origin: never a hit, at any angle.
    {"from a point of the disc, at 1e-8", kUnit, {{0.5, 0, 0}, {1, 0, -1e-8}}, 0.0,
     std::nullopt},
    {"from a point of the disc, head on", kUnit, {{0.5, 0.25, 0}, {0, 0, 1}}, 0.0,
     std::nullopt},
};
// clang-format on

TEST(Disc, HandComputedTable) {
  for (const DiscCase& c : kCases) {
    TEST_CONTEXT("case \"" << c.name << "\"");
    const std::optional<double> t = c.disc.intersect(c.ray, c.slack);
    CHECK_EQ(t.has_value(), c.t.has_value());
    if (t && c.t) CHECK_EQ(*t, *c.t);
  }
}

// A ray from a point of a tilted disc, whose (O - C)·n is not exactly zero: at angles down
// to 1e-8 it was "hit" at t ≈ ε/θ, its own origin; now never, leaving or entering, while a
// ray from just off the plane (a shadow ray's offset, 1024 ε) still crosses it.
TEST(Disc, RaysFromTheDiscNeverHitTheirOrigin) {
  const Disc tilted{{0.3, -0.2, 0.1}, rt::normalize(Vec3{1, 2, 3}), 0.9};
  const Vec3 across = rt::normalize(rt::cross(tilted.normal, Vec3{0, 0, 1}));
  const Point3 o = tilted.centre + 0.4 * across;
  for (const double angle : {1e-8, 1e-6, 1e-3, 0.5}) {
    TEST_CONTEXT("angle " << angle);
    for (const double side : {1.0, -1.0}) {
      const Vec3 v = across + (side * angle) * tilted.normal;
      CHECK(!tilted.intersect({o, v}, 0.0, 1.0).has_value());
    }
    const Point3 above = o + 1e-12 * tilted.normal;  // far outside the band
    const auto t = tilted.intersect({above, -angle * tilted.normal}, 0.0, 1.0);
    REQUIRE(t.has_value());
    CHECK_NEAR(*t, 1e-12 / angle, 1e-4 * (1e-12 / angle));  // o itself is off by ~ε
  }
}

// Flipping the normal flips both (C - O)·n and V·n: the same t, to the last bit.
TEST(Disc, EitherNormalGivesTheSameT) {
  const Disc up{{0.3, -0.2, 0.1}, rt::normalize(Vec3{1, 2, 3}), 0.9};
  const Disc down{up.centre, -up.normal, up.radius};
  const Ray ray{{2, 3, 5}, {-0.4, -0.6, -1}};
  const auto a = up.intersect(ray), b = down.intersect(ray);
  REQUIRE(a.has_value() && b.has_value());
  CHECK_EQ(*a, *b);
}

// A ray from far away keeps the point on the disc: the t found puts P(t) in the plane.
TEST(Disc, FarRayLandsInThePlane) {
  const Disc disc{{1, 1, 1}, rt::normalize(Vec3{0, 1, 1}), 1.0};
  const Point3 target{1.25, 1.5, 0.5};  // in the plane: (target - C)·n = 0
  for (const double distance : {1e3, 1e6, 1e9}) {
    const Vec3 dir = rt::normalize(Vec3{0.3, -1, -0.7});
    const Ray ray{target - distance * dir, dir};
    const auto t = disc.intersect(ray);
    REQUIRE(t.has_value());
    CHECK_NEAR(*t, distance, 1e-15 * distance * 8);
  }
}

}  // namespace
