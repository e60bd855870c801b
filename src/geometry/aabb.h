// Aabb: an axis-aligned bounding box, used to reject rays before any exact test.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "math/interval.h"
#include "math/mat4.h"
#include "math/ray.h"
#include "math/vec3.h"

namespace rt {

struct Aabb {
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  Point3 lo{kInf, kInf, kInf};     // empty by default
  Point3 hi{-kInf, -kInf, -kInf};

  static constexpr Aabb infinite() { return {{-kInf, -kInf, -kInf}, {kInf, kInf, kInf}}; }
  static Aabb of_points(const Point3& a, const Point3& b) { return {min(a, b), max(a, b)}; }

  bool empty() const { return !(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z); }
  bool is_finite() const { return !empty() && rt::is_finite(lo) && rt::is_finite(hi); }
  Point3 centre() const { return 0.5 * (lo + hi); }
  Vec3 extent() const { return hi - lo; }
  double surface_area() const {
    if (empty()) return 0.0;
    const Vec3 e = extent();
    return 2.0 * (e.x * e.y + e.y * e.z + e.z * e.x);
  }

  void expand(const Point3& p) {
    lo = min(lo, p);
    hi = max(hi, p);
  }
  void expand(const Aabb& b) {
    lo = min(lo, b.lo);
    hi = max(hi, b.hi);
  }
  // Grows the box by `margin` on every side.
  Aabb padded(double margin) const {
    const Vec3 m{margin, margin, margin};
    return {lo - m, hi + m};
  }

  // The bounds of this box after an affine map (all eight corners mapped).
  Aabb transformed(const Mat4& m) const {
    if (!is_finite()) return empty() ? Aabb{} : infinite();
    Aabb out;
    for (int i = 0; i < 8; ++i) {
      const Point3 corner{(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z};
      out.expand(m.apply_point(corner));
    }
    return out;
  }

  // Slab test: does the ray pass through the box for some t in `range`? `inv_dir` is
  // 1/V per component (±inf for a zero component, which the comparisons handle; a ray
  // lying exactly in a slab's plane is kept, as NaN comparisons fail toward "hit").
  bool hit(const Ray& ray, const Vec3& inv_dir, Interval range) const {
    return slabs_hit(lo - ray.origin, hi - ray.origin, inv_dir, range);
  }
  // The same test from the box's corners less the ray's origin (lo - O, hi - O), for rays
  // that share an origin and so share these differences: the same answer to the bit.
  static bool slabs_hit(const Vec3& lo_o, const Vec3& hi_o, const Vec3& inv_dir, Interval range) {
    double t0 = range.min, t1 = range.max;
    for (int axis = 0; axis < 3; ++axis) {
      double near = lo_o[axis] * inv_dir[axis];
      double far = hi_o[axis] * inv_dir[axis];
      if (near > far) std::swap(near, far);
      // Widen the far side by 2 ulps-worth (gamma(3) of pbrt) so that rounding in the slab
      // computation never rejects a ray that grazes the box.
      far *= 1.0 + 2.0 * 3.0 * std::numeric_limits<double>::epsilon();
      t0 = near > t0 ? near : t0;
      t1 = far < t1 ? far : t1;
      if (t0 > t1) return false;
    }
    return true;
  }
  bool hit(const Ray& ray, Interval range) const {
    const Vec3 inv{1.0 / ray.direction.x, 1.0 / ray.direction.y, 1.0 / ray.direction.z};
    return hit(ray, inv, range);
  }
};

}  // namespace rt
