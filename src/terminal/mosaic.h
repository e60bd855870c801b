// Mosaic symbols: block characters that split a cell into sx x sy samples, each sample
// showing either the foreground (ink) or the background. A symbol is named by its mask:
// bit (row * sx + col) is set when that sample is ink. Blocks are 1x2 (bit 0 upper),
// quadrants 2x2 (bits: 0 upper left, 1 upper right, 2 lower left, 3 lower right), sextants
// 2x3 (Unicode's order: bits 0..5 = sextants 1..6, left to right, top to bottom).
// Every mask of every set has a symbol, so the complement of a symbol (fg and bg swapped)
// is always in the same set.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "terminal/cell_grid.h"

namespace rt {

// The UTF-8 bytes of one code point.
std::string utf8(char32_t code_point);

// Number of samples in a cell of the encoding, and the mask with all of them set.
int mask_bits(CellEncoding encoding);
inline unsigned full_mask(CellEncoding encoding) { return (1u << mask_bits(encoding)) - 1u; }

// The symbol of a mask for Blocks, Quadrants or Sextants (mask 0 is a space, the full mask
// U+2588 FULL BLOCK). Not for Glyphs.
const Glyph& mosaic_glyph(CellEncoding encoding, unsigned mask);

// The mask of a glyph in the encoding's symbol set, or nullopt when it is not one of them.
std::optional<unsigned> mosaic_mask(CellEncoding encoding, const Glyph& glyph);

}  // namespace rt
