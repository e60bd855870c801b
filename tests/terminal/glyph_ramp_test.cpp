// The glyph ramp is ordered by ink: our own 5x7 bitmaps of its glyphs, drawn in the manner
// of small terminal fonts (one-pixel strokes), have strictly more ink pixels at each step.
#include "terminal/glyph_ramp.h"

#include <array>
#include <cmath>
#include <limits>
#include <string_view>

#include "harness/test.h"
#include "terminal/ascii.h"
#include "terminal/srgb.h"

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

// The definition the thresholds stand for: the bin of the sRGB-encoded luminance.
char glyph_by_definition(double linear_luminance) {
  const int steps = static_cast<int>(rt::kGlyphRamp.size());
  const int i = static_cast<int>(rt::srgb_encode(linear_luminance) * steps);
  return rt::kGlyphRamp[static_cast<size_t>(i < steps ? i : steps - 1)];
}

TEST(GlyphRamp, ThresholdsGiveTheBinsOfTheDefinition) {
  int wrong = 0;
  const auto check = [&](double l) {
    if (rt::glyph_for_luminance(l) != glyph_by_definition(l)) ++wrong;
  };
  for (int k = 0; k <= 200000; ++k) check(k / 200000.0);
  // At each bin edge, the luminances on either side of it to the last bit.
  const int steps = static_cast<int>(rt::kGlyphRamp.size());
  for (int i = 1; i < steps; ++i) {
    const double edge = rt::srgb_decode(double(i) / steps);
    double below = edge;
    double above = edge;
    for (int ulp = 0; ulp < 64; ++ulp) {
      check(below);
      check(above);
      below = std::nextafter(below, 0.0);
      above = std::nextafter(above, 1.0);
    }
  }
  for (double l : {-1.0, -0.0, 1e-300, 1.0, 1.5, std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity(), std::nan("")})
    check(l);
  CHECK_EQ(wrong, 0);
}

TEST(Ascii, RowsOfColumnsWithNewlines) {
  rt::Image image(3, 2);
  image.at(0, 0) = {1, 1, 1};
  image.at(2, 1) = {1, 1, 1};
  CHECK_EQ(rt::encode_ascii(image), std::string("@  \n  @\n"));
}
