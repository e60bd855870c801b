// Vector products and matrix inverses against hand-computed values.
#include <cmath>
#include <limits>

#include "harness/test.h"
#include "math/mat3.h"
#include "math/vec3.h"

TEST(Vec3, NamedProducts) {
  const rt::Vec3 a{1, 2, 3}, b{4, -5, 6};
  CHECK_EQ(rt::dot(a, b), 1 * 4 - 2 * 5 + 3 * 6);
  CHECK_EQ(rt::cross(a, b), (rt::Vec3{2 * 6 + 3 * 5, 3 * 4 - 1 * 6, -1 * 5 - 2 * 4}));
  CHECK_EQ(rt::hadamard(a, b), (rt::Vec3{4, -10, 18}));
  CHECK_EQ(rt::cross(rt::Vec3{1, 0, 0}, rt::Vec3{0, 1, 0}), (rt::Vec3{0, 0, 1}));
  CHECK_NEAR(rt::length(rt::Vec3{3, 4, 12}), 13.0, 0);
}

TEST(Mat3, InverseAndDeterminant) {
  const rt::Mat3 m = rt::Mat3::from_rows({2, 0, 1}, {1, 3, 0}, {0, 1, 4});
  CHECK_NEAR(m.determinant(), 2 * 12 - 0 + 1 * 1, 1e-15);  // 25
  const rt::Mat3 p = m * m.inverse();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) CHECK_NEAR(p.m[i][j], i == j ? 1.0 : 0.0, 1e-15);
  // M = I - d dᵀ projects onto the plane orthogonal to d: M d = 0.
  const rt::Vec3 d = rt::normalize(rt::Vec3{1, 2, 2});
  const rt::Mat3 proj = rt::Mat3::identity() - rt::Mat3::outer(d, d);
  const rt::Vec3 md = proj * d;
  CHECK_NEAR(rt::length(md), 0.0, 1e-15);
}

// nan_skipping_min / _max behave as std::fmin / std::fmax: a NaN operand gives the other.
TEST(Vec3, NanSkippingMinAndMaxAgreeWithFminFmax) {
  const double nan = std::nan("");
  const double inf = std::numeric_limits<double>::infinity();
  const double values[] = {-inf, -2.5, -1e-300, 0.0, 1.0, 3.0, inf, nan};
  int wrong = 0;
  const auto same = [](double a, double b) { return (a != a && b != b) || a == b; };
  for (double a : values) {
    for (double b : values) {
      if (!same(rt::nan_skipping_min(a, b), std::fmin(a, b))) ++wrong;
      if (!same(rt::nan_skipping_max(a, b), std::fmax(a, b))) ++wrong;
    }
  }
  CHECK_EQ(wrong, 0);
  CHECK_EQ(rt::max_component({1.0, nan, -4.0}), 1.0);
}
