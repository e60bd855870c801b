// Ellipsoid with centre C and radii (a, b, c) (the handout's "equação paramétrica" example).
//
// Derivation. The implicit equation is
//     F(x, y, z) = ((x-Cx)/a)² + ((y-Cy)/b)² + ((z-Cz)/c)² - 1 = 0.
// Dividing every coordinate by its radius about the centre, u = (P - C) ⊘ (a, b, c) (⊘ is the
// component-wise quotient), maps the ellipsoid onto the unit sphere |u| = 1. The ray maps to
//     u(t) = O' + t V',   O' = (O - C) ⊘ (a, b, c),   V' = V ⊘ (a, b, c),
// and because the map is affine, t is the same in both frames. Substituting gives the
// sphere's quadratic with r = 1:
//     (V'·V') t² + 2 (O'·V') t + (O'·O' - 1) = 0,
// which is solved exactly as in sphere.cpp, by the same code (sphere_root.h: move the origin
// to the foot of the perpendicular, t_c = -(O'·V')/(V'·V'), l = O' + t_c V', t = t_c + s,
// s = ∓sqrt((V'·V') - |O' × V'|²) / (V'·V'), refined once).
//
// Scale. The radii are divided by ρ, the power of two nearest below the largest radius,
// and the unit sphere becomes the sphere of radius ρ: every quantity then keeps the size of
// the ray's own (a ~ V·V, c ~ |O - C|²), so radii of 1e-200 or 1e200 neither underflow nor
// overflow, and for ordinary radii every result is the same to the bit (a power of two
// scales without rounding).
//
// Rays from the surface, as in sphere.cpp: an origin on the ellipsoid (o·o - ρ² within its
// rounding) has the roots 0 (the origin, never a hit) and 2 t_c, the chord's other end.
//
// Normal. n = ∇F / ||∇F||, ∇F = 2 ((x-Cx)/a², (y-Cy)/b², (z-Cz)/c²) = 2 u ⊘ (a, b, c), so
// in terms of the unit-sphere point u the normal is normalize(u ⊘ (a, b, c)). It points
// outward (toward F > 0).
#include "geometry/ellipsoid.h"

#include <cassert>
#include <cmath>

#include "geometry/offset.h"
#include "geometry/sphere_root.h"

