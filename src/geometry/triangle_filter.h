// The triangle pre-filter: the watertight test's same-sign decision (mesh.cpp) in float,
// four triangles at once, with a bound on its error, so that it rejects only triangles the
// exact test rejects.
//
// The filter computes in float what the exact test computes in double: the corners relative
// to the ray origin, sheared, and the edge functions U, V, W (mesh.cpp's notation). It says
// "miss" only when two of them have strictly opposite signs by more than a bound B on the
// difference between the float value and the double test's value. The double values then
// have strictly opposite signs too (neither is 0, so neither is recomputed in long double),
// and the exact test says miss. Every other triangle goes on to the exact test, which
// decides alone: hits, t and faces are the exact test's, bit for bit.
//
// The bound. Let R bound every |coordinate| of the mesh's corners and Om every |coordinate|
// of the ray origin; u = 2^-24. Against the exact values of the double test's formulas
// (with its shear constants S_x, S_y; |S| <= 1, as kz is the dominant axis):
//  - a corner and the origin rounded to float are off by <= u R and u Om; the difference
//    d = q - o rounds by u |q - o|, so |d - D| <= 2u (R + Om) (to first order in u);
//  - x = d_kx - s_x d_kz, s_x = fl(S_x): the errors of d, the rounding of s_x, of the product
//    and of the difference give |x - X| <= 8u (R + Om); E = 16u (R + Om) is twice that;
//  - an edge function, say U = x_C y_B - y_C x_B: |x_C y_B - X_C Y_B| <= |x_C| E +
//    (|y_B| + E) E, and the same for the other product, so the inputs' errors move U by
//    <= E S + 2 E², S = the sum of |x| and |y| over the three corners; the two products and
//    the difference round by <= 2.1u (|x_C y_B| + |y_C x_B|) <= 2.1u S² / 4 (AM-GM);
//  - the double test is off from the same exact values by terms of the same form with
//    2^-53 for u: a hair of the slack that the factors of 2 leave.
// So B = 2 S (E + u S) + 4 E², evaluated in float (its own roundings are within the same
// slack), plus a floor of 2^-120 for underflow (a subnormal or zero result has an absolute
// error); E gets that floor too. Where floats could overflow (R + Om > 1e18) or the ray is
// not valid, the filter is off and passes every triangle; an inf or NaN inside it fails
// both comparisons, which also passes the triangle.
#pragma once

#include <algorithm>  // std::max
#include <cmath>
#include <cstdint>
#include <limits>

#include "math/vec3.h"

namespace rt {

// The corners of four triangles rounded to float, side by side: p[corner][axis][lane].
struct CornerBlock {
  float p[3][3][4];
};

// What the filter needs from a ray, once per ray: the origin as floats and the shear, in
// the permuted axes of the watertight test, and the error bound E.
struct FilterRay {
  static constexpr double kUnit = 0x1p-24;       // u, float's unit roundoff
  static constexpr double kFloor = 0x1p-120;     // covers underflow's absolute errors
  static constexpr double kMaxMagnitude = 1e18;  // R + Om beyond this: the filter is off

  // kx, ky, kz, sx, sy as WatertightRay has them; max_coordinate is R.
  FilterRay(const Point3& origin, int kx, int ky, int kz, double sx, double sy,
            double max_coordinate, bool valid) {
    // Plain comparisons, not std::fmax (a library call): a NaN origin is not valid anyway.
    const double om =
        std::max(std::fabs(origin.x), std::max(std::fabs(origin.y), std::fabs(origin.z)));
    const double magnitude = max_coordinate + om;
    on = valid && magnitude <= kMaxMagnitude;  // false for NaN too
    if (!on) return;
    ox = static_cast<float>(origin[kx]);
    oy = static_cast<float>(origin[ky]);
    oz = static_cast<float>(origin[kz]);
    this->sx = static_cast<float>(sx);
    this->sy = static_cast<float>(sy);
    this->kx = kx;
    this->ky = ky;
    this->kz = kz;
    // E rounded up to a float (its double value is exact enough; 1 + 2^-20 covers both
    // roundings).
    e = static_cast<float>((16.0 * kUnit * magnitude + kFloor) * (1.0 + 0x1p-20));
  }

  float ox = 0, oy = 0, oz = 0;
  float sx = 0, sy = 0;
  float e = 0;
  int kx = 0, ky = 1, kz = 2;
  bool on = false;
};

// Bit l is set when lane l of the block may be hit (the exact test must decide), clear
// when the exact test certainly misses it. Loops over the lanes innermost, so the compiler
// tests the four side by side.
inline unsigned maybe_hits(const FilterRay& ray, const CornerBlock& block) {
  if (!ray.on) return 0xfu;
  constexpr float kU = static_cast<float>(FilterRay::kUnit);
  constexpr float kFloor = static_cast<float>(FilterRay::kFloor);
  // Translate to the origin and shear: x = d_kx - s_x d_kz, y = d_ky - s_y d_kz.
  float x[3][4], y[3][4];
  for (int k = 0; k < 3; ++k) {
    const float* px = block.p[k][ray.kx];
    const float* py = block.p[k][ray.ky];
    const float* pz = block.p[k][ray.kz];
    for (int l = 0; l < 4; ++l) {
      const float dz = pz[l] - ray.oz;
      const float shear_x = ray.sx * dz;
      const float shear_y = ray.sy * dz;
      x[k][l] = (px[l] - ray.ox) - shear_x;
      y[k][l] = (py[l] - ray.oy) - shear_y;
    }
  }
  // The edge functions, their bound, and the strict opposite-sign rule.
  const float e = ray.e;
  const float floor = 4.0f * e * e + kFloor;
  int keep[4];
  for (int l = 0; l < 4; ++l) {
    const float u1 = x[2][l] * y[1][l], u2 = y[2][l] * x[1][l];
    const float v1 = x[0][l] * y[2][l], v2 = y[0][l] * x[2][l];
    const float w1 = x[1][l] * y[0][l], w2 = y[1][l] * x[0][l];
    const float u = u1 - u2, v = v1 - v2, w = w1 - w2;
    const float s = std::fabs(x[0][l]) + std::fabs(x[1][l]) + std::fabs(x[2][l]) +
                    std::fabs(y[0][l]) + std::fabs(y[1][l]) + std::fabs(y[2][l]);
    const float b = 2.0f * s * (e + kU * s) + floor;
    const int positive = (u > b) | (v > b) | (w > b);
    const int negative = (u < -b) | (v < -b) | (w < -b);
    keep[l] = 1 - (positive & negative);
  }
  return unsigned(keep[0]) | unsigned(keep[1]) << 1 | unsigned(keep[2]) << 2 |
         unsigned(keep[3]) << 3;
}

}  // namespace rt
