// Cells -> the colours a viewer sees, and the RMS error against the samples.
#include "terminal/decode.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <string_view>

#include "harness/test.h"
#include "terminal/ansi.h"
#include "terminal/cell_encoder.h"
#include "terminal/frame_encoder.h"

namespace {
using rt::CellEncoding;
using rt::ColorMode;
using namespace rt::cell_flag;
}  // namespace

TEST(Decode, QuadrantMaskPicksForegroundOrBackground) {
  rt::CellGrid grid(1, 1, CellEncoding::Quadrants, ColorMode::Truecolor);
  grid.at(0, 0) = {"\u259E", {255, 0, 0}, {0, 0, 255}, 0};  // upper right and lower left
  const rt::DecodedImage seen = rt::decode_samples(grid);
  REQUIRE(seen.width == 2 && seen.height == 2);
  CHECK_EQ(seen.at(0, 0), (rt::Rgb8{0, 0, 255}));
  CHECK_EQ(seen.at(1, 0), (rt::Rgb8{255, 0, 0}));
  CHECK_EQ(seen.at(0, 1), (rt::Rgb8{255, 0, 0}));
  CHECK_EQ(seen.at(1, 1), (rt::Rgb8{0, 0, 255}));
}

TEST(Decode, GlyphsShowTheForegroundAndSpacesTheDefaultBackground) {
  rt::CellGrid grid(2, 1, CellEncoding::Glyphs, ColorMode::Truecolor);
  grid.at(0, 0) = {"#", {9, 8, 7}, {}, kBgDefault};
  grid.at(1, 0) = {" ", {}, {}, kFgUnused | kBgDefault};
  const rt::DecodedImage seen = rt::decode_samples(grid);
  CHECK_EQ(seen.at(0, 0), (rt::Rgb8{9, 8, 7}));
  CHECK_EQ(seen.at(1, 0), rt::kDefaultBg);
}

TEST(Decode, MonoShowsTheRampLightness) {
  rt::CellGrid grid(2, 1, CellEncoding::Glyphs, ColorMode::Mono);
  grid.at(0, 0) = {" ", {}, {}, kFgDefault | kBgDefault};
  grid.at(1, 0) = {"@", {}, {}, kFgDefault | kBgDefault};
  const rt::DecodedImage seen = rt::decode_samples(grid);
  CHECK_EQ(seen.at(0, 0).r, std::uint8_t{12});   // (0 + 0.5) / 11 * 255 = 11.6
  CHECK_EQ(seen.at(1, 0).r, std::uint8_t{243});  // (10 + 0.5) / 11 * 255 = 243.4
}

TEST(Decode, RmsErrorOfAKnownDifference) {
  rt::Image image(1, 2);
  image.at(0, 0) = rt::to_linear({100, 100, 100});
  image.at(0, 1) = rt::to_linear({0, 0, 0});
  rt::CellGrid grid(1, 1, CellEncoding::Blocks, ColorMode::Truecolor);
  grid.at(0, 0) = {"\u2580", {110, 100, 100}, {0, 0, 0}, 0};
  // One channel of six is off by 10: sqrt(100 / 6).
  CHECK_NEAR(rt::rms_error_srgb(image, grid), std::sqrt(100.0 / 6.0), 1e-9);
}

TEST(Decode, QuadrantsBeatBlocksOnTheSameSamples) {
  // A diagonal edge sampled 2x2 per cell: quadrants, fitting all four samples, have less
  // error than blocks given the same cells (blocks see each column pair averaged).
  rt::Image fine(40, 20);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 40; ++x)
      fine.at(x, y) = x > 2 * y ? rt::Color{0.9, 0.5, 0.1} : rt::Color{0.05, 0.1, 0.4};
  rt::Image coarse(20, 20);  // the same picture at blocks' 1x2 samples per cell
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x)
      coarse.at(x, y) = 0.5 * (fine.at(2 * x, y) + fine.at(2 * x + 1, y));
  const rt::CellGrid quadrants =
      rt::encode_cells(fine, CellEncoding::Quadrants, ColorMode::Truecolor);
  const rt::CellGrid blocks = rt::encode_cells(coarse, CellEncoding::Blocks, ColorMode::Truecolor);
  REQUIRE(quadrants.cols == blocks.cols && quadrants.rows == blocks.rows);
  // Blocks decoded at its own resolution, compared with the fine picture's column pairs.
  const rt::DecodedImage b = rt::decode_samples(blocks);
  double blocks_sum = 0.0;
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 40; ++x) {
      const rt::Color want = 255.0 * rt::srgb_encode(fine.at(x, y));
      const rt::Rgb8 got = b.at(x / 2, y);
      const rt::Color d = want - rt::Color{double(got.r), double(got.g), double(got.b)};
      blocks_sum += rt::dot(d, d);
    }
  const double blocks_error = std::sqrt(blocks_sum / (3.0 * 40 * 20));
  CHECK(rt::rms_error_srgb(fine, quadrants) < blocks_error);
}

