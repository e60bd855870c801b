// Sphere with centre C and radius r (the handout's "esfera").
#pragma once

#include "geometry/shape.h"

namespace rt {

class Sphere final : public Shape {
 public:
  // radius > 0.
  Sphere(const Point3& centre, double radius);

  std::string_view kind_name() const override { return "sphere"; }
  std::optional<Hit> intersect(const Ray& ray, Interval t_range) const override;
  std::optional<double> hit_t(const Ray& ray, Interval t_range) const override;
  // The queries the scene calls, each one call deep: the defaults would dispatch again.
  bool occluded(const Ray& ray, Interval t_range) const override;
  std::optional<Hit> intersect_counted(const Ray& ray, Interval t_range,
                                       BvhStats* stats) const override;
  bool occluded_counted(const Ray& ray, Interval t_range, BvhStats* stats) const override;
  Working working(const Ray& ray, Interval t_range) const override;
  Vec3 normal(const Point3& p) const override;
  Aabb bounds() const override;
  Point3 centre() const override { return centre_; }

  double radius() const { return radius_; }

 private:
  // The nearest root and P - C there, given to report(t, radial) (sphere.cpp).
  template <class Report>
  auto nearest(const Ray& ray, Interval t_range, Report report) const
      -> std::optional<decltype(report(0.0, Vec3{}))>;

  Point3 centre_;  // C
  double radius_;  // r
  double magnitude_;  // max |C_i| + r: the shape's scale for t_min and the on-surface band
};

}  // namespace rt
