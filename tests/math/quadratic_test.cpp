// solve_quadratic against hand-computed roots, and its precision when b² >> 4ac.
#include <cmath>

#include "harness/test.h"
#include "math/quadratic.h"

namespace {

struct QuadraticCase {
  double a, b, c;
  bool has_roots;
  double t0, t1;
};

// (t - 2)(t - 3) = t² - 5t + 6; (t + 1)² = t² + 2t + 1; t² + 1 has no real root;
// 2t² - 8 = 0 → ±2; linear 0·t² + 2t - 4 → 2; t² = 0 → double root 0.
constexpr QuadraticCase kCases[] = {
    {1, -5, 6, true, 2, 3},   {1, 2, 1, true, -1, -1}, {1, 0, 1, false, 0, 0},
    {2, 0, -8, true, -2, 2},  {0, 2, -4, true, 2, 2},  {1, 0, 0, true, 0, 0},
    {-1, 5, -6, true, 2, 3},  {0, 0, 1, false, 0, 0},
};

}  // namespace

TEST(Quadratic, HandComputedRoots) {
  for (const QuadraticCase& k : kCases) {
    const auto roots = rt::solve_quadratic(k.a, k.b, k.c);
    CHECK_EQ(roots.has_value(), k.has_roots);
    if (!roots || !k.has_roots) continue;
    CHECK_NEAR(roots->t0, k.t0, 1e-15);
    CHECK_NEAR(roots->t1, k.t1, 1e-15);
  }
}

TEST(Quadratic, KeepsSmallRootWhenBSquaredDominates) {
  // t² - 1e9 t + 1 = 0: roots 1e9 and 1e-9 (to 1e-27 relative). The schoolbook formula
  // computes the small one as (1e9 - sqrt(1e18 - 4)) / 2 = 0: every digit is lost.
  const auto roots = rt::solve_quadratic(1.0, -1e9, 1.0);
  REQUIRE(roots.has_value());
  CHECK(std::fabs(roots->t0 - 1e-9) <= 1e-9 * 1e-15);
  CHECK(std::fabs(roots->t1 - 1e9) <= 1e9 * 1e-15);
  // The naive form fails, which is why the stable one exists.
  const double naive = (1e9 - std::sqrt(1e18 - 4.0)) / 2.0;
  CHECK(std::fabs(naive - 1e-9) > 1e-10);
}

TEST(Quadratic, NegativeBAndPositiveB) {
  // t² + 1e8 t + 1 = 0: roots -1e8 and -1e-8.
  const auto roots = rt::solve_quadratic(1.0, 1e8, 1.0);
  REQUIRE(roots.has_value());
  CHECK(std::fabs(roots->t1 + 1e-8) <= 1e-8 * 1e-15);
  CHECK(std::fabs(roots->t0 + 1e8) <= 1e8 * 1e-15);
}

TEST(Quadratic, DiscriminantWithCancellation) {
  // b² and 4ac nearly equal: a = 1, b = 2 + 2^-26, c = 1 + 2^-26.
  // Exactly, Δ = (2 + e)² - 4(1 + e) = e² with e = 2^-26 — far below the rounding of b²;
  // the fma-based discriminant recovers it exactly.
  const double e = std::ldexp(1.0, -26);
  const double d = rt::discriminant(1.0, 2.0 + e, 1.0 + e);
  CHECK_EQ(d, e * e);
}

TEST(Quadratic, RootsSortedAndSatisfyEquation) {
  const double as[] = {1e-3, 1, 7.5, -2};
  const double bs[] = {-40, 3, 0.25};
  const double cs[] = {-9, -1e-4, 0.5};
  for (double a : as)
    for (double b : bs)
      for (double c : cs) {
        const auto r = rt::solve_quadratic(a, b, c);
        if (!r) {
          CHECK(b * b - 4 * a * c < 0);
          continue;
        }
        CHECK(r->t0 <= r->t1);
        for (double t : {r->t0, r->t1}) {
          const double residual = a * t * t + b * t + c;
          const double scale = std::fabs(a * t * t) + std::fabs(b * t) + std::fabs(c);
          CHECK(std::fabs(residual) <= 1e-14 * scale);
        }
      }
}
