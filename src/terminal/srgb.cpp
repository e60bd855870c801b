#include "terminal/srgb.h"

#include <array>
#include <cmath>

namespace rt {

SrgbTable make_srgb_table() {
  SrgbTable t{};
  for (int i = 0; i <= kSrgbTableSize; ++i) t[size_t(i)] = srgb_encode(double(i) / kSrgbTableSize);
  t[kSrgbTableSize + 1] = 1.0;
  return t;
}

const SrgbTable& srgb_table() {
  static const SrgbTable table = make_srgb_table();
  return table;
}

}  // namespace rt
