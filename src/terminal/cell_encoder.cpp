#include "terminal/cell_encoder.h"

#include <array>
#include <bit>
#include <cstddef>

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

// 1 / k, as v / k computes it (vec3.h: (1.0 / k) * v), without a division per part.
constexpr std::array<double, kMaxSamples + 1> kReciprocal = {0.0,     1.0 / 1, 1.0 / 2, 1.0 / 3,
                                                             1.0 / 4, 1.0 / 5, 1.0 / 6};

// The sum of a cell's samples, added in order (the fit and the flat cell's shortcut add
// them alike, so both give the same mean).
template <std::size_t n>
Color sum_of(const std::array<Color, n>& s) {
  Color total;
  for (const Color& c : s) total += c;
  return total;
}

// The two-colour fit of a cell's n samples s[0..n). For a part P with k samples s_i and sum
// S, mean m = S / k, the squared error sum |s_i - m|^2 = sum |s_i|^2 - |S|^2 / k. Over the
// two parts (ink S with k samples, the rest T - S with n - k, T the sum of all) the first
// terms add up to the same sum for every partition, so the best partition is the one with
// the largest
//     g = |S|^2 / k + |T - S|^2 / (n - k),
// and only sums are needed per partition. Masks with the last sample's bit clear list each
// partition once (the rest are the same partitions with fg and bg swapped); mask 0 is the
// single-colour fit. The sums are rounded differently per partition, so a g counts as
// larger only by more than kTie: partitions that fit equally well (a flat cell fits every
// one exactly) keep the lowest mask.
//
// The ink sum of a mask is the sum of the mask without its highest bit plus that bit's
// sample: the samples are added in increasing order, as a loop over the bits would add
// them, but each partition costs one addition instead of n.
template <int n>
Fit fit_two_colors(const std::array<Color, n>& s) {
  constexpr double kTie = 1e-9;  // far below one 8-bit level squared, (1/255)^2 = 1.5e-5
  const Color total = sum_of(s);
  if constexpr (n == 2) {
    // Blocks: mask 0, one colour, against mask 1, the split (g = |s0|^2 + |s1|^2).
    const Color lower = total - s[0];
    const double g_one = 0.5 * dot(total, total);
    const double g_split = dot(s[0], s[0]) + dot(lower, lower);
    if (g_split > g_one + kTie) return {1, s[0], lower};
    return {0, Color{}, kReciprocal[2] * total};
  } else {
    constexpr unsigned kPartitions = 1u << (n - 1);
    // Per mask, 1 / k for the ink part (0 for mask 0, whose ink sum is zero anyway) and
    // 1 / (n - k) for the rest, and k itself.
    struct Weights {
      std::array<double, kPartitions> ink;
      std::array<double, kPartitions> rest;
      std::array<int, kPartitions> count;
    };
    static constexpr Weights kWeights = [] {
      Weights w{};
      for (unsigned mask = 0; mask < kPartitions; ++mask) {
        const int k = std::popcount(mask);
        w.ink[mask] = kReciprocal[size_t(k)];
        w.rest[mask] = kReciprocal[size_t(n - k)];
        w.count[mask] = k;
      }
      return w;
    }();
    // The ink sums of all masks, one array per channel, so that the loop over the masks
    // below works on whole arrays. The masks from 2^b to 2^(b+1) - 1 have b as their
    // highest bit.
    alignas(16) double x[kPartitions];
    alignas(16) double y[kPartitions];
    alignas(16) double z[kPartitions];
    x[0] = y[0] = z[0] = 0.0;
    for (unsigned b = 0; b + 1 < n; ++b) {
      const unsigned first = 1u << b;
      for (unsigned mask = first; mask < 2 * first; ++mask) {
        x[mask] = x[mask - first] + s[b].x;
        y[mask] = y[mask - first] + s[b].y;
        z[mask] = z[mask - first] + s[b].z;
      }
    }
    alignas(16) double g[kPartitions];
    for (unsigned mask = 0; mask < kPartitions; ++mask) {
      const double dx = total.x - x[mask];
      const double dy = total.y - y[mask];
      const double dz = total.z - z[mask];
      g[mask] = (x[mask] * x[mask] + y[mask] * y[mask] + z[mask] * z[mask]) * kWeights.ink[mask] +
                (dx * dx + dy * dy + dz * dz) * kWeights.rest[mask];
    }
    unsigned best_mask = 0;
    for (unsigned mask = 1; mask < kPartitions; ++mask)
      if (g[mask] > g[best_mask] + kTie) best_mask = mask;
    const Color ink_sum{x[best_mask], y[best_mask], z[best_mask]};
    const int ink_count = kWeights.count[best_mask];
    if (ink_count == 0) return {0, Color{}, kReciprocal[size_t(n)] * total};
    return {best_mask, kReciprocal[size_t(ink_count)] * ink_sum,
            kReciprocal[size_t(n - ink_count)] * (total - ink_sum)};
  }
}

