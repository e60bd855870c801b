#include "terminal/frame_encoder.h"

#include <array>
#include <cstdlib>

#include "terminal/ansi.h"
#include "terminal/mosaic.h"

namespace rt {

namespace {

using namespace cell_flag;

// The terminal's current SGR colours; nullopt is the terminal default.
struct Pen {
  std::optional<Rgb8> fg;
  std::optional<Rgb8> bg;
};

// What a cell needs of one colour.
struct Want {
  enum class Kind { Any, Default, Color };
  Kind kind = Kind::Any;
  Rgb8 color;
  static Want any() { return {}; }
  static Want terminal_default() { return {Kind::Default, {}}; }
  static Want rgb(Rgb8 c) { return {Kind::Color, c}; }
};

// One way of writing a cell: a glyph and the colours it needs.
struct Choice {
  std::string_view glyph;
  Want fg;
  Want bg;
};

class Writer {
 public:
  Writer(ColorMode mode, CellEncoding encoding, int tolerance)
      : mode_(mode), encoding_(encoding), tolerance_(tolerance) {}

  // Appends the cheapest way of writing `cell` with the pen `pen`, updating the pen. The
  // ways are compared by length first; only the one picked is formatted.
  void put(const Cell& cell, Pen& pen, std::string& out) const {
    if (mode_ == ColorMode::Mono) {
      out += cell.glyph;
      return;
    }
    std::array<Choice, 2> choices;
    const size_t n = choices_for(cell, choices);
    std::array<Pen, 2> pens{pen, pen};  // the pen after each choice
    std::array<Transition, 2> steps;
    size_t best = 0;
    for (size_t i = 0; i < n; ++i) {
      steps[i] = transition(pens[i], choices[i]);
      if (i > 0 && steps[i].size + choices[i].glyph.size() <
                       steps[best].size + choices[best].glyph.size())
        best = i;
    }
    if (steps[best].reset) {
      out += sgr_reset_bytes().view();
    } else if (steps[best].size > 0) {
      out += sgr_bytes(steps[best].fg, steps[best].bg).view();
    }
    out += choices[best].glyph;
    pen = pens[best];
  }

  // Back to default colours, if not there.
  static void reset(Pen& pen, std::string& out) {
    if (pen.fg || pen.bg) out += sgr_reset();
    pen = {};
  }

 private:
  size_t choices_for(const Cell& cell, std::array<Choice, 2>& choices) const {
    if (cell.flags & kSolid) {
      choices[0] = {" ", Want::any(), Want::rgb(cell.bg)};
      choices[1] = {mosaic_glyph(CellEncoding::Blocks, 3), Want::rgb(cell.bg), Want::any()};
      return 2;
    }
    const Want fg = (cell.flags & kFgUnused)    ? Want::any()
                    : (cell.flags & kFgDefault) ? Want::terminal_default()
                                                : Want::rgb(cell.fg);
    const Want bg = (cell.flags & kBgDefault) ? Want::terminal_default() : Want::rgb(cell.bg);
    choices[0] = {cell.glyph, fg, bg};
    if (cell.flags != 0 || encoding_ == CellEncoding::Glyphs) return 1;
    // A two-colour mosaic cell looks the same as its complement with the colours swapped.
    const std::optional<unsigned> mask = mosaic_mask(encoding_, cell.glyph);
    if (!mask) return 1;
    choices[1] = {mosaic_glyph(encoding_, full_mask(encoding_) & ~*mask), bg, fg};
    return 2;
  }

  bool close(Rgb8 a, Rgb8 b) const {
    return std::abs(a.r - b.r) <= tolerance_ && std::abs(a.g - b.g) <= tolerance_ &&
           std::abs(a.b - b.b) <= tolerance_;
  }

  // The change of one pen colour a Want needs, or nullopt for none.
  std::optional<TermColor> change(std::optional<Rgb8>& current, const Want& want) const {
    switch (want.kind) {
      case Want::Kind::Any:
        return std::nullopt;
      case Want::Kind::Default:
        if (!current) return std::nullopt;
        current.reset();
        return TermColor::terminal_default();
      case Want::Kind::Color:
        if (current && close(*current, want.color)) return std::nullopt;
        current = want.color;
        return term_color(want.color, mode_);
    }
    return std::nullopt;
  }

  // The SGR that brings the pen to what the choice needs, and its length; a pen that ends
  // all default is reached with the shortest form, CSI 0 m.
  struct Transition {
    std::optional<TermColor> fg;
    std::optional<TermColor> bg;
    bool reset = false;
    size_t size = 0;
  };
  Transition transition(Pen& pen, const Choice& choice) const {
    Transition t;
    t.fg = change(pen.fg, choice.fg);
    t.bg = change(pen.bg, choice.bg);
    if (!t.fg && !t.bg) return t;
    if (!pen.fg && !pen.bg) {
      t.reset = true;
      t.size = kResetSize;
      return t;
    }
    t.size = sgr_size(t.fg, t.bg);
    return t;
  }
  static constexpr size_t kResetSize = 4;  // ESC [ 0 m

  ColorMode mode_;
  CellEncoding encoding_;
  int tolerance_;
};

// Where the cursor is: col may equal cols after writing the last cell of a row, where the
// terminal waits to wrap; only a carriage return or an absolute move is safe from there.
struct Cursor {
  bool known = false;
  int col = 0;
  int row = 0;
};

}  // namespace

std::string encode_frame(const CellGrid& grid, ColorMode mode, const FrameOptions& options) {
  const Writer writer(mode, grid.encoding, options.color_tolerance);
  std::string out;
  out.reserve(static_cast<size_t>(grid.cols + 8) * static_cast<size_t>(grid.rows) * 4);
  if (options.layout == FrameLayout::Screen) out += cursor_home();
  Pen pen;
  for (int row = 0; row < grid.rows; ++row) {
    if (options.layout == FrameLayout::Screen && row > 0) out += "\r\n";
    for (int col = 0; col < grid.cols; ++col) writer.put(grid.at(col, row), pen, out);
    Writer::reset(pen, out);
    if (options.layout == FrameLayout::File) out += '\n';
  }
  return out;
}

std::string encode_frame(const CellGrid& grid, const FrameOptions& options) {
  return encode_frame(grid, grid.mode, options);
}

std::string encode_diff(const CellGrid& previous, const CellGrid& next,
                        const FrameOptions& options) {
  if (previous.cols != next.cols || previous.rows != next.rows ||
      previous.encoding != next.encoding || previous.mode != next.mode) {
    FrameOptions screen = options;
    screen.layout = FrameLayout::Screen;
    return sync_begin() + clear_screen() + encode_frame(next, screen) + sync_end();
  }
  const Writer writer(next.mode, next.encoding, options.color_tolerance);
  std::string out;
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
    for (int c = col; c < col + cells && rewrite.size() < move.size(); ++c)
      writer.put(next.at(c, row), p, rewrite);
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
      writer.put(next.at(col, row), pen, out);
      cursor = {true, col + 1, row};
    }
  }
  if (out.empty()) return out;
  Writer::reset(pen, out);
  return sync_begin() + out + sync_end();
}

}  // namespace rt
