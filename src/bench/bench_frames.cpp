// `rayterm bench frames`: what each colour mode and cell encoding costs in bytes, encode
// time and error, for the snowman at 80x24 and 200x60.
//
// Per size and encoding, a 72-step camera orbit (5 degrees of yaw per step, orbit() from the
// scene's own camera, so step 0 is the default view) is rendered once; each colour mode then
// encodes every step three ways:
//   diffs  - encode_diff from the previous step's grid; the first step a full repaint, as
//            the viewer sends it (synchronized output, clear screen, the Screen frame);
//   full   - encode_frame in the Screen layout, our full frame every step;
//   naive  - the baseline the targets are stated against: an SGR with both colours before
//            every cell (colours exactly as the cell holds them), a reset at each row end.
// The same diffs and full frames are also sent with a colour tolerance (kTolerance units per
// channel), where the terminal keeps a colour that is close to the one asked for.
// Error: rms_error_srgb of step 0 against its own samples; with the tolerance, of the cells
// that the File-layout bytes really leave on the screen (decode_frame). Each encoding has
// its own samples (blocks 1x2 per cell fit them exactly), so the encodings are compared on a
// common reference as well: step 0 rendered at 2x6 samples per cell (a multiple of every
// encoding's), against which each sample an encoding shows stands for the reference
// samples it covers.
// Time: the median over the orbit, std::chrono::steady_clock, of render and of encode
// (encode_cells + encode_frame: samples to bytes), both on the default threads as `rayterm
// render` runs them, and of encode_diff alone (one thread, as the viewer runs it).
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <variant>
#include <vector>

#include "app/controls.h"
#include "app/default_scene.h"
#include "app/frame.h"
#include "bench/bench.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "scene/parser.h"
#include "terminal/ansi.h"
#include "terminal/cell_encoder.h"
#include "terminal/decode.h"
#include "terminal/frame_encoder.h"
#include "terminal/rgb8.h"

