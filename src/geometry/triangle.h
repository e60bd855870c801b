// Triangle P1 P2 P3 with the handout's same-sign inside test.
//
// Its normal follows the right-hand rule over the vertex order: n = (P2-P1) x (P3-P1),
// normalised, so vertices listed counter-clockwise seen from a side face that side.
#pragma once

#include <utility>

#include "geometry/shape.h"

namespace rt {

class Triangle final : public Shape {
 public:
  // The vertices must not be collinear (non-zero area).
  Triangle(const Point3& p1, const Point3& p2, const Point3& p3);

  std::string_view kind_name() const override { return "triangle"; }
  std::optional<Hit> intersect(const Ray& ray, Interval t_range) const override;
  std::optional<double> hit_t(const Ray& ray, Interval t_range) const override;
  Working working(const Ray& ray, Interval t_range) const override;
  Vec3 normal(const Point3& p) const override;
  Aabb bounds() const override;

  const Point3& vertex(int i) const { return p_[i]; }

  // The handout's steps for the triangle p1 p2 p3 with unit normal n (N.V = v_n, not 0):
  // the plane's t, the same-sign values s1, s2, s3 as terms, and t offered in `range`. The
  // mesh shows its triangles with them too.
  static void same_sign_working(Working& w, const Point3& p1, const Point3& p2, const Point3& p3,
                                const Vec3& n, const Ray& ray, double v_n, Interval range);

 private:
  // The hit's t and P(t), when P(t) is inside (triangle.cpp).
  std::optional<std::pair<double, Point3>> nearest(const Ray& ray, Interval t_range) const;

  Point3 p_[3];
  Vec3 normal_;  // unit
};

}  // namespace rt
