// Disc: the plane crossing t = (C - O)·n / (V·n), then |M q| <= R + slack (see disc.h).
#include "geometry/disc.h"

namespace rt {

std::optional<double> Disc::intersect(const Ray& ray, double slack) const {
  const double v_n = dot(ray.direction, normal);
  if (v_n == 0.0) return std::nullopt;  // Parallel to the plane.
  const Vec3 oc = ray.origin - centre;
  const double t = -dot(oc, normal) / v_n;
  // q = P(t) - C, and its part in the plane, M q = q - (q·n) n.
  const Vec3 q = oc + t * ray.direction;
  const Vec3 in_plane = q - dot(q, normal) * normal;
  const double reach = radius + slack;
  if (!(dot(in_plane, in_plane) <= reach * reach)) return std::nullopt;
  return t;
}

}  // namespace rt
