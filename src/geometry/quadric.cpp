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
// Scale. F and any positive multiple of it are the same surface with the same normals, so
// the coefficients are multiplied by the power of two that brings the largest to [1, 2):
// coefficients of 1e-300 (whose a·c underflows) or 1e300 (overflows) then give the unit
// quadric's hits, and ordinary ones the same results to the bit (a power of two scales
// without rounding). evaluate() and coefficients() keep the values as given.
//
// Rays from the surface. When F(O) is zero within its rounding (offset.h: origin_on_surface),
// the origin is a point of the quadric: the roots are 0 (the origin, never a hit) and -b/a
// with b = 2 V·∇F(O)/2, or none but 0 when a = 0.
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

// Q p, with Q the symmetric part [[A D F] [D B E] [F E C]]. Always inlined: the ray's
// quadratic calls it five times, and a call each costs more than its nine products.
[[gnu::always_inline]] inline Vec3 apply_q(const std::array<double, 10>& k, const Vec3& p) {
  return {k[0] * p.x + k[3] * p.y + k[5] * p.z,  //
          k[3] * p.x + k[1] * p.y + k[4] * p.z,  //
          k[5] * p.x + k[4] * p.y + k[2] * p.z};
}

// |Q| p, with |Q| the entries' magnitudes: the size of the terms Q p is summed from.
Vec3 apply_abs_q(const std::array<double, 10>& k, const Vec3& p) {
  std::array<double, 10> m{};
  for (int i = 0; i < 6; ++i) m[i] = std::fabs(k[i]);
  return apply_q(m, abs(p));
}

// g = (G, H, I).
Vec3 linear_part(const std::array<double, 10>& k) { return {k[6], k[7], k[8]}; }

// k times 2^-e, e = ⌊log2 max |k_i|⌋: the largest magnitude in [1, 2) (see Scale above).
std::array<double, 10> normalised(std::array<double, 10> k) {
  double largest = 0.0;
  for (double x : k) largest = std::fmax(largest, std::fabs(x));
  const int e = std::ilogb(largest);
  for (double& x : k) x = std::ldexp(x, -e);
  return k;
}

}  // namespace

Quadric::Quadric(const std::array<double, 10>& coefficients)
    : k_(coefficients), s_(normalised(coefficients)) {
  assert(std::any_of(k_.begin(), k_.begin() + 9, [](double x) { return x != 0.0; }) &&
         "a quadric needs a non-zero coefficient among A..I");
  centre_ = centre();
  g0_ = apply_q(s_, centre_) + linear_part(s_);
  f0_ = dot(centre_, apply_q(s_, centre_)) + 2.0 * dot(linear_part(s_), centre_) + s_[9];
  for (int i = 0; i < 6; ++i) q_max_ = std::fmax(q_max_, std::fabs(s_[i]));
  // ray_magnitude's scale; a NaN centre (never from centre()) would count as 0, as it skips.
  magnitude_ = max_component(abs(centre_));
  if (!(magnitude_ >= 0.0)) magnitude_ = 0.0;
  size0_ = 2.0 * norm_l1(g0_) * norm_l1(g0_) + std::fabs(f0_);
}

double Quadric::evaluate(const Point3& p) const {
  // F(P) = Pᵀ Q P + 2 g·P + J.
  return dot(p, apply_q(k_, p)) + 2.0 * dot(linear_part(k_), p) + k_[9];
}