// The cells are written in place, each from scratch.
void solid(Rgb8 c, Cell& cell) {
  cell.glyph = Glyph(' ');
  cell.fg = c;
  cell.bg = c;
  cell.flags = kSolid;
}

// Quantises the colours of one row of cells. Dithering takes the thresholds of cell
// (col, row) at (col, 2 row) for the foreground and (col, 2 row + 1) for the background
// (see cell_encoder.h); the row's offsets, which repeat every 8 columns, are taken once.
class RowQuantizer {
 public:
  RowQuantizer(ColorMode mode, bool dither, int row) : mode_(mode), dither_(dither) {
    if (!dither) return;
    for (int x = 0; x < 8; ++x) {
      fg_[size_t(x)] = dither_offset(mode, {x, 2 * row});
      bg_[size_t(x)] = dither_offset(mode, {x, 2 * row + 1});
    }
  }
  Rgb8 fg(const Color& encoded, int col) const {
    return dither_ ? quantize_moved(encoded, mode_, fg_[size_t(col & 7)])
                   : quantize(encoded, mode_);
  }
  Rgb8 bg(const Color& encoded, int col) const {
    return dither_ ? quantize_moved(encoded, mode_, bg_[size_t(col & 7)])
                   : quantize(encoded, mode_);
  }

 private:
  ColorMode mode_;
  bool dither_;
  std::array<double, 8> fg_{};
  std::array<double, 8> bg_{};
};

// Whether all samples of a cell are the same colour.
template <std::size_t n>
bool flat(const std::array<Color, n>& s) {
  for (std::size_t k = 1; k < n; ++k)
    if (!(s[k].x == s[0].x && s[k].y == s[0].y && s[k].z == s[0].z)) return false;
  return true;
}

// Whether the samples `s` of a cell equal those of cell `col` of the same rows.
template <int kSx, int kSy>
bool same_samples(const std::array<Color, kSx * kSy>& s, const Color* const (&lines)[kSy],
                  int col) {
  for (int j = 0; j < kSy; ++j) {
    for (int i = 0; i < kSx; ++i) {
      const Color& a = s[size_t(j * kSx + i)];
      const Color& b = lines[j][col * kSx + i];
      if (!(a.x == b.x && a.y == b.y && a.z == b.z)) return false;
    }
  }
  return true;
}

// One row of cells per function, with the encoding's sample counts known at compile time:
// the loops over a cell's samples unroll, and nothing is decided per cell that is the same
// for the whole row.
template <int kSx, int kSy>
void mono_row(const Image& image, int row, Cell* cells, int cols) {
  const Color* lines[kSy];
  for (int j = 0; j < kSy; ++j) lines[j] = &image.at(0, row * kSy + j);
  for (int col = 0; col < cols; ++col) {
    Color sum;
    for (int j = 0; j < kSy; ++j)
      for (int i = 0; i < kSx; ++i) sum += lines[j][col * kSx + i];
    Cell& cell = cells[col];
    cell.glyph = Glyph(glyph_for_luminance(luminance(sum / (kSx * kSy))));
    cell.fg = {};
    cell.bg = {};
    cell.flags = kFgDefault | kBgDefault;
  }
}

void glyph_row(const Image& image, int row, ColorMode mode, bool dither, Cell* cells, int cols) {
  const SrgbTable& srgb = srgb_table();
  const RowQuantizer quantizer(mode, dither, row);
  const Color* line = &image.at(0, row);
  for (int col = 0; col < cols; ++col) {
    const Color& linear = line[col];
    Cell& cell = cells[col];
    const char glyph = glyph_for_luminance(luminance(linear));
    cell.glyph = Glyph(glyph);
    cell.bg = {};
    if (glyph == ' ') {
      cell.fg = {};
      cell.flags = kFgUnused | kBgDefault;
      continue;
    }
    cell.fg = quantizer.fg(srgb_encode_tabulated(srgb, linear), col);
    cell.flags = kBgDefault;
  }
}

