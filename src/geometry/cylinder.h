// Finite cylinder: base centre B, top centre T, radius R, axis d = (T-B)/||T-B|| (the
// handout's "cilindro"), with two disc caps unless open.
#pragma once

#include "geometry/disc.h"
#include "geometry/shape.h"

namespace rt {


class Cylinder final : public Shape {
 public:
  // Hit.face of a cylinder hit.
  static constexpr std::uint32_t kSide = 0, kBaseCap = 1, kTopCap = 2;

  // radius > 0, base != top.
  Cylinder(const Point3& base, const Point3& top, double radius, bool capped = true);

  std::string_view kind_name() const override { return "cylinder"; }
  std::optional<Hit> intersect(const Ray& ray, Interval t_range) const override;
  std::optional<double> hit_t(const Ray& ray, Interval t_range) const override;
  Working working(const Ray& ray, Interval t_range) const override;
  Vec3 normal(const Point3& p) const override;
  Aabb bounds() const override;
  Point3 centre() const override { return 0.5 * (base_ + top_); }

  bool capped() const { return capped_; }

 private:
  // Every part's candidates, offered to `nearest`: a NearestHit or a NearestT.
  template <class Nearest>
  void find(const Ray& ray, Nearest& nearest) const;
  // The side's candidate hits, offered to `nearest`; `slack` as for rim_slack (offset.h).
  template <class Nearest>
  void intersect_side(const Ray& ray, double slack, Nearest& nearest) const;

  Point3 base_;    // B
  Point3 top_;     // T
  double radius_;  // R
  bool capped_;
  Vec3 axis_;      // d, unit
  double height_;  // ||T - B||
  double magnitude_;  // largest coordinate plus R: the scale of t_min and ties
  Disc base_cap_;     // centre B, normal -d
  Disc top_cap_;      // centre T, normal +d
};

}  // namespace rt
