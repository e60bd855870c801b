#include "terminal/frame_encoder.h"

#include <array>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "terminal/ansi.h"
#include "terminal/mosaic.h"

namespace rt {

namespace {

using namespace cell_flag;

// A colour as the writer handles it, packed into one integer so that comparing and copying
// pens costs nothing: 0xRRGGBB in truecolor, the palette index in 256 and 16 colours (found
// once per cell colour, not again for each SGR counted and written), or one of the marks
// above bit 23.
using Code = std::uint32_t;
constexpr Code kDefault = 1u << 24;  // the terminal's default colour
constexpr Code kAny = 2u << 24;      // (a wish) whatever the pen holds
constexpr Code kKeep = 4u << 24;     // (a step) no change to send

Code pack(Rgb8 c) { return Code{c.r} << 16 | Code{c.g} << 8 | Code{c.b}; }
Rgb8 unpack(Code c) {
  return {static_cast<std::uint8_t>(c >> 16), static_cast<std::uint8_t>(c >> 8),
          static_cast<std::uint8_t>(c)};
}

// The terminal's current SGR colours.
struct Pen {
  Code fg = kDefault;
  Code bg = kDefault;
  bool is_default() const { return fg == kDefault && bg == kDefault; }
};

// One way of writing a cell: a glyph and the colours it needs (a colour, kDefault or kAny).
struct Choice {
  const Glyph* glyph = nullptr;
  Code fg = kAny;
  Code bg = kAny;
};

// The SGR a choice needs from a pen: the colours to send (kKeep for none), and its length.
struct Step {
  Code fg = kKeep;
  Code bg = kKeep;
  bool reset = false;  // the pen ends all default: CSI 0 m, the shortest form
  size_t size = 0;
};

// Where the writer puts bytes: a buffer on the stack, appended to the string whenever it
// might not hold another cell, and at the end. The writer checks for room once per cell,
// not once per byte.
class Sink {
 public:
  // The most one cell can take: an SGR (with the room write_sgr needs) and a glyph.
  static constexpr size_t kMaxCell = kSgrRoom + Glyph::kMaxBytes;

  explicit Sink(std::string& out) : out_(out) {}
  Sink(const Sink&) = delete;
  Sink& operator=(const Sink&) = delete;
  ~Sink() { flush(); }

  // A pointer with room for kMaxCell bytes; `advance` says how many were written.
  char* room() {
    if (static_cast<size_t>(buffer_.data() + buffer_.size() - end_) < kMaxCell) flush();
    return end_;
  }
  void advance(char* end) { end_ = end; }
  void flush() {
    out_.append(buffer_.data(), static_cast<size_t>(end_ - buffer_.data()));
    end_ = buffer_.data();
  }

 private:
  std::string& out_;
  std::array<char, 4096> buffer_;
  char* end_ = buffer_.data();
};

// Writes the glyph's bytes and returns their end. The glyph's unused bytes are zero, so the
// fixed-size copy writes at most Glyph::kMaxBytes, within the room of a cell.
char* put_glyph(char* out, const Glyph& glyph) {
  std::memcpy(out, glyph.data(), Glyph::kMaxBytes);
  return out + glyph.size();
}

const Glyph kSpace(' ');
const Glyph& full_block() { return mosaic_glyph(CellEncoding::Blocks, 3); }

// Writes cells for one colour mode. One class per mode (a template), so that what depends
// on the mode is settled at compile time rather than tested for every colour of every cell.
template <ColorMode kMode>
class Writer {
  static_assert(kMode != ColorMode::Mono, "Mono cells are written without a Writer");

 public:
  Writer(CellEncoding encoding, int tolerance) : encoding_(encoding), tolerance_(tolerance) {}

