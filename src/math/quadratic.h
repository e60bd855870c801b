// solve_quadratic: the real roots of a t² + b t + c = 0, shared by every quadric.
//
// The schoolbook (-b ± sqrt(Δ)) / 2a subtracts two nearly equal numbers for one root when
// b² >> 4ac and loses every digit of it. Instead compute the root that adds magnitudes,
//     q = -(b + sign(b)·sqrt(Δ)) / 2,   t1 = q / a,   t2 = c / q,
// (Vieta: t1·t2 = c/a), which keeps full relative precision in both roots.
// Δ itself is b² - 4ac; when both terms are huge and nearly equal use fma to evaluate it
// with one rounding instead of two.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace rt {

struct QuadraticRoots {
  double t0;  // the smaller root
  double t1;  // the larger root (equal to t0 for a double root)
};

// The discriminant Δ = b² - 4ac, with the product 4ac folded in by fma (Kahan's trick) so
// that cancellation between b² and 4ac does not double the rounding error. With 4ac <= 0 there
// is no cancellation (Δ adds two magnitudes, within 1.5 ε as formed), and a finite plain Δ is
// kept without the two fma calls: the case of every stable quadric's shifted equation.
inline double discriminant(double a, double b, double c) {
  const double four_ac = 4.0 * a * c;
  const double plain = b * b - four_ac;
  if (four_ac <= 0.0 && plain <= std::numeric_limits<double>::max()) return plain;
  const double err = std::fma(-4.0 * a, c, four_ac);  // exact rounding error of 4ac
  const double bb = b * b;
  const double err_bb = std::fma(b, b, -bb);          // exact rounding error of b²
  return (bb - four_ac) + (err_bb + err);
}

// Real roots of a t² + b t + c = 0, sorted. With a == 0 the equation is linear: the single
// root -c/b is returned twice. No roots: std::nullopt (Δ < 0, or a == b == 0).
inline std::optional<QuadraticRoots> solve_quadratic(double a, double b, double c) {
  if (a == 0.0) {
    if (b == 0.0) return std::nullopt;
    const double t = -c / b;
    return QuadraticRoots{t, t};
  }
  const double delta = discriminant(a, b, c);
  if (delta < 0.0) return std::nullopt;
  const double root = std::sqrt(delta);
  const double q = -0.5 * (b + std::copysign(root, b));
  const double t0 = q / a;
  const double t1 = (q != 0.0) ? c / q : -t0;  // q == 0 only when b == 0 and Δ == 0: t = 0
  // Sorted without a branch (which root is smaller follows the sign of b, which changes from
  // ray to ray, so a branch is mispredicted half the time): the pair that swapping when
  // t0 > t1 gives, bit for bit, NaN and signed zeros included: both select on t1 < t0.
  return QuadraticRoots{std::min(t0, t1), std::max(t1, t0)};  // (t1 < t0) ? ... : ...
}

// The root of a s² + b s + c = 0 nearest to s = 0, for one refinement step: after a first
// estimate t̃ of a root, the quadratic is re-formed about the origin moved to P(t̃), where c
// is small and accurate, and the exact root is t̃ + s. The nearest root is the small
// correction (the other belongs to the far intersection). When rounding has pushed Δ just
// below zero (a tangent ray), the vertex -b / 2a is the best correction there is; a == 0
// gives the linear root -c / b. No finite correction: 0 (keep the estimate).
inline double root_nearest_zero(double a, double b, double c) {
  if (const auto roots = solve_quadratic(a, b, c)) {
    return std::fabs(roots->t0) <= std::fabs(roots->t1) ? roots->t0 : roots->t1;
  }
  if (a != 0.0) return -b / (2.0 * a);
  return 0.0;
}

// The same correction, cheaply when it can be: the Newton step s = -c / b (one division, no
// square root). The nearest root is s (1 + u + 2u² + 5u³ + ...), u = a c / b² = -a s / b,
// so once |u| <= 1/4 Newton is off by at most 4 |u s| = 4 |a| s² / |b|. When |a| s² / |b| is
// below 2^-7 ε |t| (t the estimate being refined: the error is then under 2^-5 ε |t|, far
// below the rounding of t + s) the step is kept; otherwise, and for b = 0, inf or NaN (every
// comparison false), the full root_nearest_zero decides.
inline double refinement_step(double a, double b, double c, double t) {
  if (b == 0.0) return root_nearest_zero(a, b, c);
  const double s = -c / b;
  const double as = std::fabs(a * s), abs_b = std::fabs(b);
  constexpr double kTolerance = 0x1p-7 * 0x1p-52;  // 2^-7 ε
  if (as <= 0.25 * abs_b && as * std::fabs(s) <= kTolerance * std::fabs(t) * abs_b) return s;
  return root_nearest_zero(a, b, c);
}

// root_nearest_zero, kept out of line for the rare estimate that Newton's step cannot refine.
[[gnu::noinline, gnu::cold]] inline double root_nearest_zero_cold(double a, double b, double c) {
  return root_nearest_zero(a, b, c);
}

// refinement_step with the Newton step formed as -c · (1/b): b is known before c on every
// quadric's ray, so the division runs while c is formed rather than after it. The step is
// kept under refinement_step's two conditions and |s| <= 2^-7 |t|: rounding twice instead of
// once moves s by at most 2u |s| = ε |s| <= 2^-7 ε |t| (u = ε/2), so the kept step is within
// 2^-5 ε |t| + 2^-7 ε |t| < 2^-4 ε |t| of the nearest root, far below the rounding of t + s.
// Otherwise (b = 0, inf or NaN included: every comparison is false) root_nearest_zero decides.
inline double refinement_step_reciprocal(double a, double b, double c, double t) {
  const double s = -c * (b != 0.0 ? 1.0 / b : 0.0);
  const double as = std::fabs(a * s), abs_b = std::fabs(b), abs_t = std::fabs(t);
  constexpr double kTolerance = 0x1p-7 * 0x1p-52;  // 2^-7 ε, as in refinement_step
  if (b != 0.0 && as <= 0.25 * abs_b && as * std::fabs(s) <= kTolerance * abs_t * abs_b &&
      std::fabs(s) <= 0x1p-7 * abs_t) [[likely]] {
    return s;
  }
  return root_nearest_zero_cold(a, b, c);
}

}  // namespace rt
