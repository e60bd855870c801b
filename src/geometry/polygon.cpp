// Triangulating a polygon. Newell's method gives the normal of any planar polygon (convex or
// not, a repeated corner included) as the sum over edges of the cross products of its
// corners: N = Σ p_i × p_{i+1}, which is twice the area vector. The polygon is projected
// onto the coordinate plane that drops N's largest component, where its area is largest and
// its orientation sign is that of N along the dropped axis.
//
// Ear clipping. A corner is an ear when it turns the polygon's way (a convex corner) and no
// other remaining corner lies inside its triangle; cutting off an ear leaves a simple
// polygon with one corner fewer. Each pass over the remaining corners cuts at least one ear
// from a simple polygon (the two-ears theorem), so it ends in n - 2 triangles.
#include "geometry/polygon.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace rt {

Vec3 newell_normal(std::span<const Point3> corners) {
  Vec3 n{0, 0, 0};
  for (std::size_t i = 0; i < corners.size(); ++i) {
    n = n + cross(corners[i], corners[(i + 1) % corners.size()]);
  }
  return n;
}

namespace {

struct Point2 {
  double x, y;
};

// Twice the signed area of the triangle a b c: > 0 counter-clockwise.
double orient(const Point2& a, const Point2& b, const Point2& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

// Whether p lies in the counter-clockwise triangle a b c, its edges included.
bool inside(const Point2& p, const Point2& a, const Point2& b, const Point2& c) {
  return orient(a, b, p) >= 0 && orient(b, c, p) >= 0 && orient(c, a, p) >= 0;
}

// The corners in the plane dropping N's largest axis, mirrored when needed so that the
// polygon runs counter-clockwise.
std::vector<Point2> project(std::span<const Point3> corners, const Vec3& n) {
  const Vec3 a = abs(n);
  const int drop = a.x >= a.y && a.x >= a.z ? 0 : a.y >= a.z ? 1 : 2;
  const int i = (drop + 1) % 3, j = (drop + 2) % 3;
  const double flip = n[drop] < 0 ? -1.0 : 1.0;
  std::vector<Point2> out;
  out.reserve(corners.size());
  for (const Point3& p : corners) out.push_back({p[i], flip * p[j]});
  return out;
}

bool is_convex(const std::vector<Point2>& q) {
  const std::size_t n = q.size();
  for (std::size_t k = 0; k < n; ++k) {
    if (orient(q[k], q[(k + 1) % n], q[(k + 2) % n]) < 0) return false;
  }
  return true;
}

bool is_ear(const std::vector<Point2>& q, const std::vector<std::uint32_t>& left, std::size_t k) {
  const std::size_t n = left.size();
  const Point2& a = q[left[(k + n - 1) % n]];
  const Point2& b = q[left[k]];
  const Point2& c = q[left[(k + 1) % n]];
  if (!(orient(a, b, c) > 0)) return false;
  for (std::size_t m = 0; m < n; ++m) {
    // A corner repeated at a, b or c does not block the ear: it is the same point.
    const Point2& p = q[left[m]];
    const auto same = [&](const Point2& r) { return p.x == r.x && p.y == r.y; };
    if (m == k || m == (k + 1) % n || m == (k + n - 1) % n || same(a) || same(b) || same(c))
      continue;
    if (inside(p, a, b, c)) return false;
  }
  return true;
}

}  // namespace

std::vector<std::array<std::uint32_t, 3>> triangulate_polygon(std::span<const Point3> corners) {
  std::size_t tests_left = kEarTestBudget;
  return triangulate_polygon(corners, tests_left);
}

std::vector<std::array<std::uint32_t, 3>> triangulate_polygon(std::span<const Point3> corners,
                                                              std::size_t& tests_left) {
  std::vector<std::array<std::uint32_t, 3>> out;
  if (corners.size() < 3) return out;
  const std::vector<Point2> q = project(corners, newell_normal(corners));
  std::vector<std::uint32_t> left(corners.size());
  for (std::size_t k = 0; k < left.size(); ++k) left[k] = static_cast<std::uint32_t>(k);
  // A convex polygon (the common case) is a fan from its first corner.
  if (!is_convex(q)) {
    // Cut ears while one can be found; a pass without one (degenerate input) ends it, and
    // so does the budget.
    bool cut = true;
    std::size_t tests = 0;  // see kEarTestBudget
    const std::size_t budget = std::min(kEarTestBudget, tests_left);
    while (left.size() > 3 && cut && tests < budget) {
      cut = false;
      for (std::size_t k = 0; k < left.size() && left.size() > 3 && tests < budget; ++k) {
        tests += left.size();
        if (!is_ear(q, left, k)) continue;
        const std::size_t n = left.size();
        out.push_back({left[(k + n - 1) % n], left[k], left[(k + 1) % n]});
        left.erase(left.begin() + static_cast<std::ptrdiff_t>(k));
        cut = true;
      }
    }
    tests_left -= std::min(tests, tests_left);
  }
  for (std::size_t k = 1; k + 1 < left.size(); ++k) out.push_back({left[0], left[k], left[k + 1]});
  return out;
}

}  // namespace rt
