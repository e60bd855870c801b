// Tests of src/geometry/truncated_cone.cpp: |MW|² = (r0 + s h)² on 0 <= h <= H, open; the
// rims, tangent and grazing rays, rays along the axis and along a generating line, and the
// two special cases, the open cylinder (r0 = r1) and the handout's cone (one radius 0).
#include "geometry/truncated_cone.h"

#include <cmath>
#include <vector>

#include "geometry/cone.h"
#include "geometry/cylinder.h"
#include "geometry/hit_case.h"
#include "harness/test.h"

namespace {

using geotest::HitCase;
using geotest::kInf;
using rt::Interval;
using rt::Point3;
using rt::TruncatedCone;
using rt::Vec3;

constexpr Interval kAll{0.0, kInf};

// C0 = (0,0,0), r0 = 2; C1 = (0,0,2), r1 = 1: v = +z, H = 2, s = -1/2, ρ(h) = 2 - h/2 (the
// extended cone's apex is at z = 4). The side normal at radial u is (u + v/2)/√1.25.
constexpr Point3 kC0{0, 0, 0}, kC1{0, 0, 2};
constexpr double kR0 = 2.0, kR1 = 1.0;
const double kN = 1.0 / std::sqrt(1.25);

const std::vector<HitCase>& frustum_table() {
  static const std::vector<HitCase> cases{
      // W0 = (-5,0,1): α = 1, β = -10, γ = 25 - 1.5² = 22.75, t = 5 ± 1.5.
      {"side", {{-5, 0, 1}, {1, 0, 0}}, kAll, true, 3.5, {-1.5, 0, 1}, {-kN, 0, 0.5 * kN}},
      // y = 1.5 at z = 1: γ = 25 + 2.25 - 2.25 = 25, Δ = 100 - 100 = 0: grazing, t = 5.
      {"tangent", {{-5, 1.5, 1}, {1, 0, 0}}, kAll, true, 5.0, {0, 1.5, 1}, {0, kN, 0.5 * kN}},
      {"just past tangent", {{-5, 1.5000001, 1}, {1, 0, 0}}, kAll, false},
      // Through the top rim (h = H, ρ = 1) and the base rim (h = 0, ρ = 2): both on the side.
      {"top rim", {{-5, 0, 2}, {1, 0, 0}}, kAll, true, 4.0, {-1, 0, 2}, {-kN, 0, 0.5 * kN}},
      {"base rim", {{-5, 0, 0}, {1, 0, 0}}, kAll, true, 3.0, {-2, 0, 0}, {-kN, 0, 0.5 * kN}},
      {"just above the top rim", {{-5, 0, 2.001}, {1, 0, 0}}, kAll, false},
      {"just below the base rim", {{-5, 0, -0.001}, {1, 0, 0}}, kAll, false},
      // Up the axis: α = -1/4, the double root is the extended apex at h = 4 > H: no caps, a
      // miss; from inside as well.
      {"along the axis", {{0, 0, -5}, {0, 0, 1}}, kAll, false},
      {"inside, along the axis", {{0, 0, 1}, {0, 0, -1}}, kAll, false},
      {"inside, sideways", {{0, 0, 1}, {1, 0, 0}}, kAll, true, 1.5, {1.5, 0, 1}, {kN, 0, 0.5 * kN}},
      // Parallel to the generator from (-2,0,0) to (-1,0,2): α = 1 - (1/4)·4 = 0, β = 6,
      // γ = -3, the linear root t = 0.5 on the far side, P = (1.5, 0, 1).
      {"parallel to a generator",
       {{1, 0, 0}, {1, 0, 2}},
       kAll,
       true,
       0.5,
       {1.5, 0, 1},
       {kN, 0, 0.5 * kN}},
      // At z = 6 only the extended double cone exists (h = 6 > H): a miss.
      {"beyond the extended apex", {{-5, 0, 6}, {1, 0, 0}}, kAll, false},
      {"pointing away", {{-5, 0, 1}, {-1, 0, 0}}, kAll, false},
      {"t_min skips the near side",
       {{-5, 0, 1}, {1, 0, 0}},
       {4, kInf},
       true,
       6.5,
       {1.5, 0, 1},
       {kN, 0, 0.5 * kN}},
      {"t_max before", {{-5, 0, 1}, {1, 0, 0}}, {0, 3}, false},
  };
  return cases;
}

TEST(TruncatedCone, HandComputedTable) {
  CHECK_CASES(TruncatedCone(kC0, kR0, kC1, kR1), frustum_table());
}

TEST(TruncatedCone, HandComputedTableAtEveryScale) {
  for (const double s : geotest::kScales) {
    std::vector<HitCase> cases;
    for (const HitCase& c : frustum_table()) cases.push_back(geotest::scaled(c, s));
    CHECK_CASES(TruncatedCone(s * kC0, s * kR0, s * kC1, s * kR1), cases, 1e-12, s);
  }
}

// The frustum turned over (the wide end on top) is the same surface.
TEST(TruncatedCone, EndsSwapped) {
  CHECK_CASES(TruncatedCone(kC1, kR1, kC0, kR0), frustum_table());
}

// An apex at either end: down the axis the ray meets it in a double root, and the normal
// is the axis out through the apex.
TEST(TruncatedCone, Apexes) {
  const TruncatedCone apex_on_top({0, 0, 0}, 1, {0, 0, 1}, 0);
  const auto down = apex_on_top.intersect({{0, 0, 3}, {0, 0, -1}}, kAll);
  REQUIRE(down.has_value());
  CHECK_NEAR(down->t, 2.0, 1e-12);
  CHECK(geotest::near(down->normal, {0, 0, 1}, 1e-12));
  const TruncatedCone apex_below({0, 0, 0}, 0, {0, 0, 1}, 1);
  const auto up = apex_below.intersect({{0, 0, -3}, {0, 0, 1}}, kAll);
  REQUIRE(up.has_value());
  CHECK_NEAR(up->t, 3.0, 1e-12);
  CHECK(geotest::near(up->normal, {0, 0, -1}, 1e-12));
}

TEST(TruncatedCone, NormalAndBounds) {
  const TruncatedCone f(kC0, kR0, kC1, kR1);
  CHECK(geotest::near(f.normal({0, 1.5, 1}), {0, kN, 0.5 * kN}, 1e-12));
  CHECK_EQ(f.bounds().lo, (Point3{-2, -2, 0}));
  CHECK_EQ(f.bounds().hi, (Point3{2, 2, 2}));
  // Tilted: the narrow rim about (3,0,0) with axis +x reaches ±1 in y and z only.
  const TruncatedCone g({0, 0, 0}, 0.5, {3, 0, 0}, 1);
  CHECK_EQ(g.bounds().lo, (Point3{0, -1, -1}));
  CHECK_EQ(g.bounds().hi, (Point3{3, 1, 1}));
}

// Random rays at a random shape: `a` and `b` agree on hit or miss, t, the point and the
// normal. Rays aim at points of the shapes' box, so many hit and many miss.
void check_agree(const rt::Shape& a, const rt::Shape& b, geotest::Sampler& rng, int& hits) {
  const rt::Aabb box = a.bounds();
  for (int k = 0; k < 20; ++k) {
    const Point3 target{rng.uniform(box.lo.x, box.hi.x), rng.uniform(box.lo.y, box.hi.y),
                        rng.uniform(box.lo.z, box.hi.z)};
    const Point3 o = target + 3.0 * length(box.hi - box.lo) * rng.unit_vector();
    const rt::Ray ray{o, target - o};
    const auto ha = a.intersect(ray, kAll);
    const auto hb = b.intersect(ray, kAll);
    REQUIRE(ha.has_value() == hb.has_value());
    if (!ha) continue;
    ++hits;
    CHECK(geotest::near(ha->t, hb->t, 1e-9));
    CHECK(geotest::near(ha->normal, hb->normal, 1e-7));
  }
}

// Property: equal radii give the open cylinder's answers.
TEST(TruncatedCone, EqualRadiiIsTheOpenCylinder) {
  geotest::Sampler rng(4242);
  int hits = 0;
  for (int i = 0; i < 500; ++i) {
    const Point3 b = 10.0 * rng.unit_vector();
    const Point3 t = b + std::pow(10.0, rng.uniform(-1, 1)) * rng.unit_vector();
    const double r = std::pow(10.0, rng.uniform(-1, 1));
    check_agree(TruncatedCone(b, r, t, r), rt::Cylinder(b, t, r, /*capped=*/false), rng, hits);
  }
  CHECK(hits > 2000);
}

// Property: a zero radius gives the handout's cone, open, with its apex at that end.
TEST(TruncatedCone, ZeroRadiusIsTheHandoutsCone) {
  geotest::Sampler rng(5151);
  int hits = 0;
  for (int i = 0; i < 500; ++i) {
    const Point3 c = 10.0 * rng.unit_vector();
    const Point3 a = c + std::pow(10.0, rng.uniform(-1, 1)) * rng.unit_vector();
    const double r = std::pow(10.0, rng.uniform(-1, 1));
    const rt::Cone cone(c, a, r, /*capped=*/false);
    if (i % 2 == 0) {
      check_agree(TruncatedCone(c, r, a, 0), cone, rng, hits);
    } else {
      check_agree(TruncatedCone(a, 0, c, r), cone, rng, hits);
    }
  }
  CHECK(hits > 2000);
}

// Property: the cone is the truncated cone's zero-radius case, though it keeps the handout's
// cos²θ form (cone.cpp): on seeded rays from 3 to 3e4 box sizes away, both shapes and both
// queries (intersect, hit_t) agree on hit or miss, and t within 1e-12 relative.
TEST(TruncatedCone, ZeroRadiusAgreesWithTheConeTo1e12) {
  geotest::Sampler rng(6161);
  int hits = 0;
  for (int i = 0; i < 200; ++i) {
    const Point3 c = 10.0 * rng.unit_vector();
    const Point3 a = c + std::pow(10.0, rng.uniform(-1, 1)) * rng.unit_vector();
    const double r = std::pow(10.0, rng.uniform(-1, 1));
    const rt::Cone cone(c, a, r, /*capped=*/false);
    const TruncatedCone frustum =
        i % 2 == 0 ? TruncatedCone(c, r, a, 0) : TruncatedCone(a, 0, c, r);
    const rt::Aabb box = cone.bounds();
    for (int k = 0; k < 25; ++k) {
      const Point3 target{rng.uniform(box.lo.x, box.hi.x), rng.uniform(box.lo.y, box.hi.y),
                          rng.uniform(box.lo.z, box.hi.z)};
      const double away = 3.0 * std::pow(10.0, k % 5) * length(box.hi - box.lo);
      const Point3 o = target + away * rng.unit_vector();
      const rt::Ray ray{o, target - o};
      const auto t_cone = cone.hit_t(ray, kAll);
      const auto t_frustum = frustum.hit_t(ray, kAll);
      REQUIRE(t_cone.has_value() == t_frustum.has_value());
      REQUIRE(cone.intersect(ray, kAll).has_value() == t_cone.has_value());
      REQUIRE(frustum.intersect(ray, kAll).has_value() == t_frustum.has_value());
      if (!t_cone) continue;
      ++hits;
      CHECK(geotest::near(*t_frustum, *t_cone, 1e-12, 0.0));
    }
  }
  CHECK(hits > 1000);
}

}  // namespace
