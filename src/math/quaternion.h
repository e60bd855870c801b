// Quaternion q = (x, y, z, w) = (sin(α/2)·u, cos(α/2)): the rotation by angle α (radians)
// about the unit axis u, as in the handout's "quatérnio" section.
//
// Conventions, stated once:
//  - components are stored in the order x, y, z (the vector part) then w (the scalar part);
//  - the product is Hamilton's; (a * b) rotates by b first, then by a, so q2 * q1 applied
//    to v equals rotating v by q1 and then by q2 — the same order as matrices;
//  - right-handed: a positive angle turns counter-clockwise looking down the axis toward
//    the origin (about +y by 90°, +x turns into -z).
#pragma once

#include <cmath>

#include "math/mat3.h"
#include "math/vec3.h"

namespace rt {

struct Quaternion {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  double w = 1.0;

  static constexpr Quaternion identity() { return {}; }

  // q = (sin(α/2) u, cos(α/2)); the axis need not be unit length, it is normalised here.
  static Quaternion from_axis_angle(const Vec3& axis, double angle) {
    const Vec3 u = normalize(axis);
    const double s = std::sin(0.5 * angle);
    return {s * u.x, s * u.y, s * u.z, std::cos(0.5 * angle)};
  }

  constexpr Vec3 vector_part() const { return {x, y, z}; }
  constexpr Quaternion conjugate() const { return {-x, -y, -z, w}; }
  constexpr double norm_squared() const { return x * x + y * y + z * z + w * w; }
  double norm() const { return std::sqrt(norm_squared()); }

  // Renormalised to unit length: composing many rotations drifts off |q| = 1 by rounding;
  // normalising after each composition keeps q a pure rotation.
  Quaternion normalized() const {
    const double n = norm();
    return {x / n, y / n, z / n, w / n};
  }

  // The rotation matrix of a unit quaternion (the handout's matrix; its last diagonal entry,
  // w² + x² + y² + z², is 1 here).
  constexpr Mat3 to_mat3() const {
    return Mat3::from_rows(
        {1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
        {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
        {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)});
  }

  // v' = q v q*, evaluated as v + 2w (u×v) + 2 u×(u×v) with u the vector part.
  constexpr Vec3 rotate(const Vec3& v) const {
    const Vec3 u = vector_part();
    const Vec3 uv = cross(u, v);
    return v + 2.0 * w * uv + 2.0 * cross(u, uv);
  }
};

// Hamilton product.
constexpr Quaternion operator*(const Quaternion& a, const Quaternion& b) {
  return {a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
          a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w,
          a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z};
}

}  // namespace rt
