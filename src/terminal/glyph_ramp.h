// The glyph ramp: characters ordered by how much of the cell their ink covers, dimmest to
// brightest on a dark terminal. Luminance picks the glyph.
#pragma once

#include <string_view>

#include "math/vec3.h"

namespace rt {

// Dimmest (no ink) to brightest (most ink), one glyph per step. The order follows the
// ink coverage of the glyphs in common monospace fonts; tests/terminal checks it against
// our own 5x7 bitmaps of the same glyphs.
inline constexpr std::string_view kGlyphRamp = " .,:-=+*#%@";

// Relative luminance of linear RGB (Rec. 709 / sRGB primaries).
constexpr double luminance(const Color& c) { return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z; }

// The glyph for a linear luminance. The luminance is first encoded with the sRGB transfer
// curve, so that equal steps of the ramp are equal steps of perceived lightness.
char glyph_for_luminance(double linear_luminance);

}  // namespace rt
