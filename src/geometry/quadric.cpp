// General quadric F(x,y,z) = Ax² + By² + Cz² + 2Dxy + 2Eyz + 2Fxz + 2Gx + 2Hy + 2Iz + J = 0
// (the handout's "equação paramétrica": substitute P(t), collect, solve).
//
// Derivation. In matrix form, with the symmetric 3x3 part Q and the linear part g,
//         [ A D F ]
//     Q = [ D B E ],   g = (G, H, I),   F(P) = Pᵀ Q P + 2 g·P + J.
//         [ F E C ]
// Substitute P(t) = O + tV; since Q is symmetric, Oᵀ Q V = Vᵀ Q O, and
//     F(O + tV) = (Vᵀ Q V) t² + 2 (Vᵀ (Q O + g)) t + F(O),
// so
//     a = Vᵀ Q V,   b = 2 V·(Q O + g),   c = F(O),   a t² + b t + c = 0,
// solved by solve_quadratic. When a = 0 (a plane, a paraboloid along its axis, a ray along
// an asymptote of a hyperboloid) the equation is linear and solve_quadratic returns
// t = -c/b; when a = b = 0 the ray misses, or lies in the surface, where no single nearest
// point exists: both are reported as no hit.
//
// Normal. ∇F = 2 (Q P + g), so n = (Q P + g) / ||Q P + g||, pointing toward F > 0 (outward
// for an ellipsoid written with J < 0). At a singular point (∇F = 0, e.g. the apex of
// x² + y² - z² = 0) there is no normal; intersect() then reports -V/|V|, facing the ray, so
// shading stays finite, and normal() reports the zero vector.
//
// Precision. c = F(O) cancels when the surface is far from O; issue 5 refines that.
#include "geometry/quadric.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "math/mat3.h"
#include "math/quadratic.h"

namespace rt {
namespace {

// Q p, with Q the symmetric part [[A D F] [D B E] [F E C]].
Vec3 apply_q(const std::array<double, 10>& k, const Vec3& p) {
  return {k[0] * p.x + k[3] * p.y + k[5] * p.z,  //
          k[3] * p.x + k[1] * p.y + k[4] * p.z,  //
          k[5] * p.x + k[4] * p.y + k[2] * p.z};
}

// g = (G, H, I).
Vec3 linear_part(const std::array<double, 10>& k) { return {k[6], k[7], k[8]}; }

}  // namespace

Quadric::Quadric(const std::array<double, 10>& coefficients) : k_(coefficients) {
  assert(std::any_of(k_.begin(), k_.begin() + 9, [](double x) { return x != 0.0; }) &&
         "a quadric needs a non-zero coefficient among A..I");
}

double Quadric::evaluate(const Point3& p) const {
  // F(P) = Pᵀ Q P + 2 g·P + J.
  return dot(p, apply_q(k_, p)) + 2.0 * dot(linear_part(k_), p) + k_[9];
}

std::optional<Hit> Quadric::intersect(const Ray& ray, Interval t_range) const {
  const Vec3& V = ray.direction;
  const Point3& O = ray.origin;

  // a = Vᵀ Q V, b = 2 V·(Q O + g), c = F(O).
  const double a = dot(V, apply_q(k_, V));
  const double b = 2.0 * dot(V, apply_q(k_, O) + linear_part(k_));
  const double c = evaluate(O);
  const auto roots = solve_quadratic(a, b, c);
  if (!roots) return std::nullopt;

  // Sorted roots (a linear equation gives its root twice): the first in range is nearest.
  for (const double t : {roots->t0, roots->t1}) {
    if (!t_range.contains(t)) continue;
    const Point3 p = ray.at(t);
    // ∇F/2 = Q P + g; at a singular point, face the ray instead.
    const Vec3 gradient = apply_q(k_, p) + linear_part(k_);
    const Vec3 n = length_squared(gradient) > 0.0 ? normalize(gradient) : -normalize(V);
    return Hit{.t = t, .point = p, .normal = n, .shading_normal = n, .face = 0};
  }
  return std::nullopt;
}

// n = ∇F / ||∇F||, ∇F = 2 (Q P + g); zero at a singular point, where no normal exists.
Vec3 Quadric::normal(const Point3& p) const {
  const Vec3 gradient = apply_q(k_, p) + linear_part(k_);
  if (!(length_squared(gradient) > 0.0)) return {};
  return normalize(gradient);
}

// The centre is where ∇F = 0: Q P + g = 0, P = -Q⁻¹ g, when Q is invertible (ellipsoids,
// hyperboloids, double cones). Paraboloids, cylinders and planes have no single centre (Q is
// singular); then the origin of the quadric's frame is used, which is where a quadric
// written around its own vertex or axis turns about naturally.
Point3 Quadric::centre() const {
  const Mat3 q = Mat3::from_rows({k_[0], k_[3], k_[5]}, {k_[3], k_[1], k_[4]},
                                 {k_[5], k_[4], k_[2]});
  // Singular, relative to the size of the entries: |det Q| <= 1e-12 · max|Qij|³.
  double largest = 0.0;
  for (int i = 0; i < 6; ++i) largest = std::max(largest, std::fabs(k_[i]));
  const double det = q.determinant();
  if (!(std::fabs(det) > 1e-12 * largest * largest * largest)) return {};
  return -(q.inverse() * linear_part(k_));
}

}  // namespace rt
