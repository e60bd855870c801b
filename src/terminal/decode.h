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

#include <optional>
#include <string_view>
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

// What a terminal shows after a File-layout frame (encode_frame): the glyph written into
// each cell with the SGR colours in effect when it was written, as a grid of `cols` x `rows`
// cells of `encoding` and `mode`. It reads what encode_frame writes and nothing more: SGR
// (0, 39, 49, 30-37, 90-97, 40-47, 100-107, 38;5;n, 48;5;n, 38;2;r;g;b, 48;2;r;g;b), UTF-8
// glyphs and '\n'; anything else, or a row of the wrong length, gives nullopt. With it the
// error of the bytes themselves can be measured, e.g. of a frame sent with a colour
// tolerance, where the terminal keeps a colour close to the one the cell asked for.
std::optional<CellGrid> decode_frame(std::string_view bytes, int cols, int rows,
                                     CellEncoding encoding, ColorMode mode);

}  // namespace rt
