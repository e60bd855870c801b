// Image -> cells: the symbol fit, the glyph mode, mono, dithering.
#include "terminal/cell_encoder.h"

#include <limits>
#include <random>
#include <string>
#include <vector>

#include "harness/test.h"
#include "terminal/ascii.h"
#include "terminal/decode.h"
#include "terminal/frame_encoder.h"
#include "terminal/glyph_ramp.h"
#include "terminal/mosaic.h"

namespace {

using rt::CellEncoding;
using rt::ColorMode;
using namespace rt::cell_flag;

// Two colours that survive the round trip through 8 bits exactly.
constexpr rt::Rgb8 kInk{200, 40, 90};
constexpr rt::Rgb8 kPaper{20, 160, 230};

struct Pattern {
  std::vector<std::string_view> rows;  // '#' ink, '.' paper
  std::string_view glyph;              // the symbol that draws '#' as foreground
};

// The quadrant symbols, each with the pattern it draws.
const std::vector<Pattern> kQuadrantPatterns = {
    {{"..", ".."}, " "},      {{"#.", ".."}, "\u2598"}, {{".#", ".."}, "\u259D"},
    {{"##", ".."}, "\u2580"}, {{"..", "#."}, "\u2596"}, {{"#.", "#."}, "\u258C"},
    {{".#", "#."}, "\u259E"}, {{"##", "#."}, "\u259B"}, {{"..", ".#"}, "\u2597"},
    {{"#.", ".#"}, "\u259A"}, {{".#", ".#"}, "\u2590"}, {{"##", ".#"}, "\u259C"},
    {{"..", "##"}, "\u2584"}, {{"#.", "##"}, "\u2599"}, {{".#", "##"}, "\u259F"},
    {{"##", "##"}, "\u2588"},
};

rt::Image image_of(const std::vector<std::string_view>& rows) {
  rt::Image image(static_cast<int>(rows[0].size()), static_cast<int>(rows.size()));
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      image.at(x, y) = rt::to_linear(rows[size_t(y)][size_t(x)] == '#' ? kInk : kPaper);
  return image;
}

unsigned mask_of(const std::vector<std::string_view>& rows) {
  unsigned mask = 0;
  const size_t sx = rows[0].size();
  for (size_t y = 0; y < rows.size(); ++y)
    for (size_t x = 0; x < sx; ++x)
      if (rows[y][x] == '#') mask |= 1u << (y * sx + x);
  return mask;
}

// Checks that `cell` draws the two-colour pattern `mask` exactly: as its symbol, as the
// complement symbol with the colours swapped, or as a solid cell when the pattern is.
void check_draws(const rt::Cell& cell, CellEncoding encoding, unsigned mask) {
  const unsigned full = rt::full_mask(encoding);
  if (mask == 0 || mask == full) {
    CHECK_EQ(cell.flags, kSolid);
    CHECK_EQ(cell.bg, mask == 0 ? kPaper : kInk);
    return;
  }
  CHECK_EQ(cell.flags, std::uint8_t{0});
  const bool as_is = cell.glyph == rt::mosaic_glyph(encoding, mask);
  const bool swapped = cell.glyph == rt::mosaic_glyph(encoding, full & ~mask);
  CHECK(as_is || swapped);
  CHECK_EQ(cell.fg, as_is ? kInk : kPaper);
  CHECK_EQ(cell.bg, as_is ? kPaper : kInk);
}

// A cell of the first row alone: the image holds it at column `col` of its cells, after
// cells of a colour unlike any test sample (so none is copied from a neighbour), and the
// dither thresholds, which repeat every 8 columns, are those of col.
rt::Cell cell_alone(const rt::Image& image, CellEncoding encoding, ColorMode mode, bool dither,
                    int col) {
  const rt::SamplesPerCell spc = rt::samples_per_cell(encoding);
  const int at = dither ? col % 8 : 0;
  rt::Image alone((at + 1) * spc.sx, spc.sy);
  for (int y = 0; y < spc.sy; ++y) {
    for (int x = 0; x < at * spc.sx; ++x) alone.at(x, y) = {0.123 + 0.01 * x, 0.7, 0.31};
    for (int i = 0; i < spc.sx; ++i) alone.at(at * spc.sx + i, y) = image.at(col * spc.sx + i, y);
  }
  return rt::encode_cells(alone, encoding, mode, rt::CellOptions{dither}).at(at, 0);
}

}  // namespace

TEST(SymbolFit, QuadrantTableMatchesMasks) {
  for (const Pattern& p : kQuadrantPatterns)
    CHECK_EQ(rt::mosaic_glyph(CellEncoding::Quadrants, mask_of(p.rows)), p.glyph);
}

TEST(SymbolFit, EveryQuadrantPatternIsExact) {
  for (const Pattern& p : kQuadrantPatterns) {
    const rt::Image image = image_of(p.rows);
    const rt::CellGrid grid =
        rt::encode_cells(image, CellEncoding::Quadrants, ColorMode::Truecolor);
    REQUIRE(grid.cols == 1 && grid.rows == 1);
    check_draws(grid.at(0, 0), CellEncoding::Quadrants, mask_of(p.rows));
    CHECK_NEAR(rt::rms_error_srgb(image, grid), 0.0, 1e-9);
  }
}

