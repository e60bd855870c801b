// Cells: the Glyph a cell holds, and the mosaic symbols' masks looked up from it.
#include "terminal/cell_grid.h"

#include <optional>
#include <sstream>
#include <string>

#include "harness/test.h"
#include "terminal/mosaic.h"

namespace {

using rt::CellEncoding;
using rt::Glyph;

TEST(Glyph, HoldsItsTextInPlace) {
  struct Case {
    std::string text;
    std::size_t size;
  };
  const Case cases[] = {{" ", 1}, {"@", 1}, {"\u00e9", 2}, {"\u2580", 3}, {"\U0001FB00", 4}};
  for (const Case& c : cases) {
    const Glyph g(c.text);
    CHECK_EQ(g.size(), c.size);
    CHECK_EQ(std::string(g.view()), c.text);
    // Zero past the text: a fixed-size copy of data() writes nothing else.
    for (std::size_t i = c.size; i < Glyph::kMaxBytes; ++i) CHECK_EQ(int{g.data()[i]}, 0);
  }
  CHECK(Glyph() == " ");  // a new cell is blank
  CHECK(Glyph('#') == "#");
}

TEST(Glyph, LongerTextKeepsItsFirstCharacter) {
  struct Case {
    std::string text;
    std::string kept;
  };
  const Case cases[] = {
      {"e\u0301\u0301", "e"},                  // combining accents
      {"\u2764\uFE0F", "\u2764"},              // a symbol with its emoji selector
      {"\U0001F600\U0001F600", "\U0001F600"},  // two emoji
      {"abcde", "a"},
  };
  for (const Case& c : cases) CHECK_EQ(std::string(Glyph(c.text).view()), c.kept);
}

TEST(Glyph, ComparesByText) {
  CHECK(Glyph("\u2580") == Glyph(std::string("\u2580")));
  CHECK(Glyph("\u2580") == "\u2580");
  CHECK(!(Glyph("\u2580") == "\u2584"));
  CHECK(!(Glyph("a") == "ab"));  // a prefix is not the glyph
  CHECK(!(Glyph("") == " "));
  std::ostringstream out;
  out << Glyph("\u2588");
  CHECK_EQ(out.str(), std::string("\u2588"));
}

TEST(MosaicMask, EverySymbolOfEverySetRoundTrips) {
  for (const CellEncoding e :
       {CellEncoding::Blocks, CellEncoding::Quadrants, CellEncoding::Sextants}) {
    for (unsigned mask = 0; mask <= rt::full_mask(e); ++mask)
      CHECK_EQ(rt::mosaic_mask(e, rt::mosaic_glyph(e, mask)), std::optional<unsigned>(mask));
  }
}

// The frame writer chooses between a symbol and its complement by the SGR alone, as their
// glyphs are equally long for every mask but the empty and the full one.
TEST(MosaicMask, ComplementsAreAsLong) {
  for (const CellEncoding e :
       {CellEncoding::Blocks, CellEncoding::Quadrants, CellEncoding::Sextants}) {
    const unsigned full = rt::full_mask(e);
    for (unsigned mask = 1; mask < full; ++mask)
      CHECK_EQ(rt::mosaic_glyph(e, mask).size(), rt::mosaic_glyph(e, full & ~mask).size());
  }
}

TEST(MosaicMask, OtherTextIsNoSymbol) {
  struct Case {
    CellEncoding encoding;
    const char* glyph;
  };
  // Each shares its lookup slot (the low bits of its last byte) with a symbol of the set,
  // or is a symbol of another set.
  const Case cases[] = {
      {CellEncoding::Blocks, "\u2598"},        // a quadrant, not a block
      {CellEncoding::Blocks, "a"},             // one byte, not the space
      {CellEncoding::Blocks, "\u2680"},        // last byte 0x80 as U+2580's
      {CellEncoding::Quadrants, "`"},          // 0x60 = 0x20 + 64: not the space's slot
      {CellEncoding::Quadrants, "\u0398"},     // two bytes ending in 0x98, as U+2598
      {CellEncoding::Sextants, "\u2580"},      // a block element, not a sextant
      {CellEncoding::Sextants, "\U0001FB3C"},  // just past the sextants
      {CellEncoding::Sextants, "\U0001F701"},  // ends in 0x81, as U+1FB01
      {CellEncoding::Glyphs, " "},             // Glyphs has no symbol set
  };
  for (const Case& c : cases)
    CHECK_EQ(rt::mosaic_mask(c.encoding, Glyph(c.glyph)), std::optional<unsigned>());
  CHECK_EQ(rt::mosaic_mask(CellEncoding::Sextants, Glyph("")), std::optional<unsigned>());
}

}  // namespace
