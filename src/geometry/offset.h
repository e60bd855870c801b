// The one rule for where a secondary ray (a shadow ray) starts, and the scale-relative t_min
// below which no shape reports a hit.
//
// A hit point computed in floating point lies off the true surface by an error that grows
// with the magnitude of the quantities it was computed from. A ray started exactly there can
// hit the same surface again at t ≈ 0 ("shadow acne"). Instead of a fixed epsilon we follow
// the idea of pbrt-v4's OffsetRayOrigin: bound the error of the hit point, then push the
// origin along the geometric normal by that bound, so the pushed point is certainly on the
// side of the surface the new ray leaves toward, at every scale.
//
// Error bounds, per shape, as a multiple of ε·m, m = the largest coordinate magnitude among
// the ray origin, t·|V| and the point (the `scale` below). Each stable quadric (sphere,
// ellipsoid, cylinder, cone, quadric: closest-approach shift, then one refinement step)
// places its point within a few ε·m of the surface: O + tV is three roundings of a t
// accurate to ~4ε, i.e. <= 8ε·m. Planes and triangles: t = (w·n)/(V·n) and O + tV, <= 8ε·m
// along n. Mesh triangles (Woop's test, pbrt's bound γ7 ≈ 7ε per coordinate), <= 8ε·m. The
// object-to-world transform adds, for a 4x4 affine map, about γ3 of |M||p| per coordinate,
// i.e. 4ε·m for the unit-scale transforms a scene uses. Every shape is thus within 16ε·m of
// its surface; kShapeErrorBound is that figure, and the offset takes a safety factor of 64
// over it (for the normal's own error at grazing angles and for compound transforms).
//
// Where we depart from pbrt for simplicity: pbrt carries a per-point, per-axis error box
// (pError) in every hit; our Hit has no such field, so one bound covering every shape is
// used, derived from the table above. It costs a few ulps of offset, never acne.
//
// t_min. No shape reports a hit with t < self_hit_t_min(ray, magnitude): the parameter
// of a distance kTMinRelative·m along V, m = the larger of |O| and the shape's coordinate
// magnitude. It is 4x the point error bound (so a ray that starts exactly on a surface does
// not rehit it at t ≈ 0 from rounding), and 16x smaller than the offset, so a shadow ray that
// starts offset off one surface still sees a touching neighbour (no light leaks through
// contacts).
#pragma once

#include <cmath>
#include <limits>

#include "math/interval.h"
#include "math/ray.h"
#include "math/vec3.h"

