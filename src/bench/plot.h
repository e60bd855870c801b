// Text plots for `rayterm bench`: a canvas of dots, 2 x 4 per character cell, written as
// Unicode braille (U+2800 + the cell's dot bits), or as plain ASCII (one character per cell
// saying whether its upper half, lower half or both hold dots) where braille cannot show.
// On top of it, charts: numbered axes (linear or log), points with their marks, series
// joined by line segments rasterised in the dot grid, and a legend.
//
// Coordinates: dot (0, 0) is the lower left of the canvas, x to the right, y up; character
// rows count from the top, as they are printed.
#pragma once

#include <string>
#include <vector>

namespace rt {

enum class PlotCharset { Braille, Ascii };

// Braille when the locale (the first set of LC_ALL, LC_CTYPE, LANG, as a terminal program
// reads them) names UTF-8, else ASCII. Null or empty strings count as unset.
PlotCharset plot_charset_from_locale(const char* lc_all, const char* lc_ctype, const char* lang);

class DotCanvas {
 public:
  DotCanvas(int columns, int rows);

  int columns() const { return columns_; }
  int rows() const { return rows_; }
  int dot_width() const { return 2 * columns_; }
  int dot_height() const { return 4 * rows_; }

  // Dots outside the canvas are ignored: that is the clipping of points and lines.
  void set(int x, int y);
  bool dot(int x, int y) const;

  // Every dot of the segment from (x0, y0) to (x1, y1), both ends included (Bresenham).
  void line(int x0, int y0, int x1, int y1);

  // A character drawn over the cell at (column, row from the top), hiding its dots.
  void label(int column, int row, char c);
  bool has_label(int column, int row) const;

  // The text of one character row (0 = top), columns() characters.
  std::string row_text(int row, PlotCharset charset) const;

 private:
  int columns_, rows_;
  std::vector<unsigned char> masks_;  // per cell: braille dot bits
  std::vector<char> labels_;          // per cell: 0 or the label's character
};

// ---- Axes --------------------------------------------------------------------------------

struct Tick {
  double value;
  std::string label;
};

// A tick's label: up to 3 significant digits, thousands and millions as k and M ("0.5",
// "20", "10k", "1M").
std::string tick_label(double value);

// Ticks at multiples of a 1-2-5 step (1, 2 or 5 times a power of ten), at most max_ticks of
// them (max_ticks >= 2), within [lo, hi].
std::vector<Tick> linear_ticks(double lo, double hi, int max_ticks);

// Ticks of a log axis within [lo, hi] (0 < lo < hi): powers of ten, and 2 and 5 times them
// when the range spans fewer than three decades.
std::vector<Tick> log_ticks(double lo, double hi);

struct Axis {
  double lo = 0, hi = 1;
  bool log = false;
  std::string title;  // name and unit, e.g. "ms per frame"
};

// The axis widened to round ends: for a log axis the 1-2-5 values at or around [lo, hi],
// for a linear one the multiples of its tick step (from 0 when include_zero).
Axis nice_axis(double lo, double hi, bool log, bool include_zero, std::string title);

// The dot coordinate (0 .. dots-1) of a value on the axis, unclamped: values outside the
// axis land outside the canvas and are clipped there.
int axis_dot(const Axis& axis, double value, int dots);

// ---- Charts ------------------------------------------------------------------------------

struct PlotPoint {
  double x, y;
};

struct Series {
  std::string name;               // the legend's text
  char mark = 0;                  // drawn beside each point; 0: the points are bare dots
  bool joined = false;            // consecutive points joined by segments
  std::vector<PlotPoint> points;  // in the order they are joined
};

struct Chart {
  std::string title;
  Axis x, y;
  int columns = 56, rows = 10;  // the plotting area, in character cells
};

// The chart as lines of text: the title, the y axis' title, the rows with the y labels,
// the x axis with its labels, the x axis' title and a legend of the series.
std::vector<std::string> render_chart(const Chart& chart, const std::vector<Series>& series,
                                      PlotCharset charset);

}  // namespace rt
