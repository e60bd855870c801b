// Ellipsoid with centre C and radii (a, b, c) along the x, y, z axes:
// ((x-Cx)/a)² + ((y-Cy)/b)² + ((z-Cz)/c)² = 1, the handout's "equação paramétrica" example.
#pragma once

#include "geometry/shape.h"

namespace rt {

class Ellipsoid final : public Shape {
 public:
  // Every radius > 0.
  Ellipsoid(const Point3& centre, const Vec3& radii);

  std::string_view kind_name() const override { return "ellipsoid"; }
  std::optional<Hit> intersect(const Ray& ray, Interval t_range) const override;
  std::optional<double> hit_t(const Ray& ray, Interval t_range) const override;
  Working working(const Ray& ray, Interval t_range) const override;
  // n = ∇F / ||∇F||.
  Vec3 normal(const Point3& p) const override;
  Aabb bounds() const override;
  Point3 centre() const override { return centre_; }

  const Vec3& radii() const { return radii_; }

 private:
  // The nearest root and its point u on the sphere of radius ρ, given to report(t, u).
  template <class Report>
  auto nearest(const Ray& ray, Interval t_range, Report report) const
      -> std::optional<decltype(report(0.0, Vec3{}))>;

  Point3 centre_;
  Vec3 radii_;
  Vec3 shape_;         // radii / ρ, ρ = 2^⌊log2 max radius⌋ (ellipsoid.cpp: Scale)
  double rho2_ = 1.0;  // ρ²
  double gradient_scale_ = 4.0;  // 4 / min(radii/ρ)²: bounds ||∇F||₁²/12 by |O'|² (intersect)
  double magnitude_ = 0.0;       // max |C_i| + max radius: the scale of t_min and the band
};

}  // namespace rt