namespace rt {

namespace {

using Millis = std::chrono::duration<double, std::milli>;

constexpr int kOrbitSteps = 72;
constexpr double kYawStep = 5.0 * std::numbers::pi / 180.0;  // radians
constexpr int kTolerance = 4;
constexpr SamplesPerCell kReference{2, 6};  // the least common multiple of 1x1, 1x2, 2x2, 2x3

struct ModeCase {
  std::string_view name;
  ColorMode mode;
  bool dither;
};
constexpr std::array<ModeCase, 5> kModes = {{
    {"truecolor", ColorMode::Truecolor, false},
    {"256", ColorMode::Ansi256, false},
    {"256+dither", ColorMode::Ansi256, true},
    {"16", ColorMode::Ansi16, false},
    {"mono", ColorMode::Mono, false},
}};
constexpr std::array<CellEncoding, 4> kEncodings = {
    CellEncoding::Glyphs, CellEncoding::Blocks, CellEncoding::Quadrants, CellEncoding::Sextants};

struct GridSize {
  int cols;
  int rows;
};
constexpr std::array<GridSize, 2> kSizes = {{{80, 24}, {200, 60}}};

// The baseline: every cell preceded by one SGR of both its colours, as a naive encoder
// writes it, a reset after every row; Screen layout. Mono has no colours, so only glyphs.
std::string naive_frame(const CellGrid& grid) {
  using namespace cell_flag;
  std::string out = cursor_home();
  for (int row = 0; row < grid.rows; ++row) {
    if (row > 0) out += "\r\n";
    for (int col = 0; col < grid.cols; ++col) {
      const Cell& cell = grid.at(col, row);
      if (grid.mode != ColorMode::Mono) {
        const TermColor fg = (cell.flags & kFgDefault) ? TermColor::terminal_default()
                                                       : term_color(cell.fg, grid.mode);
        const TermColor bg = (cell.flags & kBgDefault) ? TermColor::terminal_default()
                                                       : term_color(cell.bg, grid.mode);
        out += sgr(fg, bg);
      }
      out += cell.glyph.view();
    }
    if (grid.mode != ColorMode::Mono) out += sgr_reset();
  }
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// What one colour mode accumulates over the orbit of one size and encoding.
struct ModeRun {
  CellGrid previous;  // empty before the first step: the first diff is a full repaint
  double full_bytes = 0;      // step 0, File layout (as `rayterm render` writes it)
  double full_tol_bytes = 0;  // step 0, File layout, with the tolerance
  double diff_sum = 0;
  double diff_tol_sum = 0;
  double full_sum = 0;
  double naive_sum = 0;
  double error = 0;
  double error_tol = 0;
  double error_ref = 0;
  std::vector<double> encode_ms;
  std::vector<double> diff_ms;
};

struct Row {
  GridSize size;
  std::string_view mode;
  CellEncoding cells;
  double full_bytes;
  double diff_per_frame;
  double naive_per_frame;
  double full_per_frame;
  double full_tol_bytes;
  double diff_tol_per_frame;
  double encode_ms;
  double diff_ms;
  double render_ms;
  double error;
  double error_tol;
  double error_ref;
};

// The RMS difference in 8-bit sRGB levels between what the grid shows and the reference
// image, rendered at kReference samples per cell.
double reference_error(const Image& reference, const CellGrid& grid) {
  const DecodedImage seen = decode_samples(grid);
  const SamplesPerCell spc = samples_per_cell(grid.encoding);
  const int fx = kReference.sx / spc.sx;  // reference samples per shown sample, across
  const int fy = kReference.sy / spc.sy;
  double sum = 0.0;
  for (int y = 0; y < reference.height; ++y) {
    for (int x = 0; x < reference.width; ++x) {
      const Rgb8 got = seen.at(x / fx, y / fy);
      const Color want = 255.0 * srgb_encode(reference.at(x, y));
      const Color d = want - Color{double(got.r), double(got.g), double(got.b)};
      sum += dot(d, d);
    }
  }
  return std::sqrt(sum / (3.0 * reference.width * reference.height));
}

// Encodes one orbit step in one mode into the run.
void encode_step(const Image& image, const Image& reference, int step, CellEncoding encoding,
                 const ModeCase& m, ModeRun& run) {
  const ForRows rows = pool_rows(static_cast<int>(std::thread::hardware_concurrency()));
  // In `rayterm render` and the viewer the encoding follows the render at once, while the
  // pool's threads still watch for work; here other work came between, so an empty job
  // wakes them first, as the render would have left them.
  if (rows) rows(1, [](int) {});
  const auto t0 = std::chrono::steady_clock::now();
  const CellGrid grid = encode_cells(image, encoding, m.mode, CellOptions{m.dither}, rows);
  const std::string file = encode_frame(grid, FrameOptions{}, rows);
  const auto t1 = std::chrono::steady_clock::now();
  const std::string diff = encode_diff(run.previous, grid);
  const auto t2 = std::chrono::steady_clock::now();
  run.encode_ms.push_back(Millis(t1 - t0).count());
  run.diff_ms.push_back(Millis(t2 - t1).count());

  const FrameOptions tolerant{FrameLayout::Screen, kTolerance};
  run.diff_sum += double(diff.size());
  run.diff_tol_sum += double(encode_diff(run.previous, grid, tolerant).size());
  run.full_sum += double(encode_frame(grid, FrameOptions{FrameLayout::Screen, 0}).size());
  run.naive_sum += double(naive_frame(grid).size());
  if (step == 0) {
    run.full_bytes = double(file.size());
    const std::string file_tol = encode_frame(grid, FrameOptions{FrameLayout::File, kTolerance});
    run.full_tol_bytes = double(file_tol.size());
    run.error = rms_error_srgb(image, grid);
    run.error_ref = reference_error(reference, grid);
    const std::optional<CellGrid> seen =
        decode_frame(file_tol, grid.cols, grid.rows, grid.encoding, grid.mode);
    run.error_tol = seen ? rms_error_srgb(image, *seen) : std::nan("");
  }
  run.previous = grid;
}

std::vector<Row> measure(const Scene& scene, GridSize size, int steps) {
  std::vector<Row> rows;
  RenderSettings reference_settings;
  reference_settings.columns = size.cols;
  reference_settings.rows = size.rows;
  reference_settings.samples_x = kReference.sx;
  reference_settings.samples_y = kReference.sy;
  const Image reference = render(scene, Camera(scene.camera), reference_settings);
  for (const CellEncoding encoding : kEncodings) {
    RenderSettings settings;
    settings.columns = size.cols;
    settings.rows = size.rows;
    const SamplesPerCell spc = samples_per_cell(encoding);
    settings.samples_x = spc.sx;
    settings.samples_y = spc.sy;
    std::array<ModeRun, kModes.size()> runs;
    std::vector<double> render_ms;
    for (int step = 0; step < steps; ++step) {
      const CameraSpec spec = orbit(scene.camera, step * kYawStep, 0.0);
      const auto t0 = std::chrono::steady_clock::now();
      const Image image = render(scene, Camera(spec), settings);
      render_ms.push_back(Millis(std::chrono::steady_clock::now() - t0).count());
      for (size_t m = 0; m < kModes.size(); ++m)
        encode_step(image, reference, step, encoding, kModes[m], runs[m]);
    }
    for (size_t m = 0; m < kModes.size(); ++m) {
      const ModeRun& r = runs[m];
      const double n = steps;
      rows.push_back({size, kModes[m].name, encoding, r.full_bytes, r.diff_sum / n,
                      r.naive_sum / n, r.full_sum / n, r.full_tol_bytes, r.diff_tol_sum / n,
                      median(r.encode_ms), median(r.diff_ms), median(render_ms), r.error,
                      r.error_tol, r.error_ref});
    }
  }
  return rows;
}

void print_table(const std::vector<Row>& rows, int steps) {
  const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  GridSize current{0, 0};
  for (const Row& r : rows) {
    if (r.size.cols != current.cols || r.size.rows != current.rows) {
      current = r.size;
      std::printf("\nsnowman %dx%d: full frame, then bytes per frame over a %d-step orbit (5 deg "
                  "yaw); tolerance %d; render and enc on %u threads\n",
                  r.size.cols, r.size.rows, steps, kTolerance, threads);
      std::printf("%-10s %-9s %7s %7s %7s %7s %6s %6s | %7s %7s %6s | %6s %6s %6s | %5s %5s %5s\n",
                  "mode", "cells", "full", "diffs", "naive", "fulls", "d/nv", "d/full",
                  "full~", "diffs~", "d~/nv", "enc", "diff", "render", "rms", "rms~", "ref");
      std::printf("%-10s %-9s %7s %7s %7s %7s %6s %6s | %7s %7s %6s | %6s %6s %6s | %5s %5s %5s\n",
                  "", "", "B", "B/f", "B/f", "B/f", "%", "%", "B", "B/f", "%", "ms", "ms", "ms",
                  "", "", "rms");
    }
    const auto pct = [](double a, double b) { return b > 0 ? 100.0 * a / b : 0.0; };
    const std::string_view cells = to_string(r.cells);
    std::printf("%-10.*s %-9.*s %7.0f %7.0f %7.0f %7.0f %6.1f %6.1f | %7.0f %7.0f %6.1f | %6.3f "
                "%6.3f %6.2f | %5.2f %5.2f %5.2f\n",
                static_cast<int>(r.mode.size()), r.mode.data(), static_cast<int>(cells.size()),
                cells.data(), r.full_bytes, r.diff_per_frame, r.naive_per_frame,
                r.full_per_frame, pct(r.diff_per_frame, r.naive_per_frame),
                pct(r.diff_per_frame, r.full_per_frame), r.full_tol_bytes,
                r.diff_tol_per_frame, pct(r.diff_tol_per_frame, r.naive_per_frame), r.encode_ms,
                r.diff_ms, r.render_ms, r.error, r.error_tol, r.error_ref);
  }
  std::printf("\nfull: one frame as `rayterm render` writes it; diffs: encode_diff per orbit "
              "step;\nnaive: an SGR per cell; fulls: our full frame per step; ~: with the "
              "tolerance;\nenc: encode_cells + encode_frame; rms: error in sRGB levels of the "
              "first step against\nits samples; ref rms: against a 2x6-per-cell rendering "
              "of it.\ntargets: diffs <= 35%% of naive; quadrants ref rms < blocks ref rms; enc << "
              "render.\n");
}

void print_csv(const std::vector<Row>& rows) {
  std::printf("cols,rows,mode,cells,full_bytes,diff_bytes_per_frame,naive_bytes_per_frame,"
              "full_bytes_per_frame,full_bytes_tol,diff_bytes_per_frame_tol,encode_ms,diff_ms,"
              "render_ms,rms,rms_tol,rms_ref\n");
  for (const Row& r : rows) {
    const std::string_view cells = to_string(r.cells);
    std::printf("%d,%d,%.*s,%.*s,%.0f,%.1f,%.1f,%.1f,%.0f,%.1f,%.4f,%.4f,%.4f,%.3f,%.3f,%.3f\n",
                r.size.cols, r.size.rows, static_cast<int>(r.mode.size()), r.mode.data(),
                static_cast<int>(cells.size()), cells.data(), r.full_bytes, r.diff_per_frame,
                r.naive_per_frame, r.full_per_frame, r.full_tol_bytes, r.diff_tol_per_frame,
                r.encode_ms, r.diff_ms, r.render_ms, r.error, r.error_tol, r.error_ref);
  }
}

}  // namespace

int bench_frames(const std::vector<std::string>& args) {
  bool csv = false;
  int steps = kOrbitSteps;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--csv") {
      csv = true;
    } else if (args[i] == "--steps" && i + 1 < args.size()) {
      steps = std::atoi(args[++i].c_str());
      if (steps < 1) {
        std::fprintf(stderr, "rayterm: error: --steps takes a positive count\n");
        return 2;
      }
    } else if (args[i] == "--help" || args[i] == "-h") {
      std::printf("usage: rayterm bench frames [--csv] [--steps N]\n\n"
                  "Bytes per frame (full, as diffs over a camera orbit, against naive full "
                  "repaints),\nencode and render time, and error, for every colour mode and "
                  "cell encoding of the\nsnowman at 80x24 and 200x60. --steps: orbit steps of "
                  "5 degrees (default %d).\n",
                  kOrbitSteps);
      return 0;
    } else {
      std::fprintf(stderr, "rayterm: error: bench frames: unknown option '%s'\n",
                   args[i].c_str());
      return 2;
    }
  }
  auto parsed = parse_scene(kDefaultSceneText, kDefaultSceneName);
  if (const auto* e = std::get_if<ParseError>(&parsed)) {
    std::fprintf(stderr, "%s\n", e->to_string().c_str());
    return 1;
  }
  const Scene& scene = std::get<Scene>(parsed);
  std::vector<Row> rows;
  for (const GridSize size : kSizes) {
    const std::vector<Row> r = measure(scene, size, steps);
    rows.insert(rows.end(), r.begin(), r.end());
  }
  if (csv) {
    print_csv(rows);
  } else {
    print_table(rows, steps);
  }
  return 0;
}

}  // namespace rt