TEST(SymbolFit, EveryBlockAndSextantPatternIsExact) {
  for (const CellEncoding encoding : {CellEncoding::Blocks, CellEncoding::Sextants}) {
    const rt::SamplesPerCell spc = rt::samples_per_cell(encoding);
    for (unsigned mask = 0; mask <= rt::full_mask(encoding); ++mask) {
      rt::Image image(spc.sx, spc.sy);
      for (int y = 0; y < spc.sy; ++y)
        for (int x = 0; x < spc.sx; ++x)
          image.at(x, y) = rt::to_linear((mask >> (y * spc.sx + x)) & 1u ? kInk : kPaper);
      const rt::CellGrid grid = rt::encode_cells(image, encoding, ColorMode::Truecolor);
      check_draws(grid.at(0, 0), encoding, mask);
      CHECK_NEAR(rt::rms_error_srgb(image, grid), 0.0, 1e-9);
    }
  }
}

TEST(SymbolFit, SextantSymbolsAreDistinctAndInTheirBlock) {
  std::vector<std::string> seen;
  for (unsigned mask = 0; mask < 64; ++mask) {
    const std::string glyph(rt::mosaic_glyph(CellEncoding::Sextants, mask).view());
    for (const std::string& s : seen) CHECK(s != glyph);
    seen.push_back(glyph);
    CHECK_EQ(rt::mosaic_mask(CellEncoding::Sextants, glyph), std::optional<unsigned>(mask));
  }
  CHECK_EQ(std::string(rt::mosaic_glyph(CellEncoding::Sextants, 1).view()), rt::utf8(0x1FB00));
  CHECK_EQ(std::string(rt::mosaic_glyph(CellEncoding::Sextants, 62).view()), rt::utf8(0x1FB3B));
  CHECK_EQ(rt::mosaic_glyph(CellEncoding::Sextants, 21), std::string_view("\u258C"));
  CHECK_EQ(rt::mosaic_glyph(CellEncoding::Sextants, 42), std::string_view("\u2590"));
}

TEST(SymbolFit, BlocksPutTheUpperSampleInTheForeground) {
  const rt::Image image = image_of({"#", "."});
  const rt::Cell cell =
      rt::encode_cells(image, CellEncoding::Blocks, ColorMode::Truecolor).at(0, 0);
  CHECK_EQ(cell.glyph, std::string("\u2580"));
  CHECK_EQ(cell.fg, kInk);
  CHECK_EQ(cell.bg, kPaper);
}

TEST(SymbolFit, MeansOfTheParts) {
  // Three dark samples and one bright: the bright one is the ink, the dark ones' mean (in
  // encoded sRGB) the background.
  rt::Image image(2, 2);
  image.at(0, 0) = rt::to_linear({10, 10, 10});
  image.at(1, 0) = rt::to_linear({250, 250, 250});
  image.at(0, 1) = rt::to_linear({20, 20, 20});
  image.at(1, 1) = rt::to_linear({30, 30, 30});
  const rt::Cell cell =
      rt::encode_cells(image, CellEncoding::Quadrants, ColorMode::Truecolor).at(0, 0);
  CHECK_EQ(cell.glyph, std::string("\u259D"));
  CHECK_EQ(cell.fg, (rt::Rgb8{250, 250, 250}));
  CHECK_EQ(cell.bg, (rt::Rgb8{20, 20, 20}));
}

TEST(Glyphs, RampGlyphWithTheColourAsForeground) {
  rt::Image image(3, 1);
  image.at(0, 0) = {0, 0, 0};
  image.at(1, 0) = {1, 0.5, 0.25};
  image.at(2, 0) = {1, 1, 1};
  const rt::CellGrid grid = rt::encode_cells(image, CellEncoding::Glyphs, ColorMode::Truecolor);
  CHECK_EQ(grid.at(0, 0).glyph, std::string(" "));
  CHECK_EQ(grid.at(0, 0).flags, std::uint8_t(kFgUnused | kBgDefault));
  CHECK_EQ(grid.at(1, 0).glyph,
           std::string(1, rt::glyph_for_luminance(rt::luminance(image.at(1, 0)))));
  CHECK_EQ(grid.at(1, 0).fg, rt::to_rgb8(image.at(1, 0)));
  CHECK_EQ(grid.at(1, 0).flags, kBgDefault);
  CHECK_EQ(grid.at(2, 0).glyph, std::string("@"));
}

rt::Image random_image(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  rt::Image image(w, h);
  for (rt::Color& c : image.color) c = {u(rng), u(rng) * u(rng), u(rng) * 1.2};
  return image;
}

TEST(Mono, GlyphsAreThePlainAsciiFrame) {
  const rt::Image image = random_image(17, 9, 7);
  const rt::CellGrid grid = rt::encode_cells(image, CellEncoding::Glyphs, ColorMode::Mono);
  CHECK_EQ(rt::encode_frame(grid), rt::encode_ascii(image));
}

