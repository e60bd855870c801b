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

// The UTF-8 text of every symbol of a set, by mask, built once.
const std::vector<std::string>& symbols(CellEncoding encoding) {
  static const std::vector<std::string> blocks = [] {
    std::vector<std::string> v;
    for (char32_t cp : kBlockSymbols) v.push_back(utf8(cp));
    return v;
  }();
  static const std::vector<std::string> quadrants = [] {
    std::vector<std::string> v;
    for (char32_t cp : kQuadrantSymbols) v.push_back(utf8(cp));
    return v;
  }();
  static const std::vector<std::string> sextants = [] {
    std::vector<std::string> v;
    for (unsigned m = 0; m < 64; ++m) v.push_back(utf8(sextant_symbol(m)));
    return v;
  }();
  switch (encoding) {
    case CellEncoding::Blocks:
      return blocks;
    case CellEncoding::Quadrants:
      return quadrants;
    case CellEncoding::Sextants:
      return sextants;
    case CellEncoding::Glyphs:
      break;
  }
  static const std::vector<std::string> none;
  return none;
}

}  // namespace

std::string_view mosaic_glyph(CellEncoding encoding, unsigned mask) {
  const std::vector<std::string>& set = symbols(encoding);
  assert(mask < set.size());
  return set[mask];
}

std::optional<unsigned> mosaic_mask(CellEncoding encoding, std::string_view glyph) {
  const std::vector<std::string>& set = symbols(encoding);
  for (size_t m = 0; m < set.size(); ++m)
    if (set[m] == glyph) return static_cast<unsigned>(m);
  return std::nullopt;
}

}  // namespace rt
