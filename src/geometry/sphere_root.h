// The stable root of |f + tV|² = r², shared by the sphere, the ellipsoid (which maps the ray
// onto a sphere first) and the cylinder's side (the sphere of the plane orthogonal to its
// axis): the closest-approach form of sphere.cpp, refined once, at close to the textbook's
// cost.
//
// The roots. With a = V·V, the foot of the perpendicular t_c = -(f·V)/a and l = f + t_c V,
// t = t_c + s, s = ∓sqrt(Δ')/a, Δ' = a r² - |f × V|² (sphere.cpp). 1/a is formed once,
// beside everything else, and t_c and s are products with it: their extra rounding is
// removed by the refinement below, which re-forms the equation about the point l + sV.
//
// The refinement. About l_s = l + sV the equation is a σ² + 2 (l_s·V) σ + c = 0, c =
// l_s·l_s - r², and the Newton step is σ' = -c / (2 l_s·V). Its divisor waits for l_s, so
// here it is h = β + s a instead, β = l·V formed from l beside the square root (the same
// number in exact arithmetic: l_s·V = l·V + s V·V), and 1/h is formed while c is. The step
// is kept when the bound below proves it within 2^-4 ε |t| of the exact nearest root
// (a sixteenth of an ulp of t, far below its rounding), else refinement_step decides with
// the divisor of today's form, 2 l_s·V, formed exactly as before.
//
// Proof of the bound (u = ε/2, every operation rounded once, no fma; L² = l·l + l_s·l_s as
// computed). (1) The divisor: l_s·V = l·V + s (V·V) + e·V, e the rounding of l + sV, |e_i|
// <= u (|l_s,i| + 1.01 |s V_i|). β is off l·V by <= 3.01u |l||V|, the computed a off V·V by
// <= 3.01u a, and h off β + s a by <= u |h| + 1.01u |s| a. With |s| a <= 1.01 (|h| + |l||V|),
//     |h - l_s·V| <= 6.1u |h| + 8.1u (|l| + |l_s|) |V|.
// (D) h² >= a L² / 64 gives (|l| + |l_s|) |V| <= sqrt(2 a L²) (1.01) <= 11.4 |h|, so h is
// within δ <= 99u < 50ε of l_s·V. (2) The algebra: the nearest root is σ' C(w), w = -a σ'/2h,
// C(w) = 1 + w + 2w² + ..., within 4 |w σ'| of σ' for |w| <= 1/4; (A) |a σ'| <= |h| / 4 gives
// |w| <= 1/8 (with room for δ), and (B) |a| σ'² <= 2^-6 ε |t| |h| gives 4 |w σ'| <= 2^-5 ε |t|.
// (3) The divisor's error moves σ' by <= 1.01 δ |σ'|, and forming -c (1/h) / 2 by 2.01u |σ'|;
// (C) |σ'| <= 2^-13 |t| bounds both by 51ε 2^-13 |t| < 2^-7 ε |t|. In all, under (A)-(D), the
// kept step is within 2^-5 ε |t| + 2^-7 ε |t| < 2^-4 ε |t| of the exact root about l_s, as
// close as refinement_step's own Newton step (2^-5 ε |t|) plus a margin below an ulp of t.
// Any NaN or infinity makes a comparison false and takes the full path. (D) excludes grazing
// rays (the closest approach within ~0.98 r of the radius), where the full path is needed.
#pragma once

#include <cmath>
#include <optional>

#include "math/interval.h"
#include "math/quadratic.h"
#include "math/vec3.h"

