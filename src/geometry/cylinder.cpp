// Finite cylinder: base centre B, top centre T, radius R, axis d = (T - B)/||T - B||, height
// H = ||T - B|| (the handout's "cilindro").
//
// Derivation (side). With U = P(t) - B, the part of U orthogonal to the axis is
//     w = U - (U·d) d = M U,   M = I - d dᵀ,
// and the side is w·w = R². With P(t) = O + tV, U = (O - B) + tV and M U = M(O-B) + t MV:
//     (MV·MV) t² + 2 (M(O-B)·MV) t + (M(O-B)·M(O-B) - R²) = 0,
//     α = (MV)·(MV),   β = 2 (M(O-B))·(MV),   γ = (M(O-B))·(M(O-B)) - R².
// Δ = β² - 4αγ: Δ < 0 no hit, Δ = 0 tangent (a hit), Δ > 0 two points. A side hit counts
// only when its height h = (P - B)·d = (O-B)·d + t (V·d) satisfies 0 <= h <= H.
//
// Departure for robustness: this is the sphere's equation in the plane orthogonal to d, so
// it gets the sphere's cure (sphere.cpp). Far from the axis γ cancels; moving the origin to
// the ray's closest approach to the axis, t_c = -(M(O-B)·MV)/α, l = M(O-B) + t_c MV, gives
//     α s² + 2 (l·MV) s + (l·l - R²) = 0,   t = t_c + s,
// whose Δ = 4α (R² - l·l) keeps its digits. The roots are the sphere's (sphere_root.h), with
// f = M(O-B), V = MV, a = α, r = R: Δ' = α R² - |M(O-B) × MV|² (Lagrange) needs no t_c, so
// the square root runs beside the division; each root is refined once about its own point,
// by a Newton step whose divisor is formed beside it, kept only where the bound proved in
// sphere_root.h (a few multiplies and compares) puts it within 2^-4 ε |t| of the exact root
// about that point, else by the full refinement step. The proof holds for vectors of any
// direction, so it holds for the radial parts here.
//
// Rays from the side. When the origin lies on the side (γ at O within its rounding, offset.h:
// origin_on_surface), one root is t = 0, the origin itself, lost in the noise of the shifted
// γ; then γ = 0 is taken as exact, as for the sphere: the roots are 0 (never a hit) and
// -β/α = 2 t_c, the other end of the chord through the circle.
//
// Derivation (caps). The caps are discs in the planes h = 0 (centre B, normal -d) and h = H
// (centre T, normal +d): t = (h_cap - (O-B)·d) / (V·d), inside when |M U|² = |M(O-B) +
// t MV|² <= R² (the rim included); disc.h solves it. No cap hit when V·d = 0; an open
// cylinder has no caps. Departure for robustness: both the height range and the discs
// accept a rounding slack past the rim (offset.h, rim_slack), so a ray aimed at the rim
// cannot slip between side and cap.
//
// Rays parallel to the axis. Then MV = 0 and α = 0: the side equation degenerates to γ = 0,
// true for every t when the ray lies on the surface and for none otherwise. We never report
// a side hit for such a ray (on the surface it touches a whole segment, with no nearest
// point); it enters a capped cylinder through a cap, rim included. Because MV is rounded, α
// below (8ε)²·(V·V) is treated as parallel too: such a ray would meet the side only
// ~1e14 radii away, far past any real cylinder's height. This threshold is the cylinder's
// alone, by intent: the cone's α = 0 is a ray along a generating line, a real (linear) root.
//
// The side, then the discs, each offering its candidates to a NearestHit (nearest_hit.h):
// the nearest wins, and on a cap's rim, where the side and the cap tie, the side is kept
// (a rule on t with a tolerance, not on the last bit, so it holds with or without fma).
#include "geometry/cylinder.h"

#include <cassert>
#include <cmath>
#include <limits>
#include <utility>

#include "geometry/nearest_hit.h"
#include "geometry/offset.h"
#include "geometry/round_side.h"
#include "geometry/sphere_root.h"

