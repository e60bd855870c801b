#include "terminal/mosaic.h"

#include <array>
#include <cassert>
#include <cstddef>
#include <cstdint>

namespace rt {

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
constexpr char32_t sextant_symbol(unsigned mask) {
  if (mask == 0) return kSpace;
  if (mask == 63) return kFullBlock;
  if (mask == 21) return U'\u258C';
  if (mask == 42) return U'\u2590';
  const unsigned skipped = (mask > 21 ? 1u : 0u) + (mask > 42 ? 1u : 0u);
  return static_cast<char32_t>(0x1FB00 + mask - 1 - skipped);
}

// The UTF-8 text of one code point, as a Glyph (constexpr: the symbol sets are tables).
constexpr Glyph glyph_of(char32_t cp) {
  std::array<char, 4> b{};
  std::size_t n = 0;
  if (cp < 0x80) {
    b[n++] = static_cast<char>(cp);
  } else if (cp < 0x800) {
    b[n++] = static_cast<char>(0xC0 | (cp >> 6));
    b[n++] = static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    b[n++] = static_cast<char>(0xE0 | (cp >> 12));
    b[n++] = static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    b[n++] = static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    b[n++] = static_cast<char>(0xF0 | (cp >> 18));
    b[n++] = static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    b[n++] = static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    b[n++] = static_cast<char>(0x80 | (cp & 0x3F));
  }
  return Glyph(std::string_view(b.data(), n));
}

// Every symbol of a set as a Glyph, by mask, computed at compile time: the encoders ask for
// a symbol per cell.
template <std::size_t N>
constexpr std::array<Glyph, N> glyph_table(const std::array<char32_t, N>& symbols) {
  std::array<Glyph, N> t{};
  for (std::size_t m = 0; m < N; ++m) t[m] = glyph_of(symbols[m]);
  return t;
}
constexpr std::array<char32_t, 64> sextant_symbols() {
  std::array<char32_t, 64> t{};
  for (unsigned m = 0; m < 64; ++m) t[m] = sextant_symbol(m);
  return t;
}
constexpr std::array<Glyph, 4> kBlockGlyphs = glyph_table(kBlockSymbols);
constexpr std::array<Glyph, 16> kQuadrantGlyphs = glyph_table(kQuadrantSymbols);
constexpr std::array<Glyph, 64> kSextantGlyphs = glyph_table(sextant_symbols());

}  // namespace

const Glyph& mosaic_glyph(CellEncoding encoding, unsigned mask) {
  switch (encoding) {
    case CellEncoding::Blocks:
      assert(mask < kBlockGlyphs.size());
      return kBlockGlyphs[mask];
    case CellEncoding::Quadrants:
      assert(mask < kQuadrantGlyphs.size());
      return kQuadrantGlyphs[mask];
    case CellEncoding::Sextants:
      assert(mask < kSextantGlyphs.size());
      return kSextantGlyphs[mask];
    case CellEncoding::Glyphs:
      break;
  }
  assert(false && "mosaic_glyph: Glyphs has no symbol set");
  return kBlockGlyphs[0];
}

std::string utf8(char32_t code_point) { return std::string(glyph_of(code_point).view()); }

namespace {

// A glyph's slot in a 128-entry inverse table: the low six bits of its last byte, plus 64
// for four-byte glyphs. Every symbol of every set has its own slot: the block elements
// U+2580..U+259F end in bytes 0x80..0x9F (slots 0..31), the space is 0x20 (slot 32), and
// the sextants U+1FB00..U+1FB3B end in 0x80..0xBB (slots 64..123).
constexpr std::size_t slot_of(const Glyph& g) {
  if (g.size() == 0) return 127;  // no symbol; the check below rejects it
  const auto last = static_cast<unsigned char>(g.data()[g.size() - 1]);
  return (last & 0x3Fu) | (g.size() == 4 ? 64u : 0u);
}

template <std::size_t N>
constexpr std::array<std::int8_t, 128> inverse_table(const std::array<Glyph, N>& glyphs) {
  std::array<std::int8_t, 128> t{};
  t.fill(-1);
  for (std::size_t m = 0; m < N; ++m) {
    std::int8_t& slot = t[slot_of(glyphs[m])];
    // Evaluated at compile time: two symbols in one slot stop the build here.
    if (slot >= 0) throw "two symbols of a set share a slot";
    slot = static_cast<std::int8_t>(m);
  }
  return t;
}
constexpr std::array<std::int8_t, 128> kBlockMasks = inverse_table(kBlockGlyphs);
constexpr std::array<std::int8_t, 128> kQuadrantMasks = inverse_table(kQuadrantGlyphs);
constexpr std::array<std::int8_t, 128> kSextantMasks = inverse_table(kSextantGlyphs);

template <std::size_t N>
std::optional<unsigned> find_mask(const std::array<std::int8_t, 128>& inverse,
                                  const std::array<Glyph, N>& glyphs, const Glyph& glyph) {
  const int m = inverse[slot_of(glyph)];
  // Other text can share a slot with a symbol: the comparison rejects it.
  if (m < 0 || !(glyphs[static_cast<std::size_t>(m)] == glyph)) return std::nullopt;
  return static_cast<unsigned>(m);
}

}  // namespace

// Looked up rather than searched: the frame encoder asks this of every two-colour cell.
std::optional<unsigned> mosaic_mask(CellEncoding encoding, const Glyph& glyph) {
  switch (encoding) {
    case CellEncoding::Blocks:
      return find_mask(kBlockMasks, kBlockGlyphs, glyph);
    case CellEncoding::Quadrants:
      return find_mask(kQuadrantMasks, kQuadrantGlyphs, glyph);
    case CellEncoding::Sextants:
      return find_mask(kSextantMasks, kSextantGlyphs, glyph);
    case CellEncoding::Glyphs:
      break;
  }
  return std::nullopt;
}

}  // namespace rt
