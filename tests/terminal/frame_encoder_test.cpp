// Cells -> bytes: full frames and diffs, checked byte for byte on small cases and through
// the terminal model on many random frames.
#include "terminal/frame_encoder.h"

#include <functional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "harness/test.h"
#include "terminal/ansi.h"
#include "terminal/cell_encoder.h"
#include "terminal/mosaic.h"
#include "terminal_model.h"

namespace {

using rt::CellEncoding;
using rt::ColorMode;
using namespace rt::cell_flag;

rt::Cell two_color(std::string_view glyph, rt::Rgb8 fg, rt::Rgb8 bg) {
  rt::Cell c;
  c.glyph = std::string(glyph);
  c.fg = fg;
  c.bg = bg;
  c.flags = 0;
  return c;
}

rt::Cell solid(rt::Rgb8 c) {
  rt::Cell cell;
  cell.fg = c;
  cell.bg = c;
  cell.flags = kSolid;
  return cell;
}

int count(const std::string& s, const std::string& what) {
  int n = 0;
  for (size_t i = s.find(what); i != std::string::npos; i = s.find(what, i + 1)) ++n;
  return n;
}

const std::string kUpper = "\u2580";
const std::string kLower = "\u2584";
const std::string kFull = "\u2588";
constexpr rt::Rgb8 kRed{255, 0, 0};
constexpr rt::Rgb8 kBlue{0, 0, 255};

// Random images made of few colours in patches, so colours repeat (as in a render) and
// both runs and changes occur.
rt::Image random_image(int w, int h, std::mt19937& rng) {
  std::uniform_int_distribution<int> pick(0, 5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<rt::Color> palette(6);
  for (rt::Color& c : palette) c = {u(rng), u(rng), u(rng)};
  rt::Image image(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      image.at(x, y) = (x > 0 && u(rng) < 0.6) ? image.at(x - 1, y) : palette[size_t(pick(rng))];
  return image;
}

// The next frame: the same image with a random share of its samples changed.
rt::Image changed(const rt::Image& image, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double share = std::vector<double>{0.0, 0.005, 0.05, 0.3, 1.0}[rng() % 5];
  rt::Image next = image;
  for (rt::Color& c : next.color)
    if (u(rng) < share) c = {u(rng), u(rng), u(rng)};
  return next;
}

}  // namespace

TEST(Frame, ExactBytesOfABlocksRow) {
  rt::CellGrid grid(3, 1, CellEncoding::Blocks, ColorMode::Truecolor);
  grid.at(0, 0) = two_color(kUpper, kRed, kBlue);
  grid.at(1, 0) = two_color(kUpper, kRed, kBlue);  // same colours: no SGR
  grid.at(2, 0) = solid(kBlue);                    // bg already blue: a bare space
  CHECK_EQ(rt::show_escapes(rt::encode_frame(grid)),
           R"(\x1B[38;2;255;0;0;48;2;0;0;255m)" + kUpper + kUpper + R"( \x1B[0m)" + "\n");
}

TEST(Frame, ComplementSavesTheSgr) {
  // Red over blue, then blue over red: the second is drawn as the lower half block in the
  // same colours, with no SGR.
  rt::CellGrid grid(2, 1, CellEncoding::Blocks, ColorMode::Truecolor);
  grid.at(0, 0) = two_color(kUpper, kRed, kBlue);
  grid.at(1, 0) = two_color(kUpper, kBlue, kRed);
  CHECK_EQ(rt::show_escapes(rt::encode_frame(grid)),
           R"(\x1B[38;2;255;0;0;48;2;0;0;255m)" + kUpper + kLower + R"(\x1B[0m)" + "\n");
}

TEST(Frame, SolidCellUsesTheCurrentForeground) {
  rt::CellGrid grid(2, 1, CellEncoding::Quadrants, ColorMode::Truecolor);
  grid.at(0, 0) = two_color("\u2598", kRed, kBlue);
  grid.at(1, 0) = solid(kRed);
  CHECK_EQ(
      rt::show_escapes(rt::encode_frame(grid)),
      R"(\x1B[38;2;255;0;0;48;2;0;0;255m)" + std::string("\u2598") + kFull + R"(\x1B[0m)" + "\n");
}

TEST(Frame, SgrOnlyOnChange) {
  // A uniform frame: one SGR to set the colour and one reset per row, whatever the width.
  for (const CellEncoding encoding : {CellEncoding::Glyphs, CellEncoding::Blocks,
                                      CellEncoding::Quadrants, CellEncoding::Sextants}) {
    const rt::SamplesPerCell spc = rt::samples_per_cell(encoding);
    rt::Image image(40 * spc.sx, 5 * spc.sy);
    for (rt::Color& c : image.color) c = {0.6, 0.3, 0.1};
    for (const ColorMode mode : {ColorMode::Truecolor, ColorMode::Ansi256, ColorMode::Ansi16}) {
      const std::string frame = rt::encode_frame(rt::encode_cells(image, encoding, mode));
      CHECK_EQ(count(frame, std::string(1, rt::kEsc)), 2 * 5);
      CHECK_EQ(count(frame, rt::sgr_reset()), 5);
      CHECK_EQ(count(frame, "\n"), 5);
    }
  }
}

TEST(Frame, BothColoursInOneSgr) {
  // A checkerboard of swapped colours in quadrants where no complement helps: every cell
  // changes both colours, and does so with a single SGR.
  rt::CellGrid grid(6, 2, CellEncoding::Quadrants, ColorMode::Truecolor);
  const std::vector<rt::Rgb8> colors = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}, {10, 11, 12}};
  for (int row = 0; row < 2; ++row)
    for (int col = 0; col < 6; ++col)
      grid.at(col, row) =
          two_color("\u2598", colors[size_t((col + row) % 4)], colors[size_t((col + row + 1) % 4)]);
  const std::string frame = rt::encode_frame(grid);
  model::TerminalModel screen(6, 2, true);
  screen.feed(frame);
  CHECK_EQ(screen.sgr_count(), 6 * 2 + 2);
  CHECK_EQ(model::mismatch(screen, grid), "");
}

