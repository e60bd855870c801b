// Colour modes and palettes: what a terminal can show, and the nearest of it to a colour.
//
// Distance: Euclidean in OKLab (Björn Ottosson, 2020), a perceptual space in which equal
// distances look about equally different; plain RGB distance would, for instance, send dark
// blues to grey. ansi256 uses only the 6x6x6 cube and the 24 greys (indices 16..255), never
// 0..15: those sixteen are themed by users, so their colours are unknown.
#pragma once

#include <array>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

#include "terminal/ansi.h"
#include "terminal/rgb8.h"

namespace rt {

enum class ColorMode {
  Mono,       // no SGR at all: the glyph ramp alone
  Ansi16,     // the 16 standard colours, SGR 30-37/90-97 and 40-47/100-107
  Ansi256,    // the cube and grey ramp, SGR 38;5;n / 48;5;n with n in 16..255
  Truecolor,  // SGR 38;2;r;g;b / 48;2;r;g;b
};

struct Oklab {
  double L = 0.0;
  double a = 0.0;
  double b = 0.0;
};
Oklab to_oklab(const Color& linear);
double oklab_distance_squared(const Oklab& p, const Oklab& q);

// The 6x6x6 cube's channel levels: index 16 + 36 r + 6 g + b.
inline constexpr std::array<int, 6> kCubeLevels = {0, 95, 135, 175, 215, 255};
// The grey ramp: index 232 + i is grey 8 + 10 i, i in 0..23.
inline constexpr int kGreyFirst = 8;
inline constexpr int kGreyStep = 10;

// xterm's default 16 colours, the documented palette assumed for ansi16 (real terminals
// differ; this is what "nearest" and the decoder mean).
inline constexpr std::array<Rgb8, 16> kXterm16 = {{
    {0, 0, 0},        //  0 black
    {205, 0, 0},      //  1 red
    {0, 205, 0},      //  2 green
    {205, 205, 0},    //  3 yellow
    {0, 0, 238},      //  4 blue
    {205, 0, 205},    //  5 magenta
    {0, 205, 205},    //  6 cyan
    {229, 229, 229},  //  7 white
    {127, 127, 127},  //  8 bright black
    {255, 0, 0},      //  9 bright red
    {0, 255, 0},      // 10 bright green
    {255, 255, 0},    // 11 bright yellow
    {92, 92, 255},    // 12 bright blue
    {255, 0, 255},    // 13 bright magenta
    {0, 255, 255},    // 14 bright cyan
    {255, 255, 255},  // 15 bright white
}};

// The index of a colour that is exactly on the cube or the grey ramp, or -1. Inline: the
// frame encoder asks it of every colour it sends in 256-colour mode.
inline int ansi256_exact_index(Rgb8 c) {
  // The cube level of each 8-bit value, or -1.
  static constexpr std::array<std::int8_t, 256> kLevelOf = [] {
    std::array<std::int8_t, 256> t{};
    t.fill(-1);
    for (std::size_t k = 0; k < kCubeLevels.size(); ++k)
      t[static_cast<std::size_t>(kCubeLevels[k])] = static_cast<std::int8_t>(k);
    return t;
  }();
  // The grey ramp's step of each 8-bit value, or -1.
  static constexpr std::array<std::int8_t, 256> kGreyOf = [] {
    std::array<std::int8_t, 256> t{};
    t.fill(-1);
    for (int i = 0; i < 24; ++i)
      t[static_cast<std::size_t>(kGreyFirst + kGreyStep * i)] = static_cast<std::int8_t>(i);
    return t;
  }();
  const int r = kLevelOf[c.r];
  const int g = kLevelOf[c.g];
  const int b = kLevelOf[c.b];
  if ((r | g | b) >= 0) return 16 + 36 * r + 6 * g + b;
  if (c.r == c.g && c.g == c.b && kGreyOf[c.r] >= 0) return 232 + kGreyOf[c.r];
  return -1;
}

// The index of a colour that is exactly one of kXterm16, or -1. Inline, for the frame
// encoder: the sixteen colours differ in the high four bits of some channel, so those
// twelve bits find the only candidate.
inline int ansi16_exact_index(Rgb8 c) {
  static constexpr std::array<std::int8_t, 4096> kCandidate = [] {
    std::array<std::int8_t, 4096> t{};
    t.fill(-1);
    for (std::size_t i = 0; i < kXterm16.size(); ++i) {
      const Rgb8 x = kXterm16[i];
      std::int8_t& slot = t[std::size_t(x.r >> 4) << 8 | std::size_t(x.g >> 4) << 4 | (x.b >> 4)];
      if (slot >= 0) throw "two of the sixteen colours share their high bits";
      slot = static_cast<std::int8_t>(i);
    }
    return t;
  }();
  const int i = kCandidate[std::size_t(c.r >> 4) << 8 | std::size_t(c.g >> 4) << 4 | (c.b >> 4)];
  return i >= 0 && kXterm16[static_cast<std::size_t>(i)] == c ? i : -1;
}

// The colour of every 256-palette index (0..15 as kXterm16).
inline constexpr std::array<Rgb8, 256> kAnsi256Colors = [] {
  std::array<Rgb8, 256> t{};
  for (std::size_t i = 0; i < 16; ++i) t[i] = kXterm16[i];
  for (int i = 16; i < 232; ++i) {
    const auto level = [](int k) { return static_cast<std::uint8_t>(kCubeLevels[size_t(k)]); };
    const int c = i - 16;  // 36 r + 6 g + b
    t[size_t(i)] = {level(c / 36), level(c / 6 % 6), level(c % 6)};
  }
  for (int i = 232; i < 256; ++i) {
    const auto v = static_cast<std::uint8_t>(kGreyFirst + kGreyStep * (i - 232));
    t[size_t(i)] = {v, v, v};
  }
  return t;
}();
inline Rgb8 ansi256_color(int index) {
  assert(index >= 0 && index < 256);
  return kAnsi256Colors[static_cast<std::size_t>(index)];
}
// The nearest index in 16..255 by OKLab distance; exact palette colours map to themselves.
namespace palette_detail {
// A small direct-mapped memo of nearest 256-colour indices by 8-bit colour, per thread (so it
// needs no lock; it changes no result): a frame has few distinct colours, and the search
// over 240 entries dominates encoding otherwise. 16384 entries, 64 KiB: dithered frames
// have tens of thousands of distinct colours. An entry packs a colour and its index into
// one word, 0xRRGGBB << 8 | index, stored inverted so that the zeros the memo starts with
// read as 0xFFFFFFFF: white with index 255, which no search gives (white is 231). Probed
// inline; a miss searches and fills the entry (palette.cpp).
inline constexpr int kMemoBits = 14;
extern constinit thread_local std::array<std::uint32_t, std::size_t{1} << kMemoBits> ansi256_memo;
inline std::uint32_t memo_key(Rgb8 c) {
  return std::uint32_t{c.r} << 16 | std::uint32_t{c.g} << 8 | c.b;
}
inline std::size_t memo_slot(std::uint32_t key) {
  return (key * 2654435761u) >> (32 - kMemoBits);  // Knuth's multiplicative hash
}
int ansi256_search(Rgb8 c);  // a miss: searches, fills the memo's entry
// The same for the 16 colours (no search gives index 255 there either).
extern constinit thread_local std::array<std::uint32_t, std::size_t{1} << kMemoBits> ansi16_memo;
int ansi16_search(Rgb8 c);
inline int probe(const std::array<std::uint32_t, std::size_t{1} << kMemoBits>& memo, Rgb8 c) {
  const std::uint32_t key = memo_key(c);
  const std::uint32_t entry = ~memo[memo_slot(key)];
  return (entry >> 8) == key && entry != 0xFFFFFFFFu ? static_cast<int>(entry & 0xFF) : -1;
}
}  // namespace palette_detail

inline int ansi256_index(Rgb8 c) {
  const int known = palette_detail::probe(palette_detail::ansi256_memo, c);
  return known >= 0 ? known : palette_detail::ansi256_search(c);
}
int ansi256_index(const Color& encoded);  // encoded sRGB 0..1, not rounded first
inline Rgb8 ansi16_color(int index) {
  assert(index >= 0 && index < 16);
  return kXterm16[static_cast<std::size_t>(index)];
}
// The nearest of the 16 by OKLab distance; exact palette colours map to themselves.
inline int ansi16_index(Rgb8 c) {
  const int known = palette_detail::probe(palette_detail::ansi16_memo, c);
  return known >= 0 ? known : palette_detail::ansi16_search(c);
}
int ansi16_index(const Color& encoded);

// Ordered dithering: the 8x8 Bayer threshold at (x, y), in [-0.5, 0.5), mean zero.
double bayer8(int x, int y);

// Per-mode dither amplitude in encoded sRGB units, about one palette step: the cube's
// upper levels are 40/255 apart; the 16 colours are much further apart.
double dither_spread(ColorMode mode);

// The colour the mode shows for an encoded sRGB colour (0..1): Truecolor rounds to 8 bits,
// Ansi256 / Ansi16 take the nearest palette entry to it rounded to 8 bits (after adding the
// Bayer offset at `dither` when given), Mono rounds (its colours are never sent).
struct DitherAt {
  int x = 0;
  int y = 0;
};
Rgb8 quantize_any(const Color& encoded, ColorMode mode, std::optional<DitherAt> dither);

// The Bayer offset dithering adds to every channel at (x, y): bayer8(x, y) dither_spread(mode).
double dither_offset(ColorMode mode, DitherAt at);
// quantize() of a colour dithered by a given offset (dither_offset), for loops that take
// the offsets of a row once; 256 colours inline.
inline Rgb8 quantize_moved(const Color& encoded, ColorMode mode, double offset) {
  const Color c = encoded + Color{offset, offset, offset};
  if (mode == ColorMode::Ansi256) return ansi256_color(ansi256_index(round_to_rgb8(c)));
  if (mode == ColorMode::Ansi16) return ansi16_color(ansi16_index(round_to_rgb8(c)));
  return quantize_any(c, mode, std::nullopt);
}

inline Rgb8 quantize(const Color& encoded, ColorMode mode, std::optional<DitherAt> dither = {}) {
  // The common cases inline: truecolor is a rounding, the palettes a probe of their memo.
  if (!dither && mode == ColorMode::Truecolor) return round_to_rgb8(encoded);
  if (!dither && mode == ColorMode::Ansi256)
    return ansi256_color(ansi256_index(round_to_rgb8(encoded)));
  if (!dither && mode == ColorMode::Ansi16)
    return ansi16_color(ansi16_index(round_to_rgb8(encoded)));
  return quantize_any(encoded, mode, dither);
}

// How a colour already quantised for `mode` is sent: Rgb, the palette index, or Default
// for Mono.
TermColor palette_term_color(Rgb8 c, ColorMode mode);
inline TermColor term_color(Rgb8 c, ColorMode mode) {
  if (mode == ColorMode::Truecolor) return TermColor::rgb24(c);
  if (mode == ColorMode::Ansi256) {
    const int exact = ansi256_exact_index(c);
    if (exact >= 0) return TermColor::ansi256(exact);
  } else if (mode == ColorMode::Ansi16) {
    const int exact = ansi16_exact_index(c);
    if (exact >= 0) return TermColor::ansi16(exact);
  }
  return palette_term_color(c, mode);
}

// Names for flags: "none" (also "mono"), "16", "256", "truecolor" (also "24bit").
std::optional<ColorMode> parse_color_mode(std::string_view name);
std::string_view to_string(ColorMode mode);

}  // namespace rt
