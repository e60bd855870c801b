// Fuzz target: the viewer fed a random stream of terminal input, as the interactive loop
// feeds it, but headless: bytes through the input decoder in chunks at advancing times,
// every event to Viewer::handle, now and then a resize, and after each chunk a frame, sent
// as the difference from the last one. Checks: the frame has the terminal's size, its bytes
// show what its cells say, the selection is a node or none, and a quit ends the stream.
#include <chrono>
#include <cstddef>
#include <cstdint>

#include "app/viewer.h"
#include "fuzz/frame_check.h"
#include "fuzz/fuzz_input.h"
#include "fuzz/small_scene.h"
#include "input/input_decoder.h"
#include "terminal/frame_encoder.h"

namespace {

// Chunks per input, each followed by a frame of at most kMaxColumns x kMaxRows cells, and
// the chance of a resize before a chunk. The frame is the cost of an execution: 12 small
// frames keep the target fast, and a resize before one chunk in four still gives most
// inputs one, so resizes and the diffs across them stay covered.
constexpr int kMaxChunks = 12;
constexpr int kMaxColumns = 16;
constexpr int kMaxRows = 6;
constexpr int kResizeOneIn = 4;

rt::ViewerSettings settings(fuzz::Options& input) {
  rt::ViewerSettings s;
  s.columns = 1 + input.pick(kMaxColumns);
  s.rows = 1 + input.pick(kMaxRows);
  s.color = static_cast<rt::ColorMode>(input.pick(4));
  s.cells = static_cast<rt::CellEncoding>(input.pick(4));
  s.dither = input.pick(2) == 1;
  s.show_stats = input.pick(2) == 1;
  s.sampling.threads = 1;
  return s;
}

void check_viewer(rt::Viewer& viewer, int columns, int rows) {
  const rt::CellGrid& grid = viewer.frame();
  FUZZ_CHECK(grid.cols == columns && grid.rows == rows);
  fuzz::check_frame(grid);
  const int nodes = static_cast<int>(viewer.scene().nodes.size());
  FUZZ_CHECK(viewer.selection() >= -1 && viewer.selection() < nodes);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::Options input(data, size);
  const rt::ViewerSettings start = settings(input);
  rt::Viewer viewer(fuzz::snowman(), start);
  int columns = start.columns, rows = start.rows;
  rt::InputDecoder decoder;
  rt::Clock::time_point now{};
  rt::CellGrid shown;
  for (int chunk = 0; chunk < kMaxChunks && !input.empty() && !viewer.quit_requested(); ++chunk) {
    if (input.pick(kResizeOneIn) == 0) {
      columns = 1 + input.pick(kMaxColumns);
      rows = 1 + input.pick(kMaxRows);
      viewer.resize(columns, rows);
    }
    now += std::chrono::milliseconds(input.pick(4) * 20);
    decoder.feed(input.take(1 + static_cast<std::size_t>(input.pick(8))), now);
    for (const rt::Event& e : decoder.take_events()) {
      if (!viewer.quit_requested()) viewer.handle(e);
    }
    (void)viewer.suspend_requested();
    if (viewer.repaint_requested()) shown = {};
    check_viewer(viewer, columns, rows);
    (void)rt::encode_diff(shown, viewer.frame(), {rt::FrameLayout::Screen, 0});
    shown = viewer.frame();
    viewer.report_frame(1.0, 100);
  }
  return 0;
}