TEST(Frame, MonoWritesNoEscapes) {
  rt::CellGrid grid(3, 2, CellEncoding::Glyphs, ColorMode::Mono);
  for (rt::Cell& c : grid.cells) {
    c.glyph = "#";
    c.flags = kFgDefault | kBgDefault;
  }
  CHECK_EQ(rt::encode_frame(grid), std::string("###\n###\n"));
  CHECK_EQ(rt::encode_frame(grid, {rt::FrameLayout::Screen, 0}), rt::cursor_home() + "###\r\n###");
}

TEST(Frame, Ansi256AndAnsi16SendIndices) {
  rt::CellGrid grid(1, 1, CellEncoding::Blocks, ColorMode::Ansi256);
  grid.at(0, 0) = two_color(kUpper, rt::ansi256_color(196), rt::ansi256_color(244));
  CHECK_EQ(rt::show_escapes(rt::encode_frame(grid)),
           R"(\x1B[38;5;196;48;5;244m)" + kUpper + R"(\x1B[0m)" + "\n");
  grid.mode = ColorMode::Ansi16;
  grid.at(0, 0) = two_color(kUpper, rt::kXterm16[9], rt::kXterm16[4]);
  CHECK_EQ(rt::show_escapes(rt::encode_frame(grid)),
           R"(\x1B[91;44m)" + kUpper + R"(\x1B[0m)" + "\n");
}

