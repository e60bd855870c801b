// Tests of src/geometry/nearest_hit.h: the nearest candidate in range wins, t_min is raised,
// and a disc within rounding of a side hit does not replace it.
#include "geometry/nearest_hit.h"

#include <limits>

#include "harness/test.h"

namespace {

using rt::Interval;
using rt::NearestHit;
using rt::Ray;
using rt::Vec3;

constexpr std::uint32_t kSide = 0, kCap = 1, kOtherCap = 2;
constexpr Interval kAll{0.0, std::numeric_limits<double>::infinity()};
// O = (0,0,0), V = (1,0,0); magnitude 1.
const Ray kRay{{0, 0, 0}, {1, 0, 0}};

TEST(NearestHit, NothingOfferedIsNoHit) {
  const NearestHit nearest(kRay, kAll, 1.0);
  CHECK(!nearest.hit().has_value());
}

TEST(NearestHit, KeepsTheNearestInRange) {
  NearestHit nearest(kRay, {1.0, 10.0}, 1.0);
  nearest.offer(5.0, {0, 1, 0}, kSide);
  nearest.offer(0.5, {0, 0, 1}, kCap);   // before the range
  nearest.offer(12.0, {0, 0, 1}, kCap);  // past it
  nearest.offer(7.0, {0, 0, 1}, kCap);   // farther
  nearest.offer(5.0, {0, 0, 1}, kCap);   // the same t: the first stays
  REQUIRE(nearest.hit().has_value());
  CHECK_EQ(nearest.hit()->t, 5.0);
  CHECK_EQ(nearest.hit()->face, kSide);
  nearest.offer(3.0, {0, 0, -1}, kOtherCap);
  const rt::Hit& hit = *nearest.hit();
  CHECK_EQ(hit.t, 3.0);
  CHECK_EQ(hit.face, kOtherCap);
  CHECK(hit.point == (rt::Point3{3, 0, 0}));
  CHECK(hit.normal == (Vec3{0, 0, -1}));
  CHECK(hit.shading_normal == hit.normal);
  // The range ends are included.
  nearest.offer(1.0, {0, 1, 0}, kSide);
  CHECK_EQ(nearest.hit()->t, 1.0);
}

// t_min is raised to self_hit_t_min = kTMinRelative·1/1 = 64ε ≈ 1.4e-14: a hit at t = 1e-15
// (the ray's own rounding) is not reported, one at 1e-13 is.
TEST(NearestHit, RaisesTMin) {
  NearestHit nearest(kRay, kAll, 1.0);
  CHECK_EQ(nearest.range().min, rt::self_hit_t_min(kRay, 1.0));
  nearest.offer(1e-15, {1, 0, 0}, kSide);
  CHECK(!nearest.hit().has_value());
  nearest.offer(1e-13, {1, 0, 0}, kSide);
  CHECK(nearest.hit().has_value());
}

// At t = 4 the tie tolerance is 16·t_min + 64ε·4 ≈ 2.8e-13: a cap 1e-13 nearer than the
// side is the same rim point and does not replace it; a cap 1e-9 nearer does.
TEST(NearestHit, RimTiesGoToTheSide) {
  NearestHit nearest(kRay, kAll, 1.0);
  nearest.offer(4.0, {0, 1, 0}, kSide);
  nearest.offer_rim(4.0 - 1e-13, {1, 0, 0}, kCap, kSide);
  CHECK_EQ(nearest.hit()->face, kSide);
  nearest.offer_rim(4.0 - 1e-9, {1, 0, 0}, kCap, kSide);
  CHECK_EQ(nearest.hit()->face, kCap);
  // A tie with another cap is no rim: the nearer one wins as usual.
  nearest.offer_rim(4.0 - 1e-9 - 1e-13, {-1, 0, 0}, kOtherCap, kSide);
  CHECK_EQ(nearest.hit()->face, kOtherCap);
}

// With no side hit, a disc candidate is an ordinary one.
TEST(NearestHit, RimRuleNeedsASideHit) {
  NearestHit nearest(kRay, kAll, 1.0);
  nearest.offer_rim(2.0, {1, 0, 0}, kCap, kSide);
  REQUIRE(nearest.hit().has_value());
  CHECK_EQ(nearest.hit()->t, 2.0);
}

// offer_disc: the unit disc at x = 3 (normal -x) is crossed at t = 3.
TEST(NearestHit, OffersADisc) {
  NearestHit nearest(kRay, kAll, 4.0);
  const rt::Disc disc{{3, 0, 0}, {-1, 0, 0}, 1.0};
  nearest.offer_disc(disc, 0.0, kCap, kSide);
  REQUIRE(nearest.hit().has_value());
  CHECK_EQ(nearest.hit()->t, 3.0);
  CHECK(nearest.hit()->normal == disc.normal);
  // Parallel to the plane of a disc: nothing offered.
  NearestHit parallel(kRay, kAll, 4.0);
  parallel.offer_disc({{0, 0, 1}, {0, 0, 1}, 1.0}, 0.0, kCap, kSide);
  CHECK(!parallel.hit().has_value());
}

}  // namespace
