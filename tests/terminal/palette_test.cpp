// The sRGB curve, the one Rgb8 conversion, and the palettes with their nearest-colour search.
#include "terminal/palette.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <vector>

#include "harness/test.h"
#include "terminal/srgb.h"

namespace {

struct CurveCase {
  double linear;
  double encoded;
};

struct Rgb8Case {
  rt::Color linear;
  rt::Rgb8 expected;
};

struct IndexCase {
  rt::Rgb8 color;
  int index;
};

}  // namespace

TEST(Srgb, CurveAtKnownValues) {
  const std::vector<CurveCase> cases = {
      {0.0, 0.0},
      {0.0031308, 0.0031308 * 12.92},  // the joint of the two pieces: both give 0.04045
      {0.5, 0.7353569830524495},
      {0.214041140482232, 0.5},
      {1.0, 1.0},
      {-0.25, 0.0},  // clamped
      {2.0, 1.0},
  };
  for (const CurveCase& c : cases) {
    CHECK_NEAR(rt::srgb_encode(c.linear), c.encoded, 1e-9);
    if (c.linear >= 0.0 && c.linear <= 1.0) CHECK_NEAR(rt::srgb_decode(c.encoded), c.linear, 1e-9);
  }
  CHECK_NEAR(1.055 * std::pow(0.0031308, 1.0 / 2.4) - 0.055, 0.0031308 * 12.92, 1e-6);
}

// The tabulated curve the encoders use stays within 1e-5 of the exact one everywhere,
// including the steep start of the power segment and the join at 0.0031308, and is exact
// at the ends and outside 0..1.
TEST(Srgb, TabulatedCurveIsCloseToTheExactOne) {
  double worst = 0.0;
  for (int i = 0; i <= 200000; ++i) {
    const double x = i / 200000.0;
    worst = std::max(worst, std::abs(rt::srgb_encode_tabulated(x) - rt::srgb_encode(x)));
  }
  for (int i = 0; i <= 10000; ++i) {
    const double x = 0.0025 + i * 1e-7;  // around the join
    worst = std::max(worst, std::abs(rt::srgb_encode_tabulated(x) - rt::srgb_encode(x)));
  }
  CHECK(worst < 1e-5);
  CHECK_EQ(rt::srgb_encode_tabulated(0.0), 0.0);
  CHECK_EQ(rt::srgb_encode_tabulated(1.0), 1.0);
  CHECK_EQ(rt::srgb_encode_tabulated(-3.0), 0.0);
  CHECK_EQ(rt::srgb_encode_tabulated(7.0), 1.0);
  CHECK_EQ(rt::srgb_encode_tabulated(std::nan("")), 0.0);
}

TEST(Srgb, ToRgb8RoundsTheEncodedValue) {
  const std::vector<Rgb8Case> cases = {
      {{0, 0, 0}, {0, 0, 0}},
      {{1, 1, 1}, {255, 255, 255}},
      {{0.5, 0.5, 0.5}, {188, 188, 188}},  // 0.7353569 * 255 = 187.52
      {{rt::srgb_decode(128 / 255.0), 0, 1}, {128, 0, 255}},
      {{rt::srgb_decode(127.4 / 255.0), 0, 0}, {127, 0, 0}},
      {{rt::srgb_decode(127.6 / 255.0), 0, 0}, {128, 0, 0}},
      {{2, -1, 0.0031308}, {255, 0, 10}},  // clamped; 0.04045 * 255 = 10.3
  };
  for (const Rgb8Case& c : cases) CHECK_EQ(rt::to_rgb8(c.linear), c.expected);
  // round_to_rgb8 itself: halves round up, and what is not in 0..1 (NaN too) is clamped.
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<Rgb8Case> encoded = {
      {{0.5 / 255, 1.5 / 255, 254.5 / 255}, {1, 2, 255}},
      {{0.49 / 255, 1.49 / 255, 254.49 / 255}, {0, 1, 254}},
      {{std::nan(""), inf, -inf}, {0, 255, 0}},
      {{-0.0, 1.0, 1e300}, {0, 255, 255}},
  };
  for (const Rgb8Case& c : encoded) CHECK_EQ(rt::round_to_rgb8(c.linear), c.expected);
  for (int v = 0; v < 256; ++v) {
    const rt::Rgb8 c{std::uint8_t(v), std::uint8_t(v), std::uint8_t(v)};
    CHECK_EQ(rt::to_rgb8(rt::to_linear(c)), c);  // round trip of every level
  }
}

