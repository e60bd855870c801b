#include "terminal/ansi.h"

#include <array>
#include <cassert>
#include <cstdint>
#include <cstring>

namespace rt {

namespace {

std::string csi() { return std::string{kEsc, '['}; }

// The decimal text of 0..255, every number an SGR parameter can be, three bytes each
// (unused ones zero) so that one fixed-size copy writes any of them.
struct Decimal {
  std::array<char, 3> text;
  std::uint8_t size;
};
constexpr std::array<Decimal, 256> kDecimal = [] {
  std::array<Decimal, 256> t{};
  for (int n = 0; n < 256; ++n) {
    Decimal& d = t[static_cast<std::size_t>(n)];
    d.size = kDecimalDigits[static_cast<std::size_t>(n)];
    for (int i = d.size - 1, v = n; i >= 0; --i, v /= 10)
      d.text[static_cast<std::size_t>(i)] = static_cast<char>('0' + v % 10);
  }
  return t;
}();

// Writes the number and returns the end. The caller leaves room for 3 bytes. Numbers beyond
// 0..255 are bugs (asserted); without asserts they are taken mod 256, as sgr_color_size
// counts them, rather than read past the table.
char* put_number(char* out, int n) {
  assert(n >= 0 && n < 256);
  const Decimal& d = kDecimal[static_cast<std::size_t>(n) & 0xFF];
  std::memcpy(out, d.text.data(), 3);
  return out + d.size;
}

// Writes the SGR parameters of one colour; `base` is 30 for foreground, 40 for background.
char* put_color(char* out, const TermColor& c, int base) {
  switch (c.kind) {
    case TermColor::Kind::Default:
      return put_number(out, base + 9);
    case TermColor::Kind::Ansi16:
      assert(c.index >= 0 && c.index < 16);
      // The bright eight have their own codes, 90-97 and 100-107 (aixterm).
      return put_number(out, c.index < 8 ? base + c.index : base + 60 + c.index - 8);
    case TermColor::Kind::Ansi256:
      assert(c.index >= 0 && c.index < 256);
      out = put_number(out, base + 8);
      std::memcpy(out, ";5;", 3);
      return put_number(out + 3, c.index);
    case TermColor::Kind::Rgb:
      out = put_number(out, base + 8);
      std::memcpy(out, ";2;", 3);
      out = put_number(out + 3, c.rgb.r);
      *out++ = ';';
      out = put_number(out, c.rgb.g);
      *out++ = ';';
      return put_number(out, c.rgb.b);
  }
  return out;
}

}  // namespace

std::size_t sgr_size(std::optional<TermColor> fg, std::optional<TermColor> bg) {
  if (!fg && !bg) return 0;
  // ESC [ ... m, and a ';' between the two colours.
  return 3 + (fg ? sgr_color_size(*fg, 30) : 0) + (fg && bg ? 1 : 0) +
         (bg ? sgr_color_size(*bg, 40) : 0);
}

char* write_sgr(char* out, const TermColor* fg, const TermColor* bg) {
  if (!fg && !bg) return out;
  *out++ = kEsc;
  *out++ = '[';
  if (fg) out = put_color(out, *fg, 30);
  if (fg && bg) *out++ = ';';
  if (bg) out = put_color(out, *bg, 40);
  *out++ = 'm';
  return out;
}

char* write_sgr_reset(char* out) {
  std::memcpy(out, "\x1b[0m", kSgrResetSize);
  return out + kSgrResetSize;
}

SgrBytes sgr_bytes(std::optional<TermColor> fg, std::optional<TermColor> bg) {
  SgrBytes out;
  const char* end = write_sgr(out.bytes.data(), fg ? &*fg : nullptr, bg ? &*bg : nullptr);
  out.size = static_cast<std::size_t>(end - out.bytes.data());
  return out;
}

std::string sgr(std::optional<TermColor> fg, std::optional<TermColor> bg) {
  return std::string(sgr_bytes(fg, bg).view());
}

std::string sgr_reset() { return csi() + "0m"; }
std::string sgr_fg(Rgb8 c) { return sgr(TermColor::rgb24(c), std::nullopt); }
std::string sgr_bg(Rgb8 c) { return sgr(std::nullopt, TermColor::rgb24(c)); }
std::string sgr_fg_bg(Rgb8 fg, Rgb8 bg) { return sgr(TermColor::rgb24(fg), TermColor::rgb24(bg)); }
std::string sgr_fg256(int index) { return sgr(TermColor::ansi256(index), std::nullopt); }
std::string sgr_bg256(int index) { return sgr(std::nullopt, TermColor::ansi256(index)); }
std::string sgr_fg_bg256(int fg_index, int bg_index) {
  return sgr(TermColor::ansi256(fg_index), TermColor::ansi256(bg_index));
}
std::string sgr_fg16(int index) { return sgr(TermColor::ansi16(index), std::nullopt); }
std::string sgr_bg16(int index) { return sgr(std::nullopt, TermColor::ansi16(index)); }
std::string sgr_fg_bg16(int fg_index, int bg_index) {
  return sgr(TermColor::ansi16(fg_index), TermColor::ansi16(bg_index));
}
std::string sgr_default_fg() { return sgr(TermColor::terminal_default(), std::nullopt); }
std::string sgr_default_bg() { return sgr(std::nullopt, TermColor::terminal_default()); }

std::string cursor_to(int col, int row) {
  assert(col >= 0 && row >= 0);
  return csi() + std::to_string(row + 1) + ';' + std::to_string(col + 1) + 'H';
}

std::string cursor_home() { return csi() + 'H'; }

std::string cursor_forward(int n) {
  assert(n >= 1);
  return n == 1 ? csi() + 'C' : csi() + std::to_string(n) + 'C';
}

std::string clear_screen() { return csi() + "2J"; }

std::string dec_set(DecMode mode) {
  return csi() + '?' + std::to_string(static_cast<int>(mode)) + 'h';
}
std::string dec_reset(DecMode mode) {
  return csi() + '?' + std::to_string(static_cast<int>(mode)) + 'l';
}
std::string sync_begin() { return dec_set(DecMode::SyncOutput); }
std::string sync_end() { return dec_reset(DecMode::SyncOutput); }

std::string erase_line() { return csi() + "2K"; }

std::string query_cell_size() { return csi() + "16t"; }

std::string query_capability(std::string_view name) {
  // XTGETTCAP names the capability in hex, two digits per byte.
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string out{kEsc, 'P', '+', 'q'};
  for (const char c : name) {
    const auto b = static_cast<unsigned char>(c);
    out += kHex[b >> 4];
    out += kHex[b & 0xF];
  }
  return out + kEsc + '\\';
}

std::string query_device_attributes() { return csi() + 'c'; }

std::string show_escapes(std::string_view bytes) {
  std::string out;
  out.reserve(bytes.size());
  for (char c : bytes) {
    if (c == kEsc) {
      out += "\\x1B";
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace rt