// The nearest root in t_range, handed with u = P - P0 there to `report` (as in sphere.cpp:
// intersect() builds the Hit, hit_t() keeps t alone).
template <class Report>
auto Quadric::nearest(const Ray& ray, Interval t_range, Report report) const
    -> std::optional<decltype(report(0.0, Vec3{}))> {
  const Vec3& V = ray.direction;
  const double vv = dot(V, V);
  if (!(vv > 0.0)) return std::nullopt;
  const double m = max_magnitude(ray.origin, magnitude_);  // ray_magnitude(), branch-free
  t_range = clamp_t_min_at_branchless(t_range, ray, m);

  // About the reference point P0 = centre_, u = P - P0 and g' = Q P0 + g (zero at a true
  // centre): F(P) = uᵀ Q u + 2 g'·u + F(P0), ∇F/2 = Q u + g'. Forming F this way keeps the
  // digits that Pᵀ Q P + 2 g·P + J cancels away when the surface is far from the origin.
  // Q u is formed once per point and shared by F and the half slope b/2 = V·(Q u + g').
  const auto f_at = [&](const Vec3& u, const Vec3& qu) {
    return dot(u, qu) + 2.0 * dot(g0_, u) + f0_;
  };
  const auto half_b_at = [&](const Vec3& qu) { return dot(V, qu + g0_); };
  const double a = dot(V, apply_q(s_, V));
  const Vec3 u0 = ray.origin - centre_;

  // Shift the origin to the ray's closest approach to P0, t_c = -(O - P0)·V / V·V, so c is
  // formed from the smallest u on the ray; then a s² + b s + c = 0, t = t_c + s.
  const double t_c = -dot(u0, V) / vv;
  const Vec3 u_c = u0 + t_c * V;
  const Vec3 qu_c = apply_q(s_, u_c);
  const double half_b_c = half_b_at(qu_c), c_c = f_at(u_c, qu_c);

  // An origin on the quadric: the roots are 0 and -b/a; ∇F = 2 (Q u0 + g'). F(O) is first
  // rebuilt as a t_c² - b_c t_c + c_c (u0 = u_c - t_c V). With |Qij| < 2 (Scale), ||∇F||₁²/12
  // and the terms of F(O) are at most 80 |u0|² + size0_ (|u0|² formed from u0, not u_c).
  const double u0_u0 = dot(u0, u0);
  if (may_be_on_surface((a * t_c - 2.0 * half_b_c) * t_c + c_c, 80.0 * u0_u0 + size0_, m) &&
      origin_on_surface_at(u0, m)) [[unlikely]] {
    if (a == 0.0) return std::nullopt;
    const double t = -2.0 * half_b_at(apply_q(s_, u0)) / a;
    if (!t_range.contains(t)) return std::nullopt;
    return report(t, u0 + t * V);
  }
  const auto roots = solve_quadratic(a, 2.0 * half_b_c, c_c);
  if (!roots) return std::nullopt;

  // Sorted roots (a linear equation gives its root twice): the first in range is nearest.
  for (double s : {roots->t0, roots->t1}) {
    // One refinement step about the estimate u(s), where c = F(P(s)) is nearly zero; the
    // slope b is formed before c, so its reciprocal is taken while c is formed.
    const Vec3 u_s = u_c + s * V;
    const Vec3 qu_s = apply_q(s_, u_s);
    s += refinement_step_reciprocal(a, 2.0 * half_b_at(qu_s), f_at(u_s, qu_s), t_c + s);
    const double t = t_c + s;
    if (!t_range.contains(t)) continue;
    return report(t, u_c + s * V);
  }
  return std::nullopt;
}

std::optional<Hit> Quadric::intersect(const Ray& ray, Interval t_range) const {
  return nearest(ray, t_range, [&](double t, const Vec3& u) { return hit_at(ray, t, u); });
}

std::optional<double> Quadric::hit_t(const Ray& ray, Interval t_range) const {
  return nearest(ray, t_range, [](double t, const Vec3&) { return t; });
}

// Whether F(O) = 0 within rounding (offset.h), u0 = O - P0: F(O) = u0ᵀ Q u0 + 2 g'·u0 + F(P0).
// Most origins are far off the surface: an upper bound of the terms' size, |Q|max ||u0||₁²
// + 2 ||g'||∞ ||u0||₁ + |F(P0)|, rules them out before the terms are summed exactly.
bool Quadric::origin_on_surface_at(const Vec3& u0, double m) const {
  const Vec3 qu0 = apply_q(s_, u0);
  const double f_origin = dot(u0, qu0) + 2.0 * dot(g0_, u0) + f0_;
  const double gradient_l1 = 2.0 * norm_l1(qu0 + g0_);
  const double u1 = norm_l1(u0);
  const double bound = q_max_ * u1 * u1 + 2.0 * max_component(abs(g0_)) * u1 + std::fabs(f0_);
  if (!origin_on_surface(f_origin, gradient_l1, bound, m)) return false;
  const Vec3 abs_u0 = abs(u0);
  const double terms =
      dot(abs_u0, apply_abs_q(s_, u0)) + 2.0 * dot(abs(g0_), abs_u0) + std::fabs(f0_);
  return origin_on_surface(f_origin, gradient_l1, terms, m);
}

