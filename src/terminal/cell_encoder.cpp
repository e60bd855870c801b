#include "terminal/cell_encoder.h"

#include <array>
#include <limits>

#include "terminal/glyph_ramp.h"
#include "terminal/mosaic.h"

namespace rt {

namespace {

using namespace cell_flag;

constexpr int kMaxSamples = 6;  // sextants

struct Fit {
  unsigned mask = 0;  // ink samples; mask 0 means one colour for the whole cell
  Color fg;           // encoded sRGB, mean of the ink samples
  Color bg;           // encoded sRGB, mean of the other samples
};

// The two-colour fit. For a part P with n samples s_k and mean m = (sum s_k) / n, the squared
// error sum |s_k - m|^2 = sum |s_k|^2 - n |m|^2, so only sums are needed per partition.
// Masks with the last sample's bit clear list each partition once (the rest are the same
// partitions with fg and bg swapped); mask 0 is the single-colour fit. The sums are rounded
// differently per partition, so an error counts as lower only by more than kTie: partitions
// that fit equally well (a flat cell fits every one exactly) keep the lowest mask.
Fit fit_two_colors(const std::array<Color, kMaxSamples>& s, int n) {
  constexpr double kTie = 1e-9;  // far below one 8-bit level squared, (1/255)^2 = 1.5e-5
  Color total;
  double total_squares = 0.0;
  for (int k = 0; k < n; ++k) {
    total += s[size_t(k)];
    total_squares += dot(s[size_t(k)], s[size_t(k)]);
  }
  Fit best;
  double best_error = std::numeric_limits<double>::infinity();
  const unsigned partitions = 1u << (n - 1);
  for (unsigned mask = 0; mask < partitions; ++mask) {
    Color ink_sum;
    int ink_count = 0;
    for (int k = 0; k < n; ++k) {
      if (mask & (1u << k)) {
        ink_sum += s[size_t(k)];
        ++ink_count;
      }
    }
    const Color bg_sum = total - ink_sum;
    const int bg_count = n - ink_count;
    const Color fg = ink_count > 0 ? ink_sum / ink_count : Color{};
    const Color bg = bg_sum / bg_count;
    const double error = total_squares - ink_count * dot(fg, fg) - bg_count * dot(bg, bg);
    if (error < best_error - kTie) {
      best_error = error;
      best = {mask, fg, bg};
    }
  }
  return best;
}

Cell solid(Rgb8 c) {
  Cell cell;
  cell.glyph = " ";
  cell.fg = c;
  cell.bg = c;
  cell.flags = kSolid;
  return cell;
}

Cell mono_cell(const Image& image, int x0, int y0, SamplesPerCell spc) {
  Color sum;
  for (int j = 0; j < spc.sy; ++j)
    for (int i = 0; i < spc.sx; ++i) sum += image.at(x0 + i, y0 + j);
  Cell cell;
  cell.glyph = std::string(1, glyph_for_luminance(luminance(sum / (spc.sx * spc.sy))));
  cell.flags = kFgDefault | kBgDefault;
  return cell;
}

Cell glyph_cell(const Color& linear, ColorMode mode, std::optional<DitherAt> dither) {
  Cell cell;
  cell.glyph = std::string(1, glyph_for_luminance(luminance(linear)));
  if (cell.glyph == " ") {
    cell.flags = kFgUnused | kBgDefault;
    return cell;
  }
  cell.fg = quantize(srgb_encode_tabulated(linear), mode, dither);
  cell.flags = kBgDefault;
  return cell;
}

Cell mosaic_cell(const Image& image, int x0, int y0, CellEncoding encoding, ColorMode mode,
                 std::optional<DitherAt> fg_dither, std::optional<DitherAt> bg_dither) {
  const SamplesPerCell spc = samples_per_cell(encoding);
  std::array<Color, kMaxSamples> samples{};
  for (int j = 0; j < spc.sy; ++j)
    for (int i = 0; i < spc.sx; ++i)
      samples[size_t(j * spc.sx + i)] = srgb_encode_tabulated(image.at(x0 + i, y0 + j));
  const Fit fit = fit_two_colors(samples, spc.sx * spc.sy);
  const Rgb8 bg = quantize(fit.bg, mode, bg_dither);
  if (fit.mask == 0) return solid(bg);
  const Rgb8 fg = quantize(fit.fg, mode, fg_dither);
  if (fg == bg) return solid(bg);
  Cell cell;
  cell.glyph = std::string(mosaic_glyph(encoding, fit.mask));
  cell.fg = fg;
  cell.bg = bg;
  cell.flags = 0;
  return cell;
}

}  // namespace

CellGrid encode_cells(const Image& image, CellEncoding encoding, ColorMode mode,
                      const CellOptions& options) {
  const SamplesPerCell spc = samples_per_cell(encoding);
  CellGrid grid(image.width / spc.sx, image.height / spc.sy, encoding, mode);
  const bool dither = options.dither && (mode == ColorMode::Ansi256 || mode == ColorMode::Ansi16);
  for (int row = 0; row < grid.rows; ++row) {
    for (int col = 0; col < grid.cols; ++col) {
      const int x0 = col * spc.sx;
      const int y0 = row * spc.sy;
      std::optional<DitherAt> fg_dither;
      std::optional<DitherAt> bg_dither;
      if (dither) {
        fg_dither = DitherAt{col, 2 * row};
        bg_dither = DitherAt{col, 2 * row + 1};
      }
      Cell& cell = grid.at(col, row);
      if (mode == ColorMode::Mono) {
        cell = mono_cell(image, x0, y0, spc);
      } else if (encoding == CellEncoding::Glyphs) {
        cell = glyph_cell(image.at(x0, y0), mode, fg_dither);
      } else {
        cell = mosaic_cell(image, x0, y0, encoding, mode, fg_dither, bg_dither);
      }
    }
  }
  return grid;
}

}  // namespace rt
