// Quaternion identities: unit length kept, agreement with the matrix, composition order,
// a full turn, and rotation about an axis off the origin (T_back · Q · T_go).
#include <cmath>
#include <numbers>
#include <random>

#include "harness/test.h"
#include "harness/vec_check.h"
#include "math/quaternion.h"
#include "math/transform.h"

namespace {

constexpr double kPi = std::numbers::pi;

}  // namespace

TEST(Quaternion, RightHandedAboutY) {
  // 90° about +y turns +x into -z and +z into +x.
  const auto q = rt::Quaternion::from_axis_angle({0, 1, 0}, kPi / 2);
  CHECK_VEC_NEAR(q.rotate({1, 0, 0}), {0, 0, -1}, 1e-15);
  CHECK_VEC_NEAR(q.rotate({0, 0, 1}), {1, 0, 0}, 1e-15);
  // 90° about +z turns +x into +y.
  const auto qz = rt::Quaternion::from_axis_angle({0, 0, 1}, kPi / 2);
  CHECK_VEC_NEAR(qz.rotate({1, 0, 0}), {0, 1, 0}, 1e-15);
}

TEST(Quaternion, UnitLengthAndMatrixAgree) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const rt::Vec3 axis{u(rng), u(rng), u(rng) + 2.0};
    const double angle = 4.0 * u(rng);
    const auto q = rt::Quaternion::from_axis_angle(axis, angle);
    CHECK_NEAR(q.norm(), 1.0, 1e-15);
    const rt::Vec3 v{u(rng), u(rng), u(rng)};
    CHECK_VEC_NEAR(q.rotate(v), q.to_mat3() * v, 1e-14);
    // Length is preserved.
    CHECK_NEAR(rt::length(q.rotate(v)), rt::length(v), 1e-14);
    // The matrix is orthonormal with determinant 1.
    CHECK_NEAR(q.to_mat3().determinant(), 1.0, 1e-14);
  }
}

TEST(Quaternion, CompositionOrder) {
  // (qb * qa) rotates by qa first: x --(90° about z)--> y --(90° about x)--> z.
  const auto qa = rt::Quaternion::from_axis_angle({0, 0, 1}, kPi / 2);
  const auto qb = rt::Quaternion::from_axis_angle({1, 0, 0}, kPi / 2);
  CHECK_VEC_NEAR((qb * qa).rotate({1, 0, 0}), {0, 0, 1}, 1e-15);
  // The other order gives a different answer: x --(about x)--> x --(about z)--> y.
  CHECK_VEC_NEAR((qa * qb).rotate({1, 0, 0}), {0, 1, 0}, 1e-15);
  // And matches the product of the matrices in the same order.
  const rt::Mat3 m = qb.to_mat3() * qa.to_mat3();
  const rt::Mat3 mq = (qb * qa).to_mat3();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) CHECK_NEAR(m.m[i][j], mq.m[i][j], 1e-15);
}

TEST(Quaternion, FullTurnIsIdentityInSteps) {
  // 360 steps of 1° composed (and renormalised) come back to the identity rotation.
  const auto step = rt::Quaternion::from_axis_angle({1, 2, 3}, kPi / 180.0);
  rt::Quaternion q;
  for (int i = 0; i < 360; ++i) q = (step * q).normalized();
  const rt::Vec3 v{0.3, -1.2, 2.5};
  CHECK_VEC_NEAR(q.rotate(v), v, 1e-12);
  // A single 2π turn: q = -1, the same rotation.
  const auto full = rt::Quaternion::from_axis_angle({0, 1, 0}, 2 * kPi);
  CHECK_NEAR(full.w, -1.0, 1e-15);
  CHECK_VEC_NEAR(full.rotate(v), v, 1e-14);
}

TEST(Quaternion, RotationAboutOffOriginAxis) {
  // 90° about the vertical axis through (2, 0, 0): the axis point stays; (3, 0, 0) — one
  // unit along +x from it — goes to (2, 0, -1).
  const auto q = rt::Quaternion::from_axis_angle({0, 1, 0}, kPi / 2);
  const rt::Transform t = rt::Transform::rotate_about(q, {2, 0, 0});
  CHECK_VEC_NEAR(t.apply_point({2, 5, 0}), {2, 5, 0}, 1e-15);
  CHECK_VEC_NEAR(t.apply_point({3, 0, 0}), {2, 0, -1}, 1e-15);
  // The inverse undoes it.
  CHECK_VEC_NEAR(t.inverse().apply_point(t.apply_point({1, 2, 3})), {1, 2, 3}, 1e-14);
}
