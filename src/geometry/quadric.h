// General quadric F(x,y,z) = Ax² + By² + Cz² + 2Dxy + 2Eyz + 2Fxz + 2Gx + 2Hy + 2Iz + J = 0.
// Normal: n = ∇F / ||∇F|| (pointing toward F > 0). Unbounded in general.
#pragma once

#include <array>

#include "geometry/shape.h"

namespace rt {

class Quadric final : public Shape {
 public:
  // The ten coefficients in the order A B C D E F G H I J; not all of A..I zero.
  explicit Quadric(const std::array<double, 10>& coefficients);

  std::string_view kind_name() const override { return "quadric"; }
  std::optional<Hit> intersect(const Ray& ray, Interval t_range) const override;
  std::optional<double> hit_t(const Ray& ray, Interval t_range) const override;
  Working working(const Ray& ray, Interval t_range) const override;
  Vec3 normal(const Point3& p) const override;
  Aabb bounds() const override { return Aabb::infinite(); }
  Point3 centre() const override;

  // F(p), for tests and references.
  double evaluate(const Point3& p) const;
  const std::array<double, 10>& coefficients() const { return k_; }

 private:
  // The nearest root and u = P - P0 there, given to report(t, u) (quadric.cpp).
  template <class Report>
  auto nearest(const Ray& ray, Interval t_range, Report report) const
      -> std::optional<decltype(report(0.0, Vec3{}))>;
  // The hit at t, u = P(t) - P0: the normal ∇F/|∇F|, or facing the ray at a singular point.
  Hit hit_at(const Ray& ray, double t, const Vec3& u) const;
  // Whether the ray's origin, u0 = O - P0, lies on the surface up to rounding.
  bool origin_on_surface_at(const Vec3& u0, double m) const;

  std::array<double, 10> k_;  // A B C D E F G H I J, as given
  std::array<double, 10> s_;  // k_ scaled by a power of two, the largest in [1, 2)
  Point3 centre_;             // P0: the centre (or the frame origin), where F is expanded
  Vec3 g0_;                   // Q P0 + g: the linear part about P0 (zero at a true centre)
  double f0_ = 0.0;           // F(P0)
  double q_max_ = 0.0;        // the largest |Qij| of s_
  double magnitude_ = 0.0;    // max |P0_i|: the shape's scale for t_min and the on-surface band
  double size0_ = 0.0;        // 2 ||g'||₁² + |F(P0)|: the constant part of the on-surface size
};

}  // namespace rt
