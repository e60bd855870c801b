// Interval: the valid range of the ray parameter t (or any closed range of reals).
#pragma once

#include <limits>

namespace rt {

struct Interval {
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();

  constexpr Interval() = default;
  constexpr Interval(double lo, double hi) : min(lo), max(hi) {}

  constexpr bool empty() const { return !(min <= max); }
  // min <= x <= max
  constexpr bool contains(double x) const { return min <= x && x <= max; }
  // min < x < max
  constexpr bool surrounds(double x) const { return min < x && x < max; }

  static constexpr Interval positive() {
    return {0.0, std::numeric_limits<double>::infinity()};
  }
};

}  // namespace rt