TEST(Oklab, WhiteAndBlack) {
  const rt::Oklab white = rt::to_oklab({1, 1, 1});
  CHECK_NEAR(white.L, 1.0, 1e-4);
  CHECK_NEAR(white.a, 0.0, 1e-4);
  CHECK_NEAR(white.b, 0.0, 1e-4);
  CHECK_NEAR(rt::to_oklab({0, 0, 0}).L, 0.0, 1e-12);
}

TEST(Ansi256, PaletteColors) {
  const std::vector<IndexCase> cases = {
      {{0, 0, 0}, 16},  {{255, 255, 255}, 231}, {{95, 135, 175}, 16 + 36 + 12 + 3},
      {{8, 8, 8}, 232}, {{238, 238, 238}, 255}, {{255, 0, 0}, 196},
  };
  for (const IndexCase& c : cases) {
    CHECK_EQ(rt::ansi256_color(c.index), c.color);
    CHECK_EQ(rt::ansi256_index(c.color), c.index);
  }
  for (int i = 16; i < 256; ++i) CHECK_EQ(rt::ansi256_index(rt::ansi256_color(i)), i);
}

TEST(Ansi256, NearestOfKnownColors) {
  const std::vector<IndexCase> cases = {
      // Pure colours go to the cube's corners.
      {{255, 0, 0}, 196},
      {{0, 255, 0}, 46},
      {{0, 0, 255}, 21},
      {{255, 255, 0}, 226},
      {{0, 255, 255}, 51},
      {{255, 0, 255}, 201},
      {{0, 0, 0}, 16},
      {{255, 255, 255}, 231},
      // Mid greys go to the grey ramp (232 + i is 8 + 10 i), not the cube's few greys.
      {{128, 128, 128}, 244},
      {{100, 100, 100}, 241},
      {{50, 50, 50}, 236},
      {{201, 201, 201}, 251},
      // Near-black blue stays blue rather than turning grey.
      {{0, 0, 100}, 17},
  };
  for (const IndexCase& c : cases) CHECK_EQ(rt::ansi256_index(c.color), c.index);
}

TEST(Ansi256, NeverTheThemedSixteen) {
  std::mt19937 rng(256);
  std::uniform_int_distribution<int> channel(0, 255);
  for (int k = 0; k < 5000; ++k) {
    const rt::Rgb8 c{std::uint8_t(channel(rng)), std::uint8_t(channel(rng)),
                     std::uint8_t(channel(rng))};
    const int i = rt::ansi256_index(c);
    CHECK(i >= 16 && i <= 255);
  }
  for (int v = 0; v < 256; ++v) CHECK(rt::ansi256_index(rt::Color{v / 255.0, 0, 0}) >= 16);
}

TEST(Ansi16, NearestOfKnownColors) {
  const std::vector<IndexCase> cases = {
      {{0, 0, 0}, 0},     {{255, 255, 255}, 15}, {{255, 0, 0}, 9}, {{205, 0, 0}, 1},
      {{190, 10, 10}, 1}, {{120, 125, 130}, 8},  {{0, 0, 238}, 4}, {{230, 230, 230}, 7},
  };
  for (const IndexCase& c : cases) CHECK_EQ(rt::ansi16_index(c.color), c.index);
}