  // Writes the cheapest way of writing `cell` with the pen `pen`, updating the pen. The
  // ways are compared by length first; only the one picked is formatted.
  void put(const Cell& cell, Pen& pen, Sink& sink) const {
    char* out = sink.room();
    const Choice first = first_choice(cell);
    // Most cells need no SGR at all: their colours are the pen's. Such a first choice is the
    // cheapest unless the other has a shorter glyph, which only the complement of a full
    // block has (a space); a full block's cell from the encoders is kSolid, whose first
    // choice, a space, is the shorter one.
    if (satisfied(pen.fg, first.fg) && satisfied(pen.bg, first.bg) &&
        (cell.flags != 0 || !(cell.glyph == full_block_)))
      return sink.advance(put_glyph(out, *first.glyph));
    if (cell.flags & kSolid) return put_solid(first.bg, pen, out, sink);
    if (cell.flags == kBgDefault) return put_on_default(first.fg, pen, out, sink, *first.glyph);
    if (cell.flags == 0 && encoding_ != CellEncoding::Glyphs) {
      const std::optional<unsigned> mask = mosaic_mask(encoding_, cell.glyph);
      if (mask && *mask != 0 && *mask != full_mask(encoding_))
        return put_two_colors(cell.glyph, *mask, first.fg, first.bg, pen, out, sink);
    }
    Choice other;
    const bool two = other_choice(cell, first, other);
    // With one way, only whether it needs an SGR matters; with two, the shorter one wins,
    // the first on a tie.
    const Step first_step = step(pen, first, two);
    const Step other_step = two ? step(pen, other, true) : Step{};
    const bool take_other =
        two && other_step.size + other.glyph->size() < first_step.size + first.glyph->size();
    const Choice& c = take_other ? other : first;
    const Step& s = take_other ? other_step : first_step;
    if (s.reset) {
      out = write_sgr_reset(out);
    } else if (s.fg != kKeep || s.bg != kKeep) {
      const TermColor fg = s.fg != kKeep ? term_of(s.fg) : TermColor{};
      const TermColor bg = s.bg != kKeep ? term_of(s.bg) : TermColor{};
      out = write_sgr(out, s.fg != kKeep ? &fg : nullptr, s.bg != kKeep ? &bg : nullptr);
    }
    if (s.fg != kKeep) pen.fg = s.fg;
    if (s.bg != kKeep) pen.bg = s.bg;
    sink.advance(put_glyph(out, *c.glyph));
  }

  // The common cells that need an SGR, costed directly (the same choice as the general
  // path above would make for them, without its generality). A one-colour cell c whose
  // background the pen does not have: a full block if the foreground is c already,
  // otherwise a space after setting the background (the full block's SGR, for the
  // foreground, is never shorter by the two bytes its glyph is longer).
  void put_solid(Code c, Pen& pen, char* out, Sink& sink) const {
    if (satisfied(pen.fg, c)) return sink.advance(put_glyph(out, full_block_));
    const TermColor bg = term_of(c);
    out = write_sgr(out, nullptr, &bg);
    pen.bg = c;
    sink.advance(put_glyph(out, kSpace));
  }
  // A glyph in colour c on the default background (the glyphs encoding): one way only, and
  // no reset, as the foreground is a colour.
  void put_on_default(Code c, Pen& pen, char* out, Sink& sink, const Glyph& glyph) const {
    const bool send_fg = !satisfied(pen.fg, c);
    const bool send_bg = pen.bg != kDefault;
    const TermColor fg = term_of(c);
    const TermColor bg = TermColor::terminal_default();
    out = write_sgr(out, send_fg ? &fg : nullptr, send_bg ? &bg : nullptr);
    if (send_fg) pen.fg = c;
    pen.bg = kDefault;
    sink.advance(put_glyph(out, glyph));
  }
  // A symbol with colours fg on bg (neither default), or its complement with bg on fg,
  // whose glyph is as long: whichever needs the shorter SGR, the symbol on a tie.
  void put_two_colors(const Glyph& glyph, unsigned mask, Code fg, Code bg, Pen& pen, char* out,
                      Sink& sink) const {
    const bool fg0 = !satisfied(pen.fg, fg);
    const bool bg0 = !satisfied(pen.bg, bg);
    const bool fg1 = !satisfied(pen.fg, bg);
    const bool bg1 = !satisfied(pen.bg, fg);
    const auto size = [](bool f, Code fc, bool b, Code bc) -> size_t {
      if (!f && !b) return 0;
      return 3 + (f ? color_size(fc, 30) : 0) + (f && b ? 1 : 0) + (b ? color_size(bc, 40) : 0);
    };
    const bool swap = size(fg1, bg, bg1, fg) < size(fg0, fg, bg0, bg);
    const Code f = swap ? bg : fg;
    const Code b = swap ? fg : bg;
    const bool send_f = swap ? fg1 : fg0;
    const bool send_b = swap ? bg1 : bg0;
    if (send_f || send_b) {
      const TermColor tf = term_of(f);
      const TermColor tb = term_of(b);
      out = write_sgr(out, send_f ? &tf : nullptr, send_b ? &tb : nullptr);
      if (send_f) pen.fg = f;
      if (send_b) pen.bg = b;
    }
    sink.advance(
        put_glyph(out, swap ? mosaic_glyph(encoding_, full_mask(encoding_) & ~mask) : glyph));
  }

  // Back to default colours, if not there.
  static void reset(Pen& pen, Sink& sink) {
    if (!pen.is_default()) sink.advance(write_sgr_reset(sink.room()));
    pen = {};
  }