namespace {

// A picture with smooth shading and hard edges, so that every encoding uses many symbols
// and colours.
rt::Image test_picture(int w, int h) {
  rt::Image image(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double u = double(x) / w, v = double(y) / h;
      const bool inside = (u - 0.5) * (u - 0.5) + (v - 0.5) * (v - 0.5) < 0.1;
      image.at(x, y) = inside ? rt::Color{u, 0.3 + 0.5 * v, 0.2} : rt::Color{0.02, 0.02, v * v};
    }
  return image;
}

}  // namespace

// decode_frame reads back exactly the cells of a frame: the same error as the grid itself,
// in every mode and encoding.
TEST(Decode, FrameBytesDecodeToTheirCells) {
  for (const ColorMode mode :
       {ColorMode::Truecolor, ColorMode::Ansi256, ColorMode::Ansi16, ColorMode::Mono}) {
    for (const CellEncoding encoding : {CellEncoding::Glyphs, CellEncoding::Blocks,
                                        CellEncoding::Quadrants, CellEncoding::Sextants}) {
      const rt::SamplesPerCell spc = rt::samples_per_cell(encoding);
      const rt::Image image = test_picture(12 * spc.sx, 7 * spc.sy);
      const rt::CellGrid grid = rt::encode_cells(image, encoding, mode);
      const auto seen = rt::decode_frame(rt::encode_frame(grid), 12, 7, encoding, mode);
      REQUIRE(seen.has_value());
      CHECK_NEAR(rt::rms_error_srgb(image, *seen), rt::rms_error_srgb(image, grid), 1e-12);
    }
  }
}

// With a colour tolerance the terminal keeps colours within it: the decoded colours differ
// from the cells' by at most that per channel, and the frame has fewer bytes.
TEST(Decode, ToleranceKeepsColoursWithinIt) {
  constexpr int kTolerance = 4;
  const rt::Image image = test_picture(80, 60);
  const rt::CellGrid grid = rt::encode_cells(image, CellEncoding::Quadrants, ColorMode::Truecolor);
  const std::string exact = rt::encode_frame(grid);
  const std::string tolerant = rt::encode_frame(grid, {rt::FrameLayout::File, kTolerance});
  CHECK(tolerant.size() < exact.size());
  const auto seen = rt::decode_frame(tolerant, 40, 30, CellEncoding::Quadrants,
                                     ColorMode::Truecolor);
  REQUIRE(seen.has_value());
  const rt::DecodedImage want = rt::decode_samples(grid);
  const rt::DecodedImage got = rt::decode_samples(*seen);
  int worst = 0;
  for (size_t i = 0; i < want.color.size(); ++i) {
    worst = std::max({worst, std::abs(want.color[i].r - got.color[i].r),
                      std::abs(want.color[i].g - got.color[i].g),
                      std::abs(want.color[i].b - got.color[i].b)});
  }
  CHECK(worst <= kTolerance);
}

TEST(Decode, FrameDecoderRefusesWhatItDoesNotRead) {
  const auto decode = [](std::string_view bytes) {
    return rt::decode_frame(bytes, 2, 1, CellEncoding::Blocks, ColorMode::Truecolor);
  };
  CHECK(decode("ab\n").has_value());
  CHECK(!decode("a\n").has_value());                    // row too short
  CHECK(!decode("abc\n").has_value());                  // row too long
  CHECK(!decode("ab").has_value());                     // unfinished row
  CHECK(!decode(rt::clear_screen() + "ab\n").has_value());  // not an SGR
  const std::string csi{rt::kEsc, '['};
  CHECK(!decode(csi + "38;2;1;2mab\n").has_value());     // truncated colour
  CHECK(!decode(csi + "38;2;1;2;300mab\n").has_value());  // out of range
  const auto seen = decode(rt::sgr(rt::TermColor::rgb24({1, 2, 3}), rt::TermColor::ansi256(196)) +
                           "\u2580 " + rt::sgr_reset() + "\n");
  REQUIRE(seen.has_value());
  CHECK_EQ(seen->at(0, 0).fg, (rt::Rgb8{1, 2, 3}));
  CHECK_EQ(seen->at(0, 0).bg, rt::ansi256_color(196));
  CHECK_EQ(seen->at(1, 0).glyph, std::string(" "));
}