TEST(Dither, BayerIsBalanced) {
  double sum = 0.0;
  std::set<double> values;
  for (int y = 0; y < 8; ++y) {
    for (int x = 0; x < 8; ++x) {
      const double t = rt::bayer8(x, y);
      CHECK(t >= -0.5 && t < 0.5);
      CHECK_EQ(t, rt::bayer8(x + 8, y - 16));  // tiles
      sum += t;
      values.insert(t);
    }
  }
  CHECK_NEAR(sum, 0.0, 1e-12);
  CHECK_EQ(values.size(), size_t{64});
}

TEST(Dither, DeterministicAndMixesNeighbours) {
  // A flat grey between two ramp greys: undithered it is one colour everywhere; dithered, a
  // mix of several whose mean is closer to the wanted grey.
  const double grey = 0.47;
  const rt::Color flat{grey, grey, grey};
  const rt::Rgb8 plain = rt::quantize(flat, rt::ColorMode::Ansi256);
  std::set<int> levels;
  double mean = 0.0;
  for (int y = 0; y < 8; ++y) {
    for (int x = 0; x < 8; ++x) {
      const rt::Rgb8 d = rt::quantize(flat, rt::ColorMode::Ansi256, rt::DitherAt{x, y});
      CHECK_EQ(d, rt::quantize(flat, rt::ColorMode::Ansi256, rt::DitherAt{x, y}));
      levels.insert(d.g);
      mean += d.g / 64.0;
    }
  }
  CHECK(levels.size() >= 2);
  CHECK(std::fabs(mean - 255 * grey) < std::fabs(plain.g - 255 * grey));
}

TEST(Dither, VariesAlongASmoothRamp) {
  // Along a smooth ramp the dithered row changes colour more often than the plain one: the
  // bands' edges are broken up.
  int plain_changes = 0;
  int dithered_changes = 0;
  rt::Rgb8 last_plain;
  rt::Rgb8 last_dithered;
  for (int x = 0; x < 256; ++x) {
    const rt::Color c{0.2 + 0.3 * x / 255.0, 0.25, 0.6 - 0.2 * x / 255.0};
    const rt::Rgb8 p = rt::quantize(c, rt::ColorMode::Ansi256);
    const rt::Rgb8 d = rt::quantize(c, rt::ColorMode::Ansi256, rt::DitherAt{x, 0});
    if (x > 0) {
      plain_changes += p == last_plain ? 0 : 1;
      dithered_changes += d == last_dithered ? 0 : 1;
    }
    last_plain = p;
    last_dithered = d;
  }
  CHECK(plain_changes > 0);
  CHECK(dithered_changes > 3 * plain_changes);
}

TEST(ColorModeNames, ParseAndPrint) {
  CHECK(rt::parse_color_mode("none") == rt::ColorMode::Mono);
  CHECK(rt::parse_color_mode("16") == rt::ColorMode::Ansi16);
  CHECK(rt::parse_color_mode("256") == rt::ColorMode::Ansi256);
  CHECK(rt::parse_color_mode("truecolor") == rt::ColorMode::Truecolor);
  CHECK(rt::parse_color_mode("24bit") == rt::ColorMode::Truecolor);
  CHECK(!rt::parse_color_mode("auto"));
  CHECK_EQ(rt::to_string(rt::ColorMode::Ansi256), std::string_view("256"));
  CHECK_EQ(rt::to_string(rt::ColorMode::Mono), std::string_view("none"));
}

TEST(Ansi256, PrunedSearchEqualsBruteForce) {
  std::mt19937 rng(4096);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 3000; ++k) {
    const rt::Color encoded{u(rng), u(rng), u(rng)};
    const rt::Oklab p = rt::to_oklab(
        {rt::srgb_decode(encoded.x), rt::srgb_decode(encoded.y), rt::srgb_decode(encoded.z)});
    int best = 16;
    double best_d = 1e300;
    for (int i = 16; i < 256; ++i) {
      const double d =
          rt::oklab_distance_squared(rt::to_oklab(rt::to_linear(rt::ansi256_color(i))), p);
      if (d < best_d) {
        best_d = d;
        best = i;
      }
    }
    CHECK_EQ(rt::ansi256_index(encoded), best);
  }
}
