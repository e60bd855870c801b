// CellGrid -> bytes: full frames and frame-to-frame differences.
//
// Few bytes: an SGR is written only when a colour that matters changes, foreground and
// background together in one SGR, never a reset per cell. A kSolid cell is a space on its
// background or a full block in its foreground, and a two-colour mosaic cell may be written
// as its complement symbol with the colours swapped, whichever needs the shorter SGR.
// Mono writes no SGR at all.
#pragma once

#include <string>

#include "terminal/cell_grid.h"

namespace rt {

enum class FrameLayout {
  // For files and pipes: each row followed by '\n' (ROWS lines), nothing else.
  File,
  // For a terminal: cursor home first, rows separated by "\r\n" (correct with and without
  // the tty's '\n' -> "\r\n" translation), no line break after the last row.
  Screen,
};

struct FrameOptions {
  FrameLayout layout = FrameLayout::File;
  // Keep the current colour when the wanted one is within this many units in every 8-bit
  // channel. 0 (the default) is exact; a few units save bytes at an error of at most that.
  int color_tolerance = 0;
};

// A full frame of the grid, coloured for grid.mode. Every row, and so the frame, ends with
// default colours (CSI 0 m after the row when a colour was set).
// for_rows: how to spread the rows over threads (see cell_grid.h); the bytes are the same.
std::string encode_frame(const CellGrid& grid, const FrameOptions& options = {},
                         const ForRows& for_rows = {});
// The same, with the cell colours sent in `mode` (nearest palette entry when they were
// quantised for another mode).
std::string encode_frame(const CellGrid& grid, ColorMode mode, const FrameOptions& options = {},
                         const ForRows& for_rows = {});

// The bytes that turn a terminal showing `previous` (as encode_frame or encode_diff left it:
// default colours) into one showing `next`: only the changed cells, reaching each run of
// them by the cheaper of a cursor move or rewriting the unchanged cells in between, wrapped
// in synchronized output (CSI ? 2026 h ... l) and ending with default colours. Identical
// grids give the empty string. A change of size, encoding or colour mode gives a full
// repaint: clear screen, then the Screen frame. The cursor is left after the last cell
// written. options.layout is not used.
std::string encode_diff(const CellGrid& previous, const CellGrid& next,
                        const FrameOptions& options = {});

}  // namespace rt
