// Mat4: a 4x4 homogeneous matrix, row-major, acting on column vectors. Points carry w = 1
// (translation applies), directions w = 0 (it does not).
#pragma once

#include "math/mat3.h"
#include "math/vec3.h"

namespace rt {

struct Mat4 {
  double m[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};

  static constexpr Mat4 identity() { return {}; }

  // [ L t ]
  // [ 0 1 ]
  static constexpr Mat4 affine(const Mat3& linear, const Vec3& translation) {
    Mat4 a;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) a.m[i][j] = linear.m[i][j];
      a.m[i][3] = translation[i];
    }
    return a;
  }

  constexpr Mat3 linear() const {
    Mat3 l;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) l.m[i][j] = m[i][j];
    return l;
  }
  constexpr Vec3 translation() const { return {m[0][3], m[1][3], m[2][3]}; }

  constexpr Point3 apply_point(const Point3& p) const {
    return {m[0][0] * p.x + m[0][1] * p.y + m[0][2] * p.z + m[0][3],
            m[1][0] * p.x + m[1][1] * p.y + m[1][2] * p.z + m[1][3],
            m[2][0] * p.x + m[2][1] * p.y + m[2][2] * p.z + m[2][3]};
  }
  constexpr Vec3 apply_vector(const Vec3& v) const {
    return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
            m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
            m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
  }

  // The inverse of an affine matrix: [L t]⁻¹ = [L⁻¹  -L⁻¹ t].
  constexpr Mat4 affine_inverse() const {
    const Mat3 inv = linear().inverse();
    return affine(inv, -(inv * translation()));
  }

  constexpr bool operator==(const Mat4&) const = default;
};

constexpr Mat4 operator*(const Mat4& a, const Mat4& b) {
  Mat4 c;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      double s = 0.0;
      for (int k = 0; k < 4; ++k) s += a.m[i][k] * b.m[k][j];
      c.m[i][j] = s;
    }
  return c;
}

}  // namespace rt
