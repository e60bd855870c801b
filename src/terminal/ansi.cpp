#include "terminal/ansi.h"

#include <cassert>

namespace rt {

namespace {

std::string csi() { return std::string{kEsc, '['}; }

// Appends the SGR parameters of one colour; `base` is 30 for foreground, 40 for background.
void append_color(std::string& out, const TermColor& c, int base) {
  if (!out.empty()) out += ';';
  switch (c.kind) {
    case TermColor::Kind::Default:
      out += std::to_string(base + 9);
      break;
    case TermColor::Kind::Ansi16:
      assert(c.index >= 0 && c.index < 16);
      // The bright eight have their own codes, 90-97 and 100-107 (aixterm).
      out += std::to_string(c.index < 8 ? base + c.index : base + 60 + c.index - 8);
      break;
    case TermColor::Kind::Ansi256:
      assert(c.index >= 0 && c.index < 256);
      out += std::to_string(base + 8) + ";5;" + std::to_string(c.index);
      break;
    case TermColor::Kind::Rgb:
      out += std::to_string(base + 8) + ";2;" + std::to_string(c.rgb.r) + ';' +
             std::to_string(c.rgb.g) + ';' + std::to_string(c.rgb.b);
      break;
  }
}

}  // namespace

std::string sgr(std::optional<TermColor> fg, std::optional<TermColor> bg) {
  std::string params;
  if (fg) append_color(params, *fg, 30);
  if (bg) append_color(params, *bg, 40);
  if (params.empty()) return {};
  return csi() + params + 'm';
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
