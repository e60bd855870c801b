// Tests of src/geometry/triangle_filter.h: the float pre-filter never rejects a triangle
// that the exact watertight test (mesh.cpp) hits, on rays crafted to graze its edges and
// vertices, from near and from 1e6 away, at tiny and huge scales, from origins and corners
// that no float represents; and it does reject most clear misses.
#include "geometry/triangle_filter.h"

#include <cmath>
#include <cstdio>
#include <random>

#include "geometry/mesh.h"
#include "harness/test.h"

namespace {

using rt::CornerBlock;
using rt::FilterRay;
using rt::Interval;
using rt::Point3;
using rt::Ray;
using rt::Vec3;
using rt::WatertightRay;

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Triangle3 {
  Point3 p[3];
};

// The filter's answer for `tri` in lane `lane` of a block whose other lanes hold `other`.
bool filter_passes(const Ray& ray, const Triangle3& tri, const Triangle3& other, int lane,
                   double max_coordinate) {
  CornerBlock block{};
  for (int l = 0; l < 4; ++l) {
    const Triangle3& t = l == lane ? tri : other;
    for (int k = 0; k < 3; ++k) {
      for (int a = 0; a < 3; ++a) block.p[k][a][l] = static_cast<float>(t.p[k][a]);
    }
  }
  const WatertightRay w(ray);
  const FilterRay f(w.origin, w.kx, w.ky, w.kz, w.sx, w.sy, max_coordinate, w.valid);
  return (rt::maybe_hits(f, block) >> lane & 1u) != 0;
}

bool exact_hits(const Ray& ray, const Triangle3& tri) {
  return rt::intersect_watertight(WatertightRay(ray), tri.p[0], tri.p[1], tri.p[2],
                                  Interval{-kInf, kInf})
      .has_value();
}

double max_abs(const Triangle3& t) {
  double m = 0;
  for (const Point3& p : t.p)
    m = std::fmax(m, std::fmax(std::fabs(p.x), std::fmax(std::fabs(p.y), std::fabs(p.z))));
  return m;
}

// Counts over one family of rays.
struct Tally {
  int exact_hits = 0;
  int wrongly_rejected = 0;
  int clear_misses = 0;  // misses of the rays not aimed at an edge or vertex
  int clear_misses_rejected = 0;
};

// A ray from `origin` towards `target`, tested in every lane against the exact test.
void check(Tally& tally, const Point3& origin, const Point3& target, const Triangle3& tri,
           const Triangle3& other, int lane, bool clear) {
  const Ray ray{origin, target - origin};
  const bool hit = exact_hits(ray, tri);
  const bool passed = filter_passes(ray, tri, other, lane, std::fmax(max_abs(tri), max_abs(other)));
  if (hit) {
    ++tally.exact_hits;
    if (!passed) ++tally.wrongly_rejected;
  } else if (clear) {
    ++tally.clear_misses;
    if (!passed) ++tally.clear_misses_rejected;
  }
}

// Rays at points of the edges and at the vertices of random triangles at `scale`, nudged
// by a few units in the last place, from origins `distance` away (in units of scale).
Tally graze(double scale, double distance, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> nudge(-3, 3);
  const auto point = [&](double r) { return Point3{unit(rng) * r, unit(rng) * r, unit(rng) * r}; };
  Tally tally;
  for (int n = 0; n < 4000; ++n) {
    Triangle3 tri{{point(scale), point(scale), point(scale)}};
    const Triangle3 other{{point(scale), point(scale), point(scale)}};
    // An origin no float represents: a random double, away from the triangle.
    Point3 origin = point(scale * distance);
    origin.x += scale * distance * 0.1;
    // The target: a vertex, or a point of an edge, each coordinate nudged by ulps.
    const int k = n % 3;
    const double s = (n / 3) % 4 == 0 ? 0.0 : std::fabs(unit(rng));
    Point3 target = tri.p[k] + s * (tri.p[(k + 1) % 3] - tri.p[k]);
    for (int a = 0; a < 3; ++a) {
      for (int step = nudge(rng); step != 0; step += step > 0 ? -1 : 1) {
        target[a] = std::nextafter(target[a], step > 0 ? kInf : -kInf);
      }
    }
    check(tally, origin, target, tri, other, n % 4, false);
    // And a ray well inside or well outside: the filter must reject some misses.
    const Point3 far_target =
        tri.p[0] + unit(rng) * (tri.p[1] - tri.p[0]) + unit(rng) * (tri.p[2] - tri.p[0]);
    check(tally, origin, far_target, tri, other, n % 4, true);
  }
  return tally;
}

TEST(TriangleFilter, NeverRejectsAnExactHitGrazingEdgesAndVertices) {
  const Tally t = graze(1.0, 5.0, 1);
  CHECK(t.exact_hits > 1000);
  CHECK_EQ(t.wrongly_rejected, 0);
  // Not trivially "maybe": most clear misses go no further.
  std::printf("  %d exact hits, %d clear misses, %d of them rejected by the filter\n", t.exact_hits,
              t.clear_misses, t.clear_misses_rejected);
  CHECK(t.clear_misses_rejected * 10 > t.clear_misses * 9);
}

TEST(TriangleFilter, NeverRejectsAnExactHitFromFarAway) {
  const Tally near_origin = graze(1.0, 1e6, 2);
  CHECK(near_origin.exact_hits > 1000);
  CHECK_EQ(near_origin.wrongly_rejected, 0);
  const Tally offset = graze(1e-3, 1e9, 3);  // a small triangle from 1e6 away
  CHECK(offset.exact_hits > 1000);
  CHECK_EQ(offset.wrongly_rejected, 0);
}

TEST(TriangleFilter, NeverRejectsAnExactHitAtTinyAndHugeScales) {
  // Down to below the float range (corners round to subnormals or 0), up past the filter's
  // limit of 1e18 (where it passes everything).
  const double scales[] = {0x1p-160, 0x1p-130, 0x1p-100, 0x1p-40, 1e-6, 1e6, 0x1p50, 1e17, 1e25};
  unsigned seed = 10;
  for (const double scale : scales) {
    const Tally t = graze(scale, 5.0, seed++);
    CHECK(t.exact_hits > 1000);
    CHECK_EQ(t.wrongly_rejected, 0);
  }
}

TEST(TriangleFilter, HandComputedLanes) {
  // The unit triangle in the plane z = 1, seen from the origin along +z: (0.25, 0.25) is
  // inside (U, V, W = 0.5, 0.25, 0.25 of twice the area), (2, 2) is outside by far.
  const Triangle3 tri{{{0, 0, 1}, {1, 0, 1}, {0, 1, 1}}};
  const Triangle3 away{{{5, 5, 1}, {6, 5, 1}, {5, 6, 1}}};
  for (int lane = 0; lane < 4; ++lane) {
    CHECK(filter_passes(Ray{{0, 0, 0}, {0.25, 0.25, 1}}, tri, away, lane, 6.0));
    CHECK(!filter_passes(Ray{{0, 0, 0}, {2, 2, 1}}, tri, away, lane, 6.0));
    // Exactly through a vertex and along an edge: the exact test hits, so must the filter.
    CHECK(filter_passes(Ray{{0, 0, 0}, {0, 0, 1}}, tri, away, lane, 6.0));
    CHECK(filter_passes(Ray{{0, 0, 0}, {0.5, 0, 1}}, tri, away, lane, 6.0));
  }
  // An invalid ray (zero direction) turns the filter off: everything passes.
  CHECK(filter_passes(Ray{{0, 0, 0}, {0, 0, 0}}, tri, away, 0, 6.0));
}

}  // namespace
