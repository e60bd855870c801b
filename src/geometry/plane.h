// Plane through P0 with normal n (the handout's "plano").
#pragma once

#include "geometry/shape.h"

namespace rt {

class Plane final : public Shape {
 public:
  // `normal` must be non-zero; it is normalised here.
  Plane(const Point3& point, const Vec3& normal);

  std::string_view kind_name() const override { return "plane"; }
  std::optional<Hit> intersect(const Ray& ray, Interval t_range) const override;
  std::optional<double> hit_t(const Ray& ray, Interval t_range) const override;
  Working working(const Ray& ray, Interval t_range) const override;
  Vec3 normal(const Point3& p) const override;
  Aabb bounds() const override { return Aabb::infinite(); }
  Point3 centre() const override { return point_; }

  const Point3& point() const { return point_; }
  const Vec3& unit_normal() const { return normal_; }

 private:
  Point3 point_;  // P0
  Vec3 normal_;   // n, unit length
};

}  // namespace rt