namespace rt {

namespace sphere_root {

// refinement_step with the divisor 2 l_s·V, for the rays the bound rejects: out of line, so
// that the common path stays small.
[[gnu::noinline, gnu::cold]] inline double full_step(const Vec3& l_s, const Vec3& V, double a,
                                                     double c, double t_s) {
  return refinement_step(a, 2.0 * dot(l_s, V), c, t_s);
}

// The correction σ of the estimate s about l_s = l + sV: the Newton step with the divisor
// h = β + s a when (A)-(D) above hold, else full_step.
[[gnu::always_inline]] inline double correction(const Vec3& l, const Vec3& V, double a, double beta,
                                                double l_l, double r2, double t_c, double s) {
  const Vec3 l_s = l + s * V;
  const double ls_ls = dot(l_s, l_s);
  const double c = ls_ls - r2;
  const double h = beta + s * a;
  const double step = -0.5 * c * (h != 0.0 ? 1.0 / h : 0.0);
  const double t_s = t_c + s;
  const double a_step = std::fabs(a * step), abs_h = std::fabs(h);
  constexpr double kTolerance = 0x1p-6 * 0x1p-52;  // (B): 2^-6 ε
  const bool a_holds = a_step <= 0.25 * abs_h;
  const bool b_holds = a_step * std::fabs(step) <= kTolerance * std::fabs(t_s) * abs_h;
  const bool c_holds = std::fabs(step) <= 0x1p-13 * std::fabs(t_s);
  const bool d_holds = 64.0 * (h * h) > a * (l_l + ls_ls);
  if (a_holds && b_holds && c_holds && d_holds) [[likely]] {
    return step;
  }
  return full_step(l_s, V, a, c, t_s);
}

// t_c + s + σ with one rounding where it counts: t_c + s as an exact pair (Knuth's TwoSum,
// formed while σ is), so that s + σ is never rounded on its own.
[[gnu::always_inline]] inline double sum_of(double t_c, double s, double sigma) {
  const double sum = t_c + s;
  const double s_part = sum - t_c;
  const double err = (t_c - (sum - s_part)) + (s - s_part);
  return sum + (err + sigma);
}

}  // namespace sphere_root

// The chord of |f + tV|² = r2 (a = V·V > 0): t_c and l exactly as sphere.cpp always formed
// them (the division runs beside the square root); 1/a for the roots s, whose rounding the
// refinement removes; Δ' = a r² - |f × V|² (Lagrange), formed from f beside t_c, and its
// square root. Nothing when Δ' < 0 (or NaN): a miss.
struct Chord {
  double t_c, inv_a;
  Vec3 l;
  double beta, l_l, root;
};
[[gnu::always_inline]] inline std::optional<Chord> chord_of(const Vec3& f, const Vec3& V, double a,
                                                            double r2) {
  const double t_c = -dot(f, V) / a;
  const double inv_a = 1.0 / a;
  const Vec3 l = f + t_c * V;
  const double beta = dot(l, V), l_l = dot(l, l);
  const Vec3 x = cross(f, V);
  const double delta = a * r2 - dot(x, x);
  if (!(delta >= 0.0)) return std::nullopt;
  return Chord{t_c, inv_a, l, beta, l_l, std::sqrt(delta)};
}

// The nearest root t in t_range of |f + tV|² = r2 (a = V·V > 0), handed to report(t, l + sV),
// the point's offset from the centre, whose answer is returned. The caller has handled an
// origin on the surface.
template <class Report>
[[gnu::always_inline]] inline auto nearest_on_sphere(const Vec3& f, const Vec3& V, double a,
                                                     double r2, Interval t_range, Report report)
    -> std::optional<decltype(report(0.0, Vec3{}))> {
  const auto chord = chord_of(f, V, a, r2);
  if (!chord) return std::nullopt;
  const auto& [t_c, inv_a, l, beta, l_l, root] = *chord;

  // The near root first; the far one only when the near one is out of range.
  double s = -root * inv_a;
  double sigma = sphere_root::correction(l, V, a, beta, l_l, r2, t_c, s);
  double t = sphere_root::sum_of(t_c, s, sigma);
  if (!t_range.contains(t)) {
    s = root * inv_a;
    sigma = sphere_root::correction(l, V, a, beta, l_l, r2, t_c, s);
    t = sphere_root::sum_of(t_c, s, sigma);
    if (!t_range.contains(t)) return std::nullopt;
  }
  return report(t, l + (s + sigma) * V);
}

// Both roots of |f + tV|² = r2, near then far, each as nearest_on_sphere forms it, offered
// to offer(t, l + sV) until one is kept (offer returns true): for a round side, whose roots
// are also checked against its height. The caller has handled an origin on the surface.
template <class Offer>
[[gnu::always_inline]] inline void offer_sphere_roots(const Vec3& f, const Vec3& V, double a,
                                                      double r2, Offer offer) {
  const auto chord = chord_of(f, V, a, r2);
  if (!chord) return;
  const auto& [t_c, inv_a, l, beta, l_l, root] = *chord;
  for (const double s : {-root * inv_a, root * inv_a}) {
    const double sigma = sphere_root::correction(l, V, a, beta, l_l, r2, t_c, s);
    if (offer(sphere_root::sum_of(t_c, s, sigma), l + (s + sigma) * V)) return;
  }
}

}  // namespace rt
