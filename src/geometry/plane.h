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
  // The queries the scene calls, each one call deep: the defaults would dispatch again.
  bool occluded(const Ray& ray, Interval t_range) const override;
  std::optional<Hit> intersect_counted(const Ray& ray, Interval t_range,
                                       BvhStats* stats) const override;
  bool occluded_counted(const Ray& ray, Interval t_range, BvhStats* stats) const override;
  Working working(const Ray& ray, Interval t_range) const override;
  Vec3 normal(const Point3& p) const override;
  Aabb bounds() const override { return Aabb::infinite(); }
  Point3 centre() const override { return point_; }

  const Point3& point() const { return point_; }
  const Vec3& unit_normal() const { return normal_; }

 private:
  // hit_t()'s body, inlined into every query.
  std::optional<double> t_of(const Ray& ray, Interval t_range) const;

  Point3 point_;      // P0
  Vec3 normal_;       // n, unit length
  double magnitude_;  // max |P0_i|: the shape's scale for t_min
};

}  // namespace rt
