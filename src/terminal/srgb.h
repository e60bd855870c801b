// The sRGB transfer curve: linear light <-> encoded sRGB values, both in 0..1.
#pragma once

#include <cmath>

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
double srgb_encode_tabulated(double linear);

inline double srgb_decode(double encoded) {
  if (!(encoded > 0.0)) return 0.0;
  if (encoded >= 1.0) return 1.0;
  return encoded <= 0.04045 ? encoded / 12.92 : std::pow((encoded + 0.055) / 1.055, 2.4);
}

}  // namespace rt
