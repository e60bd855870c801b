// Truncated cone (NFF's `c`): base centre C0 with radius r0, top centre C1 with radius r1,
// open (no caps). The handout's cone generalised: r1 = 0 is the cone with its apex at C1,
// r0 = r1 the open cylinder. Axis v = (C1 - C0)/H, H = ||C1 - C0||; the radius grows
// linearly along it, ρ(h) = r0 + s h with slope s = (r1 - r0)/H.
#pragma once

#include "geometry/shape.h"

namespace rt {

class TruncatedCone final : public Shape {
 public:
  static constexpr std::uint32_t kSide = 0;

  // r0, r1 >= 0, not both 0; base != top.
  TruncatedCone(const Point3& base, double base_radius, const Point3& top, double top_radius);

  // One of the cone family: it is counted with the cones (it has no keyword of its own).
  std::string_view kind_name() const override { return "cone"; }
  std::optional<Hit> intersect(const Ray& ray, Interval t_range) const override;
  std::optional<double> hit_t(const Ray& ray, Interval t_range) const override;
  Working working(const Ray& ray, Interval t_range) const override;
  Vec3 normal(const Point3& p) const override;
  Aabb bounds() const override;
  Point3 centre() const override { return 0.5 * (base_ + top_); }

 private:
  // The side's candidates, offered to `nearest`: a NearestHit or a NearestT.
  template <class Nearest>
  void intersect_side(const Ray& ray, double slack, Nearest& nearest) const;
  // The outward normal at a point whose offset from C0 is radial + h v.
  Vec3 side_normal(const Vec3& radial, double apex_radius) const;

  Point3 base_;         // C0
  Point3 top_;          // C1
  double base_radius_;  // r0
  double top_radius_;   // r1
  Vec3 axis_;           // v, unit, from C0 toward C1
  double height_;       // H
  double slope_;        // s = (r1 - r0)/H
  double magnitude_;    // largest coordinate plus the larger radius: the scale of t_min
};

}  // namespace rt
