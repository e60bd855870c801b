// Cells: what a terminal grid holds, one glyph with a foreground and a background colour.
// The encoders turn an Image into a CellGrid (cell_encoder.h) and a CellGrid into bytes
// (frame_encoder.h).
#pragma once

#include <array>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "terminal/palette.h"
#include "terminal/rgb8.h"

namespace rt {

// How an encoder may spread the rows of a grid over threads without knowing about threads:
// for_rows(rows, body) must call body(row) once for every row in [0, rows), in any order on
// any threads, and return when all are done. Rows are encoded independently (every row
// starts and ends with default colours), so the bytes do not depend on it. Empty: the rows
// are encoded in order on the calling thread.
using ForRows = std::function<void(int rows, const std::function<void(int row)>& body)>;
// Grids smaller than this are encoded on the calling thread even with a for_rows: waking
// other threads would cost more than it saves (measured with `rayterm bench frames`).
// Cells into bytes: cells; samples into cells, whose work grows with the samples per cell:
// samples.
inline constexpr int kParallelMinCells = 2500;
inline constexpr int kParallelMinSamples = 6000;

// How the samples of one cell become one character with colours.
enum class CellEncoding {
  Glyphs,     // 1x1: a glyph of the luminance ramp, the colour as foreground
  Blocks,     // 1x2: upper half block, foreground = upper sample, background = lower
  Quadrants,  // 2x2: the best of the 16 quadrant symbols with a two-colour fit
  Sextants,   // 2x3: the best of the 64 sextant symbols (U+1FB00..), two-colour fit
};

// Samples per cell across (sx) and down (sy): the renderer renders cols*sx x rows*sy.
struct SamplesPerCell {
  int sx = 1;
  int sy = 1;
};
SamplesPerCell samples_per_cell(CellEncoding encoding);

// Names for flags: "glyphs", "blocks", "quadrants", "sextants".
std::optional<CellEncoding> parse_cell_encoding(std::string_view name);
std::string_view to_string(CellEncoding encoding);

// Cell::flags: which colours matter and which are the terminal's own.
namespace cell_flag {
inline constexpr std::uint8_t kFgDefault = 1;  // foreground is the terminal default (mono)
inline constexpr std::uint8_t kBgDefault = 2;  // background is the terminal default
inline constexpr std::uint8_t kFgUnused = 4;   // the glyph has no ink: fg does not matter
// One colour fills the cell, held in `bg` (and copied in `fg`); written as a space on that
// background or as a full block in that foreground, whichever the current SGR makes cheaper.
inline constexpr std::uint8_t kSolid = 8;
}  // namespace cell_flag

// One character as UTF-8 (one code point, at most 4 bytes), held in place: the encoders copy
// and compare a cell's glyph in their inner loops, where a std::string would cost a call
// and a branch on its length for each. Made from its text; view() reads it back.
class Glyph {
 public:
  static constexpr std::size_t kMaxBytes = 4;

  constexpr Glyph() : Glyph(" ") {}
  // Longer text (a character with combining marks, say) keeps only its first code point's
  // bytes, so that the glyph stays one whole character of valid UTF-8.
  constexpr Glyph(std::string_view utf8) {  // NOLINT: implicit, a glyph is its text
    std::size_t n = utf8.size();
    if (n > kMaxBytes) {
      const auto lead = static_cast<unsigned char>(utf8[0]);
      n = lead < 0x80 ? 1 : (lead >> 5) == 0x6 ? 2 : (lead >> 4) == 0xE ? 3 : 4;
    }
    size_ = static_cast<std::uint8_t>(n);
    for (std::size_t i = 0; i < size_; ++i) bytes_[i] = utf8[i];
  }
  constexpr Glyph(const char* utf8) : Glyph(std::string_view(utf8)) {}  // NOLINT
  Glyph(const std::string& utf8) : Glyph(std::string_view(utf8)) {}     // NOLINT
  explicit constexpr Glyph(char ascii) : size_(1) { bytes_[0] = ascii; }

  constexpr std::string_view view() const { return {bytes_.data(), size_}; }
  constexpr std::size_t size() const { return size_; }
  // The bytes, zero past size(): a glyph of up to 4 bytes is written with one 4-byte copy.
  constexpr const char* data() const { return bytes_.data(); }

  // Unused bytes are zero, so comparing all of them compares the text (with any text of at
  // most 4 bytes, made a Glyph).
  friend constexpr bool operator==(const Glyph&, const Glyph&) = default;
  friend std::ostream& operator<<(std::ostream& out, const Glyph& g) { return out << g.view(); }

 private:
  std::array<char, kMaxBytes> bytes_{};
  std::uint8_t size_ = 0;
};

struct Cell {
  Glyph glyph;  // one character, UTF-8
  Rgb8 fg;
  Rgb8 bg;
  std::uint8_t flags = cell_flag::kFgUnused | cell_flag::kBgDefault;

  friend bool operator==(const Cell&, const Cell&) = default;
};

// Whether two cells look the same on a terminal: colours that do not matter are ignored.
bool same_look(const Cell& a, const Cell& b);

struct CellGrid {
  int cols = 0;
  int rows = 0;
  CellEncoding encoding = CellEncoding::Glyphs;
  ColorMode mode = ColorMode::Mono;  // the colours of the cells are already quantised for it
  std::vector<Cell> cells;           // row-major, top row first

  CellGrid() = default;
  CellGrid(int c, int r, CellEncoding e, ColorMode m)
      : cols(c), rows(r), encoding(e), mode(m), cells(static_cast<size_t>(c) * size_t(r)) {}

  Cell& at(int col, int row) { return cells[index(col, row)]; }
  const Cell& at(int col, int row) const { return cells[index(col, row)]; }

 private:
  size_t index(int col, int row) const {
    assert(col >= 0 && col < cols && row >= 0 && row < rows);
    return static_cast<size_t>(row) * static_cast<size_t>(cols) + static_cast<size_t>(col);
  }
};

}  // namespace rt
