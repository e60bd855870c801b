// What the targets that make frames check of every grid: its full frame, read back as a
// terminal would (decode_frame), shows the grid's own colours in every sample, and a grid
// differs from itself by nothing.
#pragma once

#include "fuzz/fuzz_input.h"
#include "terminal/cell_grid.h"
#include "terminal/decode.h"
#include "terminal/frame_encoder.h"

namespace fuzz {

inline void check_frame(const rt::CellGrid& grid) {
  FUZZ_CHECK(grid.cells.size() == static_cast<std::size_t>(grid.cols) * grid.rows);
  const std::string bytes = rt::encode_frame(grid);
  const auto shown = rt::decode_frame(bytes, grid.cols, grid.rows, grid.encoding, grid.mode);
  FUZZ_CHECK(shown.has_value());
  FUZZ_CHECK(rt::decode_samples(*shown).color == rt::decode_samples(grid).color);
  FUZZ_CHECK(rt::encode_diff(grid, grid).empty());
}

}  // namespace fuzz