namespace rt {

inline constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
// The worst hit-point error of any shape, relative to the magnitude m (table above).
inline constexpr double kShapeErrorBound = 16.0 * kEpsilon;
// The push off the surface, relative to m: 64x the bound (1024 ε ≈ 2.3e-13).
inline constexpr double kOffsetRelative = 64.0 * kShapeErrorBound;
// The closest reportable hit, as a distance relative to m: 4x the bound (64 ε ≈ 1.4e-14).
inline constexpr double kTMinRelative = 4.0 * kShapeErrorBound;

// The origin for a ray leaving `p` on the side of the surface that `toward` points to;
// `normal` is the geometric normal at p (either orientation). `scale` is the magnitude of
// the quantities the hit was computed from (e.g. |ray origin| + t·|V|), at least |p|.
inline Point3 offset_ray_origin(const Point3& p, const Vec3& normal, const Vec3& toward,
                                double scale) {
  const double magnitude = nan_skipping_max(max_component(abs(p)), scale);
  // A floor keeps points at the origin from getting a zero offset.
  const double d =
      kOffsetRelative * nan_skipping_max(magnitude, std::numeric_limits<double>::min());
  const Vec3 n = dot(normal, toward) < 0.0 ? -normal : normal;
  return p + d * n;
}

// m = max(|O|, magnitude): the scale of t_min, of the on-surface band and of the rim slack.
// A shape computes it once per ray and passes it to the `_at` forms below.
inline double ray_magnitude(const Ray& ray, double magnitude) {
  return nan_skipping_max(max_component(abs(ray.origin)), magnitude);
}

// The smallest t a shape may report for `ray`: kTMinRelative·m / |V|, m = ray_magnitude().
// 0 for a zero direction.
inline double self_hit_t_min_at(const Ray& ray, double m) {
  const double v = max_component(abs(ray.direction));
  if (!(v > 0.0)) return 0.0;
  return kTMinRelative * m / v;
}

// The same, m = max(|O|, the shape's `magnitude`, its largest coordinate plus its size).
inline double self_hit_t_min(const Ray& ray, double magnitude) {
  return self_hit_t_min_at(ray, ray_magnitude(ray, magnitude));
}

// t_range with its lower end raised to self_hit_t_min_at(ray, m).
inline Interval clamp_t_min_at(Interval t_range, const Ray& ray, double m) {
  t_range.min = nan_skipping_max(t_range.min, self_hit_t_min_at(ray, m));
  return t_range;
}

// max(floor, |v.x|, |v.y|, |v.z|) for a floor that is not NaN, a NaN coordinate skipped (its
// comparison fails): the value of nan_skipping_max's chain, in max instructions with no
// branch. Which coordinate is largest changes from ray to ray, and a mispredicted branch
// costs more than the whole maximum. max_magnitude(O, magnitude) is ray_magnitude().
inline double max_magnitude(const Vec3& v, double floor) {
  const double x = std::fabs(v.x), y = std::fabs(v.y), z = std::fabs(v.z);
  double m = x > floor ? x : floor;
  m = y > m ? y : m;
  return z > m ? z : m;
}

// clamp_t_min_at(t_range, ray, m), the same interval bit for bit, without branches on the
// direction's coordinates: max_magnitude(V, 0) is 0 exactly when max_component(abs(V)) is 0
// or NaN, and equal to it otherwise.
inline Interval clamp_t_min_at_branchless(Interval t_range, const Ray& ray, double m) {
  const double v = max_magnitude(ray.direction, 0.0);
  const double t_min = v > 0.0 ? kTMinRelative * m / v : 0.0;
  t_range.min = nan_skipping_max(t_range.min, t_min);
  return t_range;
}

// t_range with its lower end raised to self_hit_t_min.
inline Interval clamp_t_min(Interval t_range, const Ray& ray, double magnitude) {
  return clamp_t_min_at(t_range, ray, ray_magnitude(ray, magnitude));
}

// Whether the ray's origin O lies on a quadric F = 0, up to rounding. `f_origin` is the
// computed F(O), `gradient_l1` is ||∇F(O)||₁ and `f_terms` the sum of the magnitudes of the
// terms F(O) was summed from. O is on the surface when |F(O)| is no more than a point moved
// by the shape error bound (kShapeErrorBound·m per coordinate, m as for self_hit_t_min) can
// make it, plus the rounding of F itself (8ε of its terms: a dot, a square, a difference).
// Such an origin is a point of the surface: one root of the ray's quadratic is t = 0, the
// origin itself (never a hit), and the other is -b/a. Shadow rays start 64x that bound off
// the surface along the normal (offset_ray_origin), so they never fall in this band.
// `m` is ray_magnitude().
inline bool origin_on_surface(double f_origin, double gradient_l1, double f_terms, double m) {
  return std::fabs(f_origin) <= kShapeErrorBound * m * gradient_l1 + 8.0 * kEpsilon * f_terms;
}

// A cheap necessary condition for origin_on_surface(), so that most rays skip forming ∇F(O)
// (and a quadric's F(O)): `f_estimate` is F(O) itself where it costs a dot product (sphere,
// ellipsoid, cylinder: |f|² - r², formed beside the closest approach's division), or F(O)
// rebuilt from values the closest-approach path has anyway (a quadric: a t_c² - b_c t_c +
// c_c, the quadratic about the closest approach at s = -t_c), and `size` is at least g²/12 and f_terms (up to the part of f_terms that m²
// bounds), g = ||∇F(O)||₁. Why it is safe: with 2 m x <= m² + x², x = g/(2√3), the band
// 16ε·m·g + 8ε·f_terms is at most 28ε (m² + size) + 8ε (m² + size) = 36ε (m² + size), and
// the estimate differs from the computed F(O) by a few ε·size of rounding. A band of
// 256ε (m² + size) thus holds every origin the exact test accepts, with room to spare, and
// rejects most others (every origin farther than ~256ε of the scale from the surface).
inline bool may_be_on_surface(double f_estimate, double size, double m) {
  return std::fabs(f_estimate) <= 256.0 * kEpsilon * (size + m * m);
}

// ||v||₁ = |x| + |y| + |z|, the gradient norm origin_on_surface() takes.
inline double norm_l1(const Vec3& v) { return std::fabs(v.x) + std::fabs(v.y) + std::fabs(v.z); }

// The rounding slack of the tests that bound a shape's parts (a cylinder's height range, a
// cap's disc): kTMinRelative·m, m = max(|O|, magnitude). A ray aimed at a rim must meet the
// side or the cap; testing each exactly would let rounding reject both (a crack), so both
// tests accept points this far past the exact edge.
inline double rim_slack_at(double m) { return kTMinRelative * m; }
inline double rim_slack(const Ray& ray, double magnitude) {
  return rim_slack_at(ray_magnitude(ray, magnitude));
}

// Whether two candidate t of one ray on one shape are the same point up to rounding: used to
// decide ties (a cylinder's or cone's rim, where side and cap meet) by a rule, not by the
// last bit, so every build (fma-contracted or not) picks the same part.
inline bool same_t(double t1, double t2, const Ray& ray, double magnitude) {
  const double tol = 16.0 * self_hit_t_min(ray, magnitude) +
                     64.0 * kEpsilon * nan_skipping_max(std::fabs(t1), std::fabs(t2));
  return std::fabs(t1 - t2) <= tol;
}

}  // namespace rt
