#include "terminal/decode.h"

#include <cassert>
#include <cmath>

#include "terminal/ansi.h"
#include "terminal/glyph_ramp.h"
#include "terminal/mosaic.h"

namespace rt {

namespace {

using namespace cell_flag;

Rgb8 ramp_grey(std::string_view glyph) {
  const size_t i = glyph.size() == 1 ? kGlyphRamp.find(glyph[0]) : std::string_view::npos;
  if (i == std::string_view::npos) return kDefaultFg;
  const double lightness = (static_cast<double>(i) + 0.5) / static_cast<double>(kGlyphRamp.size());
  return round_to_rgb8(Color{lightness, lightness, lightness});
}

}  // namespace

DecodedImage decode_samples(const CellGrid& grid) {
  const SamplesPerCell spc = samples_per_cell(grid.encoding);
  DecodedImage out;
  out.width = grid.cols * spc.sx;
  out.height = grid.rows * spc.sy;
  out.color.resize(static_cast<size_t>(out.width) * static_cast<size_t>(out.height));
  const unsigned full = grid.encoding == CellEncoding::Glyphs ? 1u : full_mask(grid.encoding);
  for (int row = 0; row < grid.rows; ++row) {
    for (int col = 0; col < grid.cols; ++col) {
      const Cell& cell = grid.at(col, row);
      Rgb8 fg = (cell.flags & kFgDefault) ? kDefaultFg : cell.fg;
      Rgb8 bg = (cell.flags & kBgDefault) ? kDefaultBg : cell.bg;
      unsigned mask = full;
      if (cell.flags & kSolid) {
        fg = bg;
      } else if ((cell.flags & kFgDefault) && (cell.flags & kBgDefault)) {
        fg = ramp_grey(cell.glyph.view());
      } else if (grid.encoding != CellEncoding::Glyphs) {
        const std::optional<unsigned> m = mosaic_mask(grid.encoding, cell.glyph);
        mask = m ? *m : (cell.glyph == " " ? 0u : full);
      } else if (cell.glyph == " ") {
        mask = 0;
      }
      for (int j = 0; j < spc.sy; ++j) {
        for (int i = 0; i < spc.sx; ++i) {
          const unsigned bit = grid.encoding == CellEncoding::Glyphs ? 1u : 1u << (j * spc.sx + i);
          const size_t index = static_cast<size_t>(row * spc.sy + j) * size_t(out.width) +
                               static_cast<size_t>(col * spc.sx + i);
          out.color[index] = (mask & bit) ? fg : bg;
        }
      }
    }
  }
  return out;
}

double rms_error_srgb(const Image& image, const CellGrid& grid) {
  const DecodedImage seen = decode_samples(grid);
  assert(image.width >= seen.width && image.height >= seen.height);
  double sum = 0.0;
  for (int y = 0; y < seen.height; ++y) {
    for (int x = 0; x < seen.width; ++x) {
      const Color want = 255.0 * srgb_encode(image.at(x, y));
      const Rgb8 got = seen.at(x, y);
      const Color d = want - Color{double(got.r), double(got.g), double(got.b)};
      sum += dot(d, d);
    }
  }
  const double n = 3.0 * seen.width * seen.height;
  return n > 0 ? std::sqrt(sum / n) : 0.0;
}

namespace {

// The SGR colours in effect; nullopt is the terminal default.
struct Pen {
  std::optional<Rgb8> fg;
  std::optional<Rgb8> bg;
};

// Applies the parameters of one SGR to the pen; false for one decode_frame does not read.
bool apply_sgr(std::string_view params, Pen& pen) {
  std::vector<int> p;
  int value = 0;
  for (const char c : params) {
    if (c >= '0' && c <= '9') {
      value = value * 10 + (c - '0');
      if (value > 255) return false;
    } else if (c == ';') {
      p.push_back(value);
      value = 0;
    } else {
      return false;
    }
  }
  p.push_back(value);  // also makes "CSI m" read as CSI 0 m
  for (size_t i = 0; i < p.size(); ++i) {
    const int n = p[i];
    if (n == 0) {
      pen = {};
    } else if (n == 39) {
      pen.fg.reset();
    } else if (n == 49) {
      pen.bg.reset();
    } else if (n >= 30 && n <= 37) {
      pen.fg = ansi16_color(n - 30);
    } else if (n >= 90 && n <= 97) {
      pen.fg = ansi16_color(n - 90 + 8);
    } else if (n >= 40 && n <= 47) {
      pen.bg = ansi16_color(n - 40);
    } else if (n >= 100 && n <= 107) {
      pen.bg = ansi16_color(n - 100 + 8);
    } else if ((n == 38 || n == 48) && i + 2 < p.size() && p[i + 1] == 5) {
      (n == 38 ? pen.fg : pen.bg) = ansi256_color(p[i + 2]);
      i += 2;
    } else if ((n == 38 || n == 48) && i + 4 < p.size() && p[i + 1] == 2) {
      const Rgb8 c{std::uint8_t(p[i + 2]), std::uint8_t(p[i + 3]), std::uint8_t(p[i + 4])};
      (n == 38 ? pen.fg : pen.bg) = c;
      i += 4;
    } else {
      return false;
    }
  }
  return true;
}

// The length of the UTF-8 sequence starting with `lead`, or 0 when it cannot start one.
size_t utf8_length(unsigned char lead) {
  if (lead < 0x80) return 1;
  if ((lead & 0xE0) == 0xC0) return 2;
  if ((lead & 0xF0) == 0xE0) return 3;
  if ((lead & 0xF8) == 0xF0) return 4;
  return 0;
}

// The cell a glyph written with the pen shows, flagged as the encoders flag their cells.
Cell seen_cell(std::string_view glyph, const Pen& pen, ColorMode mode) {
  using namespace cell_flag;
  Cell cell;
  cell.glyph = Glyph(glyph);
  cell.flags = 0;
  if (mode == ColorMode::Mono) {
    cell.flags = kFgDefault | kBgDefault;
    return cell;
  }
  if (pen.fg) cell.fg = *pen.fg;
  if (pen.bg) cell.bg = *pen.bg;
  if (!pen.bg) cell.flags |= kBgDefault;
  // A space shows no foreground; otherwise a default foreground on a default background
  // would read as a Mono cell.
  if (glyph == " ") {
    cell.flags |= kFgUnused;
  } else if (!pen.fg) {
    cell.flags |= kFgDefault;
  }
  return cell;
}

}  // namespace

std::optional<CellGrid> decode_frame(std::string_view bytes, int cols, int rows,
                                     CellEncoding encoding, ColorMode mode) {
  CellGrid grid(cols, rows, encoding, mode);
  Pen pen;
  int col = 0;
  int row = 0;
  for (size_t i = 0; i < bytes.size();) {
    const char c = bytes[i];
    if (c == '\n') {
      if (col != cols || row >= rows) return std::nullopt;
      col = 0;
      ++row;
      ++i;
    } else if (c == kEsc) {
      // CSI params m; nothing else.
      if (i + 1 >= bytes.size() || bytes[i + 1] != '[') return std::nullopt;
      const size_t end = bytes.find('m', i + 2);
      if (end == std::string_view::npos) return std::nullopt;
      if (!apply_sgr(bytes.substr(i + 2, end - i - 2), pen)) return std::nullopt;
      i = end + 1;
    } else {
      const size_t n = utf8_length(static_cast<unsigned char>(c));
      if (n == 0 || i + n > bytes.size() || static_cast<unsigned char>(c) < 0x20)
        return std::nullopt;
      if (col >= cols || row >= rows) return std::nullopt;
      grid.at(col, row) = seen_cell(bytes.substr(i, n), pen, mode);
      ++col;
      i += n;
    }
  }
  if (row != rows || col != 0) return std::nullopt;
  return grid;
}

}  // namespace rt
