// Rgb8: a colour as a terminal is told it, 8-bit sRGB per channel. Every Rgb8 made from a
// linear Color goes through `to_rgb8` (sRGB transfer curve, then rounding to 8 bits).
#pragma once

#include <cmath>
#include <cstdint>
#include <ostream>

#include "math/vec3.h"
#include "terminal/srgb.h"

namespace rt {

struct Rgb8 {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;

  friend constexpr bool operator==(const Rgb8&, const Rgb8&) = default;
};

inline std::ostream& operator<<(std::ostream& out, const Rgb8& c) {
  return out << "rgb(" << int{c.r} << ',' << int{c.g} << ',' << int{c.b} << ')';
}

// Per-channel sRGB encoding of linear light: the result is still 0..1, not yet quantised.
inline Color srgb_encode(const Color& linear) {
  return {srgb_encode(linear.x), srgb_encode(linear.y), srgb_encode(linear.z)};
}

// The same through the tabulated curve (srgb.h), for loops over every sample of a frame.
inline Color srgb_encode_tabulated(const SrgbTable& table, const Color& linear) {
  return {srgb_encode_tabulated(table, linear.x), srgb_encode_tabulated(table, linear.y),
          srgb_encode_tabulated(table, linear.z)};
}
inline Color srgb_encode_tabulated(const Color& linear) {
  return srgb_encode_tabulated(srgb_table(), linear);
}

// Rounds encoded sRGB values in 0..1 to 8 bits (clamped). Only for colours already encoded:
// the cell fit averages encoded values, and the dither offsets them, before rounding.
inline Rgb8 round_to_rgb8(const Color& encoded) {
  // Rounds half away from zero, as std::lround, without the call: x = v 255 is in [0, 255],
  // so the integer part i is exact and so is the fraction x - i. The clamp has no branches,
  // which colour values would mispredict: NaN and v <= 0 give 0, v >= 1 give 255.
  const auto channel = [](double v) {
    const double x = (v > 0.0 ? (v < 1.0 ? v : 1.0) : 0.0) * 255.0;
    const int i = static_cast<int>(x);
    return static_cast<std::uint8_t>(i + static_cast<int>(x - i >= 0.5));
  };
  return {channel(encoded.x), channel(encoded.y), channel(encoded.z)};
}

// THE conversion from linear Color to terminal colour: sRGB encode, round to 8 bits.
inline Rgb8 to_rgb8(const Color& linear) { return round_to_rgb8(srgb_encode(linear)); }

// Encoded sRGB 0..1 of an Rgb8, and its linear light.
inline Color to_encoded(Rgb8 c) { return Color{c.r / 255.0, c.g / 255.0, c.b / 255.0}; }
inline Color to_linear(Rgb8 c) {
  return {srgb_decode(c.r / 255.0), srgb_decode(c.g / 255.0), srgb_decode(c.b / 255.0)};
}

}  // namespace rt
