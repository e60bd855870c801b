#include "app/script.h"

#include <charconv>

#include "input/input_decoder.h"
#include "scene/token_lines.h"
#include "scene/tokenizer.h"
#include "terminal/frame_encoder.h"

namespace rt {

namespace {

struct Word {
  std::string text;
  int column;  // 1-based
};

std::optional<int> cell_number(const std::string& s) {
  int v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || v < 0 || v > 100000) return std::nullopt;
  return v;
}

MouseEvent mouse(MouseButton b, MouseAction a, int col, int row) {
  return MouseEvent{b, a, col, row, Modifiers::None};
}

}  // namespace

std::string step_marker(int step, const std::string& text) {
  return "=== step " + std::to_string(step) + ": " + text + " ===\n";
}

std::variant<std::vector<ScriptStep>, ParseError> parse_event_script(std::string_view text,
                                                                     const std::string& file) {
  LineBlocks blocks(text);
  return parse_event_script(blocks, file);
}

std::variant<std::vector<ScriptStep>, ParseError> parse_event_script(LineBlocks& blocks,
                                                                     const std::string& file) {
  std::vector<ScriptStep> steps;
  // One line at a time, each done with before the next is read.
  TokenLines lines(blocks);
  for (const TokenLine* next = lines.take(); next; lines.release(), next = lines.take()) {
    const TokenLine& line = *next;
    const int line_no = line.number;
    std::vector<Word> w;
    for (const Token& t : line.tokens) w.push_back({std::string(t.text), t.column});
    const auto error = [&](const Word& at, const std::string& msg) {
      return ParseError{{file, line_no, at.column}, msg};
    };
    // COL ROW numbers starting at word i.
    int nums[4] = {0, 0, 0, 0};
    const auto take = [&](size_t first, size_t count) -> std::optional<ParseError> {
      for (size_t k = 0; k < count; ++k) {
        const std::optional<int> v = cell_number(w[first + k].text);
        if (!v) return error(w[first + k], "'" + w[first + k].text + "' is not a cell number");
        nums[k] = *v;
      }
      return std::nullopt;
    };
    ScriptStep step;
    for (size_t k = 0; k < w.size(); ++k) step.text += (k ? " " : "") + w[k].text;
    const std::string& verb = w[0].text;
    if (verb == "click") {
      if (w.size() != 3) return error(w[0], "'click' takes COL ROW");
      if (auto e = take(1, 2)) return *e;
      step.events = {mouse(MouseButton::Left, MouseAction::Press, nums[0], nums[1]),
                     mouse(MouseButton::Left, MouseAction::Release, nums[0], nums[1])};
    } else if (verb == "drag") {
      if (w.size() != 5 && w.size() != 6)
        return error(w[0], "'drag' takes COL ROW COL ROW [STEPS]");
      if (auto e = take(1, 4)) return *e;
      int n = 8;
      if (w.size() == 6) {
        const std::optional<int> v = cell_number(w[5].text);
        if (!v || *v < 1 || *v > 1000) return error(w[5], "STEPS must be a number from 1 to 1000");
        n = *v;
      }
      step.events.push_back(mouse(MouseButton::Left, MouseAction::Press, nums[0], nums[1]));
      for (int i = 1; i <= n; ++i) {
        // Evenly spaced cells along the straight line from the start to the end.
        const int col = nums[0] + (nums[2] - nums[0]) * i / n;
        const int row = nums[1] + (nums[3] - nums[1]) * i / n;
        step.events.push_back(mouse(MouseButton::Left, MouseAction::Drag, col, row));
      }
      step.events.push_back(mouse(MouseButton::Left, MouseAction::Release, nums[2], nums[3]));
    } else if (verb == "wheel") {
      if (w.size() != 4 || (w[1].text != "up" && w[1].text != "down"))
        return error(w[0], "'wheel' takes up|down COL ROW");
      if (auto e = take(2, 2)) return *e;
      step.events = {mouse(w[1].text == "up" ? MouseButton::WheelUp : MouseButton::WheelDown,
                           MouseAction::Press, nums[0], nums[1])};
    } else if (verb == "resize") {
      if (w.size() != 2) return error(w[0], "'resize' takes COLSxROWS");
      const std::optional<Size> s = parse_size(w[1].text);
      if (!s) return error(w[1], "'" + w[1].text + "' is not COLSxROWS, e.g. 80x24");
      if (const auto why = size_too_large(*s)) return error(w[1], "'" + w[1].text + "' " + *why);
      step.resize = s;
    } else {
      if (w.size() != 1) return error(w[1], "a key step is one key name, e.g. 'Ctrl+Left'");
      const std::optional<KeyEvent> k = parse_key_name(verb);
      if (!k) return error(w[0], "unknown key or step '" + verb + "'");
      step.events = {*k};
    }
    steps.push_back(std::move(step));
  }
  if (lines.error()) return *lines.error();
  return steps;
}

std::string play_script(const Scene& scene, const ViewerSettings& settings,
                        const std::vector<ScriptStep>& steps) {
  Viewer viewer(scene, settings);
  std::string out = step_marker(0, "start") + encode_frame(viewer.frame());
  for (size_t i = 0; i < steps.size() && !viewer.quit_requested(); ++i) {
    const ScriptStep& step = steps[i];
    if (step.resize) viewer.resize(step.resize->columns, step.resize->rows);
    for (const Event& e : step.events) viewer.handle(e);
    out += step_marker(static_cast<int>(i) + 1, step.text) + encode_frame(viewer.frame());
  }
  return out;
}

std::vector<ScriptStep> key_script(std::string_view keys) {
  InputDecoder decoder;
  const Clock::time_point t0{};
  decoder.feed(keys, t0);
  decoder.timeout(t0 + 2 * kEscapeTimeout);  // a trailing ESC is the Escape key
  std::vector<ScriptStep> steps;
  for (const Event& e : decoder.take_events()) steps.push_back({event_name(e), {e}, {}});
  return steps;
}

}  // namespace rt
