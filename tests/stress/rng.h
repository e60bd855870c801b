// The seeded generator of the stress tests' rays: uniform numbers, log-uniform scales and
// random unit vectors, all from one std::mt19937_64, so every run draws the same rays.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

#include "math/vec3.h"

namespace stress {

class Rng {
 public:
  explicit Rng(std::uint32_t seed) : e_(seed) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<>(lo, hi)(e_); }
  double log_uniform(double lo, double hi) {
    return std::exp(uniform(std::log(lo), std::log(hi)));
  }
  // A unit vector, uniform on the sphere: a point of the unit ball (not too near its centre,
  // where the direction is all rounding), normalised.
  rt::Vec3 unit() {
    for (;;) {
      const rt::Vec3 v{uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)};
      const double l2 = rt::length_squared(v);
      if (l2 > 1e-4 && l2 <= 1) return v / std::sqrt(l2);
    }
  }
  // A unit vector orthogonal to unit `d`.
  rt::Vec3 orthogonal(const rt::Vec3& d) {
    for (;;) {
      const rt::Vec3 w = unit();
      const rt::Vec3 o = w - rt::dot(w, d) * d;
      if (rt::length_squared(o) > 1e-4) return rt::normalize(o);
    }
  }

 private:
  std::mt19937_64 e_;
};

}  // namespace stress
