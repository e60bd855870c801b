// Tests of src/geometry/cylinder.cpp: M = I - d dᵀ, α t² + β t + γ = 0 for the side, two
// disc caps, and rays parallel to the axis.
#include "geometry/cylinder.h"

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "geometry/hit_case.h"
#include "geometry/sphere_root.h"
#include "harness/test.h"

namespace {

using geotest::HitCase;
using geotest::kInf;
using rt::Cylinder;
using rt::Interval;
using rt::Point3;
using rt::Vec3;

constexpr Interval kAll{0.0, kInf};
constexpr auto kSide = Cylinder::kSide, kBase = Cylinder::kBaseCap, kTop = Cylinder::kTopCap;

// B = (0,0,0), T = (0,2,0), R = 1: d = (0,1,0), H = 2.
constexpr Point3 kB{0, 0, 0}, kT{0, 2, 0};
constexpr double kR = 1.0;

// Rows that hold for the capped cylinder; every number is exact in binary.
const std::vector<HitCase>& capped_table() {
  static const std::vector<HitCase> cases{
      // M(O-B) = (-5,0,0), MV = (1,0,0): α = 1, β = -10, γ = 24, t = 4 or 6; h = 1.
      {"side", {{-5, 1, 0}, {1, 0, 0}}, kAll, true, 4.0, {-1, 1, 0}, {-1, 0, 0}, kSide},
      {"side, |V| = 2", {{-5, 1, 0}, {2, 0, 0}}, kAll, true, 2.0, {-1, 1, 0}, {-1, 0, 0}, kSide},
      // z = 0.6: x² = 1 - 0.36, x = -0.8, t = 4.2, n = (-0.8, 0, 0.6).
      {"side off centre", {{-5, 1, 0.6}, {1, 0, 0}}, kAll, true, 4.2, {-0.8, 1, 0.6},
       {-0.8, 0, 0.6}, kSide},
      // z = R: γ = 1 + 25 - 1... M(O-B) = (-5,0,1), β = -10, γ = 25: Δ = 0, a tangent hit.
      {"tangent", {{-5, 1, 1}, {1, 0, 0}}, kAll, true, 5.0, {0, 1, 1}, {0, 0, 1}, kSide},
      {"beside", {{-5, 1, 1.5}, {1, 0, 0}}, kAll, false},
      // h = 3 > H and V·d = 0: neither the side nor a cap.
      {"above", {{-5, 3, 0}, {1, 0, 0}}, kAll, false},
      {"below", {{-5, -0.5, 0}, {1, 0, 0}}, kAll, false},
      {"pointing away", {{-5, 1, 0}, {-1, 0, 0}}, kAll, false},
      // Parallel to the axis (α = 0): only the caps. Outside, from above: the top at t = 3.
      {"parallel, from above", {{0.5, 5, 0}, {0, -1, 0}}, kAll, true, 3.0, {0.5, 2, 0},
       {0, 1, 0}, kTop},
      {"parallel, from below", {{0.5, -3, 0}, {0, 1, 0}}, kAll, true, 3.0, {0.5, 0, 0},
       {0, -1, 0}, kBase},
      // Inside, parallel to the axis: out through a cap, whose normal is still outward.
      {"parallel, inside, down", {{0.5, 1, 0}, {0, -1, 0}}, kAll, true, 1.0, {0.5, 0, 0},
       {0, -1, 0}, kBase},
      {"parallel, inside, up", {{0, 1, 0.25}, {0, 1, 0}}, kAll, true, 1.0, {0, 2, 0.25},
       {0, 1, 0}, kTop},
      {"parallel, beyond R", {{2, 5, 0}, {0, -1, 0}}, kAll, false},
      // On the surface: no side hit by choice; the top cap's rim (inclusive) at t = 3.
      {"parallel, on the surface", {{1, 5, 0}, {0, -1, 0}}, kAll, true, 3.0, {1, 2, 0},
       {0, 1, 0}, kTop},
      {"parallel, just outside", {{1.0000001, 5, 0}, {0, -1, 0}}, kAll, false},
      {"from inside, sideways", {{0, 1, 0}, {1, 0, 0}}, kAll, true, 1.0, {1, 1, 0}, {1, 0, 0},
       kSide},
      // t_min = 5 skips x = -1 (t = 4): x = 1 at t = 6.
      {"t_min skips near side", {{-5, 1, 0}, {1, 0, 0}}, {5, kInf}, true, 6.0, {1, 1, 0},
       {1, 0, 0}, kSide},
      {"t_max before", {{-5, 1, 0}, {1, 0, 0}}, {0, 3.5}, false},
      // In the top cap's plane: V·d = 0, no cap; the side at h = H exactly counts.
      {"rim, in the top plane", {{-5, 2, 0}, {1, 0, 0}}, kAll, true, 4.0, {-1, 2, 0},
       {-1, 0, 0}, kSide},
      // Through the rim point (-1,2,0) at t = 1: the side (roots 1, 3; h = 3 - 1 = 2) and the
      // top cap (t = (2-3)/(-1) = 1, |MU|² = 1) tie, and the side is kept.
      {"rim, diagonal", {{-2, 3, 0}, {1, -1, 0}}, kAll, true, 1.0, {-1, 2, 0}, {-1, 0, 0},
       kSide},
      // Down through the top at a slant: the cap at t = 2 (x = 0.5) before the side at t = 4.
      {"slanted into the top", {{0, 4, 0}, {0.25, -1, 0}}, kAll, true, 2.0, {0.5, 2, 0},
       {0, 1, 0}, kTop},
      // t_min = 3 skips the cap: the inside of the side at t = 4, x = 1, y = 0 (h = 0, the
      // base rim; side and base cap tie there, the side is kept).
      {"slanted, past the cap", {{0, 4, 0}, {0.25, -1, 0}}, {3, kInf}, true, 4.0, {1, 0, 0},
       {1, 0, 0}, kSide},
  };
  return cases;
}

TEST(Cylinder, HandComputedTable) { CHECK_CASES(Cylinder(kB, kT, kR), capped_table()); }

TEST(Cylinder, HandComputedTableAtEveryScale) {
  for (const double s : geotest::kScales) {
    std::vector<HitCase> cases;
    for (const HitCase& c : capped_table()) cases.push_back(geotest::scaled(c, s));
    CHECK_CASES(Cylinder(s * kB, s * kT, s * kR), cases, 1e-12, s);
  }
}

TEST(Cylinder, Open) {
  const Cylinder open(kB, kT, kR, /*capped=*/false);
  CHECK(!open.capped());
  const std::array<HitCase, 5> cases{{
      {"side", {{-5, 1, 0}, {1, 0, 0}}, kAll, true, 4.0, {-1, 1, 0}, {-1, 0, 0}, kSide},
      {"parallel, through both ends", {{0.5, 5, 0}, {0, -1, 0}}, kAll, false},
      {"parallel, on the surface", {{1, 5, 0}, {0, -1, 0}}, kAll, false},
      // In through the open top: x = 0.25t = 1 at t = 4, h = 1; the outward normal is not
      // flipped toward the ray.
      {"inner wall", {{0, 5, 0}, {0.25, -1, 0}}, kAll, true, 4.0, {1, 1, 0}, {1, 0, 0}, kSide},
      {"rim, diagonal", {{-2, 3, 0}, {1, -1, 0}}, kAll, true, 1.0, {-1, 2, 0}, {-1, 0, 0},
       kSide},
  }};
  CHECK_CASES(open, cases);
}

TEST(Cylinder, TiltedAxis) {
  // B = 0, T = (2,2,0): d = (1,1,0)/√2, H = 2√2. The line x = 1 (z = 0) is at distance
  // |1 - y|/√2 from the axis, = 1 at y = 1 + √2: t = 5 - (1 + √2) = 4 - √2 from y = 5;
  // h = (1 + 1 + √2)/√2 = 1 + √2 <= H; M U = (1, 1+√2, 0) - (1 + 1/√2)(1,1,0) = (-1,1,0)/√2.
  const Cylinder c({0, 0, 0}, {2, 2, 0}, 1);
  const double r2 = std::sqrt(2.0), k = 1 / r2;
  // Parallel to d from below the base: the base plane at t = 3, P = (0.25, -0.25, 0),
  // |P|² = 0.125 <= 1: a base-cap hit, n = -d. MV is zero only up to rounding here.
  const std::array<HitCase, 2> cases{{
      {"side", {{1, 5, 0}, {0, -1, 0}}, kAll, true, 4 - r2, {1, 1 + r2, 0}, {-k, k, 0}, kSide},
      {"parallel to a tilted axis", {{-2.75, -3.25, 0}, {1, 1, 0}}, kAll, true, 3.0,
       {0.25, -0.25, 0}, {-k, -k, 0}, kBase},
  }};
  CHECK_CASES(c, cases);
}

// A vertical cylinder of radius 1 at distance D along x, met at z = 0.6: t = D - 0.8. The
// unshifted γ = (D² + 0.36) - 1 loses the radius at D = 1e8; the shifted form does not.
TEST(Cylinder, FarAwayKeepsPrecision) {
  for (const double distance : {1e6, 1e8}) {
    const Cylinder c({distance, -1, 0}, {distance, 1, 0}, 1);
    const auto hit = c.intersect({{0, 0, 0.6}, {1, 0, 0}}, kAll);
    REQUIRE(hit.has_value());
    CHECK_NEAR(hit->t, distance - 0.8, 1e-6);
    CHECK(geotest::near(hit->normal, Vec3{-0.8, 0, 0.6}, 1e-6));
  }
}

// The side is the sphere |M(O-B) + t MV|² = R² of the plane orthogonal to d, solved by
// sphere_root.h: its t is offer_sphere_roots' root to the bit (the near root, or the far one
// when the near one is off the height), and within 8 ε / sin θ of a long-double reference
// (sin θ the root's conditioning). Rays are aimed at the closest approach
// R sqrt(63/65) (1 + k 1e-9), k = -4..4, the edge of the fast refinement's condition (D), and
// at 0.3 R, from 2 to 2e6 radii away, a quarter of them from inside, where the near root is
// behind the origin and the far one is offered; hit_t() gives intersect()'s t to the bit.
TEST(Cylinder, SideIsTheSpheresRootInThePlane) {
  using LD = long double;
  geotest::Sampler rng(2027);
  int near_roots = 0, far_roots = 0;
  for (int i = 0; i < 4000; ++i) {
    const double r = std::pow(10.0, rng.uniform(-3, 3));
    const Point3 b = r * rng.uniform(0, 10) * rng.unit_vector();
    const double length = r * std::pow(10.0, rng.uniform(0, 2));
    const Point3 t = b + length * rng.unit_vector();
    const Cylinder cyl(b, t, r, false);
    const Vec3 d = rt::normalize(t - b);
    const auto [u, w] = geotest::orthonormal_basis(d);
    const double phi = rng.uniform(0, 6.283185307179586);
    const Vec3 dir = std::cos(phi) * u + std::sin(phi) * w;  // orthogonal to d
    const Vec3 side = rt::cross(d, dir);
    const double gap = i % 2 == 0 ? std::sqrt(63.0 / 65.0) * (1.0 + 1e-9 * (i % 9 - 4)) : 0.3;
    const double far = r * 2.0 * std::pow(10.0, rng.uniform(0, 6));
    const double back = (i % 4 == 1) ? 0.0 : far;  // from inside: at the closest approach
    const Point3 o = b + length * rng.uniform(0.1, 0.9) * d + gap * r * side - back * dir;
    const rt::Ray ray{o, dir * rng.uniform(0.5, 2)};
    const auto hit = cyl.intersect(ray, kAll);
    const auto t_only = cyl.hit_t(ray, kAll);
    REQUIRE(hit.has_value() == t_only.has_value());
    if (!hit) continue;
    CHECK_EQ(*t_only, hit->t);

    // The same root from sphere_root.h on the projected ray, exactly as the cylinder forms it.
    const Vec3 u0 = ray.origin - b;
    const Vec3 m_u0 = u0 - rt::dot(u0, d) * d;
    const Vec3 m_v = ray.direction - rt::dot(ray.direction, d) * d;
    double want = -1;
    bool near_one = true;
    rt::offer_sphere_roots(m_u0, m_v, rt::dot(m_v, m_v), r * r, [&](double tt, const Vec3&) {
      const double hh = rt::dot(u0, d) + tt * rt::dot(ray.direction, d);
      const bool kept = tt > 0 && hh >= 0 && hh <= rt::length(t - b);
      if (kept) want = tt;
      if (!kept) near_one = false;
      return kept;
    });
    TEST_CONTEXT("ray " + std::to_string(i));
    CHECK_EQ(hit->t, want);
    ++(near_one ? near_roots : far_roots);

    // The reference: two long-double Newton steps from the hit, on the same projected ray.
    const LD f[3] = {m_u0.x, m_u0.y, m_u0.z}, v[3] = {m_v.x, m_v.y, m_v.z};
    LD tr = hit->t;
    for (int step = 0; step < 2; ++step) {
      LD pp = 0, pv = 0;
      for (int k = 0; k < 3; ++k) {
        const LD p = f[k] + tr * v[k];
        pp += p * p, pv += p * v[k];
      }
      tr -= (pp - LD(r) * r) / (2 * pv);
    }
    const double sin_theta = i % 2 == 0 ? 0.176 : 0.95;
    CHECK(geotest::near(hit->t, static_cast<double>(tr), 8.0 * 2.2e-16 / sin_theta, 0.0));
  }
  CHECK(near_roots > 1000);
  CHECK(far_roots > 100);
}

TEST(Cylinder, NormalFunction) {
  const Cylinder c(kB, kT, kR);
  CHECK_EQ(c.normal({1, 1, 0}), (Vec3{1, 0, 0}));
  CHECK_EQ(c.normal({0, 1.5, -1}), (Vec3{0, 0, -1}));
  CHECK_EQ(c.normal({0.5, 2, 0}), (Vec3{0, 1, 0}));
  CHECK_EQ(c.normal({0.5, 0, 0.2}), (Vec3{0, -1, 0}));
  // Without caps the same points near the ends report the side.
  const Cylinder open(kB, kT, kR, false);
  CHECK_EQ(open.normal({1, 1.99, 0}), (Vec3{1, 0, 0}));
}

TEST(Cylinder, Bounds) {
  const rt::Aabb box = Cylinder(kB, kT, kR).bounds();
  CHECK_EQ(box.lo, (Point3{-1, 0, -1}));
  CHECK_EQ(box.hi, (Point3{1, 2, 1}));
  // Tilted: the rims reach R·sqrt(1 - 1/2) = 1/√2 along x and y, R along z.
  const rt::Aabb tilted = Cylinder({0, 0, 0}, {2, 2, 0}, 1).bounds();
  const double k = 1 / std::sqrt(2.0);
  CHECK(geotest::near(tilted.lo, Point3{-k, -k, -1}, 1e-15));
  CHECK(geotest::near(tilted.hi, Point3{2 + k, 2 + k, 1}, 1e-15));
}

// Property: on random cylinders, points sampled on the side and on both caps (away from the
// rims) are hit at t = 1 with the expected face and normal, by rays from their outward
// hemisphere and from inside; every sampled point, rims included, lies in the bounds.
TEST(Cylinder, SampledPointsAreHitAtTheirT) {
  geotest::Sampler rng(31337);
  int counts[3] = {0, 0, 0};
  for (int i = 0; i < 3000; ++i) {
    const double r = std::pow(10.0, rng.uniform(-3, 3));
    const Point3 b = 10.0 * rng.unit_vector();
    const Point3 t = b + r * std::pow(10.0, rng.uniform(-1, 1)) * rng.unit_vector();
    const Cylinder cyl(b, t, r, /*capped=*/i % 4 != 0);
    const Vec3 d = rt::normalize(t - b);
    const auto [u, w] = geotest::orthonormal_basis(d);
    const double phi = rng.uniform(0, 6.283185307179586);
    const Vec3 radial = std::cos(phi) * u + std::sin(phi) * w;

    // Rims and their neighbourhood are where rounding picks the face: bounds only.
    const double length = rt::length(t - b);
    CHECK(geotest::contains(cyl.bounds(), b + r * radial, 1e-12 * (10 + length + r)));
    CHECK(geotest::contains(cyl.bounds(), t + r * radial, 1e-12 * (10 + length + r)));

    const int part = cyl.capped() ? i % 3 : 0;
    Point3 p;
    Vec3 n;
    if (part == 0) {
      p = b + rng.uniform(0.01, 0.99) * (t - b) + r * radial;
      n = radial;
    } else {
      p = (part == 1 ? b : t) + rng.uniform(0, 0.99) * r * radial;
      n = part == 1 ? -d : d;
    }
    ++counts[part];
    const auto hit = cyl.intersect(geotest::ray_to(rng, p, n, r * rng.uniform(0.1, 10)), kAll);
    REQUIRE(hit.has_value());
    CHECK(geotest::near(hit->t, 1.0, 1e-9));
    CHECK_EQ(hit->face, static_cast<std::uint32_t>(part));
    CHECK(geotest::near(hit->normal, n, 1e-6));

    // An origin inside: a height strictly between the caps, a radius below R.
    const double psi = rng.uniform(0, 6.283185307179586);
    const Point3 o = b + rng.uniform(0.01, 0.99) * (t - b) +
                     rng.uniform(0, 0.99) * r * (std::cos(psi) * u + std::sin(psi) * w);
    const auto from_inside = cyl.intersect({o, p - o}, kAll);
    REQUIRE(from_inside.has_value());
    CHECK(geotest::near(from_inside->t, 1.0, 1e-9));
    CHECK_EQ(from_inside->face, static_cast<std::uint32_t>(part));
  }
  CHECK(counts[0] > 500 && counts[1] > 500 && counts[2] > 500);
}

}  // namespace
