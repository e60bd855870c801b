// A small terminal for the tests: a grid of cells, a cursor and the current SGR colours,
// driven by the bytes rayterm writes. It understands exactly what the encoders may emit (CUP,
// CUF, ED 2, SGR colours, DEC modes incl. synchronized output, CR, LF, UTF-8 glyphs) and
// records an error for anything else, and for writing where a real terminal would wrap or
// scroll, which the encoders must never rely on.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "terminal/cell_grid.h"
#include "terminal/rgb8.h"

namespace model {

struct ModelCell {
  std::string glyph = " ";
  std::optional<rt::Rgb8> fg;  // nullopt: the terminal default
  std::optional<rt::Rgb8> bg;
};

class TerminalModel {
 public:
  // `newline_returns`: '\n' also returns to column 0, as a tty does for a file cat'ed to it
  // (ONLCR); false is raw mode, where '\n' only moves down.
  TerminalModel(int cols, int rows, bool newline_returns);

  void feed(std::string_view bytes);

  const ModelCell& at(int col, int row) const;
  int cols() const { return cols_; }
  int rows() const { return rows_; }
  bool default_colors() const { return !fg_ && !bg_; }
  int sync_depth() const { return sync_depth_; }
  int sgr_count() const { return sgr_count_; }
  const std::vector<std::string>& errors() const { return errors_; }

 private:
  void control_sequence(std::string_view body, char final);
  void sgr(std::string_view params);
  void put(std::string glyph);
  void error(const std::string& what);

  int cols_;
  int rows_;
  bool newline_returns_;
  std::vector<ModelCell> cells_;
  int col_ = 0;
  int row_ = 0;
  bool wrap_pending_ = false;
  std::optional<rt::Rgb8> fg_;
  std::optional<rt::Rgb8> bg_;
  int sync_depth_ = 0;
  int sgr_count_ = 0;
  std::vector<std::string> errors_;
};

// "" when the model shows what the grid means (colours that do not matter ignored, a solid
// cell as a space or a full block, a mosaic symbol or its complement with swapped colours);
// else the first difference. Colours may differ by `tolerance` per channel.
std::string mismatch(const TerminalModel& screen, const rt::CellGrid& grid, int tolerance = 0);

}  // namespace model
