#include "terminal/srgb.h"

#include <array>
#include <cmath>

namespace rt {

namespace {

using SrgbTable = std::array<double, kSrgbTableSize + 2>;  // one spare entry for x = 1

SrgbTable make_table() {
  SrgbTable t{};
  for (int i = 0; i <= kSrgbTableSize; ++i) t[size_t(i)] = srgb_encode(double(i) / kSrgbTableSize);
  t[kSrgbTableSize + 1] = 1.0;
  return t;
}

}  // namespace

double srgb_encode_tabulated(double linear) {
  static const SrgbTable table = make_table();
  if (!(linear > 0.0)) return 0.0;  // also maps NaN to 0
  if (linear >= 1.0) return 1.0;
  // x = linear * N = i + f, 0 <= f < 1: value = t[i] + f (t[i+1] - t[i]).
  const double x = linear * kSrgbTableSize;
  const double i = std::floor(x);
  const size_t k = static_cast<size_t>(i);
  return table[k] + (x - i) * (table[k + 1] - table[k]);
}

}  // namespace rt
