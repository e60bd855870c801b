#include "terminal/decode.h"

#include <cassert>
#include <cmath>

#include "terminal/glyph_ramp.h"
#include "terminal/mosaic.h"

namespace rt {

namespace {

using namespace cell_flag;

Rgb8 ramp_grey(const std::string& glyph) {
  const size_t i = glyph.size() == 1 ? kGlyphRamp.find(glyph[0]) : std::string_view::npos;
  if (i == std::string_view::npos) return kDefaultFg;
  const double lightness = (static_cast<double>(i) + 0.5) / static_cast<double>(kGlyphRamp.size());
  return round_to_rgb8(Color{lightness, lightness, lightness});
}

}  // namespace

DecodedImage decode_samples(const CellGrid& grid) {
  const SamplesPerCell spc = samples_per_cell(grid.encoding);
  DecodedImage out;
  out.width = grid.cols * spc.sx;
  out.height = grid.rows * spc.sy;
  out.color.resize(static_cast<size_t>(out.width) * static_cast<size_t>(out.height));
  const unsigned full = grid.encoding == CellEncoding::Glyphs ? 1u : full_mask(grid.encoding);
  for (int row = 0; row < grid.rows; ++row) {
    for (int col = 0; col < grid.cols; ++col) {
      const Cell& cell = grid.at(col, row);
      Rgb8 fg = (cell.flags & kFgDefault) ? kDefaultFg : cell.fg;
      Rgb8 bg = (cell.flags & kBgDefault) ? kDefaultBg : cell.bg;
      unsigned mask = full;
      if (cell.flags & kSolid) {
        fg = bg;
      } else if ((cell.flags & kFgDefault) && (cell.flags & kBgDefault)) {
        fg = ramp_grey(cell.glyph);
      } else if (grid.encoding != CellEncoding::Glyphs) {
        const std::optional<unsigned> m = mosaic_mask(grid.encoding, cell.glyph);
        mask = m ? *m : (cell.glyph == " " ? 0u : full);
      } else if (cell.glyph == " ") {
        mask = 0;
      }
      for (int j = 0; j < spc.sy; ++j) {
        for (int i = 0; i < spc.sx; ++i) {
          const unsigned bit = grid.encoding == CellEncoding::Glyphs ? 1u : 1u << (j * spc.sx + i);
          const size_t index = static_cast<size_t>(row * spc.sy + j) * size_t(out.width) +
                               static_cast<size_t>(col * spc.sx + i);
          out.color[index] = (mask & bit) ? fg : bg;
        }
      }
    }
  }
  return out;
}

double rms_error_srgb(const Image& image, const CellGrid& grid) {
  const DecodedImage seen = decode_samples(grid);
  assert(image.width >= seen.width && image.height >= seen.height);
  double sum = 0.0;
  for (int y = 0; y < seen.height; ++y) {
    for (int x = 0; x < seen.width; ++x) {
      const Color want = 255.0 * srgb_encode(image.at(x, y));
      const Rgb8 got = seen.at(x, y);
      const Color d = want - Color{double(got.r), double(got.g), double(got.b)};
      sum += dot(d, d);
    }
  }
  const double n = 3.0 * seen.width * seen.height;
  return n > 0 ? std::sqrt(sum / n) : 0.0;
}

}  // namespace rt
