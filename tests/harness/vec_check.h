// CHECK_VEC_NEAR(a, b, tol): every component of two Vec3 within tol, reported at the caller's
// line with both vectors. A function behind a variadic macro, so braced vectors such as
// {2, 0, -10} can be passed.
#pragma once

#include <cmath>

#include "harness/test.h"
#include "math/vec3.h"

namespace test {

inline void check_vec_near(const char* file, int line, const char* text, const rt::Vec3& a,
                           const rt::Vec3& b, double tol) {
  if (std::fabs(a.x - b.x) <= tol && std::fabs(a.y - b.y) <= tol && std::fabs(a.z - b.z) <= tol)
    return;
  report_failure(file, line,
                 std::string("CHECK_VEC_NEAR(") + text + "): " + to_text(a) + " vs " + to_text(b));
}

}  // namespace test

#define CHECK_VEC_NEAR(...) ::test::check_vec_near(__FILE__, __LINE__, #__VA_ARGS__, __VA_ARGS__)
