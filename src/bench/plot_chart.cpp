// render_chart (plot.h): a DotCanvas framed by numbered axes, with a legend.
//
//     RMS error, sRGB 0..255
//       6 ┤⠀⠀⠀⠀⠈⠢⡀...       y labels right-aligned, ┤ at the rows of the ticks
//       0 └──┬─────┬───       x axis, ┬ under the columns of the ticks
//           0.5    1   2      x labels centred under them
//                  ms per frame (log)
//     1 fast  2 balanced  ⠒⠒ Pareto front
#include <algorithm>
#include <string>
#include <string_view>

#include "bench/plot.h"

namespace rt {

namespace {

struct Frame {
  std::string_view vertical, tick_y, corner, horizontal, tick_x;
};

constexpr Frame kBrailleFrame{"│", "┤", "└", "─", "┬"};
constexpr Frame kAsciiFrame{"|", "+", "+", "-", "+"};

// One point: a plus of five dots, and its mark in the cell beside it (right, else left,
// else its own cell) unless a mark already sits there.
void draw_point(DotCanvas& canvas, int x, int y, char mark) {
  for (const auto& [dx, dy] : {std::pair{0, 0}, {1, 0}, {-1, 0}, {0, 1}, {0, -1}})
    canvas.set(x + dx, y + dy);
  if (mark == 0 || x < 0 || y < 0 || x >= canvas.dot_width() || y >= canvas.dot_height()) return;
  const int column = x / 2, row = canvas.rows() - 1 - y / 4;
  for (const int c : {column + 1, column - 1, column}) {
    if (c >= 0 && c < canvas.columns() && !canvas.has_label(c, row)) {
      canvas.label(c, row, mark);
      return;
    }
  }
}

DotCanvas draw_series(const Chart& chart, const std::vector<Series>& series) {
  DotCanvas canvas(chart.columns, chart.rows);
  const auto dot_of = [&](const PlotPoint& p) {
    return std::pair{axis_dot(chart.x, p.x, canvas.dot_width()),
                     axis_dot(chart.y, p.y, canvas.dot_height())};
  };
  // Lines first, so that every mark is drawn over them.
  for (const Series& s : series) {
    for (size_t i = 1; s.joined && i < s.points.size(); ++i) {
      const auto [x0, y0] = dot_of(s.points[i - 1]);
      const auto [x1, y1] = dot_of(s.points[i]);
      canvas.line(x0, y0, x1, y1);
    }
  }
  for (const Series& s : series) {
    if (s.joined && s.mark == 0) continue;
    for (const PlotPoint& p : s.points) {
      const auto [x, y] = dot_of(p);
      draw_point(canvas, x, y, s.mark);
    }
  }
  return canvas;
}

// The x axis' label line: each tick's label centred under its column, skipped where it
// would touch the previous one.
std::string x_labels(const Chart& chart, int dots, size_t indent) {
  std::string line(indent, ' ');
  for (const Tick& t :
       chart.x.log ? log_ticks(chart.x.lo, chart.x.hi) : linear_ticks(chart.x.lo, chart.x.hi, 8)) {
    const int column = axis_dot(chart.x, t.value, dots) / 2;
    const size_t start =
        indent + 1 +
        static_cast<size_t>(std::max(0, column - static_cast<int>(t.label.size()) / 2));
    if (start < line.size() + (line.size() > indent ? 1 : 0)) continue;
    line.resize(start, ' ');
    line += t.label;
  }
  return line;
}

std::string legend(const std::vector<Series>& series, PlotCharset charset) {
  std::string out = "  ";
  for (const Series& s : series) {
    if (s.mark != 0) {
      out += s.mark;
    } else {
      // A short horizontal run of dots, as the series' lines look on the canvas.
      DotCanvas sample(2, 1);
      sample.line(0, 1, 3, 1);
      out += sample.row_text(0, charset);
    }
    out += " " + s.name + "   ";
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

}  // namespace

std::vector<std::string> render_chart(const Chart& chart, const std::vector<Series>& series,
                                      PlotCharset charset) {
  const Frame& f = charset == PlotCharset::Braille ? kBrailleFrame : kAsciiFrame;
  const DotCanvas canvas = draw_series(chart, series);
  // About one y tick per two rows, so that no two share a row.
  const int max_y_ticks = std::clamp(chart.rows / 2 + 1, 2, 6);
  const std::vector<Tick> y_ticks = chart.y.log ? log_ticks(chart.y.lo, chart.y.hi)
                                                : linear_ticks(chart.y.lo, chart.y.hi, max_y_ticks);
  size_t width = 1;
  for (const Tick& t : y_ticks) width = std::max(width, t.label.size());
  const size_t indent = 2 + width + 1;

  std::vector<std::string> out;
  if (!chart.title.empty()) out.push_back(chart.title);
  out.push_back(std::string(indent - width - 1, ' ') + chart.y.title);
  // The rows; a y tick labels the row that holds its dot.
  std::vector<std::string> labels(static_cast<size_t>(canvas.rows()));
  for (const Tick& t : y_ticks) {
    const int row = canvas.rows() - 1 - axis_dot(chart.y, t.value, canvas.dot_height()) / 4;
    if (row >= 0 && row < canvas.rows() && labels[static_cast<size_t>(row)].empty())
      labels[static_cast<size_t>(row)] = t.label;
  }
  for (int r = 0; r < canvas.rows(); ++r) {
    const std::string& l = labels[static_cast<size_t>(r)];
    std::string line = std::string(indent - 1 - l.size(), ' ') + l;
    line += l.empty() ? f.vertical : f.tick_y;
    out.push_back(line + canvas.row_text(r, charset));
  }
  // The x axis, its ticks, its labels and its title.
  std::vector<bool> tick_at(static_cast<size_t>(canvas.columns()), false);
  for (const Tick& t :
       chart.x.log ? log_ticks(chart.x.lo, chart.x.hi) : linear_ticks(chart.x.lo, chart.x.hi, 8)) {
    const int column = axis_dot(chart.x, t.value, canvas.dot_width()) / 2;
    if (column >= 0 && column < canvas.columns()) tick_at[static_cast<size_t>(column)] = true;
  }
  std::string axis = std::string(indent - 1, ' ') + std::string(f.corner);
  for (const bool tick : tick_at) axis += tick ? f.tick_x : f.horizontal;
  out.push_back(axis);
  out.push_back(x_labels(chart, canvas.dot_width(), indent - 1));
  out.push_back(std::string(indent + static_cast<size_t>(canvas.columns()) -
                                std::min(chart.x.title.size(), indent + canvas.columns()),
                            ' ') +
                chart.x.title);
  out.push_back(legend(series, charset));
  return out;
}

}  // namespace rt
