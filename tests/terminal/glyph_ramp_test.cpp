// The glyph ramp is ordered by ink: our own 5x7 bitmaps of its glyphs, drawn in the manner
// of small terminal fonts (one-pixel strokes), have strictly more ink pixels at each step.
#include "terminal/glyph_ramp.h"

#include <array>
#include <string_view>

#include "harness/test.h"
#include "terminal/ascii.h"

namespace {

struct Bitmap {
  char glyph;
  std::array<std::string_view, 7> rows;  // '#' is ink
};

constexpr std::array<Bitmap, 11> kBitmaps = {{
    {' ', {".....", ".....", ".....", ".....", ".....", ".....", "....."}},
    {'.', {".....", ".....", ".....", ".....", ".....", "..#..", "..#.."}},
    {',', {".....", ".....", ".....", ".....", "..#..", "..#..", ".#..."}},
    {':', {".....", "..#..", "..#..", ".....", "..#..", "..#..", "....."}},
    {'-', {".....", ".....", ".....", "#####", ".....", ".....", "....."}},
    {'+', {".....", "..#..", "..#..", "#####", "..#..", "..#..", "....."}},
    {'=', {".....", ".....", "#####", ".....", "#####", ".....", "....."}},
    {'*', {".....", "..#..", "#.#.#", ".###.", "#.#.#", "..#..", "....."}},
    {'%', {"##...", "##..#", "...#.", "..#..", ".#...", "#..##", "...##"}},
    {'#', {".#.#.", ".#.#.", "#####", ".#.#.", "#####", ".#.#.", ".#.#."}},
    {'@', {".###.", "#...#", "#.###", "#.#.#", "#.###", "#....", ".####"}},
}};

int ink(const Bitmap& b) {
  int n = 0;
  for (std::string_view row : b.rows)
    for (char c : row) n += c == '#' ? 1 : 0;
  return n;
}

}  // namespace

TEST(GlyphRamp, BitmapsAreFiveBySeven) {
  for (const Bitmap& b : kBitmaps)
    for (std::string_view row : b.rows) CHECK_EQ(row.size(), size_t{5});
}

TEST(GlyphRamp, BitmapsCoverTheRampInOrder) {
  REQUIRE(kBitmaps.size() == rt::kGlyphRamp.size());
  for (size_t i = 0; i < kBitmaps.size(); ++i) CHECK_EQ(kBitmaps[i].glyph, rt::kGlyphRamp[i]);
}

TEST(GlyphRamp, InkStrictlyIncreases) {
  CHECK_EQ(ink(kBitmaps.front()), 0);
  for (size_t i = 1; i < kBitmaps.size(); ++i) {
    if (!(ink(kBitmaps[i - 1]) < ink(kBitmaps[i])))
      CHECK_EQ(std::string(1, kBitmaps[i - 1].glyph) + " < " + kBitmaps[i].glyph, "");
  }
}

TEST(GlyphRamp, LuminanceEndsMapToEndGlyphs) {
  CHECK_EQ(rt::glyph_for_luminance(0.0), ' ');
  CHECK_EQ(rt::glyph_for_luminance(1.0), rt::kGlyphRamp.back());
  CHECK_EQ(rt::glyph_for_luminance(-1.0), ' ');
  CHECK_EQ(rt::glyph_for_luminance(7.0), rt::kGlyphRamp.back());
}

TEST(GlyphRamp, MonotoneInLuminanceAndUsesEveryGlyph) {
  size_t previous = 0;
  std::array<bool, rt::kGlyphRamp.size()> seen{};
  for (int k = 0; k <= 10000; ++k) {
    const size_t i = rt::kGlyphRamp.find(rt::glyph_for_luminance(k / 10000.0));
    REQUIRE(i != std::string_view::npos);
    CHECK(i >= previous);
    previous = i;
    seen[i] = true;
  }
  for (bool s : seen) CHECK(s);
}

TEST(Ascii, RowsOfColumnsWithNewlines) {
  rt::Image image(3, 2);
  image.at(0, 0) = {1, 1, 1};
  image.at(2, 1) = {1, 1, 1};
  CHECK_EQ(rt::encode_ascii(image), std::string("@  \n  @\n"));
}