namespace rt {

Cylinder::Cylinder(const Point3& base, const Point3& top, double radius, bool capped)
    : base_(base),
      top_(top),
      radius_(radius),
      capped_(capped),
      axis_(normalize(top - base)),
      height_(length(top - base)),
      magnitude_(std::fmax(max_component(abs(base)), max_component(abs(top))) + radius),
      base_cap_{base, -axis_, radius},
      top_cap_{top, axis_, radius} {
  assert(radius > 0.0 && "a cylinder needs a positive radius");
  assert(height_ > 0.0 && "a cylinder needs base != top");
}

// The side, then the caps, offered to `nearest` (a NearestHit or a NearestT).
template <class Nearest>
void Cylinder::find(const Ray& ray, Nearest& nearest) const {
  // Both the side's height range and the caps' discs accept `slack` past the rim (no crack).
  const double slack = rim_slack_at(nearest.m());
  intersect_side(ray, slack, nearest);
  if (capped_) {
    nearest.offer_disc(base_cap_, slack, kBaseCap, kSide);
    nearest.offer_disc(top_cap_, slack, kTopCap, kSide);
  }
}

// Both queries are flattened: GCC kept the root search and its offer lambdas out of line,
// and each call spilled the query's live doubles around it.
[[gnu::flatten]] std::optional<Hit> Cylinder::intersect(const Ray& ray, Interval t_range) const {
  NearestHit nearest(ray, t_range, magnitude_);
  find(ray, nearest);
  return nearest.hit();
}

[[gnu::flatten]] std::optional<double> Cylinder::hit_t(const Ray& ray, Interval t_range) const {
  NearestT nearest(ray, t_range, magnitude_);
  find(ray, nearest);
  return nearest.t();
}

// The side: α t² + β t + γ = 0, kept where 0 <= h <= H; skipped when the ray is parallel.
template <class Nearest>
void Cylinder::intersect_side(const Ray& ray, double slack, Nearest& nearest) const {
  const Vec3& V = ray.direction;
  const Vec3& d = axis_;
  // U0 = O - B split along the axis: heights (O-B)·d and V·d, radial parts M(O-B) and MV.
  const Vec3 u0 = ray.origin - base_;
  const double u0_d = dot(u0, d), v_d = dot(V, d);
  const Vec3 m_u0 = u0 - u0_d * d;
  const Vec3 m_v = V - v_d * d;
  const double r2 = radius_ * radius_;
  const double alpha = dot(m_v, m_v);
  constexpr double kParallel = 64.0 * std::numeric_limits<double>::epsilon() *
                               std::numeric_limits<double>::epsilon();
  if (!(alpha > kParallel * dot(V, V))) return;
  // A root at t, with radial part M U(t), is kept where its height is on the side.
  const auto offer_side = [&](double t, const Vec3& radial) {
    const double h = u0_d + t * v_d;
    if (!(h >= -slack && h <= height_ + slack) || !nearest.range().contains(t)) return false;
    // The outward normal is M U, normalised (only a full query builds it).
    nearest.offer_lazy(
        t, [&radial] { return normalize(radial); }, kSide);
    return true;
  };
  // An origin on the side: the roots are 0 and 2 t_c, t_c = -(M(O-B)·MV)/α; ∇F = 2 M(O-B).
  // γ(O) = |M(O-B)|² - R² needs no t_c, so the cheap band runs first, and ||∇F||₁ only inside.
  const double mu_mu = dot(m_u0, m_u0);
  if (may_be_on_surface(mu_mu - r2, mu_mu + r2, nearest.m())) {
    if (origin_on_surface(mu_mu - r2, 2.0 * norm_l1(m_u0), mu_mu + r2, nearest.m())) {
      const double t_c = -dot(m_u0, m_v) / alpha;
      offer_side(2.0 * t_c, m_u0 + (2.0 * t_c) * m_v);
      return;
    }
  }
  // Otherwise the side is the sphere |M(O-B) + t MV|² = R² of the plane orthogonal to d: its
  // roots about the closest approach, each refined once, as the sphere's (sphere_root.h).
  offer_sphere_roots(m_u0, m_v, alpha, r2, offer_side);
}

// The working: the handout's alpha, beta, gamma about the ray origin, each root's height h
// checked against 0 <= h <= H, then the caps' t and |M U|^2 <= R^2.
Working Cylinder::working(const Ray& ray, Interval t_range) const {
  Working w;
  w.equation =
      "alpha t^2 + beta t + gamma = 0,  M = I - d d^T;  alpha = MV.MV,  "
      "beta = 2 M(O-B).MV,  gamma = M(O-B).M(O-B) - R^2;  h = (P - B).d";
  const Vec3& V = ray.direction;
  const Vec3& d = axis_;
  const Vec3 u0 = ray.origin - base_;
  const double u0_d = dot(u0, d), v_d = dot(V, d);
  const Vec3 m_u0 = u0 - u0_d * d, m_v = V - v_d * d;
  const double alpha = dot(m_v, m_v), beta = 2.0 * dot(m_u0, m_v);
  const double gamma = dot(m_u0, m_u0) - radius_ * radius_;
  const TextbookRoots r = side_quadratic_terms(w, alpha, beta, gamma, height_);
  const double m = ray_magnitude(ray, magnitude_);
  const Interval range = clamp_t_min_at(t_range, ray, m);
  const double slack = rim_slack_at(m);
  const auto height_reason = [&](double h) -> std::string_view {
    return h >= -slack && h <= height_ + slack ? "" : "outside the height (0 <= h <= H)";
  };
  if (!r.real || alpha == 0.0) {
    w.note = alpha == 0.0 ? "alpha = 0: the ray is parallel to the axis, no side hit"
                          : "discriminant < 0: the ray misses the side";
  } else {
    offer_side_roots(w, {"t1 (side)", "t2 (side)"}, r.t1, r.t2, u0_d, v_d, range, height_reason);
  }
  if (!capped_) return w;
  for (const auto& [name, cap] :
       {std::pair{"t (cap h = 0)", &base_cap_}, std::pair{"t (cap h = H)", &top_cap_}}) {
    if (v_d == 0.0) continue;
    const double t = -dot(ray.origin - cap->centre, cap->normal) / dot(V, cap->normal);
    const bool inside = cap->intersect(ray, slack, m).has_value();
    w.offer(name, t, range, inside ? "" : "outside the cap's rim (|M U|^2 > R^2)");
  }
  return w;
}

// The part nearest to p decides: the side (normal M(p-B)/|M(p-B)|) or a cap (∓d).
Vec3 Cylinder::normal(const Point3& p) const {
  const Vec3 u = p - base_;
  const double h = dot(u, axis_);
  const Vec3 radial = u - h * axis_;
  const double rho = length(radial);
  if (capped_) {
    const double to_side = std::fabs(rho - radius_);
    if (std::fabs(h) < to_side && std::fabs(h) <= std::fabs(h - height_)) return -axis_;
    if (std::fabs(h - height_) < to_side) return axis_;
  }
  // On the axis itself (not on the surface) any radial direction is as good: use the axis.
  if (!(rho > 0.0)) return axis_;
  return radial / rho;
}

// The box of the two rim circles (round_side.h).
Aabb Cylinder::bounds() const { return rim_circles_box(base_, radius_, top_, radius_, axis_); }

}  // namespace rt
