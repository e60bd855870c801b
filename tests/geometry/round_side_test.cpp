// Tests of src/geometry/round_side.h's fma-free solve: side_discriminant and
// solve_side_quadratic return, to the bit, what math/quadratic.h's discriminant and
// solve_quadratic return, on seeded coefficients across the whole exponent range, on
// near-double roots where b² and 4ac cancel, and at the edges of exact_product_range
// (2^±450, just inside and just outside), zeros, subnormals, infinities and NaN; and
// side_refinement_step skips only steps below 2^-69 |t|, tested at the edge of its bound in
// each of refinement_step's branches.
#include "geometry/round_side.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "harness/test.h"
#include "math/quadratic.h"

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The same double to the bit, or both NaN.
bool same_bits(double a, double b) {
  if (std::isnan(a) && std::isnan(b)) return true;
  std::uint64_t x = 0, y = 0;
  std::memcpy(&x, &a, sizeof x);
  std::memcpy(&y, &b, sizeof y);
  return x == y;
}

// Whether the two solves agree: both without roots, or both roots to the bit.
bool same_roots(double a, double b, double c) {
  const auto want = rt::solve_quadratic(a, b, c);
  const auto got = rt::solve_side_quadratic(a, b, c);
  if (!want || !got) return !want && !got;
  return same_bits(want->t0, got->t0) && same_bits(want->t1, got->t1);
}

// Checks one coefficient triple, both functions.
void check_triple(double a, double b, double c) {
  TEST_CONTEXT("a = " << a << ", b = " << b << ", c = " << c);
  CHECK(same_bits(rt::discriminant(a, b, c), rt::side_discriminant(a, b, c)));
  CHECK(same_roots(a, b, c));
}

// The edge values of the product range and of the double format, both signs.
std::vector<double> edge_values() {
  const double base[] = {0.0,      0x1p-450,      0x1p-450 * (1 - 0x1p-53),
                         0x1p-451, 0x1p450,       0x1p450 * (1 + 0x1p-52),
                         0x1p451,  0x1p-1074,     std::numeric_limits<double>::min(),
                         0x1p1023, kInf,          kNaN,
                         1.0,      1.0 + 0x1p-52, 3.0,
                         0x1p-225, 0x1p225,       0x1.fffffffffffffp-1};
  std::vector<double> out;
  for (double x : base) {
    out.push_back(x);
    out.push_back(-x);
  }
  return out;
}

TEST(RoundSide, SideDiscriminantMatchesAtTheRangeEdges) {
  const std::vector<double> edges = edge_values();
  for (double a : edges) {
    for (double b : edges) {
      for (double c : edges) check_triple(a, b, c);
    }
  }
}

TEST(RoundSide, SideDiscriminantMatchesOnSeededCoefficients) {
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> mantissa(-2.0, 2.0);
  std::uniform_int_distribution<int> exponent(-520, 520);
  for (int i = 0; i < 200000; ++i) {
    const double a = std::ldexp(mantissa(rng), exponent(rng));
    const double b = std::ldexp(mantissa(rng), exponent(rng));
    const double c = std::ldexp(mantissa(rng), exponent(rng));
    check_triple(a, b, c);
  }
}

// b² = 4ac up to rounding (a near-double root), where the fma errors decide Δ's sign, at
// scales from 2^-440 to 2^440 (inside the range) and past it.
TEST(RoundSide, SideDiscriminantMatchesNearDoubleRoots) {
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> u(0.5, 1.0);
  for (int scale = -500; scale <= 500; scale += 20) {
    for (int i = 0; i < 500; ++i) {
      const double a = std::ldexp(u(rng), scale), r = u(rng);
      const double b = -2.0 * a * r;
      const double c = a * r * r * (1.0 + (i % 7 - 3) * 0x1p-52);
      check_triple(a, b, c);
      check_triple(-a, -b, -c);
    }
  }
}

// One refinement case: a s² + b s + c = 0 refined about an estimate t.
struct StepCase {
  const char* branch;
  double a, b, t;
};

// At the bound |c| = 2^-70 |t| |b| the step is skipped, and the full step it skips is below
// 2^-69 |t| (the proof in round_side.h); one ulp of c past it, the full step is taken, bit for
// bit.
TEST(RoundSide, RefinementSkipsOnlyNegligibleSteps) {
  const StepCase cases[] = {
      {"Newton", 1.0, 1.0, 1.0},
      {"Newton, far t", 0.5, -3.0, 1e8},
      {"nearest real root (a s large next to b)", -0x1p70, 1.0, 1.0},
      {"a s large next to b, a > 0 (vertex or real root by the sign of c)", 0x1p70, -1.0, 4.0},
      {"vertex (b^2 < 4ac)", 0x1p80, 0x1p-70, 1.0},
      {"vertex, negative t", -0x1p80, -0x1p-70, -2.0},
  };
  for (const StepCase& k : cases) {
    TEST_CONTEXT(k.branch);
    for (double sign : {1.0, -1.0}) {
      const double edge = sign * 0x1p-70 * std::fabs(k.t) * std::fabs(k.b);
      CHECK_EQ(rt::side_refinement_step(k.a, k.b, edge, k.t), 0.0);
      CHECK(std::fabs(rt::refinement_step(k.a, k.b, edge, k.t)) <=
            0x1p-69 * (1 + 0x1p-50) * std::fabs(k.t));
      const double past = std::nextafter(edge, sign * kInf);
      CHECK(same_bits(rt::side_refinement_step(k.a, k.b, past, k.t),
                      rt::refinement_step(k.a, k.b, past, k.t)));
    }
  }
  // b = 0 skips only c = 0 (a step of 0 either way); NaN always takes the full step.
  CHECK_EQ(rt::side_refinement_step(1.0, 0.0, 0.0, 1.0), 0.0);
  CHECK(same_bits(rt::side_refinement_step(1.0, 0.0, 0x1p-70, 1.0),
                  rt::refinement_step(1.0, 0.0, 0x1p-70, 1.0)));
  CHECK(std::isnan(rt::side_refinement_step(1.0, kNaN, 1.0, 1.0)) ==
        std::isnan(rt::refinement_step(1.0, kNaN, 1.0, 1.0)));
}

}  // namespace