TEST(Frame, EveryLayoutAndModeReproducesTheGrid) {
  std::mt19937 rng(2026);
  for (int trial = 0; trial < 200; ++trial) {
    const auto encoding = static_cast<CellEncoding>(trial % 4);
    const auto mode = static_cast<ColorMode>(trial / 4 % 4);
    const rt::SamplesPerCell spc = rt::samples_per_cell(encoding);
    const int cols = 1 + static_cast<int>(rng() % 30);
    const int rows = 1 + static_cast<int>(rng() % 8);
    const rt::CellGrid grid = rt::encode_cells(random_image(cols * spc.sx, rows * spc.sy, rng),
                                               encoding, mode, rt::CellOptions{trial % 3 == 0});
    for (const rt::FrameLayout layout : {rt::FrameLayout::File, rt::FrameLayout::Screen}) {
      model::TerminalModel screen(cols, rows, layout == rt::FrameLayout::File);
      const std::string frame = rt::encode_frame(grid, {layout, 0});
      screen.feed(frame);
      CHECK_EQ(model::mismatch(screen, grid), "");
      CHECK(screen.errors().empty());
      for (const std::string& e : screen.errors()) CHECK_EQ(e, "");
      CHECK(screen.default_colors());
      CHECK(frame == rt::encode_frame(grid, {layout, 0}));  // deterministic
      if (layout == rt::FrameLayout::File) CHECK_EQ(count(frame, "\n"), rows);
    }
  }
}

// Rows spread over threads (three std::threads taking every third row, last row first)
// give the same cells and the same bytes as rows in order on one thread.
TEST(Frame, RowsOnThreadsGiveTheSameCellsAndBytes) {
  const rt::ForRows three_threads = [](int rows, const std::function<void(int)>& body) {
    std::vector<std::thread> threads;
    for (int t = 0; t < 3; ++t) {
      threads.emplace_back([&, t] {
        for (int row = rows - 1 - t; row >= 0; row -= 3) body(row);
      });
    }
    for (std::thread& th : threads) th.join();
  };
  std::mt19937 rng(77);
  int differ = 0;
  int parallel = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const auto encoding = static_cast<CellEncoding>(trial % 4);
    const auto mode = static_cast<ColorMode>(trial / 4 % 4);
    const rt::SamplesPerCell spc = rt::samples_per_cell(encoding);
    // Grids on both sides of kParallelMinCells, below which the rows stay on one thread.
    const int cols = 20 + static_cast<int>(rng() % 100);
    const int rows = 10 + static_cast<int>(rng() % 40);
    parallel += cols * rows >= rt::kParallelMinCells;
    const rt::Image image = random_image(cols * spc.sx, rows * spc.sy, rng);
    const rt::CellOptions options{trial % 3 == 0};
    const rt::CellGrid one = rt::encode_cells(image, encoding, mode, options);
    const rt::CellGrid many = rt::encode_cells(image, encoding, mode, options, three_threads);
    for (const rt::FrameLayout layout : {rt::FrameLayout::File, rt::FrameLayout::Screen}) {
      const rt::FrameOptions frame{layout, trial % 2 == 0 ? 0 : 3};
      if (rt::encode_frame(one, frame) != rt::encode_frame(many, frame, three_threads)) ++differ;
    }
  }
  CHECK_EQ(differ, 0);
  CHECK(parallel >= 10);
}

TEST(Frame, EveryRowEndsInResetState) {
  std::mt19937 rng(5);
  const rt::CellGrid grid =
      rt::encode_cells(random_image(12, 8, rng), CellEncoding::Blocks, ColorMode::Truecolor);
  const std::string frame = rt::encode_frame(grid);
  size_t start = 0;
  for (int row = 0; row < 4; ++row) {
    const size_t end = frame.find('\n', start);
    REQUIRE(end != std::string::npos);
    model::TerminalModel line(12, 1, true);
    line.feed(frame.substr(start, end - start));
    CHECK(line.default_colors());
    start = end + 1;
  }
}

