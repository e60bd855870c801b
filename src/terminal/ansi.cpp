#include "terminal/ansi.h"

#include <cassert>
#include <charconv>
#include <system_error>

namespace rt {

namespace {

std::string csi() { return std::string{kEsc, '['}; }

// Appends to the SGR being built; never past its array, which holds the longest SGR.
class SgrBuilder {
 public:
  explicit SgrBuilder(SgrBytes& out) : out_(out) {}
  void put(char c) {
    assert(out_.size < out_.bytes.size());
    out_.bytes[out_.size++] = c;
  }
  void put(int n) {
    char* const first = out_.bytes.data() + out_.size;
    const std::to_chars_result r = std::to_chars(first, out_.bytes.data() + out_.bytes.size(), n);
    assert(r.ec == std::errc{});
    out_.size = static_cast<std::size_t>(r.ptr - out_.bytes.data());
  }

 private:
  SgrBytes& out_;
};

// Appends the SGR parameters of one colour; `base` is 30 for foreground, 40 for background.
void append_color(SgrBuilder& out, const TermColor& c, int base) {
  switch (c.kind) {
    case TermColor::Kind::Default:
      out.put(base + 9);
      break;
    case TermColor::Kind::Ansi16:
      assert(c.index >= 0 && c.index < 16);
      // The bright eight have their own codes, 90-97 and 100-107 (aixterm).
      out.put(c.index < 8 ? base + c.index : base + 60 + c.index - 8);
      break;
    case TermColor::Kind::Ansi256:
      assert(c.index >= 0 && c.index < 256);
      out.put(base + 8);
      out.put(';');
      out.put(5);
      out.put(';');
      out.put(c.index);
      break;
    case TermColor::Kind::Rgb:
      out.put(base + 8);
      out.put(';');
      out.put(2);
      for (const int v : {int{c.rgb.r}, int{c.rgb.g}, int{c.rgb.b}}) {
        out.put(';');
        out.put(v);
      }
      break;
  }
}

}  // namespace

std::size_t sgr_size(std::optional<TermColor> fg, std::optional<TermColor> bg) {
  if (!fg && !bg) return 0;
  // ESC [ ... m, and a ';' between the two colours.
  return 3 + (fg ? sgr_color_size(*fg, 30) : 0) + (fg && bg ? 1 : 0) +
         (bg ? sgr_color_size(*bg, 40) : 0);
}

SgrBytes sgr_bytes(std::optional<TermColor> fg, std::optional<TermColor> bg) {
  SgrBytes out;
  if (!fg && !bg) return out;
  SgrBuilder b(out);
  b.put(kEsc);
  b.put('[');
  if (fg) append_color(b, *fg, 30);
  if (fg && bg) b.put(';');
  if (bg) append_color(b, *bg, 40);
  b.put('m');
  return out;
}

SgrBytes sgr_reset_bytes() {
  SgrBytes out;
  SgrBuilder b(out);
  b.put(kEsc);
  b.put('[');
  b.put('0');
  b.put('m');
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
