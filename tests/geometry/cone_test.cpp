// Tests of src/geometry/cone.cpp: (W·v)² = cos²θ (W·W) on the nappe 0 <= W·v <= H, the base
// disc, the apex and rays parallel to the surface.
#include "geometry/cone.h"

#include <array>
#include <vector>

#include "geometry/hit_case.h"
#include "harness/test.h"

namespace {

using geotest::HitCase;
using geotest::kInf;
using rt::Cone;
using rt::Interval;
using rt::Point3;
using rt::Vec3;

constexpr Interval kAll{0.0, kInf};
constexpr auto kSide = Cone::kSide, kBase = Cone::kBaseCap;

// Base C = (0,0,0), apex A = (0,1,0), R = 1: v = (0,-1,0), H = 1, θ = 45°, cos²θ = 1/2.
// The radius at height y is 1 - y; the side normal at radial u is (u + (0,1,0))/√2; the
// mirror nappe is y > 1.
constexpr Point3 kC{0, 0, 0}, kA{0, 1, 0};
constexpr double kR = 1.0;
const double kS = std::sqrt(0.5);

const std::vector<HitCase>& capped_table() {
  static const std::vector<HitCase> cases{
      // W0 = (-5,-0.5,0): α = -0.5, β = 5, γ = 0.25 - 12.625, so t² - 10t + 24.75 = 0,
      // t = 4.5 or 5.5; h = W0·v = 0.5 for both. P = (-0.5, 0.5, 0).
      {"side", {{-5, 0.5, 0}, {1, 0, 0}}, kAll, true, 4.5, {-0.5, 0.5, 0}, {-kS, kS, 0}, kSide},
      // z = 0.5 at y = 0.5: γ = 0.25 - 12.75, Δ = 25 - 25 = 0, a tangent hit at t = 5.
      {"tangent", {{-5, 0.5, 0.5}, {1, 0, 0}}, kAll, true, 5.0, {0, 0.5, 0.5}, {0, kS, kS}, kSide},
      {"just past tangent", {{-5, 0.5, 0.5000001}, {1, 0, 0}}, kAll, false},
      {"beside", {{-5, 0.5, 2}, {1, 0, 0}}, kAll, false},
      {"pointing away", {{-5, 0.5, 0}, {-1, 0, 0}}, kAll, false},
      // At y = 2 only the mirror nappe exists (x = ±1, t = 4 and 6, h = -1): a miss.
      {"mirror nappe only", {{-5, 2, 0}, {1, 0, 0}}, kAll, false},
      // Down x = 0.5: the mirror nappe at y = 1.5 (t = 1.5, h = -0.5) is rejected, the real one
      // at y = 0.5 (t = 2.5, h = 0.5) is kept.
      {"through the mirror nappe", {{0.5, 3, 0}, {0, -1, 0}}, kAll, true, 2.5, {0.5, 0.5, 0},
       {kS, kS, 0}, kSide},
      // At y = -0.5 the infinite cone has x = ±1.5 (h = 1.5 > H): past the base, rejected.
      {"past the base", {{-5, -0.5, 0}, {1, 0, 0}}, kAll, false},
      // Down the axis: W = 0 at t = 2, a double root at h = 0; the apex normal is -v.
      {"down the axis to the apex", {{0, 3, 0}, {0, -1, 0}}, kAll, true, 2.0, {0, 1, 0},
       {0, 1, 0}, kSide},
      // Through the apex into the cone: α = 0.375, β = -0.75, γ = 0.375, Δ = 0, t = 1.
      {"steep through the apex", {{-0.5, 2, 0}, {0.5, -1, 0}}, kAll, true, 1.0, {0, 1, 0},
       {0, 1, 0}, kSide},
      // The same ray with t_min = 1.5: out through the base at t = 2, P = (0.5, 0, 0).
      {"past the apex, t_min", {{-0.5, 2, 0}, {0.5, -1, 0}}, {1.5, kInf}, true, 2.0,
       {0.5, 0, 0}, {0, -1, 0}, kBase},
      // Through the apex from outside the cone's angle: α = -1.5, β = 3, γ = -1.5, Δ = 0.
      {"shallow through the apex", {{-2, 2, 0}, {2, -1, 0}}, kAll, true, 1.0, {0, 1, 0},
       {0, 1, 0}, kSide},
      // Along a generating line through the apex: α = β = γ = 0, so no side hit; the base rim
      // at t = 2 (P = (1,0,0), |MW|² = 1).
      {"along a generator", {{-1, 2, 0}, {1, -1, 0}}, kAll, true, 2.0, {1, 0, 0}, {0, -1, 0},
       kBase},
      // Parallel to a generator, off it: α = 0, β = 0.5, γ = -0.375, t = 0.75 (linear);
      // P = (-0.25, 0.75, 0) at h = 0.25, where the radius is 0.25.
      {"parallel to a generator", {{-1, 1.5, 0}, {1, -1, 0}}, kAll, true, 0.75, {-0.25, 0.75, 0},
       {-kS, kS, 0}, kSide},
      {"base from below", {{0.5, -2, 0}, {0, 1, 0}}, kAll, true, 2.0, {0.5, 0, 0}, {0, -1, 0},
       kBase},
      {"base, outside the disc", {{1.5, -2, 0}, {0, 1, 0}}, kAll, false},
      // From inside: up the axis reaches the apex (double root at t = 0.75), sideways the side
      // (radius 0.75 at y = 0.25), down the base.
      {"inside, up to the apex", {{0, 0.25, 0}, {0, 1, 0}}, kAll, true, 0.75, {0, 1, 0},
       {0, 1, 0}, kSide},
      {"inside, sideways", {{0, 0.25, 0}, {1, 0, 0}}, kAll, true, 0.75, {0.75, 0.25, 0},
       {kS, kS, 0}, kSide},
      {"inside, down", {{0, 0.5, 0}, {0, -1, 0}}, kAll, true, 0.5, {0, 0, 0}, {0, -1, 0}, kBase},
      {"t_min skips near side", {{-5, 0.5, 0}, {1, 0, 0}}, {5, kInf}, true, 5.5, {0.5, 0.5, 0},
       {kS, kS, 0}, kSide},
      {"t_max before", {{-5, 0.5, 0}, {1, 0, 0}}, {0, 4}, false},
      // In the base plane: V·v = 0, no base hit; the side at h = H exactly, t² - 10t + 24 = 0.
      {"rim, in the base plane", {{-5, 0, 0}, {1, 0, 0}}, kAll, true, 4.0, {-1, 0, 0},
       {-kS, kS, 0}, kSide},
      // Down x = 1: the mirror nappe at t = 3 (h = -1) is rejected; the rim at t = 5 is on
      // the side (h = 1) and the base (|MW|² = 1) at once, and the side is kept.
      {"rim, from above", {{1, 5, 0}, {0, -1, 0}}, kAll, true, 5.0, {1, 0, 0}, {kS, kS, 0},
       kSide},
  };
  return cases;
}

TEST(Cone, HandComputedTable) { CHECK_CASES(Cone(kC, kA, kR), capped_table()); }

TEST(Cone, HandComputedTableAtEveryScale) {
  for (const double s : geotest::kScales) {
    std::vector<HitCase> cases;
    for (const HitCase& c : capped_table()) cases.push_back(geotest::scaled(c, s));
    CHECK_CASES(Cone(s * kC, s * kA, s * kR), cases, 1e-12, s);
  }
}

TEST(Cone, Open) {
  const Cone open(kC, kA, kR, /*capped=*/false);
  const std::array<HitCase, 4> cases{{
      // Up into the open base: the inner side at x = 0.25, y = 0.75, t = 2.75, with the
      // outward normal (not flipped toward the ray).
      {"inner side", {{0.25, -2, 0}, {0, 1, 0}}, kAll, true, 2.75, {0.25, 0.75, 0}, {kS, kS, 0},
       kSide},
      {"along a generator", {{-1, 2, 0}, {1, -1, 0}}, kAll, false},
      {"past the base", {{-5, -0.5, 0}, {1, 0, 0}}, kAll, false},
      {"inside, down", {{0, 0.5, 0}, {0, -1, 0}}, kAll, false},
  }};
  CHECK_CASES(open, cases);
}

TEST(Cone, TiltedAxis) {
  // A = 0, C = (1,1,0), R = √2: H = √2, v = (1,1,0)/√2, θ = 45°. Down x = 1, y = 0.5:
  // W·v = 1.5/√2, (W·v)² = 1.125 = (1.25 + z²)/2, z = ±1; h = 1.06 <= H: t = 4 at z = 1.
  // Outward ∝ cos²θ W - (W·v) v = (0.5, 0.25, 0.5) - (0.75, 0.75, 0) = (-0.25, -0.5, 0.5).
  const Cone cone({1, 1, 0}, {0, 0, 0}, std::sqrt(2.0));
  const std::array<HitCase, 1> cases{{
      {"side", {{1, 0.5, 5}, {0, 0, -1}}, kAll, true, 4.0, {1, 0.5, 1},
       Vec3{-1, -2, 2} / 3.0, kSide},
  }};
  CHECK_CASES(cone, cases);
}

TEST(Cone, NormalFunction) {
  const Cone cone(kC, kA, kR);
  CHECK(geotest::near(cone.normal({0.5, 0.5, 0}), Vec3{kS, kS, 0}, 1e-15));
  CHECK(geotest::near(cone.normal({0, 0.25, -0.75}), Vec3{0, kS, -kS}, 1e-15));
  CHECK_EQ(cone.normal({0.3, 0, 0.1}), (Vec3{0, -1, 0}));
  CHECK_EQ(cone.normal(kA), (Vec3{0, 1, 0}));
  // Without the base, a point near it reports the side.
  CHECK(geotest::near(Cone(kC, kA, kR, false).normal({0.99, 0.01, 0}), Vec3{kS, kS, 0}, 1e-15));
}

TEST(Cone, Bounds) {
  const rt::Aabb box = Cone(kC, kA, kR).bounds();
  CHECK_EQ(box.lo, (Point3{-1, 0, -1}));
  CHECK_EQ(box.hi, (Point3{1, 1, 1}));
  // Tilted: the base disc reaches R·sqrt(1 - 1/2) = 1 along x and y and R = √2 along z
  // around (1,1,0); the apex (0,0,0) is already inside.
  const rt::Aabb tilted = Cone({1, 1, 0}, {0, 0, 0}, std::sqrt(2.0)).bounds();
  CHECK(geotest::near(tilted.lo, Point3{0, 0, -std::sqrt(2.0)}, 1e-15));
  CHECK(geotest::near(tilted.hi, Point3{2, 2, std::sqrt(2.0)}, 1e-15));
  // A cone pointing down the axis: the apex sets one side of the box.
  const rt::Aabb down = Cone({0, 0, 0}, {0, 0, -3}, 0.5).bounds();
  CHECK_EQ(down.lo, (Point3{-0.5, -0.5, -3}));
  CHECK_EQ(down.hi, (Point3{0.5, 0.5, 0}));
}

// Property: on random cones, points sampled on the side and the base (away from the rim and
// the apex) are hit at t = 1 with the expected face and normal, from their outward
// hemisphere and from inside; the rim and the apex lie in the bounds.
TEST(Cone, SampledPointsAreHitAtTheirT) {
  geotest::Sampler rng(8080);
  int counts[2] = {0, 0};
  for (int i = 0; i < 3000; ++i) {
    const double r = std::pow(10.0, rng.uniform(-3, 3));
    const Point3 a = 10.0 * rng.unit_vector();
    const double height = r * std::pow(10.0, rng.uniform(-1, 1));
    const Vec3 v = rng.unit_vector();
    const Point3 c = a + height * v;
    const Cone cone(c, a, r, /*capped=*/i % 4 != 0);
    const auto [u, w] = geotest::orthonormal_basis(v);
    const double phi = rng.uniform(0, 6.283185307179586);
    const Vec3 radial = std::cos(phi) * u + std::sin(phi) * w;
    const double slack = 1e-12 * (10 + height + r);
    CHECK(geotest::contains(cone.bounds(), c + r * radial, slack));
    CHECK(geotest::contains(cone.bounds(), a, slack));

    const bool capped = i % 4 != 0;
    const int part = capped ? i % 2 : 0;
    Point3 p;
    Vec3 n;
    if (part == 0) {
      const double h = rng.uniform(0.01, 0.99) * height;
      p = a + h * v + (h * r / height) * radial;
      n = rt::normalize(height * radial - r * v);
    } else {
      p = c + rng.uniform(0, 0.99) * r * radial;
      n = v;
    }
    ++counts[part];
    const auto hit = cone.intersect(geotest::ray_to(rng, p, n, r * rng.uniform(0.1, 10)), kAll);
    REQUIRE(hit.has_value());
    CHECK(geotest::near(hit->t, 1.0, 1e-9));
    CHECK_EQ(hit->face, static_cast<std::uint32_t>(part));
    CHECK(geotest::near(hit->normal, n, 1e-6));

    // An origin inside: a height strictly inside, a radius below the cone's there.
    const double h = rng.uniform(0.01, 0.99) * height;
    const double psi = rng.uniform(0, 6.283185307179586);
    const Point3 o = a + h * v + rng.uniform(0, 0.99) * (h * r / height) *
                                     (std::cos(psi) * u + std::sin(psi) * w);
    const auto from_inside = cone.intersect({o, p - o}, kAll);
    REQUIRE(from_inside.has_value());
    CHECK(geotest::near(from_inside->t, 1.0, 1e-9));
    CHECK_EQ(from_inside->face, static_cast<std::uint32_t>(part));
  }
  CHECK(counts[0] > 1000 && counts[1] > 1000);
}

// Property: a ray from the mirror side (W0·v < 0) aimed at the apex of a random cone meets
// the cone first at the apex, t = 1, with the normal -v, whether it then enters the cone or
// passes outside it.
TEST(Cone, RaysThroughTheApexHitIt) {
  geotest::Sampler rng(1701);
  for (int i = 0; i < 2000; ++i) {
    const Point3 a = 10.0 * rng.unit_vector();
    const Vec3 v = rng.unit_vector();
    const Cone cone(a + std::pow(10.0, rng.uniform(-1, 1)) * v, a,
                    std::pow(10.0, rng.uniform(-1, 1)));
    const Point3 o = a + rng.uniform(0.1, 10) * rng.toward(-v, 0.01);
    const auto hit = cone.intersect({o, a - o}, kAll);
    REQUIRE(hit.has_value());
    CHECK(geotest::near(hit->t, 1.0, 1e-12));
    CHECK_EQ(hit->face, Cone::kSide);
    CHECK(geotest::near(hit->normal, -v, 1e-12));
  }
}

}  // namespace