TEST(Frame, ToleranceReusesNearColours) {
  rt::CellGrid grid(4, 1, CellEncoding::Blocks, ColorMode::Truecolor);
  for (int col = 0; col < 4; ++col) {
    const auto v = static_cast<std::uint8_t>(100 + col);
    grid.at(col, 0) = two_color(kUpper, {v, v, v}, {0, 0, std::uint8_t(50 - col)});
  }
  const std::string exact = rt::encode_frame(grid);
  const std::string near = rt::encode_frame(grid, {rt::FrameLayout::File, 3});
  model::TerminalModel a(4, 1, true);
  model::TerminalModel b(4, 1, true);
  a.feed(exact);
  b.feed(near);
  CHECK_EQ(a.sgr_count(), 4 + 1);
  CHECK_EQ(b.sgr_count(), 1 + 1);
  CHECK_EQ(model::mismatch(a, grid), "");
  CHECK_EQ(model::mismatch(b, grid, 3), "");
  CHECK(model::mismatch(b, grid, 2) != "");
}

TEST(Diff, IdenticalFramesCostNothing) {
  std::mt19937 rng(1);
  for (int e = 0; e < 4; ++e) {
    const rt::CellGrid grid = rt::encode_cells(random_image(40, 24, rng),
                                               static_cast<CellEncoding>(e), ColorMode::Truecolor);
    CHECK_EQ(rt::encode_diff(grid, grid), std::string());
  }
}

TEST(Diff, OneChangedCell) {
  rt::CellGrid prev(10, 3, CellEncoding::Blocks, ColorMode::Truecolor);
  for (rt::Cell& c : prev.cells) c = solid(kBlue);
  rt::CellGrid next = prev;
  next.at(4, 1) = solid(kRed);
  CHECK_EQ(rt::show_escapes(rt::encode_diff(prev, next)),
           R"(\x1B[?2026h\x1B[2;5H\x1B[48;2;255;0;0m \x1B[0m\x1B[?2026l)");
}

TEST(Diff, ShortGapsAreRewrittenLongOnesSkipped) {
  rt::CellGrid prev(30, 1, CellEncoding::Blocks, ColorMode::Truecolor);
  for (rt::Cell& c : prev.cells) c = solid(kBlue);
  rt::CellGrid next = prev;
  next.at(0, 0) = two_color(kUpper, kRed, kBlue);
  next.at(2, 0) = two_color(kUpper, kRed, kBlue);   // gap of one blue cell: rewrite " "
  next.at(20, 0) = two_color(kUpper, kRed, kBlue);  // gap of 17: CUF 17
  CHECK_EQ(rt::show_escapes(rt::encode_diff(prev, next)),
           R"(\x1B[?2026h\x1B[1;1H\x1B[38;2;255;0;0;48;2;0;0;255m)" + kUpper + " " + kUpper +
               R"(\x1B[17C)" + kUpper + R"(\x1B[0m\x1B[?2026l)");
}

TEST(Diff, ReproducesTheNextFrameOnRandomPairs) {
  std::mt19937 rng(72);
  int nonempty = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const auto encoding = static_cast<CellEncoding>(trial % 4);
    const auto mode = static_cast<ColorMode>(trial / 4 % 4);
    const rt::SamplesPerCell spc = rt::samples_per_cell(encoding);
    const int cols = 1 + static_cast<int>(rng() % 40);
    const int rows = 1 + static_cast<int>(rng() % 12);
    const rt::CellOptions options{trial % 5 == 0};
    const rt::Image first = random_image(cols * spc.sx, rows * spc.sy, rng);
    const rt::CellGrid prev = rt::encode_cells(first, encoding, mode, options);
    const rt::CellGrid next = rt::encode_cells(changed(first, rng), encoding, mode, options);

    model::TerminalModel screen(cols, rows, false);
    screen.feed(rt::encode_frame(prev, {rt::FrameLayout::Screen, 0}));
    REQUIRE(model::mismatch(screen, prev) == "");
    const std::string diff = rt::encode_diff(prev, next);
    screen.feed(diff);
    CHECK_EQ(model::mismatch(screen, next), "");
    for (const std::string& e : screen.errors()) CHECK_EQ(e, "");
    CHECK(screen.default_colors());
    CHECK_EQ(screen.sync_depth(), 0);
    if (!diff.empty()) {
      ++nonempty;
      CHECK(diff.starts_with(rt::sync_begin()));
      CHECK(diff.ends_with(rt::sync_end()));
      CHECK(diff.size() <= rt::encode_frame(next, {rt::FrameLayout::Screen, 0}).size() +
                               rt::sync_begin().size() + rt::sync_end().size() + 8);
    }
  }
  CHECK(nonempty > 200);
}

