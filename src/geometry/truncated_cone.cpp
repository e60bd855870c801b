// Truncated cone: base centre C0, radius r0; top centre C1, radius r1; open. Axis
// v = (C1 - C0)/H, height H = ||C1 - C0||, radius at height h: ρ(h) = r0 + s h,
// s = (r1 - r0)/H.
//
// Derivation. With W = P(t) - C0, its height h = W·v and radial part M W, M = I - v vᵀ, the
// surface is |M W|² = ρ(h)². With P(t) = O + tV, W = W0 + tV, W0 = O - C0, and writing
// MV, MW0 for the radial parts and V·v, W0·v for the heights:
//     |MW0 + t MV|² = (r0 + s W0·v + t s V·v)²,
// and collecting powers of t,
//     α = MV·MV - s² (V·v)²,
//     β = 2 (MW0·MV - s ρ(W0·v) (V·v)),
//     γ = MW0·MW0 - ρ(W0·v)²,               α t² + β t + γ = 0.
// A root is on the frustum when 0 <= h <= H; since r0, r1 >= 0, ρ(h) >= 0 there, so the
// mirror nappe (where ρ(h) < 0) and the double cone's far half are both rejected by the
// height alone. The rims (h = 0 and h = H) belong to the surface.
//
// Special cases. s = 0 is the cylinder's equation (cylinder.cpp): α = |MV|², and a ray
// parallel to the axis (α = 0, and then β = 0) meets no side; as there, α below (8ε)²(V·V)
// counts as parallel. With s != 0, α = 0 is a ray parallel to a generating line: the
// equation is linear and its root real, as for the handout's cone (cone.cpp). r1 = 0 puts
// the apex at C1, r0 = 0 at C0; a ray through the apex has a double root there.
//
// Departure for robustness, as in cone.cpp: β and γ are formed about the ray's closest
// approach to the frustum's centre, not about O (γ would cancel for a far origin), and each
// root is refined once about its own estimate.
//
// Normal. F(W) = |MW|² - ρ(h)² has gradient 2 MW - 2 ρ s v = 2ρ (u - s v), u the unit radial
// direction: the outward normal is normalize(u - s v), leaning toward the narrow end. At an
// apex (ρ = 0) u is undefined, and the normal is the axis pointing out through the apex.
#include "geometry/truncated_cone.h"

#include <cassert>
#include <cmath>
#include <limits>

#include "geometry/nearest_hit.h"
#include "geometry/offset.h"
#include "geometry/round_side.h"

