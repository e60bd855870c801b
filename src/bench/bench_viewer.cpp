// `rayterm bench viewer`: what dragging costs in the interactive viewer. The snowman's hat
// is picked and dragged round in STEPS motion events; for each event the time to handle it,
// render and encode the frame, and the bytes of the diff sent, as the viewer loop does.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <variant>
#include <vector>

#include "app/cli.h"
#include "app/default_scene.h"
#include "app/viewer.h"
#include "bench/bench.h"
#include "scene/parser.h"
#include "terminal/frame_encoder.h"

namespace rt {

namespace {

using Millis = std::chrono::duration<double, std::milli>;

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The first cell (row-major) whose centre ray hits `path`.
bool cell_of(const Viewer& v, const std::string& path, int& col, int& row) {
  const Scene& s = v.scene();
  const int node = s.find(path);
  const Camera camera(s.camera);
  RenderSettings rs;
  rs.columns = v.settings().columns;
  rs.rows = v.settings().rows - 1;
  rs.cell_aspect = v.settings().cell_aspect;
  const Window win = render_window(camera, rs);
  for (row = 0; row < rs.rows; ++row)
    for (col = 0; col < rs.columns; ++col) {
      const auto hit = s.intersect(camera.ray_through(win, col, row), {1e-9, 1e300});
      if (hit && hit->node == node) return true;
    }
  return false;
}

}  // namespace

int bench_viewer(const std::vector<std::string>& args) {
  Size size{120, 40};
  int steps = 60;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--size" && i + 1 < args.size() && parse_size(args[i + 1])) {
      size = *parse_size(args[++i]);
    } else if (args[i] == "--steps" && i + 1 < args.size()) {
      steps = std::max(1, std::atoi(args[++i].c_str()));
    } else {
      std::printf("usage: rayterm bench viewer [--size COLSxROWS] [--steps N]\n");
      return args[i] == "--help" ? 0 : 2;
    }
  }
  auto parsed = parse_scene(kDefaultSceneText, kDefaultSceneName);
  const Scene scene = std::get<Scene>(std::move(parsed));
  std::printf("dragging the snowman's hat at %dx%d, %d motion events\n\n", size.columns,
              size.rows, steps);
  std::printf("%-10s %-10s %10s %10s %12s %12s %10s\n", "colour", "cells", "ms/frame",
              "ms render", "bytes/frame", "full frame", "idle");
  const std::pair<ColorMode, CellEncoding> modes[] = {
      {ColorMode::Truecolor, CellEncoding::Blocks},
      {ColorMode::Truecolor, CellEncoding::Quadrants},
      {ColorMode::Ansi256, CellEncoding::Blocks},    {ColorMode::Mono, CellEncoding::Glyphs},
  };
  for (const auto& [mode, cells] : modes) {
    ViewerSettings vs;
    vs.columns = size.columns;
    vs.rows = size.rows;
    vs.color = mode;
    vs.cells = cells;
    Viewer viewer(scene, vs);
    int col = 0, row = 0;
    if (!cell_of(viewer, "snowman/hat/crown", col, row)) return 1;
    const auto click = [&](int c, int r) {
      viewer.handle(MouseEvent{MouseButton::Left, MouseAction::Press, c, r, Modifiers::None});
      viewer.handle(MouseEvent{MouseButton::Left, MouseAction::Release, c, r, Modifiers::None});
    };
    click(col, row);
    click(col, row);  // the whole hat
    CellGrid shown = viewer.frame();
    const std::size_t full = encode_diff(CellGrid{}, shown).size();
    viewer.handle(MouseEvent{MouseButton::Left, MouseAction::Press, col, row, Modifiers::None});
    std::vector<double> frame_ms, render_ms;
    std::size_t bytes = 0;
    for (int i = 1; i <= steps; ++i) {
      const int c = col + (i % 30) - 15, r = row + (i % 10);
      const auto t0 = std::chrono::steady_clock::now();
      viewer.handle(MouseEvent{MouseButton::Left, MouseAction::Drag, c, r, Modifiers::None});
      const CellGrid& grid = viewer.frame();
      const auto t1 = std::chrono::steady_clock::now();
      const std::string diff = encode_diff(shown, grid);
      const auto t2 = std::chrono::steady_clock::now();
      shown = grid;
      bytes += diff.size();
      render_ms.push_back(Millis(t1 - t0).count());
      frame_ms.push_back(Millis(t2 - t0).count());
    }
    // An unchanged frame: nothing rendered, nothing sent.
    const std::size_t idle = encode_diff(shown, viewer.frame()).size();
    std::printf("%-10s %-10s %10.2f %10.2f %12zu %12zu %10zu\n",
                std::string(to_string(mode)).c_str(), std::string(to_string(cells)).c_str(),
                median(frame_ms), median(render_ms), bytes / static_cast<std::size_t>(steps),
                full, idle);
  }
  return 0;
}

}  // namespace rt
