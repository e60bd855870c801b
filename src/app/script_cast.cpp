#include "app/script_cast.h"

namespace rt {

CastTime cast_frame_time(long long n) {
  // n / 30 s in microseconds, rounded to the nearest.
  constexpr long long kMicros = 1000000;
  return CastTime((n * kMicros + kCastFramesPerSecond / 2) / kCastFramesPerSecond);
}

namespace {

// The recording as it is written: the text so far, the frame of the grid events go to, and
// what the recorded terminal shows.
class CastTimeline {
 public:
  explicit CastTimeline(const ScriptCastOptions& options) : options_(options) {}

  // An event at the current frame, which stays open for more events.
  void add(CastCode code, std::string_view data) {
    text_ += cast_event_line(cast_frame_time(at_), code, data);
    last_ = at_;
  }
  // The viewer's screen, if it changed, as the viewer loop sends it; then the next frame.
  void draw(Viewer& viewer) {
    if (viewer.repaint_requested()) shown_ = CellGrid{};
    if (!viewer.dirty()) return;
    const CellGrid& grid = viewer.frame();
    const std::string bytes = encode_diff(shown_, grid, options_.frame);
    shown_ = grid;
    if (bytes.empty()) return;
    add(CastCode::Output, bytes);
    at_ = last_ + 1;
  }
  // The pause before a step: `step_frames` after the last event written.
  void pause() { at_ = last_ + options_.step_frames; }
  std::string& text() { return text_; }

 private:
  const ScriptCastOptions& options_;
  std::string text_;
  long long at_ = 0;    // the frame the next event goes to
  long long last_ = 0;  // the frame of the last event written
  CellGrid shown_;      // empty: the first frame is a full repaint
};

}  // namespace

std::string script_cast(const Scene& scene, const ViewerSettings& settings,
                        const std::vector<ScriptStep>& steps, const ScriptCastOptions& options) {
  Viewer viewer(scene, settings);
  CastTimeline cast(options);
  CastHeader header;
  header.width = settings.columns;
  header.height = settings.rows;
  header.term = options.term;
  cast.text() = cast_header_line(header);
  cast.add(CastCode::Output, options.enter);
  cast.draw(viewer);
  for (size_t i = 0; i < steps.size() && !viewer.quit_requested(); ++i) {
    const ScriptStep& step = steps[i];
    cast.pause();
    cast.add(CastCode::Marker, std::to_string(i + 1) + ": " + step.text);
    if (step.resize) {
      viewer.resize(step.resize->columns, step.resize->rows);
      cast.add(CastCode::Resize,
               std::to_string(step.resize->columns) + "x" + std::to_string(step.resize->rows));
      cast.draw(viewer);
    }
    for (std::size_t k = 0; k < step_event_count(step); ++k) {
      viewer.handle(step_event(step, k));
      if (viewer.quit_requested()) break;
      cast.draw(viewer);
    }
  }
  // A quit leaves at once; the end of the script holds the last frame for one more step.
  if (!viewer.quit_requested()) cast.pause();
  cast.add(CastCode::Output, options.leave);
  return std::move(cast.text());
}

}  // namespace rt
