// The sRGB transfer curve: linear light <-> encoded sRGB values, both in 0..1.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

namespace rt {

// IEC 61966-2-1: 12.92·c below 0.0031308, else 1.055·c^(1/2.4) - 0.055. Clamped to 0..1.
inline double srgb_encode(double linear) {
  if (!(linear > 0.0)) return 0.0;  // also maps NaN to 0
  if (linear >= 1.0) return 1.0;
  return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
}

// The same curve tabulated, for the encoders' loops over every sample of a frame, where pow
// costs more than all the rest of a cell's two-colour fit: linear interpolation between
// kSrgbTableSize + 1 exact points, within 1e-5 of srgb_encode (about 0.003 of an 8-bit
// level; tests/terminal/palette_test.cpp checks it). Clamped to 0..1 like srgb_encode.
inline constexpr int kSrgbTableSize = 8192;
using SrgbTable = std::array<double, kSrgbTableSize + 2>;  // one spare entry for x = 1
SrgbTable make_srgb_table();
const SrgbTable& srgb_table();  // made once

// With the table at hand: loops fetch it once, not once per value (a static's guard).
inline double srgb_encode_tabulated(const SrgbTable& table, double linear) {
  // Clamped without branches (colour values are not predictable): NaN and values <= 0 give
  // x = 0 and so table[0] = 0; values >= 1 give x = N, f = 0 and so table[N] = 1.
  const double c = linear > 0.0 ? (linear < 1.0 ? linear : 1.0) : 0.0;
  // x = c * N = i + f, 0 <= f < 1: value = t[i] + f (t[i+1] - t[i]). x >= 0, so the
  // conversion to an integer is the floor (and needs no call to floor).
  const double x = c * kSrgbTableSize;
  const std::size_t k = static_cast<std::size_t>(x);
  const double i = static_cast<double>(k);
  return table[k] + (x - i) * (table[k + 1] - table[k]);
}
inline double srgb_encode_tabulated(double linear) {
  return srgb_encode_tabulated(srgb_table(), linear);
}

inline double srgb_decode(double encoded) {
  if (!(encoded > 0.0)) return 0.0;
  if (encoded >= 1.0) return 1.0;
  return encoded <= 0.04045 ? encoded / 12.92 : std::pow((encoded + 0.055) / 1.055, 2.4);
}

}  // namespace rt