TEST(Mono, OtherEncodingsUseTheRampOfTheCellMean) {
  rt::Image image(2, 2);
  image.at(0, 0) = {1, 1, 1};
  const rt::CellGrid grid = rt::encode_cells(image, CellEncoding::Quadrants, ColorMode::Mono);
  CHECK_EQ(grid.at(0, 0).glyph, std::string(1, rt::glyph_for_luminance(0.25)));
  CHECK_EQ(grid.at(0, 0).flags, std::uint8_t(kFgDefault | kBgDefault));
  CHECK(rt::encode_frame(grid).find(rt::kEsc) == std::string::npos);
}

TEST(Dither, CellsAreDeterministicAndDiffer) {
  // A smooth horizontal ramp in blocks: dithered twice gives the same cells, and not the
  // undithered ones.
  rt::Image image(64, 8);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 64; ++x) image.at(x, y) = {x / 63.0, 0.3 * x / 63.0, 0.2};
  const rt::CellOptions dither{true};
  const rt::CellGrid a = rt::encode_cells(image, CellEncoding::Blocks, ColorMode::Ansi256, dither);
  const rt::CellGrid b = rt::encode_cells(image, CellEncoding::Blocks, ColorMode::Ansi256, dither);
  const rt::CellGrid plain = rt::encode_cells(image, CellEncoding::Blocks, ColorMode::Ansi256);
  CHECK(a.cells == b.cells);
  CHECK(!(a.cells == plain.cells));
  for (const rt::Cell& c : a.cells) {
    CHECK_EQ(rt::ansi256_color(rt::ansi256_index(c.bg)), c.bg);  // palette colours only
    CHECK(rt::ansi256_index(c.bg) >= 16);
  }
}

TEST(Encodings, NamesAndSamplesPerCell) {
  struct Case {
    std::string_view name;
    CellEncoding encoding;
    int sx;
    int sy;
  };
  const std::vector<Case> cases = {{"glyphs", CellEncoding::Glyphs, 1, 1},
                                   {"blocks", CellEncoding::Blocks, 1, 2},
                                   {"quadrants", CellEncoding::Quadrants, 2, 2},
                                   {"sextants", CellEncoding::Sextants, 2, 3}};
  for (const Case& c : cases) {
    CHECK(rt::parse_cell_encoding(c.name) == c.encoding);
    CHECK_EQ(rt::to_string(c.encoding), c.name);
    CHECK_EQ(rt::samples_per_cell(c.encoding).sx, c.sx);
    CHECK_EQ(rt::samples_per_cell(c.encoding).sy, c.sy);
  }
  CHECK(!rt::parse_cell_encoding("braille"));
}

TEST(Encodings, GridSizeFromSamples) {
  const rt::CellGrid grid =
      rt::encode_cells(random_image(9, 7, 1), CellEncoding::Sextants, ColorMode::Truecolor);
  CHECK_EQ(grid.cols, 4);
  CHECK_EQ(grid.rows, 2);
  CHECK(grid.encoding == CellEncoding::Sextants);
  CHECK(grid.mode == ColorMode::Truecolor);
}

// Runs of equal cells (the background) are copied from their left neighbour: every cell must
// still be what it is alone, with and without dithering, zeros of either sign and NaN.
TEST(Runs, EveryCellIsWhatItIsAlone) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<rt::Color> colours = {{0.2, 0.3, 0.4},  {0.2, 0.3, 0.4}, {-0.0, 0.0, 0.5},
                                          {0.0, -0.0, 0.5}, {nan, 0.1, 0.1}, {nan, 0.1, 0.1},
                                          {0.9, 0.05, 0.6}, {0.2, 0.3, 0.4}};
  for (CellEncoding encoding :
       {CellEncoding::Blocks, CellEncoding::Quadrants, CellEncoding::Sextants}) {
    const rt::SamplesPerCell spc = rt::samples_per_cell(encoding);
    const int cols = 24;
    rt::Image image(cols * spc.sx, spc.sy);
    // Cells in runs of three; within a cell, the lower samples of odd runs differ.
    for (int col = 0; col < cols; ++col) {
      const int run = col / 3;
      for (int y = 0; y < spc.sy; ++y) {
        for (int i = 0; i < spc.sx; ++i) {
          const bool other = run % 2 == 1 && y + 1 == spc.sy;
          image.at(col * spc.sx + i, y) =
              colours[static_cast<size_t>((run + (other ? 3 : 0)) % colours.size())];
        }
      }
    }
    for (ColorMode mode : {ColorMode::Truecolor, ColorMode::Ansi256, ColorMode::Ansi16}) {
      for (bool dither : {false, true}) {
        TEST_CONTEXT(rt::to_string(encoding)
                     << " mode " << static_cast<int>(mode) << (dither ? " dithered" : ""));
        const rt::CellGrid grid = rt::encode_cells(image, encoding, mode, rt::CellOptions{dither});
        for (int col = 0; col < cols; ++col) {
          CHECK(grid.at(col, 0) == cell_alone(image, encoding, mode, dither, col));
        }
      }
    }
  }
}
