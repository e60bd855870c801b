// CellGrid -> the colours a viewer sees, one per sample, to measure an encoding's error.
//
// Per sample of a cell (samples_per_cell(grid.encoding) of them):
//   mosaic symbols (blocks, quadrants, sextants, and the space and full block): the
//     foreground where the symbol's mask has ink, else the background;
//   any other glyph (the ramp in Glyphs mode): the foreground for the whole cell, treating
//     the glyph as a swatch of its colour, and a space the background;
//   the terminal's default colours are taken as white on black (kDefaultFg, kDefaultBg);
//   Mono cells (both colours default) show the grey of the lightness their ramp glyph
//     stands for, the centre of its bin (glyph i of n: (i + 0.5) / n in encoded sRGB).
#pragma once

#include <vector>

#include "render/image.h"
#include "terminal/cell_grid.h"

namespace rt {

inline constexpr Rgb8 kDefaultFg{255, 255, 255};
inline constexpr Rgb8 kDefaultBg{0, 0, 0};

struct DecodedImage {
  int width = 0;            // cols * sx
  int height = 0;           // rows * sy
  std::vector<Rgb8> color;  // row-major, top row first
  const Rgb8& at(int x, int y) const {
    return color[static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)];
  }
};

DecodedImage decode_samples(const CellGrid& grid);

// The root-mean-square difference, in 8-bit sRGB levels (0..255) over all three channels of
// every sample, between the image's samples (sRGB encoded, not rounded) and what the grid
// shows. The image must have at least the grid's samples; extra ones are ignored.
double rms_error_srgb(const Image& image, const CellGrid& grid);

}  // namespace rt
