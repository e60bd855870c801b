#include "bench/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string_view>

namespace rt {

PlotCharset plot_charset_from_locale(const char* lc_all, const char* lc_ctype, const char* lang) {
  for (const char* v : {lc_all, lc_ctype, lang}) {
    if (v == nullptr || *v == '\0') continue;
    std::string s(v);
    std::transform(s.begin(), s.end(), s.begin(), [](char c) {
      return static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
    });
    return s.find("utf-8") != std::string::npos || s.find("utf8") != std::string::npos
               ? PlotCharset::Braille
               : PlotCharset::Ascii;
  }
  return PlotCharset::Ascii;
}

// ---- The canvas --------------------------------------------------------------------------

namespace {

// Braille's dot bits by (column, row from the top of the cell): dots 1-2-3-7 down the left
// column, 4-5-6-8 down the right one.
constexpr unsigned char kDotBit[2][4] = {{0x01, 0x02, 0x04, 0x40}, {0x08, 0x10, 0x20, 0x80}};
constexpr unsigned char kUpperHalf = 0x01 | 0x02 | 0x08 | 0x10;
constexpr unsigned char kLowerHalf = 0x04 | 0x40 | 0x20 | 0x80;

// U+2800 + mask is three bytes of UTF-8: 1110'0010, 10'1000'mm, 10'mmmmmm.
void append_braille(std::string& out, unsigned char mask) {
  out += static_cast<char>(0xE2);
  out += static_cast<char>(0xA0 | (mask >> 6));
  out += static_cast<char>(0x80 | (mask & 0x3F));
}

char ascii_cell(unsigned char mask) {
  const bool upper = (mask & kUpperHalf) != 0, lower = (mask & kLowerHalf) != 0;
  return upper && lower ? ':' : upper ? '\'' : lower ? '.' : ' ';
}

}  // namespace

DotCanvas::DotCanvas(int columns, int rows)
    : columns_(std::max(columns, 1)),
      rows_(std::max(rows, 1)),
      masks_(static_cast<size_t>(columns_ * rows_), 0),
      labels_(masks_.size(), 0) {}

void DotCanvas::set(int x, int y) {
  if (x < 0 || y < 0 || x >= dot_width() || y >= dot_height()) return;
  // Dot rows count up from the bottom; cell rows and the rows inside a cell count down.
  const int from_top = dot_height() - 1 - y;
  masks_[static_cast<size_t>((from_top / 4) * columns_ + x / 2)] |= kDotBit[x % 2][from_top % 4];
}

bool DotCanvas::dot(int x, int y) const {
  if (x < 0 || y < 0 || x >= dot_width() || y >= dot_height()) return false;
  const int from_top = dot_height() - 1 - y;
  return (masks_[static_cast<size_t>((from_top / 4) * columns_ + x / 2)] &
          kDotBit[x % 2][from_top % 4]) != 0;
}

void DotCanvas::line(int x0, int y0, int x1, int y1) {
  // Bresenham over all octants: step along both axes, keeping err = dx·y - dy·x offsets.
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  int err = dx + dy;
  for (;;) {
    set(x0, y0);
    if (x0 == x1 && y0 == y1) return;
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x0 += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y0 += sy;
    }
  }
}

void DotCanvas::label(int column, int row, char c) {
  if (column < 0 || row < 0 || column >= columns_ || row >= rows_) return;
  labels_[static_cast<size_t>(row * columns_ + column)] = c;
}

bool DotCanvas::has_label(int column, int row) const {
  if (column < 0 || row < 0 || column >= columns_ || row >= rows_) return false;
  return labels_[static_cast<size_t>(row * columns_ + column)] != 0;
}

std::string DotCanvas::row_text(int row, PlotCharset charset) const {
  std::string out;
  for (int c = 0; c < columns_; ++c) {
    const size_t i = static_cast<size_t>(row * columns_ + c);
    if (labels_[i] != 0) {
      out += labels_[i];
    } else if (charset == PlotCharset::Braille) {
      append_braille(out, masks_[i]);
    } else {
      out += ascii_cell(masks_[i]);
    }
  }
  return out;
}

