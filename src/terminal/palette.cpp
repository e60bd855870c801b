#include "terminal/palette.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace rt {

// OKLab from linear sRGB: M1 to cone-like responses, cube root, M2 to L, a, b.
Oklab to_oklab(const Color& linear) {
  const double l = 0.4122214708 * linear.x + 0.5363325363 * linear.y + 0.0514459929 * linear.z;
  const double m = 0.2119034982 * linear.x + 0.6806995451 * linear.y + 0.1073969566 * linear.z;
  const double s = 0.0883024619 * linear.x + 0.2817188376 * linear.y + 0.6299787005 * linear.z;
  const double l_ = std::cbrt(l);
  const double m_ = std::cbrt(m);
  const double s_ = std::cbrt(s);
  return {0.2104542553 * l_ + 0.7936177850 * m_ - 0.0040720468 * s_,
          1.9779984951 * l_ - 2.4285922050 * m_ + 0.4505937099 * s_,
          0.0259040371 * l_ + 0.7827717662 * m_ - 0.8086757660 * s_};
}

double oklab_distance_squared(const Oklab& p, const Oklab& q) {
  const double dL = p.L - q.L;
  const double da = p.a - q.a;
  const double db = p.b - q.b;
  return dL * dL + da * da + db * db;
}

namespace {

// The OKLab coordinates of palette entries first..last, computed once.
template <int First, int Last>
const std::array<Oklab, Last - First + 1>& palette_oklab(Rgb8 (*color)(int)) {
  static const std::array<Oklab, Last - First + 1> table = [color] {
    std::array<Oklab, Last - First + 1> t{};
    for (int i = First; i <= Last; ++i) t[size_t(i - First)] = to_oklab(to_linear(color(i)));
    return t;
  }();
  return table;
}

// The nearest entry by OKLab distance. The entries are searched in order of L outward from
// the query's L, stopping once the difference in L alone exceeds the best distance: exact,
// and a few entries instead of all of them. Ties go to the lower index.
template <size_t N>
int nearest(const std::array<Oklab, N>& table, const Oklab& p) {
  static const std::array<int, N> by_lightness = [&table] {
    std::array<int, N> order{};
    for (size_t i = 0; i < N; ++i) order[i] = static_cast<int>(i);
    std::stable_sort(order.begin(), order.end(),
                     [&table](int a, int b) { return table[size_t(a)].L < table[size_t(b)].L; });
    return order;
  }();
  const auto first_not_darker =
      std::lower_bound(by_lightness.begin(), by_lightness.end(), p.L,
                       [&table](int i, double L) { return table[size_t(i)].L < L; });
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  const auto consider = [&](int i) {
    const double d = oklab_distance_squared(table[size_t(i)], p);
    if (d < best_d || (d == best_d && i < best)) {
      best_d = d;
      best = i;
    }
  };
  auto up = first_not_darker;
  auto down = first_not_darker;
  while (up != by_lightness.end() || down != by_lightness.begin()) {
    bool progressed = false;
    if (up != by_lightness.end()) {
      const double dL = table[size_t(*up)].L - p.L;
      if (dL * dL <= best_d) {
        consider(*up++);
        progressed = true;
      } else {
        up = by_lightness.end();
      }
    }
    if (down != by_lightness.begin()) {
      const double dL = p.L - table[size_t(*(down - 1))].L;
      if (dL * dL <= best_d) {
        consider(*--down);
        progressed = true;
      } else {
        down = by_lightness.begin();
      }
    }
    if (!progressed) break;
  }
  return best;
}

Color clamp01(const Color& c) {
  const auto f = [](double v) { return v > 0.0 ? (v < 1.0 ? v : 1.0) : 0.0; };
  return {f(c.x), f(c.y), f(c.z)};
}

Color decode_encoded(const Color& encoded) {
  const Color e = clamp01(encoded);
  return {srgb_decode(e.x), srgb_decode(e.y), srgb_decode(e.z)};
}

}  // namespace

int ansi256_index(const Color& encoded) {
  return 16 + nearest(palette_oklab<16, 255>(ansi256_color), to_oklab(decode_encoded(encoded)));
}

namespace {

// OKLab of an 8-bit colour, the linear light of each channel from a table of
// srgb_decode(v / 255): the very values decode_encoded(to_encoded(c)) computes, without
// three pow calls per search.
Oklab oklab_of(Rgb8 c) {
  static const std::array<double, 256> linear = [] {
    std::array<double, 256> t{};
    for (int v = 0; v < 256; ++v) t[size_t(v)] = srgb_decode(v / 255.0);
    return t;
  }();
  return to_oklab({linear[c.r], linear[c.g], linear[c.b]});
}

}  // namespace

