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
//
// The ink sum of a mask is the sum of the mask without its highest bit plus that bit's
// sample: the samples are added in increasing order, as a loop over the bits would add
// them, but each partition costs one addition instead of n.
Fit fit_two_colors(const std::array<Color, kMaxSamples>& s, int n) {
  constexpr double kTie = 1e-9;  // far below one 8-bit level squared, (1/255)^2 = 1.5e-5
  if (n == 2) {
    // Blocks: the loop below for two samples, unrolled (the same operations in the same
    // order, so the same choice and colours): mask 0, one colour, against mask 1, the split.
    const Color total = s[0] + s[1];
    const double total_squares = dot(s[0], s[0]) + dot(s[1], s[1]);
    const Color one = 0.5 * total;
    const double error_one = total_squares - 2 * dot(one, one);
    const Color lower = total - s[0];
    const double error_split = total_squares - dot(s[0], s[0]) - dot(lower, lower);
    if (error_split < error_one - kTie) return {1, s[0], lower};
    return {0, Color{}, one};
  }
  Color total;
  double total_squares = 0.0;
  for (int k = 0; k < n; ++k) {
    total += s[size_t(k)];
    total_squares += dot(s[size_t(k)], s[size_t(k)]);
  }
  // 1 / k, as v / k computes it (vec3.h: (1.0 / k) * v), without a division per part.
  static constexpr std::array<double, kMaxSamples + 1> kReciprocal = {
      0.0, 1.0 / 1, 1.0 / 2, 1.0 / 3, 1.0 / 4, 1.0 / 5, 1.0 / 6};
  constexpr size_t kMaxPartitions = size_t{1} << (kMaxSamples - 1);
  // Plain arrays, left uninitialised: each entry is written before it is read.
  double ink_sums[kMaxPartitions][3];
  int ink_counts[kMaxPartitions];
  ink_sums[0][0] = ink_sums[0][1] = ink_sums[0][2] = 0.0;
  ink_counts[0] = 0;
  Fit best;
  double best_error = std::numeric_limits<double>::infinity();
  const unsigned partitions = 1u << (n - 1);
  int high = -1;  // the highest bit of mask
  for (unsigned mask = 0; mask < partitions; ++mask) {
    if (mask != 0) {
      if ((mask & (mask - 1)) == 0) ++high;
      const unsigned rest = mask & ~(1u << high);
      const Color& add = s[size_t(high)];
      ink_sums[mask][0] = ink_sums[rest][0] + add.x;
      ink_sums[mask][1] = ink_sums[rest][1] + add.y;
      ink_sums[mask][2] = ink_sums[rest][2] + add.z;
      ink_counts[mask] = ink_counts[rest] + 1;
    }
    const Color ink_sum{ink_sums[mask][0], ink_sums[mask][1], ink_sums[mask][2]};
    const int ink_count = ink_counts[mask];
    const Color bg_sum = total - ink_sum;
    const int bg_count = n - ink_count;
    const Color fg = ink_count > 0 ? kReciprocal[size_t(ink_count)] * ink_sum : Color{};
    const Color bg = kReciprocal[size_t(bg_count)] * bg_sum;
    const double error = total_squares - ink_count * dot(fg, fg) - bg_count * dot(bg, bg);
    if (error < best_error - kTie) {
      best_error = error;
      best = {mask, fg, bg};
    }
  }
  return best;
}

// The cells are written in place: a grid's cells keep their glyph strings, so writing one
// assigns a few bytes and allocates nothing.
void solid(Rgb8 c, Cell& cell) {
  cell.glyph.assign(" ");
  cell.fg = c;
  cell.bg = c;
  cell.flags = kSolid;
}

void mono_cell(const Image& image, int x0, int y0, SamplesPerCell spc, Cell& cell) {
  Color sum;
  for (int j = 0; j < spc.sy; ++j)
    for (int i = 0; i < spc.sx; ++i) sum += image.at(x0 + i, y0 + j);
  cell.glyph.assign(1, glyph_for_luminance(luminance(sum / (spc.sx * spc.sy))));
  cell.fg = {};
  cell.bg = {};
  cell.flags = kFgDefault | kBgDefault;
}

void glyph_cell(const Color& linear, ColorMode mode, std::optional<DitherAt> dither, Cell& cell) {
  cell.glyph.assign(1, glyph_for_luminance(luminance(linear)));
  cell.bg = {};
  if (cell.glyph == " ") {
    cell.fg = {};
    cell.flags = kFgUnused | kBgDefault;
    return;
  }
  cell.fg = quantize(srgb_encode_tabulated(linear), mode, dither);
  cell.flags = kBgDefault;
}

void mosaic_cell(const Image& image, int x0, int y0, CellEncoding encoding, ColorMode mode,
                 std::optional<DitherAt> fg_dither, std::optional<DitherAt> bg_dither,
                 Cell& cell) {
  const SamplesPerCell spc = samples_per_cell(encoding);
  std::array<Color, kMaxSamples> samples;  // the first sx·sy are written
  for (int j = 0; j < spc.sy; ++j)
    for (int i = 0; i < spc.sx; ++i)
      samples[size_t(j * spc.sx + i)] = srgb_encode_tabulated(image.at(x0 + i, y0 + j));
  const Fit fit = fit_two_colors(samples, spc.sx * spc.sy);
  const Rgb8 bg = quantize(fit.bg, mode, bg_dither);
  if (fit.mask == 0) return solid(bg, cell);
  const Rgb8 fg = quantize(fit.fg, mode, fg_dither);
  if (fg == bg) return solid(bg, cell);
  cell.glyph.assign(mosaic_glyph(encoding, fit.mask));
  cell.fg = fg;
  cell.bg = bg;
  cell.flags = 0;
}

}  // namespace

CellGrid encode_cells(const Image& image, CellEncoding encoding, ColorMode mode,
                      const CellOptions& options, const ForRows& for_rows) {
  const SamplesPerCell spc = samples_per_cell(encoding);
  CellGrid grid(image.width / spc.sx, image.height / spc.sy, encoding, mode);
  const bool dither = options.dither && (mode == ColorMode::Ansi256 || mode == ColorMode::Ansi16);
  const auto encode_row = [&](int row) {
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
        mono_cell(image, x0, y0, spc, cell);
      } else if (encoding == CellEncoding::Glyphs) {
        glyph_cell(image.at(x0, y0), mode, fg_dither, cell);
      } else {
        mosaic_cell(image, x0, y0, encoding, mode, fg_dither, bg_dither, cell);
      }
    }
  };
  if (for_rows && grid.cols * grid.rows >= kParallelMinCells) {
    for_rows(grid.rows, encode_row);
  } else {
    for (int row = 0; row < grid.rows; ++row) encode_row(row);
  }
  return grid;
}

}  // namespace rt
