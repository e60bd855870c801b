// Finite cone: base centre C, apex A, base radius R (the handout's "cone"). Height
// H = ||C - A||, axis v = (C - A)/H from the apex toward the base, half-angle θ with
// tan θ = R/H, so cos²θ = H²/(H² + R²).
//
// Derivation (side). With W = P(t) - A, points of the (double) cone satisfy
//     (W·v)² = cos²θ (W·W).
// With P(t) = O + tV, W = W0 + tV, W0 = O - A:
//     (W0·v + t V·v)² = cos²θ (W0·W0 + 2t W0·V + t² V·V),
// and collecting powers of t,
//     α = (V·v)² - cos²θ (V·V),
//     β = 2 ((V·v)(W0·v) - cos²θ (V·W0)),
//     γ = (W0·v)² - cos²θ (W0·W0),        α t² + β t + γ = 0.
// A root is on the finite cone when its height h = W·v = W0·v + t (V·v) has 0 <= h <= H:
// h < 0 is the mirror nappe past the apex (the handout's "wrong sign" check, done with the
// dot product), h > H is past the base.
//
// Derivation (base). The base is the disc in the plane h = H with normal +v, centred at C:
// t = (H - W0·v)/(V·v) = (C - O)·v/(V·v), inside when the radial part |M W|² <= R²,
// M = I - v vᵀ (the rim included); disc.h solves it. No base hit when V·v = 0, or when the
// cone is open.
//
// Departure for robustness: the handout forms β and γ about the ray origin, and γ cancels
// when the origin is far from the apex (t off by 1e-5 at 1e6). We form them about the ray's
// closest approach to the apex, then refine each root once (see intersect_side()).
//
// Rays from the side. When the origin lies on the cone (γ(W0) within its rounding, offset.h:
// origin_on_surface), one root is t = 0, the origin itself, which the shifted form leaves in
// the noise; then γ = 0 is taken as exact: the roots are 0 (never a hit) and -β(W0)/α, or
// none but 0 when α = 0 (the ray runs along the line it starts on, or leaves it).
//
// Hard cases. α = 0 (V parallel to a generating line) makes the equation linear, and
// solve_quadratic returns t = -γ/β; when β = 0 as well, the ray misses the side or lies on
// it along a whole line, and no side hit is reported. Unlike the cylinder's α = 0 (a ray
// parallel to the axis, which meets no side), this one is a real root, so the cone has no
// parallel-ray threshold, by intent. A ray through the apex has W = 0 there and a double
// root (Δ = 0) at h = 0, which counts as a hit: the apex belongs to the cone.
//
// The truncated cone (truncated_cone.cpp) is this cone generalised: TruncatedCone(A, 0, C, R)
// is the same surface, open. The two share their box, their root refinement and their
// working's side roots (round_side.h). The cone keeps the handout's form of the equation,
// about the apex with cos²θ, which `explain` shows: the frustum's radial form has the same
// roots to about 1e-14 relative, but not the same last bits (or normals), and the product's
// numbers are printed to the last bit.
//
// The side, then the base, each offering its candidates to a NearestHit (nearest_hit.h):
// the nearest wins, and on the rim, where the side and the base tie, the side is kept.
//
// Normal. On the side at radial direction u (the unit part of W orthogonal to v), the
// outward normal is cosθ u - sinθ v ∝ H u - R v: it leans back toward the apex by θ. At the
// apex u is undefined and the normal is -v, the average of the side normals around it.
#include "geometry/cone.h"

#include <cassert>
#include <cmath>

#include "geometry/nearest_hit.h"
#include "geometry/offset.h"
#include "geometry/round_side.h"

