// Finite cone: base centre C, apex A, base radius R (the handout's "cone"): height
// H = ||C - A||, axis v = (C - A)/H, tan θ = R/H; only the nappe that opens toward the base,
// closed by the base disc unless open.
#pragma once

#include "geometry/disc.h"
#include "geometry/shape.h"

namespace rt {

class Cone final : public Shape {
 public:
  static constexpr std::uint32_t kSide = 0, kBaseCap = 1;

  // radius > 0, base != apex.
  Cone(const Point3& base, const Point3& apex, double radius, bool capped = true);

  std::string_view kind_name() const override { return "cone"; }
  std::optional<Hit> intersect(const Ray& ray, Interval t_range) const override;
  std::optional<double> hit_t(const Ray& ray, Interval t_range) const override;
  Working working(const Ray& ray, Interval t_range) const override;
  Vec3 normal(const Point3& p) const override;
  Aabb bounds() const override;
  Point3 centre() const override { return 0.5 * (base_ + apex_); }

 private:
  // Every part's candidates, offered to `nearest`: a NearestHit or a NearestT.
  template <class Nearest>
  void find(const Ray& ray, Nearest& nearest) const;
  // The side's candidate hits, offered to `nearest`; `slack` as for rim_slack (offset.h).
  template <class Nearest>
  void intersect_side(const Ray& ray, double slack, Nearest& nearest) const;

  Point3 base_;    // C
  Point3 apex_;    // A
  double radius_;  // R
  bool capped_;
  Vec3 axis_;      // v, unit, from the apex toward the base
  double height_;  // H
  double cos2_theta_;  // cos²θ = H² / (H² + R²)
  double cos_theta_;   // H / sqrt(H² + R²), for the side normal
  double sin_theta_;   // R / sqrt(H² + R²)
  double magnitude_;   // largest coordinate plus R: the scale of t_min and ties
  Disc base_cap_;      // centre C, normal +v
};

}  // namespace rt