TEST(Diff, AppliedTwiceInARow) {
  // A sequence of frames, each sent as a diff from the one before, onto one screen.
  std::mt19937 rng(9);
  rt::Image image = random_image(60, 40, rng);
  rt::CellGrid shown = rt::encode_cells(image, CellEncoding::Quadrants, ColorMode::Ansi256);
  model::TerminalModel screen(30, 20, false);
  screen.feed(rt::encode_diff(rt::CellGrid{}, shown));
  for (int frame = 0; frame < 30; ++frame) {
    image = changed(image, rng);
    const rt::CellGrid next = rt::encode_cells(image, CellEncoding::Quadrants, ColorMode::Ansi256);
    screen.feed(rt::encode_diff(shown, next));
    CHECK_EQ(model::mismatch(screen, next), "");
    shown = next;
  }
  for (const std::string& e : screen.errors()) CHECK_EQ(e, "");
}

TEST(Diff, SizeChangeRepaintsEverything) {
  std::mt19937 rng(3);
  const rt::CellGrid small =
      rt::encode_cells(random_image(10, 10, rng), CellEncoding::Blocks, ColorMode::Truecolor);
  const rt::CellGrid large =
      rt::encode_cells(random_image(20, 12, rng), CellEncoding::Blocks, ColorMode::Truecolor);
  const std::string diff = rt::encode_diff(small, large);
  CHECK(diff.starts_with(rt::sync_begin() + rt::clear_screen() + rt::cursor_home()));
  model::TerminalModel screen(20, 6, false);
  screen.feed(diff);
  CHECK_EQ(model::mismatch(screen, large), "");
  for (const std::string& e : screen.errors()) CHECK_EQ(e, "");
}

TEST(Diff, ToleranceStaysWithinIt) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const rt::Image first = random_image(24, 16, rng);
    const rt::CellGrid prev =
        rt::encode_cells(first, CellEncoding::Quadrants, ColorMode::Truecolor);
    const rt::CellGrid next =
        rt::encode_cells(changed(first, rng), CellEncoding::Quadrants, ColorMode::Truecolor);
    const rt::FrameOptions options{rt::FrameLayout::Screen, 4};
    model::TerminalModel screen(12, 8, false);
    screen.feed(rt::encode_frame(prev, options));
    screen.feed(rt::encode_diff(prev, next, options));
    CHECK_EQ(model::mismatch(screen, next, 4), "");
  }
}

TEST(Model, CatchesAWrongScreenAndUnsafeBytes) {
  rt::CellGrid grid(3, 1, CellEncoding::Blocks, ColorMode::Truecolor);
  for (rt::Cell& c : grid.cells) c = solid(kBlue);
  rt::CellGrid other = grid;
  other.at(1, 0) = two_color(kUpper, kRed, kBlue);
  model::TerminalModel screen(3, 1, false);
  screen.feed(rt::encode_frame(grid, {rt::FrameLayout::Screen, 0}));
  CHECK_EQ(model::mismatch(screen, grid), "");
  CHECK(model::mismatch(screen, other) != "");
  CHECK(screen.errors().empty());
  screen.feed("x");  // past the last column: a real terminal would wrap
  CHECK(!screen.errors().empty());
}