 private:
  // The code of a cell's colour (the nearest palette entry if the grid's colours were
  // quantised for another mode).
  static Code code_of(Rgb8 c) {
    if constexpr (kMode == ColorMode::Truecolor) {
      return pack(c);
    } else {
      return static_cast<Code>(term_color(c, kMode).index);
    }
  }
  // The 8-bit colour a code shows.
  static Rgb8 rgb_of(Code c) {
    if constexpr (kMode == ColorMode::Truecolor) return unpack(c);
    if constexpr (kMode == ColorMode::Ansi256) return ansi256_color(int(c));
    return ansi16_color(int(c));
  }

  // The ways of writing the cell: the first as the cell has it, and perhaps another.
  Choice first_choice(const Cell& cell) const {
    if (cell.flags & kSolid) return {&kSpace, kAny, code_of(cell.bg)};
    const Code fg = (cell.flags & kFgUnused)    ? kAny
                    : (cell.flags & kFgDefault) ? kDefault
                                                : code_of(cell.fg);
    const Code bg = (cell.flags & kBgDefault) ? kDefault : code_of(cell.bg);
    return {&cell.glyph, fg, bg};
  }
  // (One-colour cells never get here: put_solid writes them.)
  bool other_choice(const Cell& cell, const Choice& first, Choice& other) const {
    if (cell.flags != 0 || encoding_ == CellEncoding::Glyphs) return false;
    // A two-colour mosaic cell looks the same as its complement with the colours swapped.
    const std::optional<unsigned> mask = mosaic_mask(encoding_, cell.glyph);
    if (!mask) return false;
    other = {&mosaic_glyph(encoding_, full_mask(encoding_) & ~*mask), first.bg, first.fg};
    return true;
  }

  // Whether two colours are within the tolerance in every channel.
  bool close(Code a, Code b) const {
    const Rgb8 p = rgb_of(a);
    const Rgb8 q = rgb_of(b);
    return std::abs(p.r - q.r) <= tolerance_ && std::abs(p.g - q.g) <= tolerance_ &&
           std::abs(p.b - q.b) <= tolerance_;
  }

  // Whether a pen colour satisfies a wish as it is: change() would send nothing.
  bool satisfied(Code current, Code want) const {
    return want == kAny || want == current ||
           (tolerance_ > 0 && want != kDefault && current != kDefault && close(current, want));
  }

  // The SGR that turns the pen into one that satisfies a choice: the colours to send, and
  // its length, counted only when there are choices to compare (otherwise only whether it
  // is empty matters).
  Step step(const Pen& pen, const Choice& choice, bool count) const {
    Step s;
    if (!satisfied(pen.fg, choice.fg)) s.fg = choice.fg;
    if (!satisfied(pen.bg, choice.bg)) s.bg = choice.bg;
    if (s.fg == kKeep && s.bg == kKeep) return s;
    // A pen that ends all default is sent as CSI 0 m, the shortest form.
    if ((s.fg != kKeep ? s.fg : pen.fg) == kDefault &&
        (s.bg != kKeep ? s.bg : pen.bg) == kDefault) {
      s.reset = true;
      s.size = kSgrResetSize;
      return s;
    }
    if (!count) {
      s.size = 1;
      return s;
    }
    // ESC [ ... m, the colours' parameters, and a ';' between the two.
    s.size = 3 + (s.fg != kKeep ? color_size(s.fg, 30) : 0) +
             (s.fg != kKeep && s.bg != kKeep ? 1 : 0) + (s.bg != kKeep ? color_size(s.bg, 40) : 0);
    return s;
  }

  // The length of a colour's SGR parameters. Inline, the mode known: the compiler folds
  // sgr_color_size's switch on the kind.
  static size_t color_size(Code c, int base) { return sgr_color_size(term_of(c), base); }

  // A colour to send as the SGR functions take it.
  static TermColor term_of(Code c) {
    if (c == kDefault) return TermColor::terminal_default();
    if constexpr (kMode == ColorMode::Truecolor) return TermColor::rgb24(unpack(c));
    if constexpr (kMode == ColorMode::Ansi256) return TermColor::ansi256(int(c));
    return TermColor::ansi16(int(c));
  }

