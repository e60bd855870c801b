// Named escape sequences: SGR colours, cursor movement, DEC private modes. Every byte of
// terminal control that rayterm writes is built here; no other file types an ESC.
//
// CSI is "ESC [". SGR is "CSI params m"; several parameters joined by ';' apply together, so
// a change of foreground and background costs one sequence.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "terminal/rgb8.h"

namespace rt {

inline constexpr char kEsc = '\x1b';

// A colour in the form the terminal is told it.
struct TermColor {
  enum class Kind { Default, Ansi16, Ansi256, Rgb };
  Kind kind = Kind::Default;
  int index = 0;  // 0..15 for Ansi16, 0..255 for Ansi256
  Rgb8 rgb;       // for Rgb

  static constexpr TermColor terminal_default() { return {}; }
  static constexpr TermColor ansi16(int i) { return {Kind::Ansi16, i, {}}; }
  static constexpr TermColor ansi256(int i) { return {Kind::Ansi256, i, {}}; }
  static constexpr TermColor rgb24(Rgb8 c) { return {Kind::Rgb, 0, c}; }
  friend constexpr bool operator==(const TermColor&, const TermColor&) = default;
};

// One SGR setting the given foreground and/or background (nullopt: leave it as it is).
// Both nullopt gives the empty string. Parameters per colour:
//   Default 39 / 49; Ansi16 30-37, 90-97 / 40-47, 100-107; Ansi256 38;5;n / 48;5;n;
//   Rgb 38;2;r;g;b / 48;2;r;g;b.
std::string sgr(std::optional<TermColor> fg, std::optional<TermColor> bg);

// The same bytes held in place, for the encoders' inner loop, which compares the lengths of
// several candidate SGRs per cell and must not allocate for each. The longest SGR, both
// colours as 38;2;r;g;b and 48;2;r;g;b, is 36 bytes.
struct SgrBytes {
  std::array<char, 40> bytes;  // only the first `size` are written
  std::size_t size = 0;
  std::string_view view() const { return {bytes.data(), size}; }
};
SgrBytes sgr_bytes(std::optional<TermColor> fg, std::optional<TermColor> bg);
// sgr_bytes(fg, bg).size, counted without writing: an encoder comparing ways of writing a
// cell formats only the one it picks.
std::size_t sgr_size(std::optional<TermColor> fg, std::optional<TermColor> bg);

// The length of one colour's parameters in an SGR (`base` 30 for the foreground, 40 for
// the background), as sgr_bytes writes them; inline for encoders that count per cell.
// The number of decimal digits of 0..255, every number an SGR parameter can be.
inline constexpr std::array<std::uint8_t, 256> kDecimalDigits = [] {
  std::array<std::uint8_t, 256> t{};
  for (int n = 0; n < 256; ++n) t[static_cast<std::size_t>(n)] = n < 10 ? 1 : n < 100 ? 2 : 3;
  return t;
}();
constexpr std::size_t sgr_color_size(const TermColor& c, int base) {
  const auto digits = [](int n) -> std::size_t {
    return kDecimalDigits[static_cast<std::size_t>(n) & 0xFF];
  };
  switch (c.kind) {
    case TermColor::Kind::Default:
      return 2;  // 39 / 49
    case TermColor::Kind::Ansi16:
      return digits(c.index < 8 ? base + c.index : base + 60 + c.index - 8);
    case TermColor::Kind::Ansi256:
      return 5 + digits(c.index);  // 38;5;n
    case TermColor::Kind::Rgb:
      return 7 + digits(c.rgb.r) + digits(c.rgb.g) + digits(c.rgb.b);  // 38;2;r;g;b
  }
  return 0;
}

// The same bytes written straight into an encoder's buffer, returning their end (null: leave
// that colour as it is). The buffer must have room for kSgrRoom bytes: the writer copies
// whole 3-byte digit groups, some bytes past the end it returns.
inline constexpr std::size_t kSgrRoom = 40;
inline constexpr std::size_t kSgrResetSize = 4;  // ESC [ 0 m
char* write_sgr(char* out, const TermColor* fg, const TermColor* bg);
char* write_sgr_reset(char* out);

std::string sgr_reset();  // CSI 0 m: default colours and attributes
std::string sgr_fg(Rgb8 c);
std::string sgr_bg(Rgb8 c);
std::string sgr_fg_bg(Rgb8 fg, Rgb8 bg);
std::string sgr_fg256(int index);
std::string sgr_bg256(int index);
std::string sgr_fg_bg256(int fg_index, int bg_index);
std::string sgr_fg16(int index);  // 0..7 normal, 8..15 bright
std::string sgr_bg16(int index);
std::string sgr_fg_bg16(int fg_index, int bg_index);
std::string sgr_default_fg();  // CSI 39 m
std::string sgr_default_bg();  // CSI 49 m

// CUP. Takes 0-based column and row (as every grid in rayterm is 0-based) and writes the
// 1-based "CSI row;col H" the terminal expects.
std::string cursor_to(int col, int row);
std::string cursor_home();  // CSI H: top-left cell
// CUF "CSI n C": n >= 1 cells to the right, not past the last column; n = 1 omits the n.
std::string cursor_forward(int n);
std::string clear_screen();  // ED 2 "CSI 2 J": erase the whole screen, cursor stays put
std::string erase_line();    // EL 2 "CSI 2 K": erase the cursor's line, cursor stays put

// DEC private modes, set with "CSI ? n h" and reset with "CSI ? n l".
enum class DecMode {
  CursorVisible = 25,
  MouseButtons = 1000,  // press and release
  MouseDrag = 1002,     // motion while a button is held
  MouseAnyMotion = 1003,
  FocusEvents = 1004,
  MouseSgr = 1006,   // extended "CSI < b;x;y M/m" mouse reports
  AltScreen = 1049,  // alternate screen, saving the cursor
  BracketedPaste = 2004,
  SyncOutput = 2026,  // synchronized output: the terminal shows the frame at once
};
std::string dec_set(DecMode mode);
std::string dec_reset(DecMode mode);
std::string sync_begin();  // CSI ? 2026 h
std::string sync_end();    // CSI ? 2026 l

// Queries to the terminal, whose replies the input decoder reads (input/terminal_reply.h).
std::string query_cell_size();                        // CSI 16 t
std::string query_capability(std::string_view name);  // XTGETTCAP: DCS + q HEX(name) ST
std::string query_device_attributes();                // DA1: CSI c

// The bytes with every ESC written as the text "\x1B", so that coloured frames can be
// stored as readable golden files and shown in test failures.
std::string show_escapes(std::string_view bytes);

}  // namespace rt
