#include "terminal/glyph_ramp.h"

#include <array>
#include <bit>
#include <cstdint>

#include "terminal/srgb.h"

namespace rt {

namespace {

constexpr int kSteps = static_cast<int>(kGlyphRamp.size());

// The definition: split the perceptual lightness 0..1 into kSteps equal bins; 1.0 itself
// falls into the last.
int bin_of(double linear_luminance) {
  const double lightness = srgb_encode(linear_luminance);  // 0..1, perceptual
  if (!(lightness > 0.0)) return 0;                         // black, and NaN
  const int i = static_cast<int>(lightness * kSteps);
  return i < kSteps ? i : kSteps - 1;
}

// The first luminance of each bin but the first: the least double L with bin_of(L) >= i,
// found by bisection over the bit patterns of the doubles in [0, 1] (ordered as integers,
// as positive doubles are). bin_of only grows with L, so then
//     bin_of(L) = the number of thresholds <= L
// for every L, NaN included (it compares false: bin 0, as srgb_encode maps it to 0).
std::array<double, kSteps - 1> make_thresholds() {
  std::array<double, kSteps - 1> t{};
  for (int i = 1; i < kSteps; ++i) {
    std::uint64_t lo = 0;                                  // bin_of(0) = 0 < i
    std::uint64_t hi = std::bit_cast<std::uint64_t>(1.0);  // bin_of(1) = kSteps - 1 >= i
    while (hi - lo > 1) {
      const std::uint64_t mid = lo + (hi - lo) / 2;
      (bin_of(std::bit_cast<double>(mid)) >= i ? hi : lo) = mid;
    }
    t[static_cast<std::size_t>(i - 1)] = std::bit_cast<double>(hi);
  }
  return t;
}

}  // namespace

char glyph_for_luminance(double linear_luminance) {
  // The bin of the definition without a pow per glyph: counting the thresholds below.
  static const std::array<double, kSteps - 1> thresholds = make_thresholds();
  int i = 0;
  for (const double t : thresholds) i += linear_luminance >= t ? 1 : 0;
  return kGlyphRamp[static_cast<std::size_t>(i)];
}

}  // namespace rt
