// Tests of src/geometry/plane.cpp: t = (w·n) / (V·n), w = P0 - O.
#include "geometry/plane.h"

#include <array>
#include <cstring>
#include <limits>
#include <optional>

#include "geometry/hit_case.h"
#include "geometry/offset.h"
#include "harness/test.h"

namespace {

using geotest::HitCase;
using geotest::kInf;
using rt::Interval;
using rt::Plane;
using rt::Point3;
using rt::Vec3;

constexpr Interval kAll{0.0, kInf};

// The plane y = 1, given a normal that is not unit length.
const Plane kGround{{0, 1, 0}, {0, 2, 0}};

TEST(Plane, NormalIsNormalised) {
  CHECK_EQ(kGround.unit_normal(), (Vec3{0, 1, 0}));
  const Plane tilted{{0, 0, 0}, {3, 0, 4}};
  CHECK(geotest::near(tilted.unit_normal(), Vec3{0.6, 0, 0.8}, 1e-15));
  CHECK_EQ(tilted.normal({5, 1, -3.75}), tilted.unit_normal());
}

TEST(Plane, HandComputedTable) {
  const std::array<HitCase, 9> cases{{
      // w = (0,1,0) - (1,5,2), w·n = -4, V·n = -1: t = 4, P = (1, 1, 2).
      {"straight down", {{1, 5, 2}, {0, -1, 0}}, kAll, true, 4.0, {1, 1, 2}, {0, 1, 0}},
      // w·n = -2, V·n = -2: t = 1, P = (0,3,0) + (1,-2,0) = (1, 1, 0).
      {"slanted, V not unit", {{0, 3, 0}, {1, -2, 0}}, kAll, true, 1.0, {1, 1, 0}, {0, 1, 0}},
      // From below: w·n = 2, V·n = 1, t = 2; the normal stays the given one (one-sided).
      {"from below", {{0, -1, 0}, {0, 1, 0}}, kAll, true, 2.0, {0, 1, 0}, {0, 1, 0}},
      {"parallel above", {{0, 2, 0}, {1, 0, 0}}, kAll, false},
      {"lying in the plane", {{0, 1, 0}, {1, 0, 0}}, kAll, false},
      // t = -4: behind the origin.
      {"pointing away", {{0, 5, 0}, {0, 1, 0}}, kAll, false},
      // t = 4 exactly at either end of a closed interval counts.
      {"t at t_max", {{0, 5, 0}, {0, -1, 0}}, {0, 4}, true, 4.0, {0, 1, 0}, {0, 1, 0}},
      {"t at t_min", {{0, 5, 0}, {0, -1, 0}}, {4, kInf}, true, 4.0, {0, 1, 0}, {0, 1, 0}},
      {"t below t_min", {{0, 5, 0}, {0, -1, 0}}, {4.5, kInf}, false},
  }};
  CHECK_CASES(kGround, cases);
}

TEST(Plane, Tilted) {
  // P0 = (1,2,3), n = (1,1,1)/√3; O = 0, V = (1,1,1): w·n = 6/√3, V·n = 3/√3, t = 2.
  const Plane plane{{1, 2, 3}, {1, 1, 1}};
  const double k = 1.0 / std::sqrt(3.0);
  const std::array<HitCase, 2> cases{{
      {"along the normal", {{0, 0, 0}, {1, 1, 1}}, kAll, true, 2.0, {2, 2, 2}, {k, k, k}},
      // A direction orthogonal to n: (1,-1,0)·(1,1,1) = 0.
      {"orthogonal to n", {{0, 0, 0}, {1, -1, 0}}, kAll, false},
  }};
  CHECK_CASES(plane, cases);
}

TEST(Plane, Bounds) {
  const rt::Aabb box = kGround.bounds();
  CHECK(!box.empty());
  CHECK(!box.is_finite());
}

// Property: points sampled on a tilted plane are hit at t = 1 by rays aimed at them from
// either side.
TEST(Plane, SampledPointsAreHitAtTheirT) {
  geotest::Sampler rng(20250101);
  const Vec3 n = rt::normalize(Vec3{1, -2, 0.5});
  const Plane plane{{3, -1, 2}, n};
  const Vec3 u = rt::normalize(rt::cross(n, Vec3{0, 0, 1}));
  const Vec3 v = rt::cross(n, u);
  for (int i = 0; i < 500; ++i) {
    const Point3 p = Point3{3, -1, 2} + rng.uniform(-100, 100) * u + rng.uniform(-100, 100) * v;
    const Vec3 side = (i % 2 == 0) ? n : -n;
    const rt::Ray ray = geotest::ray_to(rng, p, side, rng.uniform(0.1, 50));
    const auto hit = plane.intersect(ray, kAll);
    REQUIRE(hit.has_value());
    CHECK_NEAR(hit->t, 1.0, 1e-12);
    CHECK(geotest::near(hit->point, p, 1e-12));
    CHECK_EQ(hit->normal, plane.unit_normal());
  }
}

// The reference answer of hit_t: t_min raised first, then the whole range tested, as it
// was computed before the early rejection. Every t must be the same to the bit.
std::optional<double> reference_hit_t(const Plane& plane, const rt::Ray& ray, Interval range) {
  const double v_n = rt::dot(ray.direction, plane.unit_normal());
  if (v_n == 0.0) return std::nullopt;
  range = rt::clamp_t_min(range, ray, rt::max_component(rt::abs(plane.point())));
  const double t = rt::dot(plane.point() - ray.origin, plane.unit_normal()) / v_n;
  if (!range.contains(t)) return std::nullopt;
  return t;
}

// Property: the early rejection never changes an answer, for seeded random rays from either
// side, rays from on the plane and just off it, ranges that end at the hit, and NaN ends.
TEST(Plane, EarlyRejectionAgreesWithTheFullTest) {
  geotest::Sampler rng(20261217);
  const Vec3 n = rt::normalize(Vec3{0.3, 1, -0.2});
  const Plane plane{{1, -2, 0.5}, n};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  int hits = 0;
  for (int i = 0; i < 4000; ++i) {
    const Point3 on = Point3{1, -2, 0.5} + Vec3{rng.uniform(-50, 50), 0, rng.uniform(-50, 50)};
    const double lift = (i % 4 == 0) ? 0.0 : (i % 4 == 1 ? 1e-13 : rng.uniform(-20, 20));
    const Point3 origin = on + lift * n;
    const Vec3 dir{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    const rt::Ray ray{origin, dir};
    const double t_full = rt::dot(plane.point() - origin, n) / rt::dot(dir, n);
    const std::array<Interval, 6> ranges = {kAll, Interval{0.0, 1.0}, Interval{0.0, t_full},
                                           Interval{t_full, kInf}, Interval{nan, kInf},
                                           Interval{0.0, nan}};
    for (const Interval& range : ranges) {
      const std::optional<double> want = reference_hit_t(plane, ray, range);
      const std::optional<double> got = plane.hit_t(ray, range);
      REQUIRE(got.has_value() == want.has_value());
      if (got) {
        CHECK_EQ(std::memcmp(&*got, &*want, sizeof(double)), 0);
        ++hits;
      }
    }
  }
  CHECK(hits > 1000);
}

}  // namespace
