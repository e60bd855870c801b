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
// Departure for robustness. c = F(O) cancels when the surface is far from O (t off by 1e-5
// at 1e6, wrong at 1e8). We form a, b, c about the ray's closest approach to the quadric's
// centre (F written about the centre), then refine each root once from its estimate.
#include "geometry/quadric.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "geometry/offset.h"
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
  centre_ = centre();
  g0_ = apply_q(k_, centre_) + linear_part(k_);
  f0_ = evaluate(centre_);
}

double Quadric::evaluate(const Point3& p) const {
  // F(P) = Pᵀ Q P + 2 g·P + J.
  return dot(p, apply_q(k_, p)) + 2.0 * dot(linear_part(k_), p) + k_[9];
}

std::optional<Hit> Quadric::intersect(const Ray& ray, Interval t_range) const {
  const Vec3& V = ray.direction;
  const double vv = dot(V, V);
  if (!(vv > 0.0)) return std::nullopt;
  t_range = clamp_t_min(t_range, ray, max_component(abs(centre_)));

  // About the reference point P0 = centre_, u = P - P0 and g' = Q P0 + g (zero at a true
  // centre): F(P) = uᵀ Q u + 2 g'·u + F(P0), ∇F/2 = Q u + g'. Forming F this way keeps the
  // digits that Pᵀ Q P + 2 g·P + J cancels away when the surface is far from the origin.
  const auto f_at = [&](const Vec3& u) { return dot(u, apply_q(k_, u)) + 2.0 * dot(g0_, u) + f0_; };
  const auto half_b_at = [&](const Vec3& u) { return dot(V, apply_q(k_, u) + g0_); };

  // Shift the origin to the ray's closest approach to P0, t_c = -(O - P0)·V / V·V, so c is
  // formed from the smallest u on the ray; then a s² + b s + c = 0, t = t_c + s.
  const Vec3 u0 = ray.origin - centre_;
  const double t_c = -dot(u0, V) / vv;
  const Vec3 u_c = u0 + t_c * V;
  const double a = dot(V, apply_q(k_, V));
  const auto roots = solve_quadratic(a, 2.0 * half_b_at(u_c), f_at(u_c));
  if (!roots) return std::nullopt;

  // Sorted roots (a linear equation gives its root twice): the first in range is nearest.
  for (double s : {roots->t0, roots->t1}) {
    // One refinement step about the estimate u(s), where c = F(P(s)) is nearly zero.
    const Vec3 u_s = u_c + s * V;
    s += root_nearest_zero(a, 2.0 * half_b_at(u_s), f_at(u_s));
    const double t = t_c + s;
    if (!t_range.contains(t)) continue;
    const Vec3 u = u_c + s * V;
    // ∇F/2 = Q u + g'; at a singular point, face the ray instead.
    const Vec3 gradient = apply_q(k_, u) + g0_;
    const Vec3 n = length_squared(gradient) > 0.0 ? normalize(gradient) : -normalize(V);
    return Hit{.t = t, .point = ray.at(t), .normal = n, .shading_normal = n, .face = 0};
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
