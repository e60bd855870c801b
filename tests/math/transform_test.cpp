// Transforms: composition order, inverses, normals with the inverse transpose.
#include "harness/test.h"
#include "harness/vec_check.h"
#include "math/transform.h"

TEST(Transform, OrderOfComposition) {
  // translate * scale applies the scale first: (1,0,0) -> (2,0,0) -> (2,0,-10).
  const auto t = rt::Transform::translate({0, 0, -10}) * rt::Transform::scale({2, 2, 2});
  CHECK_VEC_NEAR(t.apply_point({1, 0, 0}), {2, 0, -10}, 0);
  const auto u = rt::Transform::scale({2, 2, 2}) * rt::Transform::translate({0, 0, -10});
  CHECK_VEC_NEAR(u.apply_point({1, 0, 0}), {2, 0, -20}, 0);
}

TEST(Transform, InverseAndDirections) {
  const auto t = rt::Transform::translate({1, 2, 3}) * rt::Transform::scale({2, 4, 0.5});
  const rt::Point3 p{0.5, -1, 7};
  CHECK_VEC_NEAR(t.inverse().apply_point(t.apply_point(p)), p, 1e-15);
  // Directions ignore the translation.
  CHECK_VEC_NEAR(t.apply_vector({1, 1, 1}), {2, 4, 0.5}, 0);
  CHECK(rt::Transform().is_identity());
  CHECK(!t.is_identity());
}

TEST(Transform, NormalsUseInverseTranspose) {
  // The plane x + y = 0 (normal (1,1,0)) scaled by (2,1,1) becomes x/2 + y = 0, whose
  // normal is (1/2, 1, 0): not the scaled normal (2, 1, 0).
  const auto t = rt::Transform::scale({2, 1, 1});
  const rt::Vec3 n = rt::normalize(t.apply_normal({1, 1, 0}));
  CHECK_VEC_NEAR(n, rt::normalize(rt::Vec3{0.5, 1, 0}), 1e-15);
  // It stays orthogonal to transformed tangents.
  const rt::Vec3 tangent = t.apply_vector({1, -1, 0});
  CHECK_NEAR(rt::dot(n, tangent), 0.0, 1e-15);
}

TEST(Transform, RayKeepsT) {
  const auto t = rt::Transform::translate({0, 0, -10}) * rt::Transform::scale({3, 3, 3});
  const rt::Ray r{{1, 2, 3}, {0.1, -0.4, 2}};
  const rt::Ray r_obj = t.inverse().apply_ray(r);
  for (double time : {0.0, 0.5, 2.0})
    CHECK_VEC_NEAR(t.apply_point(r_obj.at(time)), r.at(time), 1e-14);
}