namespace rt {
namespace {

// With s = 0, alpha below (8 eps)^2 (V.V) counts as a ray parallel to the axis.
constexpr double kParallel =
    64.0 * std::numeric_limits<double>::epsilon() * std::numeric_limits<double>::epsilon();

}  // namespace

TruncatedCone::TruncatedCone(const Point3& base, double base_radius, const Point3& top,
                             double top_radius)
    : base_(base),
      top_(top),
      base_radius_(base_radius),
      top_radius_(top_radius),
      axis_(normalize(top - base)),
      height_(length(top - base)),
      slope_((top_radius - base_radius) / height_),
      magnitude_(std::fmax(max_component(abs(base)), max_component(abs(top))) +
                 std::fmax(base_radius, top_radius)) {
  assert(base_radius >= 0.0 && top_radius >= 0.0 && base_radius + top_radius > 0.0 &&
         "a truncated cone needs radii >= 0, not both 0");
  assert(height_ > 0.0 && "a truncated cone needs base != top");
}

// Both queries are flattened: GCC kept the root search and its offer lambdas out of line,
// and each call spilled the query's live doubles around it.
[[gnu::flatten]] std::optional<Hit> TruncatedCone::intersect(const Ray& ray,
                                                             Interval t_range) const {
  if (!(dot(ray.direction, ray.direction) > 0.0)) return std::nullopt;
  NearestHit nearest(ray, t_range, magnitude_);
  // The height range accepts `slack` past each rim, and a radial part below it is an apex.
  intersect_side(ray, rim_slack_at(nearest.m()), nearest);
  return nearest.hit();
}

[[gnu::flatten]] std::optional<double> TruncatedCone::hit_t(const Ray& ray,
                                                            Interval t_range) const {
  if (!(dot(ray.direction, ray.direction) > 0.0)) return std::nullopt;
  NearestT nearest(ray, t_range, magnitude_);
  intersect_side(ray, rim_slack_at(nearest.m()), nearest);
  return nearest.t();
}

// α s² + β s + γ = 0 about W_c, kept where 0 <= h <= H; `nearest` a NearestHit or a NearestT.
template <class Nearest>
void TruncatedCone::intersect_side(const Ray& ray, double slack, Nearest& nearest) const {
  const Vec3& V = ray.direction;
  const Vec3& v = axis_;
  const double s = slope_;
  const double vv = dot(V, V);
  const double v_v = dot(V, v);
  const Vec3 m_v = V - v_v * v;
  const double alpha = dot(m_v, m_v) - s * s * v_v * v_v;
  if (s == 0.0 && !(alpha > kParallel * vv)) return;
  // The coefficients about a point W of the ray: β(W), γ(W).
  const auto rho = [&](double h) { return base_radius_ + s * h; };
  const auto beta_at = [&](const Vec3& w) {
    const double h = dot(w, v);
    return 2.0 * (dot(w - h * v, m_v) - s * rho(h) * v_v);
  };
  const auto gamma_at = [&](const Vec3& w) {
    const double h = dot(w, v);
    const Vec3 m_w = w - h * v;
    const double r = rho(h);
    return dot(m_w, m_w) - r * r;
  };
  // Shift to the closest approach to the centre, t_c = -((O - centre)·V)/(V·V); t = t_c + x.
  const double t_c = -dot(ray.origin - centre(), V) / vv;
  const Vec3 w_c = (ray.origin - base_) + t_c * V;
  // A root at t, at W = w, is kept on the frustum, 0 <= h <= H.
  const auto offer_side = [&](double t, const Vec3& w) {
    return offer_side_hit(nearest, t, w, v, height_, slack, kSide,
                          [&](const Vec3& radial) { return side_normal(radial, slack); });
  };
  // Sorted: the first root on the frustum and in range, refined once about its own
  // estimate (round_side.h), is the nearest hit.
  offer_refined_roots(alpha, beta_at(w_c), gamma_at(w_c), t_c, w_c, V, beta_at, gamma_at,
                      offer_side);
}

// The working: the handout's alpha, beta, gamma about the ray origin, then each root's
// height h checked against the frustum, 0 <= h <= H (as the cone's nappe and base checks).
Working TruncatedCone::working(const Ray& ray, Interval t_range) const {
  Working w;
  w.equation =
      "alpha t^2 + beta t + gamma = 0,  W0 = O - C0,  rho(h) = r0 + s h;  "
      "alpha = MV.MV - s^2 (V.v)^2;  beta = 2 (MW0.MV - s rho(W0.v) (V.v));  "
      "gamma = MW0.MW0 - rho(W0.v)^2,  M = I - v v^T;  h = (P - C0).v";
  const Vec3& V = ray.direction;
  const Vec3& v = axis_;
  const double s = slope_;
  const Vec3 w0 = ray.origin - base_;
  const double v_v = dot(V, v), w0_v = dot(w0, v);
  const Vec3 m_v = V - v_v * v, m_w0 = w0 - w0_v * v;
  const double rho0 = base_radius_ + s * w0_v;
  const double alpha = dot(m_v, m_v) - s * s * v_v * v_v;
  const double beta = 2.0 * (dot(m_w0, m_v) - s * rho0 * v_v);
  const double gamma = dot(m_w0, m_w0) - rho0 * rho0;
  w.term("s", s);
  const TextbookRoots r = side_quadratic_terms(w, alpha, beta, gamma, height_);
  if (s == 0.0 && !(alpha > kParallel * dot(V, V))) {
    w.note = "alpha = 0 with s = 0: the ray is parallel to the axis and meets no side";
    return w;
  }
  if (!r.real) {
    w.note = "discriminant < 0 (or alpha = beta = 0): the ray misses the side";
    return w;
  }
  const Interval range = clamp_t_min(t_range, ray, magnitude_);
  const double slack = rim_slack(ray, magnitude_);
  const auto height_reason = [&](double h) -> std::string_view {
    return h < -slack            ? "below the base (h < 0)"
           : h > height_ + slack ? "past the top (h > H)"
                                 : "";
  };
  offer_side_roots(w, {"t1", "t2"}, std::fmin(r.t1, r.t2), std::fmax(r.t1, r.t2), w0_v, v_v, range,
                   height_reason);
  return w;
}

// normalize(u - s v); an apex (a radial part no larger than its rounding) gets the axis out
// through the apex: +v when the top is the narrow end, -v when the base is.
Vec3 TruncatedCone::side_normal(const Vec3& radial, double apex_radius) const {
  const double rho2 = length_squared(radial);
  if (!(rho2 > apex_radius * apex_radius)) return slope_ < 0.0 ? axis_ : -axis_;
  return normalize(radial / std::sqrt(rho2) - slope_ * axis_);
}

Vec3 TruncatedCone::normal(const Point3& p) const {
  const Vec3 w = p - base_;
  return side_normal(w - dot(w, axis_) * axis_, 0.0);
}

// The two rim circles (round_side.h).
Aabb TruncatedCone::bounds() const {
  return rim_circles_box(base_, base_radius_, top_, top_radius_, axis_);
}

}  // namespace rt
