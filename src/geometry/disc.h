// Disc: a flat round part of a shape (a cylinder's caps, a cone's base), with centre C, unit
// normal n and radius R.
//
// Derivation. The disc's plane is (P - C)·n = 0; with P(t) = O + tV,
//     t = (C - O)·n / (V·n).
// The point is on the disc when its distance from the centre, measured in the plane, is at
// most R (the rim included): with q = P(t) - C = (O - C) + tV,
//     |M q|² <= R²,   M = I - n nᵀ,
// M removing the part of q along n that rounding leaves there.
//
// Hard cases. V·n = 0: the ray is parallel to the plane and never crosses it; if it lies in
// the plane it touches a whole chord, with no nearest point, and no hit is reported either.
// A ray through the centre has q = 0. The side of the plane does not matter: n and -n give
// the same t.
//
// Departure for robustness: a shape whose side meets the disc along the rim passes a
// `slack`, accepted past the rim (|M q| <= R + slack), so that rounding cannot reject a ray
// aimed at the rim by both the side and the disc (a crack); see offset.h, rim_slack.
#pragma once

#include <optional>

#include "math/ray.h"
#include "math/vec3.h"

namespace rt {

struct Disc {
  Point3 centre;  // C
  Vec3 normal;    // n, unit: the outward normal of the part
  double radius;  // R

  // The t where the ray crosses the disc's plane within R + slack of the centre, or nothing
  // (for any t: keeping it in a range is the caller's job). Inline: it runs once per cap
  // and ray, next to the side's test.
  std::optional<double> intersect(const Ray& ray, double slack = 0.0) const {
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
};

}  // namespace rt
