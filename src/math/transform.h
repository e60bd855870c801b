// Transform: an affine map kept together with its inverse, named by the frames it joins
// (`world_from_object * p` takes a point of the object's frame into the world's).
//
// Normals are covectors: they transform with the inverse transpose, n' = (M⁻¹)ᵀ n.
#pragma once

#include "math/mat4.h"
#include "math/quaternion.h"
#include "math/ray.h"

namespace rt {

class Transform {
 public:
  Transform() = default;
  Transform(const Mat4& m, const Mat4& m_inverse) : m_(m), inv_(m_inverse) {}

  static Transform translate(const Vec3& delta) {
    return {Mat4::affine(Mat3::identity(), delta), Mat4::affine(Mat3::identity(), -delta)};
  }
  static Transform scale(const Vec3& s) {
    const Mat3 l = Mat3::from_rows({s.x, 0, 0}, {0, s.y, 0}, {0, 0, s.z});
    const Mat3 li = Mat3::from_rows({1 / s.x, 0, 0}, {0, 1 / s.y, 0}, {0, 0, 1 / s.z});
    return {Mat4::affine(l, {}), Mat4::affine(li, {})};
  }
  // The rotation Q of a unit quaternion, about an axis through the origin.
  static Transform rotate(const Quaternion& q) {
    const Mat3 r = q.to_mat3();
    return {Mat4::affine(r, {}), Mat4::affine(r.transposed(), {})};
  }
  // P_f = T_back · Q · T_go · P_i: move the axis point to the origin (T_go), rotate (Q),
  // move it back (T_back). The handout's "quatérnio" section for an axis off the origin.
  static Transform rotate_about(const Quaternion& q, const Point3& axis_point) {
    const Transform t_go = translate(-axis_point);
    const Transform t_back = translate(axis_point);
    return t_back * rotate(q) * t_go;
  }

  const Mat4& matrix() const { return m_; }
  const Mat4& inverse_matrix() const { return inv_; }
  Transform inverse() const { return {inv_, m_}; }
  bool is_identity() const { return m_ == Mat4::identity(); }

  Point3 apply_point(const Point3& p) const { return m_.apply_point(p); }
  Vec3 apply_vector(const Vec3& v) const { return m_.apply_vector(v); }
  // (M⁻¹)ᵀ n, not normalised.
  Vec3 apply_normal(const Vec3& n) const {
    return {inv_.m[0][0] * n.x + inv_.m[1][0] * n.y + inv_.m[2][0] * n.z,
            inv_.m[0][1] * n.x + inv_.m[1][1] * n.y + inv_.m[2][1] * n.z,
            inv_.m[0][2] * n.x + inv_.m[1][2] * n.y + inv_.m[2][2] * n.z};
  }
  // The ray in the other frame; the direction is not renormalised, so t is unchanged.
  Ray apply_ray(const Ray& r) const { return {apply_point(r.origin), apply_vector(r.direction)}; }

  // (a * b) applies b first, then a.
  friend Transform operator*(const Transform& a, const Transform& b) {
    return {a.m_ * b.m_, b.inv_ * a.inv_};
  }

 private:
  Mat4 m_;
  Mat4 inv_;
};

}  // namespace rt