template <int kSx, int kSy>
void mosaic_row(const Image& image, int row, CellEncoding encoding, ColorMode mode, bool dither,
                Cell* cells, int cols) {
  const SrgbTable& srgb = srgb_table();
  const RowQuantizer quantizer(mode, dither, row);
  const Color* lines[kSy];
  for (int j = 0; j < kSy; ++j) lines[j] = &image.at(0, row * kSy + j);
  for (int col = 0; col < cols; ++col) {
    std::array<Color, kSx * kSy> linear;
    for (int j = 0; j < kSy; ++j)
      for (int i = 0; i < kSx; ++i) linear[size_t(j * kSx + i)] = lines[j][col * kSx + i];
    // Samples equal to the previous cell's (a run of background) make the same cell, unless
    // dithering, whose thresholds change with the column, moves them apart. Equal values
    // differ at most in the sign of a zero, which the encoding takes to 0 either way.
    if (col > 0 && !dither && same_samples<kSx, kSy>(linear, lines, col - 1)) {
      cells[col] = cells[col - 1];
      continue;
    }
    Fit fit;
    std::array<Color, kSx * kSy> samples;
    if (flat(linear)) {
      // One colour (the background, say): every partition fits it exactly, so the fit
      // would pick mask 0 with the mean of the samples; encode one of them, not all.
      samples.fill(srgb_encode_tabulated(srgb, linear[0]));
      fit = {0, Color{}, kReciprocal[size_t(kSx * kSy)] * sum_of(samples)};
    } else {
      for (size_t k = 0; k < samples.size(); ++k)
        samples[k] = srgb_encode_tabulated(srgb, linear[k]);
      fit = fit_two_colors<kSx * kSy>(samples);
    }
    Cell& cell = cells[col];
    const Rgb8 bg = quantizer.bg(fit.bg, col);
    if (fit.mask == 0) {
      solid(bg, cell);
      continue;
    }
    const Rgb8 fg = quantizer.fg(fit.fg, col);
    if (fg == bg) {
      solid(bg, cell);
      continue;
    }
    cell.glyph = mosaic_glyph(encoding, fit.mask);
    cell.fg = fg;
    cell.bg = bg;
    cell.flags = 0;
  }
}

}  // namespace

CellGrid encode_cells(const Image& image, CellEncoding encoding, ColorMode mode,
                      const CellOptions& options, const ForRows& for_rows) {
  const SamplesPerCell spc = samples_per_cell(encoding);
  CellGrid grid(image.width / spc.sx, image.height / spc.sy, encoding, mode);
  if (grid.cols == 0 || grid.rows == 0) return grid;
  const bool dither = options.dither && (mode == ColorMode::Ansi256 || mode == ColorMode::Ansi16);
  const auto encode_row = [&](int row) {
    Cell* cells = &grid.at(0, row);
    const int cols = grid.cols;
    switch (encoding) {
      case CellEncoding::Glyphs:
        if (mode == ColorMode::Mono) return mono_row<1, 1>(image, row, cells, cols);
        return glyph_row(image, row, mode, dither, cells, cols);
      case CellEncoding::Blocks:
        if (mode == ColorMode::Mono) return mono_row<1, 2>(image, row, cells, cols);
        return mosaic_row<1, 2>(image, row, encoding, mode, dither, cells, cols);
      case CellEncoding::Quadrants:
        if (mode == ColorMode::Mono) return mono_row<2, 2>(image, row, cells, cols);
        return mosaic_row<2, 2>(image, row, encoding, mode, dither, cells, cols);
      case CellEncoding::Sextants:
        if (mode == ColorMode::Mono) return mono_row<2, 3>(image, row, cells, cols);
        return mosaic_row<2, 3>(image, row, encoding, mode, dither, cells, cols);
    }
  };
  if (for_rows && grid.cols * grid.rows * spc.sx * spc.sy >= kParallelMinSamples) {
    for_rows(grid.rows, encode_row);
  } else {
    for (int row = 0; row < grid.rows; ++row) encode_row(row);
  }
  return grid;
}

}  // namespace rt
