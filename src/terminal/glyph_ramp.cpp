#include "terminal/glyph_ramp.h"

#include "terminal/srgb.h"

namespace rt {

char glyph_for_luminance(double linear_luminance) {
  const double lightness = srgb_encode(linear_luminance);  // 0..1, perceptual
  const int steps = static_cast<int>(kGlyphRamp.size());
  // Split 0..1 into `steps` equal bins; 1.0 itself falls into the last.
  int i = static_cast<int>(lightness * steps);
  if (i >= steps) i = steps - 1;
  return kGlyphRamp[static_cast<size_t>(i)];
}

}  // namespace rt