namespace rt {

Cone::Cone(const Point3& base, const Point3& apex, double radius, bool capped)
    : base_(base),
      apex_(apex),
      radius_(radius),
      capped_(capped),
      axis_(normalize(base - apex)),
      height_(length(base - apex)),
      cos2_theta_(height_ * height_ / (height_ * height_ + radius * radius)),
      cos_theta_(height_ / std::sqrt(height_ * height_ + radius * radius)),
      sin_theta_(radius / std::sqrt(height_ * height_ + radius * radius)),
      magnitude_(std::fmax(max_component(abs(base)), max_component(abs(apex))) + radius),
      base_cap_{base, axis_, radius} {
  assert(radius > 0.0 && "a cone needs a positive radius");
  assert(height_ > 0.0 && "a cone needs base != apex");
}

namespace {

// The outward side normal from the radial part of W: cosθ u - sinθ v, u = radial / ρ, which is
// unit already (u ⊥ v), so one square root and one division where normalising H u - R v took
// two of each. At the apex, where the radial part is no larger than its rounding
// (`apex_radius`) and its direction is noise, not geometry: -v.
Vec3 side_normal(const Vec3& radial, const Vec3& v, double cos_theta, double sin_theta,
                 double apex_radius = 0.0) {
  const double rho2 = length_squared(radial);
  if (!(rho2 > apex_radius * apex_radius)) return -v;
  return (cos_theta / std::sqrt(rho2)) * radial - sin_theta * v;
}

}  // namespace

// The side, then the base, offered to `nearest` (a NearestHit or a NearestT).
template <class Nearest>
void Cone::find(const Ray& ray, Nearest& nearest) const {
  // The nappe's height range and the base disc accept `slack` past the rim (no crack), and
  // a radial part below it is the apex (its normal -v).
  const double slack = rim_slack_at(nearest.m());
  intersect_side(ray, slack, nearest);
  if (capped_) nearest.offer_disc(base_cap_, slack, kBaseCap, kSide);
}

// Both queries are flattened: GCC kept the root search and its offer lambdas out of line,
// and each call spilled the query's live doubles around it.
[[gnu::flatten]] std::optional<Hit> Cone::intersect(const Ray& ray, Interval t_range) const {
  if (!(dot(ray.direction, ray.direction) > 0.0)) return std::nullopt;
  NearestHit nearest(ray, t_range, magnitude_);
  find(ray, nearest);
  return nearest.hit();
}

[[gnu::flatten]] std::optional<double> Cone::hit_t(const Ray& ray, Interval t_range) const {
  if (!(dot(ray.direction, ray.direction) > 0.0)) return std::nullopt;
  NearestT nearest(ray, t_range, magnitude_);
  find(ray, nearest);
  return nearest.t();
}

// The side: α s² + β s + γ = 0 about W_c, kept on the real nappe below the base, 0 <= h <= H.
template <class Nearest>
void Cone::intersect_side(const Ray& ray, double slack, Nearest& nearest) const {
  const Vec3& V = ray.direction;
  const Vec3& v = axis_;
  const double k = cos2_theta_;
  const double vv = dot(V, V);
  // Shift the origin to the ray's closest approach to the apex, t_c = -(W0·V)/(V·V), so
  // that γ is formed from |W_c| <= |W0| (the far ray no longer cancels); t = t_c + s.
  const Vec3 w0 = ray.origin - apex_;
  const double t_c = -dot(w0, V) / vv;
  const Vec3 w_c = w0 + t_c * V;
  const double v_v = dot(V, v);
  // The coefficients about a point W of the ray: α (independent of W), β(W), γ(W).
  const double alpha = v_v * v_v - k * vv;
  const auto beta_at = [&](const Vec3& w) { return 2.0 * (v_v * dot(w, v) - k * dot(V, w)); };
  const auto gamma_at = [&](const Vec3& w) {
    const double w_v = dot(w, v);
    return w_v * w_v - k * dot(w, w);
  };
  // A root at t, at W = w, is kept on the real nappe below the base, 0 <= h <= H.
  const auto offer_side = [&](double t, const Vec3& w) {
    return offer_side_hit(nearest, t, w, v, height_, slack, kSide, [&](const Vec3& radial) {
      return side_normal(radial, v, cos_theta_, sin_theta_, slack);
    });
  };
  // The coefficients about W_c, where γ is formed from the smallest W on the ray.
  const double w_c_v = dot(w_c, v), w_c_w_c = dot(w_c, w_c);
  const double beta_c = beta_at(w_c);
  const double gamma_c = w_c_v * w_c_v - k * w_c_w_c;  // gamma_at(w_c)
  // An origin on the cone: the roots are 0 and -β(W0)/α; ∇F = 2 ((W0·v) v - cos²θ W0).
  // γ(W0) is first rebuilt as α t_c² - β_c t_c + γ_c (W0 = W_c - t_c V); ||∇F||₁²/12 and
  // the terms are at most 4 |W0|² = 4 (|W_c|² + (V·V) t_c²).
  if (may_be_on_surface((alpha * t_c - beta_c) * t_c + gamma_c, 4.0 * (w_c_w_c + vv * t_c * t_c),
                        nearest.m())) {
    const double w0_v = dot(w0, v), w0_w0 = dot(w0, w0);
    if (origin_on_surface(w0_v * w0_v - k * w0_w0, 2.0 * norm_l1(w0_v * v - k * w0),
                          w0_v * w0_v + k * w0_w0, nearest.m())) {
      if (alpha == 0.0) return;
      const double t = -beta_at(w0) / alpha;
      offer_side(t, w0 + t * V);
      return;
    }
  }
  // Sorted, but α < 0 can put the mirror-nappe root first: both are tried in order, each
  // refined once about its own estimate (round_side.h).
  offer_refined_roots(alpha, beta_c, gamma_c, t_c, w_c, V, beta_at, gamma_at, offer_side);
}

// The working: the handout's alpha, beta, gamma about the ray origin, each root's height h
// checked for the nappe (h >= 0) and the base (h <= H), then the base disc.
Working Cone::working(const Ray& ray, Interval t_range) const {
  Working w;
  w.equation =
      "alpha t^2 + beta t + gamma = 0,  W0 = O - A;  alpha = (V.v)^2 - cos^2(theta) V.V;  "
      "beta = 2((V.v)(W0.v) - cos^2(theta) V.W0);  gamma = (W0.v)^2 - cos^2(theta) W0.W0;  "
      "h = (P - A).v";
  const Vec3& V = ray.direction;
  const Vec3& v = axis_;
  const double k = cos2_theta_;
  const Vec3 w0 = ray.origin - apex_;
  const double v_v = dot(V, v), w0_v = dot(w0, v);
  const double alpha = v_v * v_v - k * dot(V, V);
  const double beta = 2.0 * (v_v * w0_v - k * dot(V, w0));
  const double gamma = w0_v * w0_v - k * dot(w0, w0);
  w.term("cos^2(theta)", k);
  const TextbookRoots r = side_quadratic_terms(w, alpha, beta, gamma, height_);
  const Interval range = clamp_t_min(t_range, ray, magnitude_);
  const double slack = rim_slack(ray, magnitude_);
  if (!r.real) {
    w.note = "discriminant < 0 (or alpha = beta = 0): the ray misses the side";
  } else {
    // alpha < 0 can order the roots either way: offer the smaller first.
    const auto height_reason = [&](double h) -> std::string_view {
      return h < -slack            ? "the wrong nappe (h < 0)"
             : h > height_ + slack ? "past the base (h > H)"
                                   : "";
    };
    offer_side_roots(w, {"t1 (side)", "t2 (side)"}, std::fmin(r.t1, r.t2), std::fmax(r.t1, r.t2),
                     w0_v, v_v, range, height_reason);
  }
  if (!capped_ || v_v == 0.0) return w;
  const double t = dot(base_cap_.centre - ray.origin, v) / v_v;
  const bool inside = base_cap_.intersect(ray, slack).has_value();
  w.offer("t (base h = H)", t, range, inside ? "" : "outside the base's rim (|M W|^2 > R^2)");
  return w;
}

// The part nearest to p decides: the base (+v) or the side. The distance to the side is
// measured in the meridian half-plane: |ρ cosθ - h sinθ| = |ρ H - h R| / sqrt(H² + R²).
Vec3 Cone::normal(const Point3& p) const {
  const Vec3 w = p - apex_;
  const double h = dot(w, axis_);
  const Vec3 radial = w - h * axis_;
  if (capped_) {
    const double to_side = std::fabs(length(radial) * height_ - h * radius_) /
                           std::sqrt(height_ * height_ + radius_ * radius_);
    if (std::fabs(h - height_) < to_side) return axis_;
  }
  return side_normal(radial, axis_, cos_theta_, sin_theta_);
}

// The base's rim circle, and the apex (a rim of radius 0), as the truncated cone's box.
Aabb Cone::bounds() const { return rim_circles_box(base_, radius_, apex_, 0.0, axis_); }

}  // namespace rt