  CellEncoding encoding_;
  int tolerance_;
  Glyph full_block_ = full_block();
};

// Mono: the glyphs alone.
class MonoWriter {
 public:
  void put(const Cell& cell, Pen&, Sink& sink) const {
    sink.advance(put_glyph(sink.room(), cell.glyph));
  }
  static void reset(Pen&, Sink&) {}
};

// Calls body(writer) with the writer for the mode.
template <typename Body>
decltype(auto) with_writer(ColorMode mode, CellEncoding encoding, int tolerance, Body&& body) {
  switch (mode) {
    case ColorMode::Truecolor:
      return body(Writer<ColorMode::Truecolor>(encoding, tolerance));
    case ColorMode::Ansi256:
      return body(Writer<ColorMode::Ansi256>(encoding, tolerance));
    case ColorMode::Ansi16:
      return body(Writer<ColorMode::Ansi16>(encoding, tolerance));
    case ColorMode::Mono:
      break;
  }
  return body(MonoWriter());
}

// Where the cursor is: col may equal cols after writing the last cell of a row, where the
// terminal waits to wrap; only a carriage return or an absolute move is safe from there.
struct Cursor {
  bool known = false;
  int col = 0;
  int row = 0;
};

}  // namespace

std::string encode_frame(const CellGrid& grid, ColorMode mode, const FrameOptions& options,
                         const ForRows& for_rows) {
  // One row: its cells from default colours, back to them at the end, and its line end.
  const auto encode_row = [&](int row, std::string& out) {
    if (options.layout == FrameLayout::Screen && row > 0) out += "\r\n";
    with_writer(mode, grid.encoding, options.color_tolerance, [&](const auto& writer) {
      Pen pen;
      Sink sink(out);
      for (int col = 0; col < grid.cols; ++col) writer.put(grid.at(col, row), pen, sink);
      writer.reset(pen, sink);
    });
    if (options.layout == FrameLayout::File) out += '\n';
  };
  std::string out;
  if (options.layout == FrameLayout::Screen) out += cursor_home();
  if (!for_rows || grid.cols * grid.rows < kParallelMinCells) {
    out.reserve(static_cast<size_t>(grid.cols + 8) * static_cast<size_t>(grid.rows) * 4);
    for (int row = 0; row < grid.rows; ++row) encode_row(row, out);
    return out;
  }
  std::vector<std::string> rows(static_cast<size_t>(grid.rows));
  for_rows(grid.rows, [&](int row) { encode_row(row, rows[static_cast<size_t>(row)]); });
  size_t size = out.size();
  for (const std::string& r : rows) size += r.size();
  out.reserve(size);
  for (const std::string& r : rows) out += r;
  return out;
}

std::string encode_frame(const CellGrid& grid, const FrameOptions& options,
                         const ForRows& for_rows) {
  return encode_frame(grid, grid.mode, options, for_rows);
}

std::string encode_diff(const CellGrid& previous, const CellGrid& next,
                        const FrameOptions& options) {
  if (previous.cols != next.cols || previous.rows != next.rows ||
      previous.encoding != next.encoding || previous.mode != next.mode) {
    FrameOptions screen = options;
    screen.layout = FrameLayout::Screen;
    return sync_begin() + clear_screen() + encode_frame(next, screen) + sync_end();
  }
  std::string out;
  with_writer(next.mode, next.encoding, options.color_tolerance, [&](const auto& writer) {
    Pen pen;
    Cursor cursor;

    // Appends the cheaper of moving right over `cells` unchanged cells of `row` from `col` and
    // rewriting them.
    const auto skip = [&](int row, int col, int cells) {
      if (cells <= 0) return;
      const std::string move = cursor_forward(cells);
      Pen p = pen;
      std::string rewrite;
      // Rewriting is abandoned as soon as it is no shorter than the move.
      for (int c = col; c < col + cells && rewrite.size() < move.size(); ++c) {
        Sink sink(rewrite);
        writer.put(next.at(c, row), p, sink);
      }
      if (rewrite.size() < move.size()) {
        out += rewrite;
        pen = p;
      } else {
        out += move;
      }
    };

    // Moves the cursor to (col, row) by the cheapest of: an absolute move; moving right in
    // the same row; carriage return and line feeds, then moving right.
    const auto move_to = [&](int col, int row) {
      if (cursor.known && cursor.row == row && cursor.col == col) return;
      const std::string absolute = cursor_to(col, row);
      if (cursor.known && cursor.row == row && cursor.col < col) {
        skip(row, cursor.col, col - cursor.col);
        return;
      }
      if (cursor.known && cursor.row < row) {
        const int feeds = row - cursor.row;
        const size_t relative =
            1 + static_cast<size_t>(feeds) + (col == 0 ? 0 : cursor_forward(col).size());
        if (relative < absolute.size()) {
          out += '\r';
          out.append(static_cast<size_t>(feeds), '\n');
          skip(row, 0, col);
          return;
        }
      }
      out += absolute;
    };

    for (int row = 0; row < next.rows; ++row) {
      for (int col = 0; col < next.cols; ++col) {
        if (same_look(previous.at(col, row), next.at(col, row))) continue;
        move_to(col, row);
        Sink sink(out);
        writer.put(next.at(col, row), pen, sink);
        cursor = {true, col + 1, row};
      }
    }
    if (out.empty()) return;
    Sink sink(out);
    writer.reset(pen, sink);
  });
  if (out.empty()) return out;
  return sync_begin() + out + sync_end();
}

}  // namespace rt
