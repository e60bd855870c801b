// Tests of src/bench/plot.h: the dot canvas (braille bits worked out by hand from the
// dot numbering 1-2-3-7 / 4-5-6-8), the line rasteriser, clipping, ticks and a small chart.
#include "bench/plot.h"

#include <string>
#include <vector>

#include "harness/test.h"

namespace {

using rt::DotCanvas;
using rt::PlotCharset;

TEST(DotCanvas, CornersAreBrailleDotsOneAndEight) {
  // (0, 3) is the top left dot: dot 1, bit 0x01, U+2801. (1, 0) the bottom right: dot 8,
  // bit 0x80, U+2880.
  DotCanvas top_left(1, 1);
  top_left.set(0, 3);
  CHECK_EQ(top_left.row_text(0, PlotCharset::Braille), std::string("\u2801"));
  DotCanvas bottom_right(1, 1);
  bottom_right.set(1, 0);
  CHECK_EQ(bottom_right.row_text(0, PlotCharset::Braille), std::string("\u2880"));
  CHECK_EQ(DotCanvas(2, 1).row_text(0, PlotCharset::Braille), std::string("\u2800\u2800"));
}

TEST(DotCanvas, DiagonalLineCrossesTwoCells) {
  // (0,0) and (1,1) fall in cell 0 as dots 7 and 6 (0x40 | 0x20 = U+2860); (2,2) and (3,3)
  // in cell 1 as dots 2 and 4 (0x02 | 0x08 = U+280A).
  DotCanvas c(2, 1);
  c.line(0, 0, 3, 3);
  CHECK_EQ(c.row_text(0, PlotCharset::Braille), std::string("\u2860\u280a"));
}

TEST(DotCanvas, LineSetsBothEndpointsAndOneDotPerMajorStep) {
  // From (3, 7) to (10, 2): dx 7 is the major axis, so 8 dots, one per column.
  for (const bool reversed : {false, true}) {
    TEST_CONTEXT("reversed " << reversed);
    DotCanvas c(8, 2);
    if (reversed) {
      c.line(10, 2, 3, 7);
    } else {
      c.line(3, 7, 10, 2);
    }
    CHECK(c.dot(3, 7));
    CHECK(c.dot(10, 2));
    int count = 0;
    for (int x = 0; x < c.dot_width(); ++x) {
      int in_column = 0;
      for (int y = 0; y < c.dot_height(); ++y) in_column += c.dot(x, y) ? 1 : 0;
      CHECK_EQ(in_column, x >= 3 && x <= 10 ? 1 : 0);
      count += in_column;
    }
    CHECK_EQ(count, 8);
  }
}

TEST(DotCanvas, PointsAndLinesOutsideAreClipped) {
  DotCanvas c(1, 1);
  c.set(-1, 0);
  c.set(2, 0);
  c.set(0, 4);
  c.set(0, -1);
  CHECK_EQ(c.row_text(0, PlotCharset::Braille), std::string("\u2800"));
  // Of the diagonal from (-4, -4) to (5, 5), only (0, 0) and (1, 1) are on the canvas.
  c.line(-4, -4, 5, 5);
  CHECK_EQ(c.row_text(0, PlotCharset::Braille), std::string("\u2860"));
  CHECK(!c.dot(2, 2));
}

TEST(DotCanvas, AsciiShowsWhichHalvesHoldDots) {
  struct Case {
    int x, y;
    char expected;
  };
  // Rows 2 and 3 (y up) are the upper half, 0 and 1 the lower.
  for (const Case& k : {Case{0, 3, '\''}, Case{1, 2, '\''}, Case{0, 0, '.'}, Case{1, 1, '.'}}) {
    TEST_CONTEXT("dot " << k.x << "," << k.y);
    DotCanvas c(1, 1);
    c.set(k.x, k.y);
    CHECK_EQ(c.row_text(0, PlotCharset::Ascii), std::string(1, k.expected));
  }
  DotCanvas both(2, 1);
  both.line(0, 0, 0, 3);
  CHECK_EQ(both.row_text(0, PlotCharset::Ascii), std::string(": "));
}

TEST(DotCanvas, LabelsHideTheirCellsDots) {
  DotCanvas c(2, 2);
  c.line(0, 0, 3, 7);
  c.label(1, 0, 'x');
  CHECK(c.has_label(1, 0));
  CHECK(!c.has_label(0, 0));
  CHECK_EQ(c.row_text(0, PlotCharset::Ascii), std::string(" x"));
}

TEST(PlotTicks, LabelsUseThreeDigitsAndSuffixes) {
  CHECK_EQ(rt::tick_label(0), std::string("0"));
  CHECK_EQ(rt::tick_label(0.5), std::string("0.5"));
  CHECK_EQ(rt::tick_label(20), std::string("20"));
  CHECK_EQ(rt::tick_label(1500), std::string("1.5k"));
  CHECK_EQ(rt::tick_label(100000), std::string("100k"));
  CHECK_EQ(rt::tick_label(1e6), std::string("1M"));
}

std::string joined(const std::vector<rt::Tick>& ticks) {
  std::string s;
  for (const rt::Tick& t : ticks) s += (s.empty() ? "" : " ") + t.label;
  return s;
}

TEST(PlotTicks, LinearTicksStepOneTwoFive) {
  // 6.2 / 5 steps = 1.24, rounded up to 2.
  CHECK_EQ(joined(rt::linear_ticks(0, 6.2, 6)), std::string("0 2 4 6"));
  // 1 / 5 = 0.2 exactly: six ticks, 0.6 printed as 0.6 though 3 x 0.2 is not.
  CHECK_EQ(joined(rt::linear_ticks(0, 1, 6)), std::string("0 0.2 0.4 0.6 0.8 1"));
  // At most 2 ticks: a step of 5 over [0, 7] gives two.
  CHECK_EQ(joined(rt::linear_ticks(0, 7, 2)), std::string("0 5"));
  CHECK_EQ(joined(rt::linear_ticks(-3, 3, 4)), std::string("-2 0 2"));
}

TEST(PlotTicks, LogTicksArePowersOfTenAndTheirDoublesAndFives) {
  CHECK_EQ(joined(rt::log_ticks(0.5, 20)), std::string("0.5 1 2 5 10 20"));
  CHECK_EQ(joined(rt::log_ticks(1, 1e4)), std::string("1 10 100 1k 10k"));
  CHECK_EQ(joined(rt::log_ticks(3, 40)), std::string("5 10 20"));
}

TEST(PlotAxis, NiceAxisWidensToRoundEnds) {
  const rt::Axis t = rt::nice_axis(0.77, 12.13, true, false, "ms");
  CHECK_NEAR(t.lo, 0.5, 1e-12);
  CHECK_NEAR(t.hi, 20, 1e-12);
  const rt::Axis e = rt::nice_axis(0.7, 5.88, false, true, "rms");
  CHECK_NEAR(e.lo, 0, 1e-12);
  CHECK_NEAR(e.hi, 6, 1e-12);
}

TEST(PlotAxis, ValuesMapToDotsAndOutsideValuesLeaveTheCanvas) {
  const rt::Axis log{1, 100, true, ""};
  CHECK_EQ(rt::axis_dot(log, 1, 101), 0);
  CHECK_EQ(rt::axis_dot(log, 10, 101), 50);
  CHECK_EQ(rt::axis_dot(log, 100, 101), 100);
  CHECK_EQ(rt::axis_dot(log, 1000, 101), 150);
  const rt::Axis lin{0, 4, false, ""};
  CHECK_EQ(rt::axis_dot(lin, 1, 9), 2);
  CHECK_EQ(rt::axis_dot(lin, -2, 9), -4);
}

TEST(PlotLocale, UtfEightLocalesGetBraille) {
  CHECK(rt::plot_charset_from_locale(nullptr, nullptr, "en_US.UTF-8") == PlotCharset::Braille);
  CHECK(rt::plot_charset_from_locale("", "", "C.utf8") == PlotCharset::Braille);
  // LC_ALL, when set, overrides the others.
  CHECK(rt::plot_charset_from_locale("C", nullptr, "en_US.UTF-8") == PlotCharset::Ascii);
  CHECK(rt::plot_charset_from_locale(nullptr, nullptr, nullptr) == PlotCharset::Ascii);
  CHECK(rt::plot_charset_from_locale(nullptr, "POSIX", nullptr) == PlotCharset::Ascii);
}

TEST(PlotChart, PointMarkAxesAndLegend) {
  rt::Chart chart;
  chart.x = {1, 1000, true, "ms (log)"};
  chart.y = {0, 1, false, "error"};
  chart.columns = 10;
  chart.rows = 2;
  rt::Series s{"fast", 'a', false, {{1, 0}}};
  const std::vector<std::string> lines = rt::render_chart(chart, {s}, PlotCharset::Braille);
  // The y title, 2 rows, the axis, its labels, its title, the legend.
  REQUIRE(lines.size() == 7);
  CHECK_EQ(lines[0], std::string("  error"));
  // Rows: y labels "1" (dot 7, top row) and "0" (dot 0, bottom row) right-aligned.
  CHECK(lines[1].starts_with("  1\u2524"));
  // The point's plus at dot (0, 0): (0,0) dot 7, (1,0) dot 8, (0,1) dot 3 = 0xC4; the
  // others are clipped; its mark in the next cell.
  CHECK(lines[2].starts_with("  0\u2524\u28c4a"));
  // Three decades: ticks 1, 10, 100, 1k at dots 0, 6 (6.33), 13 (12.67), 19 of 20, so
  // columns 0, 3, 6, 9; the label 1k would touch 100 and is left out.
  CHECK_EQ(lines[3], std::string("   \u2514\u252c\u2500\u2500\u252c\u2500\u2500\u252c\u2500"
                                 "\u2500\u252c"));
  CHECK_EQ(lines[4], std::string("    1 10 100"));
  CHECK(lines[5].ends_with("ms (log)"));
  CHECK_EQ(lines[6], std::string("  a fast"));
}

TEST(PlotChart, JoinedSeriesWithoutMarkIsALineInTheLegend) {
  rt::Chart chart;
  chart.x = {0, 1, false, "x"};
  chart.y = {0, 1, false, "y"};
  chart.columns = 4;
  chart.rows = 1;
  rt::Series s{"front", 0, true, {{0, 0}, {1, 1}}};
  const std::vector<std::string> lines = rt::render_chart(chart, {s}, PlotCharset::Ascii);
  REQUIRE(lines.size() == 6);
  // The diagonal from dot (0, 0) to (7, 3) crosses the row's halves: lower, then upper.
  CHECK(lines[1].ends_with("..''"));
  CHECK_EQ(lines.back(), std::string("  .. front"));
}

}  // namespace
