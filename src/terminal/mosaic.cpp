#include "terminal/mosaic.h"

#include <array>
#include <cassert>
#include <vector>

namespace rt {

std::string utf8(char32_t cp) {
  std::string out;
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
  return out;
}

int mask_bits(CellEncoding encoding) {
  const SamplesPerCell s = samples_per_cell(encoding);
  return s.sx * s.sy;
}

namespace {

constexpr char32_t kSpace = U' ';
constexpr char32_t kFullBlock = U'\u2588';

// Blocks, by mask: none, upper, lower, both.
constexpr std::array<char32_t, 4> kBlockSymbols = {kSpace, U'\u2580', U'\u2584', kFullBlock};

// Quadrants, by mask (1 UL, 2 UR, 4 LL, 8 LR).
constexpr std::array<char32_t, 16> kQuadrantSymbols = {
    kSpace,    U'\u2598', U'\u259D', U'\u2580', U'\u2596', U'\u258C', U'\u259E', U'\u259B',
    U'\u2597', U'\u259A', U'\u2590', U'\u259C', U'\u2584', U'\u2599', U'\u259F', kFullBlock,
};

// Sextants: U+1FB00 + n lists the masks 1..62 in order, except the two columns, which are
// the older half blocks U+258C (mask 1+4+16 = 21) and U+2590 (mask 2+8+32 = 42).
char32_t sextant_symbol(unsigned mask) {
  assert(mask < 64);
  if (mask == 0) return kSpace;
  if (mask == 63) return kFullBlock;
  if (mask == 21) return U'\u258C';
  if (mask == 42) return U'\u2590';
  const unsigned skipped = (mask > 21 ? 1u : 0u) + (mask > 42 ? 1u : 0u);
  return static_cast<char32_t>(0x1FB00 + mask - 1 - skipped);
}

// The UTF-8 text of every symbol of a set, by mask, built once (one guard for all sets:
// the encoders ask for a symbol per cell).
struct SymbolSets {
  std::vector<std::string> blocks;
  std::vector<std::string> quadrants;
  std::vector<std::string> sextants;
  std::vector<std::string> none;
};

SymbolSets make_symbol_sets() {
  SymbolSets sets;
  for (char32_t cp : kBlockSymbols) sets.blocks.push_back(utf8(cp));
  for (char32_t cp : kQuadrantSymbols) sets.quadrants.push_back(utf8(cp));
  for (unsigned m = 0; m < 64; ++m) sets.sextants.push_back(utf8(sextant_symbol(m)));
  return sets;
}

const std::vector<std::string>& symbols(CellEncoding encoding) {
  static const SymbolSets sets = make_symbol_sets();
  switch (encoding) {
    case CellEncoding::Blocks:
      return sets.blocks;
    case CellEncoding::Quadrants:
      return sets.quadrants;
    case CellEncoding::Sextants:
      return sets.sextants;
    case CellEncoding::Glyphs:
      break;
  }
  return sets.none;
}

}  // namespace

std::string_view mosaic_glyph(CellEncoding encoding, unsigned mask) {
  const std::vector<std::string>& set = symbols(encoding);
  assert(mask < set.size());
  return set[mask];
}

namespace {

// The code point a UTF-8 string starts with (the string's length is checked by the caller's
// comparison with the symbol's text), or nullopt for no valid lead byte.
std::optional<char32_t> first_code_point(std::string_view s) {
  if (s.empty()) return std::nullopt;
  const auto byte = [&s](size_t i) {
    return static_cast<char32_t>(static_cast<unsigned char>(s[i]));
  };
  const char32_t b0 = byte(0);
  const size_t length = b0 < 0x80             ? 1
                        : (b0 >> 5) == 0x6    ? 2
                        : (b0 >> 4) == 0xE    ? 3
                        : (b0 >> 3) == 0x1E   ? 4
                                              : 0;
  if (length == 0 || s.size() < length) return std::nullopt;
  if (length == 1) return b0;
  char32_t cp = b0 & (0x7Fu >> length);
  for (size_t i = 1; i < length; ++i) cp = cp << 6 | (byte(i) & 0x3F);
  return cp;
}

// The mask whose symbol is the code point, or nullopt.
std::optional<unsigned> mask_of(CellEncoding encoding, char32_t cp) {
  const auto find = [cp](const auto& table) -> std::optional<unsigned> {
    for (size_t m = 0; m < table.size(); ++m)
      if (table[m] == cp) return static_cast<unsigned>(m);
    return std::nullopt;
  };
  switch (encoding) {
    case CellEncoding::Blocks:
      return find(kBlockSymbols);
    case CellEncoding::Quadrants:
      return find(kQuadrantSymbols);
    case CellEncoding::Sextants: {
      // The inverse of sextant_symbol: U+1FB00 + n is mask n + 1, skipping 21 and 42.
      if (cp == kSpace) return 0u;
      if (cp == kFullBlock) return 63u;
      if (cp == U'\u258C') return 21u;
      if (cp == U'\u2590') return 42u;
      if (cp < 0x1FB00 || cp > 0x1FB3B) return std::nullopt;
      unsigned mask = static_cast<unsigned>(cp - 0x1FB00) + 1;
      if (mask >= 21) ++mask;
      if (mask >= 42) ++mask;
      return mask;
    }
    case CellEncoding::Glyphs:
      break;
  }
  return std::nullopt;
}

}  // namespace

// Decoded rather than searched: the frame encoder asks this of every two-colour cell. The
// final comparison with the symbol's own text keeps it exactly the inverse of mosaic_glyph.
std::optional<unsigned> mosaic_mask(CellEncoding encoding, std::string_view glyph) {
  const std::optional<char32_t> cp = first_code_point(glyph);
  if (!cp) return std::nullopt;
  const std::optional<unsigned> mask = mask_of(encoding, *cp);
  if (!mask || mosaic_glyph(encoding, *mask) != glyph) return std::nullopt;
  return mask;
}

}  // namespace rt
