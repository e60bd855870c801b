// The parts shared by the round sides (the cylinder's, the cone's and the truncated cone's):
// the box of their rim circles, the refined roots of their side quadratic, and the side's
// roots in a working.
//
// Each side is a surface of revolution about a unit axis v whose radius changes linearly with
// the height h along it, so the three differ only in the coefficients β(W), γ(W) of their
// quadratic at a point W of the ray (about their own reference point) and in how a root's
// height is checked; what is done with those is written once, here.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "geometry/aabb.h"
#include "geometry/working.h"
#include "math/quadratic.h"
#include "math/vec3.h"

namespace rt {

// The box of the two rim circles about the axis v: a circle of radius r reaches
// r·sqrt(1 - v_i²) along world axis i (the length of the i-th unit vector's part orthogonal
// to v) around its centre. A radius of 0 (a cone's apex) is the centre alone.
inline Aabb rim_circles_box(const Point3& c0, double r0, const Point3& c1, double r1,
                            const Vec3& v) {
  const auto rim = [&](double r) {
    const auto reach = [&](double v_i) { return r * std::sqrt(std::max(0.0, 1 - v_i * v_i)); };
    return Vec3{reach(v.x), reach(v.y), reach(v.z)};
  };
  Aabb box{c0 - rim(r0), c0 + rim(r0)};
  box.expand(c1 - rim(r1));
  box.expand(c1 + rim(r1));
  return box;
}

// Exact products without fma. Built without -mfma, std::fma is a call into libm, and a call
// spills every live double of the query around it; the side's discriminant needs two of
// them whenever 4αγ > 0 (the cone's α < 0 inside the nappe, every refinement). Dekker's
// two-product gives the same exact error inline: Veltkamp's split x = x_hi + x_lo (C·x,
// C = 2^27 + 1) leaves halves of at most 26 significant bits, so the four partial products
// are exact, and Dekker's sum of them, less the rounded p = fl(x y), is the exact
// e = x y - p (Dekker 1971). Why the range below makes that hold: x_lo is a multiple of
// ulp(x) >= 2^(e_x - 52), so every partial product and e are multiples of
// 2^(e_x + e_y - 104); with |x|, |y| >= 2^-450 that is >= 2^-1004, above the subnormal
// quantum 2^-1074, so no product underflows into lost bits; with |x|, |y| <= 2^450 neither C·x
// (< 2^478) nor a product (< 2^901) overflows. e is then the very number fma returns.
inline bool exact_product_range(double x) {
  const double m = std::fabs(x);
  return m >= 0x1p-450 && m <= 0x1p450;  // NaN fails both
}

// e = x y - p for p = fl(x y): the exact rounding error of the product, both factors in
// exact_product_range (see above).
inline double product_error(double x, double y, double p) {
  constexpr double kSplit = 0x1p27 + 1.0;
  const double cx = kSplit * x, cy = kSplit * y;
  const double x_hi = cx - (cx - x), y_hi = cy - (cy - y);
  const double x_lo = x - x_hi, y_lo = y - y_hi;
  return ((x_hi * y_hi - p) + x_hi * y_lo + x_lo * y_hi) + x_lo * y_lo;
}

// Why not in math/quadratic.h for every shape: the sphere, ellipsoid and quadric measured
// 4-10% slower in bench intersect with these products inline in their discriminant (more
// instructions than the fma call they save, on their paths); the round sides gain.
//
// discriminant(a, b, c) of math/quadratic.h, to the bit: the same plain branch, then the
// same sum (bb - 4ac) + (err_bb + err) with the two fma errors taken from product_error when
// 4a, c and b are all in its range (-err is the error of (4a)·c, 4a exact), else from
// discriminant() itself.
inline double side_discriminant(double a, double b, double c) {
  const double four_a = 4.0 * a;
  const double four_ac = four_a * c;
  const double bb = b * b;
  const double plain = bb - four_ac;
  if (four_ac <= 0.0 && plain <= std::numeric_limits<double>::max()) return plain;
  if (!(exact_product_range(four_a) && exact_product_range(c) && exact_product_range(b))) {
    return discriminant(a, b, c);
  }
  return plain + (product_error(b, b, bb) - product_error(four_a, c, four_ac));
}

// solve_quadratic(a, b, c) of math/quadratic.h, to the bit, with side_discriminant: the
// sorted real roots, the linear root twice when a = 0, nothing when Δ < 0 or a = b = 0.
inline std::optional<QuadraticRoots> solve_side_quadratic(double a, double b, double c) {
  if (a == 0.0) {
    if (b == 0.0) return std::nullopt;
    const double t = -c / b;
    return QuadraticRoots{t, t};
  }
  const double delta = side_discriminant(a, b, c);
  if (delta < 0.0) return std::nullopt;
  const double root = std::sqrt(delta);
  const double q = -0.5 * (b + std::copysign(root, b));
  double t0 = q / a;
  double t1 = (q != 0.0) ? c / q : -t0;
  if (t0 > t1) std::swap(t0, t1);
  return QuadraticRoots{t0, t1};
}

// refinement_step(a, b, c, t) of math/quadratic.h, without its division when the step is
// provably negligible: |c| <= 2^-70 |t| |b| (no division needed to test it) returns 0.
// Proof that the step it skips is below 2^-69 |t| (with the test's own rounding, (1 + ε)
// times that): refinement_step returns either Newton's -c/b, of magnitude <= 2^-70 |t|; or the
// root of a s² + b s + c nearest 0, which is 2c / (-b ∓ sqrt(b² - 4ac)) with the larger
// denominator, of magnitude <= 2|c| / |b| <= 2^-69 |t|; or, when b² < 4ac, the vertex -b / 2a,
// where b² < 4|a||c| <= 2^-68 |a||t||b| gives |b / 2a| < 2^-69 |t|; or 0 when b = c = 0. As
// ulp(t) >= 2^-53 |t|, the skipped step is under 2^-16 of an ulp of t: t = t_c + x moves by an
// ulp only when t_c + x lies that close to a rounding boundary. NaN (any comparison false),
// and b = 0 with c != 0, take the full step.
inline double side_refinement_step(double a, double b, double c, double t) {
  if (std::fabs(c) <= 0x1p-70 * std::fabs(t) * std::fabs(b)) return 0.0;
  return refinement_step(a, b, c, t);
}

// The roots of α x² + β x + γ = 0, the side's quadratic about W_c, the ray's point at t_c
// (t = t_c + x; β, γ formed there), in order, each refined once: the quadratic re-formed about
// the estimate's own point W(x) = W_c + x U, where γ is nearly zero and accurate, and its root
// nearest zero added. Cheap (two dots), and it recovers the digits γ(W_c) lost when W_c is
// far from the surface. The first root that `offer(t, W(x))` keeps ends the search.
// U is W's change per unit t: the ray's direction V, or its radial part M V.
template <class BetaAt, class GammaAt, class Offer>
void offer_refined_roots(double alpha, double beta_c, double gamma_c, double t_c, const Vec3& w_c,
                         const Vec3& u, BetaAt beta_at, GammaAt gamma_at, Offer offer) {
  const auto roots = solve_side_quadratic(alpha, beta_c, gamma_c);
  if (!roots) return;
  for (double x : {roots->t0, roots->t1}) {
    const Vec3 w_x = w_c + x * u;
    x += side_refinement_step(alpha, beta_at(w_x), gamma_at(w_x), t_c + x);
    if (offer(t_c + x, w_c + x * u)) return;
  }
}

// A side root at t, at W = w about the side's reference point (an apex, a base centre): kept
// when its height h = W·v is on the side, -slack <= h <= H + slack, and t is in the range of
// `nearest` (a NearestHit or a NearestT); normal_at(W - h v), from the radial part, is built
// only for a full query. Whether it was kept is returned (offer_refined_roots' `offer`).
template <class Nearest, class NormalAt>
bool offer_side_hit(Nearest& nearest, double t, const Vec3& w, const Vec3& v, double height,
                    double slack, std::uint32_t face, NormalAt normal_at) {
  const double h = dot(w, v);
  if (!(h >= -slack && h <= height + slack) || !nearest.range().contains(t)) return false;
  nearest.offer_lazy(
      t, [&] { return normal_at(w - h * v); }, face);
  return true;
}

// A working's side quadratic α t² + β t + γ = 0 about the ray origin, solved as a reader
// would (textbook_roots), its numbers shown as the terms alpha, beta, gamma, discriminant and
// the side's height H.
inline TextbookRoots side_quadratic_terms(Working& w, double alpha, double beta, double gamma,
                                          double height) {
  const TextbookRoots r = textbook_roots(alpha, beta, gamma);
  w.term("alpha", alpha);
  w.term("beta", beta);
  w.term("gamma", gamma);
  w.term("discriminant", r.delta);
  w.term("H", height);
  return r;
}

// A working's two side roots t_a, t_b (named by `names`), in that order: each one's height
// h = h0 + t (V·v) shown as the term "h(NAME)", then offered, rejected for `height_reason(h)`
// (empty: on the side) when it is not on the side.
template <class HeightReason>
void offer_side_roots(Working& w, const char* const (&names)[2], double t_a, double t_b, double h0,
                      double v_v, Interval range, HeightReason height_reason) {
  const double ts[2] = {t_a, t_b};
  for (int i = 0; i < 2; ++i) {
    const double h = h0 + ts[i] * v_v;
    w.term(std::string("h(") + names[i] + ")", h);
    w.offer(names[i], ts[i], range, height_reason(h));
  }
}

}  // namespace rt
