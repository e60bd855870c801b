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
//
// Rays from the disc. A ray whose origin lies in the disc's plane, F(O) = (O - C)·n = 0 up to
// rounding (offset.h: origin_on_surface, with ∇F = n), crosses the plane only at its origin,
// which is never a hit. Without this rule the rounding of (O - C)·n, divided by a small V·n,
// put that crossing at t ≈ ε|O - C| / (V·n): past t_min for a ray leaving a cap at a
// shallow angle, a hit at the ray's own origin.
#pragma once

#include <cmath>
#include <optional>

#include "geometry/offset.h"
#include "math/ray.h"
#include "math/vec3.h"

namespace rt {

struct Disc {
  Point3 centre;  // C
  Vec3 normal;    // n, unit: the outward normal of the part
  double radius;  // R

  // The t where the ray crosses the disc's plane within R + slack of the centre, or nothing
  // (for any t: keeping it in a range is the caller's job); nothing when the origin lies in
  // the plane. `m` is the scale of that test (offset.h: ray_magnitude). Inline: it runs once
  // per cap and ray, next to the side's test.
  std::optional<double> intersect(const Ray& ray, double slack = 0.0, double m = 0.0) const {
    const double v_n = dot(ray.direction, normal);
    if (v_n == 0.0) return std::nullopt;  // Parallel to the plane.
    const Vec3 oc = ray.origin - centre;
    const double f_origin = dot(oc, normal);
    // F(O) = (O - C)·n, summed from |oc_i n_i| <= |oc_i|: an origin in the plane.
    if (origin_on_surface(f_origin, norm_l1(normal), norm_l1(oc), m)) return std::nullopt;
    const double t = -f_origin / v_n;
    // q = P(t) - C, and its part in the plane, M q = q - (q·n) n.
    const Vec3 q = oc + t * ray.direction;
    const Vec3 in_plane = q - dot(q, normal) * normal;
    const double reach = radius + slack;
    if (!(dot(in_plane, in_plane) <= reach * reach)) return std::nullopt;
    return t;
  }
};

}  // namespace rt
