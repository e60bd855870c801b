// The one rule for where a secondary ray (a shadow ray) starts.
//
// A hit point computed in floating point lies off the true surface by an error that grows
// with the magnitude of its coordinates. A ray started exactly there can hit the same
// surface again at t ≈ 0 ("shadow acne"). Instead of a fixed epsilon, push the origin
// along the geometric normal by a bound proportional to the largest coordinate magnitude
// (the idea of pbrt-v4's OffsetRayOrigin): the offset scales with the scene, so a scene
// scaled by 1e-4 or 1e6 behaves the same.
#pragma once

#include <cmath>
#include <limits>

#include "math/vec3.h"

namespace rt {

// Relative size of the push, in units of the largest |coordinate| of the point (and of
// the scene's scale through `scale`, the magnitude of the values that produced it).
inline constexpr double kOffsetRelative = 1024.0 * std::numeric_limits<double>::epsilon();

// The origin for a ray leaving `p` on the side of the surface that `toward` points to;
// `normal` is the geometric normal at p (either orientation). `scale` is the magnitude of
// the quantities the hit was computed from (e.g. |ray origin| + t·|V|), at least |p|.
inline Point3 offset_ray_origin(const Point3& p, const Vec3& normal, const Vec3& toward,
                                double scale) {
  const double magnitude = std::fmax(max_component(abs(p)), scale);
  // A floor keeps points at the origin from getting a zero offset.
  const double d = kOffsetRelative * std::fmax(magnitude, std::numeric_limits<double>::min());
  const Vec3 n = dot(normal, toward) < 0.0 ? -normal : normal;
  return p + d * n;
}

}  // namespace rt
