#include "terminal_model.h"

#include <cstdlib>

#include "harness/test.h"
#include "terminal/ansi.h"
#include "terminal/mosaic.h"
#include "terminal/palette.h"

namespace model {

TerminalModel::TerminalModel(int cols, int rows, bool newline_returns)
    : cols_(cols),
      rows_(rows),
      newline_returns_(newline_returns),
      cells_(static_cast<size_t>(cols) * static_cast<size_t>(rows)) {}

const ModelCell& TerminalModel::at(int col, int row) const {
  return cells_[static_cast<size_t>(row) * static_cast<size_t>(cols_) + static_cast<size_t>(col)];
}

void TerminalModel::error(const std::string& what) {
  errors_.push_back(what + " at col " + std::to_string(col_) + " row " + std::to_string(row_));
}

void TerminalModel::feed(std::string_view bytes) {
  size_t i = 0;
  while (i < bytes.size()) {
    const auto c = static_cast<unsigned char>(bytes[i]);
    if (c == static_cast<unsigned char>(rt::kEsc)) {
      if (i + 1 >= bytes.size() || bytes[i + 1] != '[') {
        error("ESC not followed by [");
        return;
      }
      size_t j = i + 2;
      while (j < bytes.size() && !(bytes[j] >= 0x40 && bytes[j] <= 0x7E)) ++j;
      if (j >= bytes.size()) {
        error("unterminated CSI");
        return;
      }
      control_sequence(bytes.substr(i + 2, j - i - 2), bytes[j]);
      i = j + 1;
    } else if (c == '\r') {
      col_ = 0;
      wrap_pending_ = false;
      ++i;
    } else if (c == '\n') {
      if (row_ >= rows_) error("line feed below the last row");
      ++row_;
      if (newline_returns_) {
        col_ = 0;
        wrap_pending_ = false;
      }
      ++i;
    } else if (c < 0x20 || c == 0x7F) {
      error("control byte " + std::to_string(c));
      ++i;
    } else {
      const size_t length = c < 0x80 ? 1 : c < 0xE0 ? 2 : c < 0xF0 ? 3 : 4;
      if (i + length > bytes.size()) {
        error("truncated UTF-8");
        return;
      }
      put(std::string(bytes.substr(i, length)));
      i += length;
    }
  }
}

namespace {
std::vector<int> numbers(std::string_view params) {
  std::vector<int> out;
  size_t start = 0;
  while (true) {
    const size_t end = params.find(';', start);
    const std::string_view p = params.substr(start, end - start);
    out.push_back(p.empty() ? 0 : std::atoi(std::string(p).c_str()));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return out;
}
}  // namespace

void TerminalModel::control_sequence(std::string_view body, char final) {
  if (!body.empty() && body[0] == '?') {
    const int mode = std::atoi(std::string(body.substr(1)).c_str());
    if (final != 'h' && final != 'l') return error("unknown DEC sequence");
    if (mode == 2026) {
      if (final == 'h' && sync_depth_ != 0) error("nested synchronized output");
      if (final == 'l' && sync_depth_ != 1) error("synchronized output ended twice");
      sync_depth_ += final == 'h' ? 1 : -1;
    }
    return;
  }
  const std::vector<int> n = numbers(body);
  switch (final) {
    case 'm':
      return sgr(body);
    case 'H': {
      const int row = n.size() > 0 && n[0] > 0 ? n[0] : 1;
      const int col = n.size() > 1 && n[1] > 0 ? n[1] : 1;
      if (row > rows_ || col > cols_) error("CUP outside the screen");
      row_ = row - 1;
      col_ = col - 1;
      wrap_pending_ = false;
      return;
    }
    case 'C': {
      if (wrap_pending_) error("CUF while a wrap is pending");
      col_ += n[0] > 0 ? n[0] : 1;
      if (col_ >= cols_) error("CUF past the last column");
      return;
    }
    case 'J':
      if (n[0] != 2) return error("ED other than 2");
      if (!default_colors()) error("ED with colours set");
      for (ModelCell& cell : cells_) cell = ModelCell{};
      return;
    default:
      error(std::string("unknown CSI final ") + final);
  }
}

void TerminalModel::sgr(std::string_view params) {
  ++sgr_count_;
  const std::vector<int> p = numbers(params);
  for (size_t k = 0; k < p.size(); ++k) {
    const int v = p[k];
    if (v == 0) {
      fg_.reset();
      bg_.reset();
    } else if (v >= 30 && v <= 37) {
      fg_ = rt::kXterm16[size_t(v - 30)];
    } else if (v >= 90 && v <= 97) {
      fg_ = rt::kXterm16[size_t(v - 90 + 8)];
    } else if (v >= 40 && v <= 47) {
      bg_ = rt::kXterm16[size_t(v - 40)];
    } else if (v >= 100 && v <= 107) {
      bg_ = rt::kXterm16[size_t(v - 100 + 8)];
    } else if (v == 39) {
      fg_.reset();
    } else if (v == 49) {
      bg_.reset();
    } else if ((v == 38 || v == 48) && k + 1 < p.size()) {
      std::optional<rt::Rgb8>& target = v == 38 ? fg_ : bg_;
      if (p[k + 1] == 5 && k + 2 < p.size()) {
        if (p[k + 2] < 16) error("a themed colour 0..15 sent as 38;5 / 48;5");
        target = rt::ansi256_color(p[k + 2]);
        k += 2;
      } else if (p[k + 1] == 2 && k + 4 < p.size()) {
        target = rt::Rgb8{std::uint8_t(p[k + 2]), std::uint8_t(p[k + 3]), std::uint8_t(p[k + 4])};
        k += 4;
      } else {
        return error("bad extended colour");
      }
    } else {
      return error("unknown SGR " + std::to_string(v));
    }
  }
}

void TerminalModel::put(std::string glyph) {
  if (wrap_pending_) error("glyph written where the terminal would wrap");
  if (row_ >= rows_ || col_ >= cols_) return error("glyph outside the screen");
  ModelCell& cell = cells_[static_cast<size_t>(row_) * size_t(cols_) + size_t(col_)];
  cell = {std::move(glyph), fg_, bg_};
  if (col_ + 1 == cols_) {
    wrap_pending_ = true;
  } else {
    ++col_;
  }
}

namespace {

using namespace rt::cell_flag;

bool close(const std::optional<rt::Rgb8>& got, rt::Rgb8 want, int tolerance) {
  return got && std::abs(got->r - want.r) <= tolerance && std::abs(got->g - want.g) <= tolerance &&
         std::abs(got->b - want.b) <= tolerance;
}

std::string show(const std::optional<rt::Rgb8>& c) {
  return c ? test::to_text(*c) : std::string("default");
}

bool looks_same(const ModelCell& m, const rt::Cell& c, rt::CellEncoding encoding,
                rt::ColorMode mode, int tolerance) {
  if (mode == rt::ColorMode::Mono) return m.glyph == c.glyph && !m.fg && !m.bg;
  if (c.flags & kSolid) {
    return (m.glyph == " " && close(m.bg, c.bg, tolerance)) ||
           (m.glyph == "\u2588" && close(m.fg, c.bg, tolerance));
  }
  if (c.flags == 0 && encoding != rt::CellEncoding::Glyphs) {
    const std::optional<unsigned> want = rt::mosaic_mask(encoding, c.glyph);
    const std::optional<unsigned> got = rt::mosaic_mask(encoding, m.glyph);
    if (want && got) {
      for (int bit = 0; bit < rt::mask_bits(encoding); ++bit) {
        const unsigned b = 1u << bit;
        const rt::Rgb8 wanted = (*want & b) ? c.fg : c.bg;
        if (!close((*got & b) ? m.fg : m.bg, wanted, tolerance)) return false;
      }
      return true;
    }
  }
  if (m.glyph != c.glyph) return false;
  const bool fg_ok = (c.flags & kFgUnused)    ? true
                     : (c.flags & kFgDefault) ? !m.fg
                                              : close(m.fg, c.fg, tolerance);
  const bool bg_ok = (c.flags & kBgDefault) ? !m.bg : close(m.bg, c.bg, tolerance);
  return fg_ok && bg_ok;
}

}  // namespace

std::string mismatch(const TerminalModel& screen, const rt::CellGrid& grid, int tolerance) {
  if (screen.cols() != grid.cols || screen.rows() != grid.rows) return "size differs";
  for (int row = 0; row < grid.rows; ++row) {
    for (int col = 0; col < grid.cols; ++col) {
      const ModelCell& m = screen.at(col, row);
      const rt::Cell& c = grid.at(col, row);
      if (!looks_same(m, c, grid.encoding, grid.mode, tolerance)) {
        return "cell " + std::to_string(col) + "," + std::to_string(row) + ": screen \"" + m.glyph +
               "\" " + show(m.fg) + " on " + show(m.bg) + ", grid \"" +
               std::string(c.glyph.view()) + "\" " + test::to_text(c.fg) + " on " +
               test::to_text(c.bg) + " flags " + std::to_string(c.flags);
      }
    }
  }
  return "";
}

}  // namespace model
