#include "terminal/ascii.h"

#include "terminal/glyph_ramp.h"

namespace rt {

std::string encode_ascii(const Image& image) {
  std::string out;
  out.reserve(static_cast<size_t>(image.width + 1) * static_cast<size_t>(image.height));
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) out += glyph_for_luminance(luminance(image.at(x, y)));
    out += '\n';
  }
  return out;
}

}  // namespace rt
