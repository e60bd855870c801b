// Image -> CellGrid: each cell's samples become one glyph with colours, quantised for the
// colour mode.
//
// The image has cols*sx x rows*sy samples (samples_per_cell); extra samples at the right or
// bottom edge are ignored.
//
// Glyphs: the ramp glyph of the sample's luminance (as the plain ASCII frame), the sample's
//   colour as foreground on the terminal's default background; a space needs no colour.
// Blocks, Quadrants, Sextants: the two-colour fit, as chafa does it. Each partition of the
//   cell's samples into ink and background is tried; the foreground and background are the
//   mean colours of the two parts, and the partition with the least squared error wins
//   (ties: the lowest mask). Means and errors are taken in encoded sRGB, the space in which
//   the terminal shows the colours and the benchmark measures the error. Blocks thus always
//   give U+2580 with the upper sample as foreground. When both colours quantise to the same
//   value the cell becomes kSolid (a space on that background, or a full block).
// Mono, in any encoding: no colours at all; the ramp glyph of the mean luminance of the
//   cell's samples, so Mono Glyphs is the plain ASCII frame.
//
// Dithering (optional, Ansi256 and Ansi16): an 8x8 Bayer offset is added to each colour
// before the nearest palette entry is taken. The foreground of cell (col, row) uses the
// threshold at (col, 2 row), the background at (col, 2 row + 1), in every encoding (for
// blocks these are exactly the sample positions). Deterministic: same image, same cells.
#pragma once

#include "render/image.h"
#include "terminal/cell_grid.h"

namespace rt {

struct CellOptions {
  bool dither = false;
};

// for_rows: how to spread the rows over threads (see cell_grid.h); the cells are the same.
CellGrid encode_cells(const Image& image, CellEncoding encoding, ColorMode mode,
                      const CellOptions& options = {}, const ForRows& for_rows = {});

}  // namespace rt