// ---- Axes --------------------------------------------------------------------------------

std::string tick_label(double value) {
  const double a = std::fabs(value);
  const char* suffix = a >= 1e6 ? "M" : a >= 1e3 ? "k" : "";
  const double shown = a >= 1e6 ? value / 1e6 : a >= 1e3 ? value / 1e3 : value;
  char text[32];
  std::snprintf(text, sizeof text, "%.3g%s", shown, suffix);
  return text;
}

namespace {

// The smallest 1, 2 or 5 times a power of ten that is at least `x` (x > 0).
double nice_step(double x) {
  const double p = std::pow(10.0, std::floor(std::log10(x)));
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= x * (1 - 1e-12)) return m * p;
  }
  return 10 * p;
}

double linear_step(double lo, double hi, int max_ticks) {
  // The first guess; linear_ticks widens it while it gives too many ticks.
  return nice_step(std::max(hi - lo, 1e-300) / std::max(max_ticks, 1));
}

}  // namespace

std::vector<Tick> linear_ticks(double lo, double hi, int max_ticks) {
  std::vector<Tick> ticks;
  if (!(hi > lo)) return ticks;
  double step = linear_step(lo, hi, max_ticks);
  // The 1-2-5 step of the range may still leave one tick too many at the ends.
  while (std::floor(hi / step + 1e-9) - std::ceil(lo / step - 1e-9) + 1 > max_ticks)
    step = nice_step(step * 1.0001);
  // Each tick is k·step, computed from k, so that no error accumulates; + 0.0 turns -0
  // into 0.
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + step * 1e-9; k += 1) {
    const double v = k * step + 0.0;
    ticks.push_back({v, tick_label(v)});
  }
  return ticks;
}

std::vector<Tick> log_ticks(double lo, double hi) {
  std::vector<Tick> ticks;
  if (!(lo > 0 && hi > lo)) return ticks;
  const bool dense = std::log10(hi / lo) < 3;
  for (int e = static_cast<int>(std::floor(std::log10(lo))); e <= std::ceil(std::log10(hi)); ++e) {
    for (const double m : {1.0, 2.0, 5.0}) {
      if (m != 1.0 && !dense) continue;
      const double v = m * std::pow(10.0, e);
      if (v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9)) ticks.push_back({v, tick_label(v)});
    }
  }
  return ticks;
}

Axis nice_axis(double lo, double hi, bool log, bool include_zero, std::string title) {
  Axis a;
  a.log = log;
  a.title = std::move(title);
  if (log) {
    lo = std::max(lo, 1e-300);
    hi = std::max(hi, lo * 1.0001);
    // The 1-2-5 values at or below lo and at or above hi.
    const double p_lo = std::pow(10.0, std::floor(std::log10(lo)));
    a.lo = p_lo;
    for (const double m : {2.0, 5.0, 10.0})
      if (m * p_lo <= lo * (1 + 1e-12)) a.lo = m * p_lo;
    a.hi = nice_step(hi);
    return a;
  }
  if (include_zero) lo = std::min(lo, 0.0), hi = std::max(hi, 0.0);
  if (!(hi > lo)) hi = lo + 1;
  const double step = linear_step(lo, hi, 6);
  a.lo = std::floor(lo / step + 1e-9) * step;
  a.hi = std::ceil(hi / step - 1e-9) * step;
  return a;
}

int axis_dot(const Axis& axis, double value, int dots) {
  const double f = axis.log ? std::log10(value / axis.lo) / std::log10(axis.hi / axis.lo)
                            : (value - axis.lo) / (axis.hi - axis.lo);
  if (!std::isfinite(f)) return -1;
  return static_cast<int>(std::lround(std::clamp(f, -1.0, 2.0) * (dots - 1)));
}

}  // namespace rt