namespace rt {
namespace {

// The component-wise quotient v ⊘ r.
Vec3 divide(const Vec3& v, const Vec3& r) { return {v.x / r.x, v.y / r.y, v.z / r.z}; }

}  // namespace

Ellipsoid::Ellipsoid(const Point3& centre, const Vec3& radii) : centre_(centre), radii_(radii) {
  assert(radii.x > 0.0 && radii.y > 0.0 && radii.z > 0.0 && "radii must be positive");
  // ρ = 2^e, e = ⌊log2 max radius⌋; radii / ρ is exact.
  const int e = std::ilogb(max_component(radii));
  shape_ = {std::ldexp(radii.x, -e), std::ldexp(radii.y, -e), std::ldexp(radii.z, -e)};
  rho2_ = std::ldexp(1.0, 2 * e);
  const double s_min = std::fmin(shape_.x, std::fmin(shape_.y, shape_.z));
  gradient_scale_ = 4.0 / (s_min * s_min);
  magnitude_ = max_component(abs(centre)) + max_component(radii);
}

// The nearest root in t_range, handed with the hit u on the sphere of radius ρ to `report`
// (as in sphere.cpp: intersect() builds the Hit, hit_t() keeps t alone).
template <class Report>
auto Ellipsoid::nearest(const Ray& ray, Interval t_range, Report report) const
    -> std::optional<decltype(report(0.0, Vec3{}))> {
  // The ray in the frame of the sphere of radius ρ: O' = (O - C) ⊘ (radii/ρ), V' = V ⊘
  // (radii/ρ); t is unchanged.
  const Vec3 o = divide(ray.origin - centre_, shape_);
  const Vec3 v = divide(ray.direction, shape_);
  const double a = dot(v, v);
  if (!(a > 0.0)) return std::nullopt;
  const double m = max_magnitude(ray.origin, magnitude_);  // ray_magnitude(), branch-free
  t_range = clamp_t_min_at_branchless(t_range, ray, m);

  // An origin on the surface: the roots are 0 and 2 t_c, t_c = -(O'·V')/a; ∇F = 2 O' ⊘
  // (radii/ρ). F(O) = O'·O' - ρ² needs no t_c; ||∇F||₁²/12 <= 4 |O'|² / min(radii/ρ)², and
  // |O'|² + ρ² <= that plus m².
  const double o_o = dot(o, o);
  if (may_be_on_surface(o_o - rho2_, o_o * gradient_scale_, m)) [[unlikely]] {
    if (origin_on_surface(o_o - rho2_, 2.0 * norm_l1(divide(o, shape_)), o_o + rho2_, m)) {
      const double t = 2.0 * (-dot(o, v) / a);
      if (!t_range.contains(t)) return std::nullopt;
      return report(t, o + t * v);
    }
  }
  // Otherwise the sphere's stable roots with r = ρ (sphere_root.h); u = l + sV' is the hit
  // on the sphere of radius ρ.
  return nearest_on_sphere(o, v, a, rho2_, t_range, report);
}

std::optional<Hit> Ellipsoid::intersect(const Ray& ray, Interval t_range) const {
  return nearest(ray, t_range, [&](double t, const Vec3& u) {
    const Vec3 n = normalize(divide(u, shape_));  // ∇F ∝ u ⊘ radii
    return Hit{.t = t, .point = ray.at(t), .normal = n, .shading_normal = n, .face = 0};
  });
}

std::optional<double> Ellipsoid::hit_t(const Ray& ray, Interval t_range) const {
  return nearest(ray, t_range, [](double t, const Vec3&) { return t; });
}

// The working: the radii, the implicit form's a, b, c about the ray origin in the unit-sphere
// frame and its schoolbook roots, then ∇F at the accepted root (the radii are written r_x,
// r_y, r_z here, so that a, b, c name the quadratic's coefficients alone).
Working Ellipsoid::working(const Ray& ray, Interval t_range) const {
  Working w;
  w.equation =
      "F(P) = ((x-Cx)/r_x)^2 + ((y-Cy)/r_y)^2 + ((z-Cz)/r_z)^2 - 1 = 0;  "
      "O' = (O - C) / r,  V' = V / r  (per axis);  "
      "a = V'.V',  b = 2 O'.V',  c = O'.O' - 1;  "
      "n = grad F / |grad F|,  grad F = 2 ((x-Cx)/r_x^2, (y-Cy)/r_y^2, (z-Cz)/r_z^2)";
  const Vec3 o = divide(ray.origin - centre_, radii_);
  const Vec3 v = divide(ray.direction, radii_);
  const double a = dot(v, v), b = 2.0 * dot(o, v), c = dot(o, o) - 1.0;
  const TextbookRoots r = textbook_roots(a, b, c);
  w.term("r_x", radii_.x);
  w.term("r_y", radii_.y);
  w.term("r_z", radii_.z);
  w.term("a", a);
  w.term("b", b);
  w.term("c", c);
  w.term("discriminant", r.delta);
  if (!(a > 0.0) || !r.real) {
    w.note = "discriminant < 0: the ray misses the ellipsoid";
    return w;
  }
  t_range = clamp_t_min(t_range, ray, max_component(abs(centre_)) + max_component(radii_));
  w.offer("t1", r.t1, t_range, "");
  w.offer("t2", r.t2, t_range, "");
  for (const WorkingRoot& root : w.roots) {
    if (!root.accepted) continue;
    // grad F at P(t) = O + t V, from (P - C) / r^2 per axis.
    const Vec3 grad = 2.0 * divide(divide(ray.at(root.t) - centre_, radii_), radii_);
    w.term("grad F(P).x", grad.x);
    w.term("grad F(P).y", grad.y);
    w.term("grad F(P).z", grad.z);
  }
  return w;
}

// n = ∇F / ||∇F||, ∇F ∝ ((x-Cx)/a², (y-Cy)/b², (z-Cz)/c²).
Vec3 Ellipsoid::normal(const Point3& p) const {
  return normalize(divide(divide(p - centre_, shape_), shape_));
}

// The ellipsoid's extreme points along each axis are C ± the radius on that axis.
Aabb Ellipsoid::bounds() const { return {centre_ - radii_, centre_ + radii_}; }

}  // namespace rt
