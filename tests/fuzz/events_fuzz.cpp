// Fuzz target: event scripts (`render --events FILE`). Any text gives steps or a located
// error; short scripts are played through the Viewer on the snowman at a few cells, a frame
// after each step, the way `render --events` writes them.
#include <cstddef>
#include <cstdint>
#include <variant>

#include "app/script.h"
#include "fuzz/fuzz_input.h"
#include "fuzz/small_scene.h"

namespace {

// Scripts played: at most this many steps, resized to at most this many cells, so that one
// input renders a few thousand cells at most.
constexpr std::size_t kMaxPlayedSteps = 32;
constexpr int kMaxPlayedCells = 24 * 12;

bool small_enough(const std::vector<rt::ScriptStep>& steps) {
  if (steps.size() > kMaxPlayedSteps) return false;
  for (const rt::ScriptStep& step : steps) {
    if (step.resize && step.resize->columns * step.resize->rows > kMaxPlayedCells) return false;
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto parsed = rt::parse_event_script(fuzz::as_text(data, size), "fuzz.events");
  if (const auto* e = std::get_if<rt::ParseError>(&parsed)) return fuzz::check_error(*e), 0;
  const auto& steps = std::get<std::vector<rt::ScriptStep>>(parsed);
  if (!small_enough(steps)) return 0;
  rt::ViewerSettings settings;
  settings.columns = 12;
  settings.rows = 6;
  settings.sampling.threads = 1;
  const std::string frames = rt::play_script(fuzz::snowman(), settings, steps);
  FUZZ_CHECK(frames.rfind(rt::step_marker(0, "start"), 0) == 0);
  return 0;
}