// The hit at t, where u = P(t) - P0; ∇F/2 = Q u + g', and at a singular point the normal
// faces the ray instead.
Hit Quadric::hit_at(const Ray& ray, double t, const Vec3& u) const {
  const Vec3 gradient = apply_q(s_, u) + g0_;
  const Vec3 n = length_squared(gradient) > 0.0 ? normalize(gradient) : -normalize(ray.direction);
  return Hit{.t = t, .point = ray.at(t), .normal = n, .shading_normal = n, .face = 0};
}

// The working: the coefficients A..J as given, the handout's a, b, c about the ray origin
// and their schoolbook roots (a linear equation when a = 0), then ∇F at the accepted root.
Working Quadric::working(const Ray& ray, Interval t_range) const {
  Working w;
  w.equation =
      "F(P) = Ax^2 + By^2 + Cz^2 + 2Dxy + 2Eyz + 2Fxz + 2Gx + 2Hy + 2Iz + J = 0;  "
      "a = V^T Q V,  b = 2 V.(Q O + g),  c = F(O),  Q = [A D F; D B E; F E C],  g = (G, H, I);  "
      "n = grad F / |grad F|,  grad F = 2 (Q P + g)";
  static constexpr const char* kNames[10] = {"A", "B", "C", "D", "E", "F", "G", "H", "I", "J"};
  for (int i = 0; i < 10; ++i) w.term(kNames[i], k_[i]);
  const Vec3& V = ray.direction;
  const double a = dot(V, apply_q(k_, V));
  const double b = 2.0 * dot(V, apply_q(k_, ray.origin) + linear_part(k_));
  const double c = evaluate(ray.origin);
  const TextbookRoots r = textbook_roots(a, b, c);
  w.term("a", a);
  w.term("b", b);
  w.term("c", c);
  w.term("discriminant", r.delta);
  if (!r.real) {
    w.note = a == 0.0 ? "a = b = 0: the ray misses the quadric or lies in it"
                      : "discriminant < 0: the ray misses the quadric";
    return w;
  }
  t_range = clamp_t_min(t_range, ray, max_component(abs(centre_)));
  if (a == 0.0) {
    w.offer("t (linear, -c/b)", r.t1, t_range, "");
  } else {
    // a < 0 orders the schoolbook roots the other way: offer the smaller first.
    w.offer("t1", std::fmin(r.t1, r.t2), t_range, "");
    w.offer("t2", std::fmax(r.t1, r.t2), t_range, "");
  }
  for (const WorkingRoot& root : w.roots) {
    if (!root.accepted) continue;
    const Vec3 grad = 2.0 * (apply_q(k_, ray.at(root.t)) + linear_part(k_));
    w.term("grad F(P).x", grad.x);
    w.term("grad F(P).y", grad.y);
    w.term("grad F(P).z", grad.z);
  }
  return w;
}

// n = ∇F / ||∇F||, ∇F = 2 (Q P + g); zero at a singular point, where no normal exists.
Vec3 Quadric::normal(const Point3& p) const {
  const Vec3 gradient = apply_q(s_, p) + linear_part(s_);
  if (!(length_squared(gradient) > 0.0)) return {};
  return normalize(gradient);
}

// The centre is where ∇F = 0: Q P + g = 0, P = -Q⁻¹ g, when Q is invertible (ellipsoids,
// hyperboloids, double cones). Paraboloids, cylinders and planes have no single centre (Q is
// singular); then the origin of the quadric's frame is used, which is where a quadric
// written around its own vertex or axis turns about naturally.
Point3 Quadric::centre() const {
  const Mat3 q =
      Mat3::from_rows({s_[0], s_[3], s_[5]}, {s_[3], s_[1], s_[4]}, {s_[5], s_[4], s_[2]});
  // Singular, relative to the size of the entries: |det Q| <= 1e-12 · max|Qij|³.
  double largest = 0.0;
  for (int i = 0; i < 6; ++i) largest = std::max(largest, std::fabs(s_[i]));
  const double det = q.determinant();
  if (!(std::fabs(det) > 1e-12 * largest * largest * largest)) return {};
  return -(q.inverse() * linear_part(s_));
}

}  // namespace rt
