// Sphere with centre C and radius r (the handout's "esfera").
//
// Derivation. Points of the sphere satisfy |P - C|² = r². Substitute the ray P(t) = O + tV
// and write f = O - C (the handout's w):
//     (V·V) t² + 2 (f·V) t + (f·f - r²) = 0,
//     a = V·V,   b = 2 f·V,   c = f·f - r²,   Δ = b² - 4ac.
// No hit when Δ < 0; otherwise t = (-b ± sqrt(Δ)) / 2a, and the nearer root in range wins.
//
// Departure for robustness (Ray Tracing Gems, ch. 7). When the sphere is far away or small
// next to |f|, b² and 4ac agree in almost every digit and Δ = b² - 4ac keeps none of them:
// c = f·f - r² has already lost r² once |f|² > r²/ε. The same Δ can be written with the
// part of f perpendicular to the ray, l, which is computed from f directly and so keeps its
// precision:
//     b' = -f·V,   t_c = b'/a,   l = f + t_c V = f - ((f·V)/a) V,
//     Δ = 4 (b'² - a c) = 4a (r² - l·l).
// t_c is the foot of the perpendicular from C to the ray's line. Writing t = t_c + s moves
// the origin there, where the quadratic becomes
//     a s² + 2 (l·V) s + (l·l - r²) = 0,
// with b = 2 l·V zero up to rounding, and Δ/4 = a (r² - l·l) = a r² - |f × V|² (Lagrange's
// identity a l·l = a f·f - (f·V)²), which the cross product gives as accurately as l does but
// without waiting for t_c's division. The roots are then s = ∓sqrt(Δ/4) / a, each refined once
// about its own point l + sV (which accounts for the rounding of l·V), the far one only when
// the near one is out of range. The code is sphere_root.h, shared with the ellipsoid: one
// square root, and divisions (t_c, 1/a, the refinement's 1/(l·V + s a)) that all run beside
// it or beside the residual rather than after them; the refinement's Newton step is kept
// under a proven bound and re-taken by refinement_step otherwise (grazing rays).
//
// Rays from the surface. When the origin lies on the sphere (c = f·f - r² within its
// rounding, offset.h: origin_on_surface), one root is t = 0, the origin itself, and the
// shift above would bury it in the noise of l·l - r² (a tangent ray "hit" at ~1e-11, a
// grazing one's far root lost). Then c = 0 is taken as exact: the roots are 0 (never a hit)
// and -b/a = 2 t_c, the chord's other end, since the foot of the perpendicular halves it.
//
// Choices. A tangent ray (l·l = r², a double root) counts as a hit. A ray from inside has
// its near root behind it and hits the far side. The normal at the hit is computed from
// P - C = l + sV, not from P, so it stays accurate when P is far from the origin.
#include "geometry/sphere.h"

#include <cassert>

#include "geometry/offset.h"
#include "geometry/sphere_root.h"

namespace rt {

Sphere::Sphere(const Point3& centre, double radius)
    : centre_(centre), radius_(radius), magnitude_(max_component(abs(centre)) + radius) {
  assert(radius > 0.0 && "a sphere needs a positive radius");
}

// The nearest root in t_range, handed with P - C there (unnormalised) to `report`, whose
// answer is returned: intersect() builds the Hit from the two, hit_t() keeps t alone, so
// both take every root from the same arithmetic.
template <class Report>
auto Sphere::nearest(const Ray& ray, Interval t_range, Report report) const
    -> std::optional<decltype(report(0.0, Vec3{}))> {
  const Vec3& V = ray.direction;
  const double a = dot(V, V);
  if (!(a > 0.0)) return std::nullopt;  // no direction: nothing is hit
  const double m = max_magnitude(ray.origin, magnitude_);  // ray_magnitude(), branch-free
  t_range = clamp_t_min_at_branchless(t_range, ray, m);
  const double r2 = radius_ * radius_;

  // An origin on the sphere: the roots are 0 (the origin) and 2 t_c, t_c = -(f·V)/a; ∇F = 2f.
  // F(O) = f·f - r² needs no t_c, so the cheap band runs first, and ||∇F||₁ only inside it.
  const Vec3 f = ray.origin - centre_;
  const double f_f = dot(f, f);
  if (may_be_on_surface(f_f - r2, f_f + r2, m)) [[unlikely]] {
    if (origin_on_surface(f_f - r2, 2.0 * norm_l1(f), f_f + r2, m)) {
      const double t = 2.0 * (-dot(f, V) / a);
      if (!t_range.contains(t)) return std::nullopt;
      return report(t, f + t * V);
    }
  }
  // Otherwise the stable roots about the closest approach, refined once (sphere_root.h).
  return nearest_on_sphere(f, V, a, r2, t_range, report);
}

std::optional<Hit> Sphere::intersect(const Ray& ray, Interval t_range) const {
  return nearest(ray, t_range, [&ray](double t, const Vec3& radial) {
    const Vec3 n = normalize(radial);  // (P - C) / r
    return Hit{.t = t, .point = ray.at(t), .normal = n, .shading_normal = n, .face = 0};
  });
}

std::optional<double> Sphere::hit_t(const Ray& ray, Interval t_range) const {
  return nearest(ray, t_range, [](double t, const Vec3&) { return t; });
}

bool Sphere::occluded(const Ray& ray, Interval t_range) const {
  return nearest(ray, t_range, [](double t, const Vec3&) { return t; }).has_value();
}

// No structure of its own: the counted queries are the plain ones.
std::optional<Hit> Sphere::intersect_counted(const Ray& ray, Interval t_range, BvhStats*) const {
  return intersect(ray, t_range);
}

bool Sphere::occluded_counted(const Ray& ray, Interval t_range, BvhStats*) const {
  return occluded(ray, t_range);
}

// The working: the handout's a, b, c about the ray origin and its schoolbook roots, then the
// stable form's terms (t_c, l.l and its discriminant 4a (r^2 - l.l)) for comparison.
Working Sphere::working(const Ray& ray, Interval t_range) const {
  Working w;
  w.equation = "a t^2 + b t + c = 0;  f = O - C,  a = V.V,  b = 2 f.V,  c = f.f - r^2";
  const Vec3& V = ray.direction;
  const Vec3 f = ray.origin - centre_;
  const double a = dot(V, V), b = 2.0 * dot(f, V), c = dot(f, f) - radius_ * radius_;
  const TextbookRoots r = textbook_roots(a, b, c);
  w.term("a", a);
  w.term("b", b);
  w.term("c", c);
  w.term("discriminant", r.delta);
  if (a > 0.0) {
    // The stable form: the foot of the perpendicular t_c and l = f + t_c V.
    const double t_c = -dot(f, V) / a;
    const Vec3 l = f + t_c * V;
    w.term("t_c", t_c);
    w.term("l.l", dot(l, l));
    w.term("stable discriminant 4a(r^2 - l.l)", 4.0 * a * (radius_ * radius_ - dot(l, l)));
  }
  if (!r.real) {
    w.note = "discriminant < 0: the ray misses the sphere";
    return w;
  }
  t_range = clamp_t_min(t_range, ray, max_component(abs(centre_)) + radius_);
  w.offer("t1", r.t1, t_range, "");
  w.offer("t2", r.t2, t_range, "");
  return w;
}

// n = (P - C) / ||P - C||: outward, and exactly unit even when P is slightly off the surface.
Vec3 Sphere::normal(const Point3& p) const { return normalize(p - centre_); }

// C ± r on every axis.
Aabb Sphere::bounds() const {
  const Vec3 r{radius_, radius_, radius_};
  return {centre_ - r, centre_ + r};
}

}  // namespace rt
