// The glyph ramp: characters ordered by how much of the cell their ink covers, dimmest to
// brightest on a dark terminal. Luminance picks the glyph.
#pragma once

#include <string_view>

#include "math/vec3.h"

namespace rt {

// Dimmest (no ink) to brightest (most ink), one glyph per step, ordered by ink coverage.
// tests/terminal/glyph_ramp_test.cpp draws each glyph as a 5x7 bitmap in the manner of
// small terminal fonts and checks that the ink strictly increases along the ramp:
//   ' ' 0, '.' 2, ',' 3, ':' 4, '-' 5, '+' 9, '=' 10, '*' 11, '%' 13, '#' 20, '@' 21
// of 35 pixels. ('+' has less ink than '=', and '%' less than '#', in such fonts.)
inline constexpr std::string_view kGlyphRamp = " .,:-+=*%#@";

// Relative luminance of linear RGB (Rec. 709 / sRGB primaries).
constexpr double luminance(const Color& c) { return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z; }

// The glyph for a linear luminance. The luminance is first encoded with the sRGB transfer
// curve, so that equal steps of the ramp are equal steps of perceived lightness: glyph i of
// n for lightness in [i / n, (i + 1) / n), the last also for 1. Computed by comparing the
// luminance with the first luminance of each bin, found once, so no curve is evaluated per
// glyph (exactly the same glyphs: tests/terminal/glyph_ramp_test.cpp).
char glyph_for_luminance(double linear_luminance);

}  // namespace rt