namespace palette_detail {

constinit thread_local std::array<std::uint32_t, std::size_t{1} << kMemoBits> ansi256_memo{};
constinit thread_local std::array<std::uint32_t, std::size_t{1} << kMemoBits> ansi16_memo{};

namespace {
// Stores a search's answer in its memo entry, and returns it.
int remember(std::array<std::uint32_t, std::size_t{1} << kMemoBits>& memo, Rgb8 c, int index) {
  const std::uint32_t key = memo_key(c);
  memo[memo_slot(key)] = ~(key << 8 | static_cast<std::uint32_t>(index));
  return index;
}
}  // namespace

// No test for an exact palette colour first: the memo answers it as fast, and the search
// finds the colour itself (at distance 0).
int ansi256_search(Rgb8 c) {
  return remember(ansi256_memo, c,
                  16 + nearest(palette_oklab<16, 255>(ansi256_color), oklab_of(c)));
}
int ansi16_search(Rgb8 c) {
  return remember(ansi16_memo, c, nearest(palette_oklab<0, 15>(ansi16_color), oklab_of(c)));
}

}  // namespace palette_detail

int ansi16_index(const Color& encoded) {
  return nearest(palette_oklab<0, 15>(ansi16_color), to_oklab(decode_encoded(encoded)));
}

// The classic recursive Bayer matrix, entries 0..63.
double bayer8(int x, int y) {
  static constexpr std::array<std::array<int, 8>, 8> kBayer = {{
      {0, 32, 8, 40, 2, 34, 10, 42},
      {48, 16, 56, 24, 50, 18, 58, 26},
      {12, 44, 4, 36, 14, 46, 6, 38},
      {60, 28, 52, 20, 62, 30, 54, 22},
      {3, 35, 11, 43, 1, 33, 9, 41},
      {51, 19, 59, 27, 49, 17, 57, 25},
      {15, 47, 7, 39, 13, 45, 5, 37},
      {63, 31, 55, 23, 61, 29, 53, 21},
  }};
  // v mod 8 in 0..7, for negative v too (two's complement).
  const auto wrap = [](int v) { return static_cast<size_t>(static_cast<unsigned>(v) & 7u); };
  // (k + 0.5) / 64 - 0.5 keeps the offsets symmetric about zero (1 / 64 is exact).
  return (kBayer[wrap(y)][wrap(x)] + 0.5) * (1.0 / 64.0) - 0.5;
}

double dither_spread(ColorMode mode) {
  switch (mode) {
    case ColorMode::Ansi256:
      return 40.0 / 255.0;
    case ColorMode::Ansi16:
      return 96.0 / 255.0;
    case ColorMode::Mono:
    case ColorMode::Truecolor:
      break;
  }
  return 0.0;
}

double dither_offset(ColorMode mode, DitherAt at) {
  return bayer8(at.x, at.y) * dither_spread(mode);
}

Rgb8 quantize_any(const Color& encoded, ColorMode mode, std::optional<DitherAt> dither) {
  if (dither) return quantize_moved(encoded, mode, dither_offset(mode, *dither));
  const Color& c = encoded;
  // The palettes are searched for the 8-bit colour: what a finer search could change is
  // far below their steps.
  switch (mode) {
    case ColorMode::Ansi256:
      return ansi256_color(ansi256_index(round_to_rgb8(c)));
    case ColorMode::Ansi16:
      return ansi16_color(ansi16_index(round_to_rgb8(c)));
    case ColorMode::Mono:
    case ColorMode::Truecolor:
      break;
  }
  return round_to_rgb8(c);
}

TermColor palette_term_color(Rgb8 c, ColorMode mode) {
  switch (mode) {
    case ColorMode::Truecolor:
      return TermColor::rgb24(c);
    case ColorMode::Ansi256:
      return TermColor::ansi256(ansi256_index(c));
    case ColorMode::Ansi16:
      return TermColor::ansi16(ansi16_index(c));
    case ColorMode::Mono:
      break;
  }
  return TermColor::terminal_default();
}

namespace {
struct ModeName {
  std::string_view name;
  ColorMode mode;
};
// The first name of each mode is the one to_string gives.
constexpr std::array<ModeName, 6> kModeNames = {{
    {"none", ColorMode::Mono},
    {"mono", ColorMode::Mono},
    {"16", ColorMode::Ansi16},
    {"256", ColorMode::Ansi256},
    {"truecolor", ColorMode::Truecolor},
    {"24bit", ColorMode::Truecolor},
}};
}  // namespace

std::optional<ColorMode> parse_color_mode(std::string_view name) {
  for (const ModeName& m : kModeNames)
    if (m.name == name) return m.mode;
  return std::nullopt;
}

std::string_view to_string(ColorMode mode) {
  for (const ModeName& m : kModeNames)
    if (m.mode == mode) return m.name;
  return "?";
}

}  // namespace rt
