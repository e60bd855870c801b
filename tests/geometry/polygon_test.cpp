// Tests of src/geometry/polygon.cpp: fans for convex polygons, ear clipping for others, the
// winding kept, and degenerate outlines that must still end.
#include "geometry/polygon.h"

#include <cmath>
#include <vector>

#include "harness/test.h"

namespace {

using rt::Point3;
using rt::Vec3;

// The summed area vectors of the triangles: equal to the polygon's when they tile it with
// the polygon's winding.
Vec3 area_of(const std::vector<Point3>& p) {
  Vec3 sum{0, 0, 0};
  for (const auto& t : rt::triangulate_polygon(p)) {
    sum = sum + 0.5 * cross(p[t[1]] - p[t[0]], p[t[2]] - p[t[0]]);
  }
  return sum;
}

TEST(Polygon, ConvexIsAFan) {
  const std::vector<Point3> square{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const auto tris = rt::triangulate_polygon(square);
  REQUIRE(tris.size() == 2u);
  CHECK(tris[0] == (std::array<std::uint32_t, 3>{0, 1, 2}));
  CHECK(tris[1] == (std::array<std::uint32_t, 3>{0, 2, 3}));
  CHECK_EQ(rt::newell_normal(square), (Vec3{0, 0, 2}));
}

// An L (area 3), counter-clockwise seen from +y, in the xz plane: a fan from corner 0 would cover
// the notch; ear clipping must not.
TEST(Polygon, ConcaveByEarClipping) {
  const std::vector<Point3> ell{{0, 0, 0}, {0, 0, 2}, {1, 0, 2}, {1, 0, 1}, {2, 0, 1}, {2, 0, 0}};
  CHECK_EQ(rt::triangulate_polygon(ell).size(), 4u);
  const Vec3 a = area_of(ell);
  CHECK(rt::length(a - 0.5 * rt::newell_normal(ell)) < 1e-12);
  CHECK_NEAR(a.y, 3.0, 1e-12);
  // The same outline from another corner.
  const std::vector<Point3> rotated{ell[3], ell[4], ell[5], ell[0], ell[1], ell[2]};
  CHECK_NEAR(area_of(rotated).y, 3.0, 1e-12);
}

// A gear-like star of 2·12 corners alternating between radii 1 and 0.5, tilted.
TEST(Polygon, StarTilted) {
  std::vector<Point3> star;
  for (int k = 0; k < 24; ++k) {
    const double phi = k * 3.141592653589793 / 12, r = k % 2 ? 0.5 : 1.0;
    const double x = r * std::cos(phi), y = r * std::sin(phi);
    star.push_back({x, 0.6 * y, 0.8 * y + 3});
  }
  CHECK_EQ(rt::triangulate_polygon(star).size(), 22u);
  CHECK(rt::length(area_of(star) - 0.5 * rt::newell_normal(star)) < 1e-12);
}

// Repeated and collinear corners, a bow tie, and too few corners: it ends, with n - 2 or
// fewer triangles.
TEST(Polygon, DegenerateOutlinesEnd) {
  const std::vector<Point3> repeated{{0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  CHECK_EQ(rt::triangulate_polygon(repeated).size(), 3u);
  const std::vector<Point3> line{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
  CHECK(rt::triangulate_polygon(line).size() <= 2u);
  const std::vector<Point3> bow{{0, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0}};
  CHECK(rt::triangulate_polygon(bow).size() <= 2u);
  CHECK(rt::triangulate_polygon(std::vector<Point3>{{0, 0, 0}, {1, 0, 0}}).empty());
}

// Polygons sharing a budget of ear tests: each takes what it spends from it, and once it is
// spent a concave polygon is fanned from its first corner, as past its own budget.
TEST(Polygon, SharedEarTestBudget) {
  const std::vector<Point3> ell{{0, 0, 0}, {0, 0, 2}, {1, 0, 2}, {1, 0, 1}, {2, 0, 1}, {2, 0, 0}};
  std::size_t left = 1000;
  CHECK(rt::triangulate_polygon(ell, left) == rt::triangulate_polygon(ell));
  CHECK(left < 1000u);
  const std::size_t spent = 1000 - left;
  std::size_t short_by_one = spent - 1;
  CHECK(rt::triangulate_polygon(ell, short_by_one).size() == 4u);
  CHECK_EQ(short_by_one, std::size_t{0});
  std::size_t none = 0;
  const std::vector<std::array<std::uint32_t, 3>> fan{{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 5}};
  CHECK(rt::triangulate_polygon(ell, none) == fan);
  // A convex polygon spends none.
  const std::vector<Point3> square{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  std::size_t kept = 5;
  CHECK(rt::triangulate_polygon(square, kept).size() == 2u);
  CHECK_EQ(kept, std::size_t{5});
}

}  // namespace
