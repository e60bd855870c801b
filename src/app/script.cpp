#include "app/script.h"

#include <charconv>

#include "app/checked_file.h"
#include "input/input_decoder.h"
#include "scene/token_lines.h"
#include "scene/tokenizer.h"
#include "terminal/frame_encoder.h"
#include "scene/quote.h"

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
  const auto keep = [&](ScriptStep&& step) {
    steps.push_back(std::move(step));
    return true;
  };
  if (std::optional<ParseError> e = for_each_script_step(blocks, file, keep)) return *e;
  return steps;
}

std::variant<std::vector<ScriptStep>, ParseError> read_event_script(SourceStream& in,
                                                                    const std::string& file) {
  const auto check = [&](LineBlocks& blocks) {
    return for_each_script_step(blocks, file, [](ScriptStep&&) { return true; });
  };
  if (std::optional<ParseError> e = check_then_rewind(in, file, check)) return *e;
  LineBlocks blocks(in);
  return parse_event_script(blocks, file);
}

std::optional<ParseError> for_each_script_step(LineBlocks& blocks, const std::string& file,
                                               const std::function<bool(ScriptStep&&)>& each) {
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
        if (!v)
          return error(w[first + k], quoted_word(w[first + k].text) + " is not a cell number");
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
      step.drag = DragStroke{nums[0], nums[1], nums[2], nums[3], n};
    } else if (verb == "wheel") {
      if (w.size() != 4 || (w[1].text != "up" && w[1].text != "down"))
        return error(w[0], "'wheel' takes up|down COL ROW");
      if (auto e = take(2, 2)) return *e;
      step.events = {mouse(w[1].text == "up" ? MouseButton::WheelUp : MouseButton::WheelDown,
                           MouseAction::Press, nums[0], nums[1])};
    } else if (verb == "resize") {
      if (w.size() != 2) return error(w[0], "'resize' takes COLSxROWS");
      const std::optional<Size> s = parse_size(w[1].text);
      if (!s) return error(w[1], quoted_word(w[1].text) + " is not COLSxROWS, e.g. 80x24");
      if (const auto why = size_too_large(*s))
        return error(w[1], quoted_word(w[1].text) + " " + *why);
      step.resize = s;
    } else {
      if (w.size() != 1) return error(w[1], "a key step is one key name, e.g. 'Ctrl+Left'");
      const std::optional<KeyEvent> k = parse_key_name(verb);
      if (!k) return error(w[0], "unknown key or step " + quoted_word(verb));
      step.events = {*k};
    }
    if (!each(std::move(step))) return std::nullopt;
  }
  return lines.error();
}

std::size_t step_event_count(const ScriptStep& step) {
  // A drag: the press, its motion events, the release.
  const std::size_t drag = step.drag ? static_cast<std::size_t>(step.drag->steps) + 2 : 0;
  return step.events.size() + drag;
}

Event step_event(const ScriptStep& step, std::size_t k) {
  if (k < step.events.size()) return step.events[k];
  const DragStroke& d = *step.drag;
  const int i = static_cast<int>(k - step.events.size());  // 0: the press
  if (i == 0) return mouse(MouseButton::Left, MouseAction::Press, d.from_col, d.from_row);
  if (i > d.steps) return mouse(MouseButton::Left, MouseAction::Release, d.to_col, d.to_row);
  // Evenly spaced cells along the straight line from the start to the end.
  const int col = d.from_col + (d.to_col - d.from_col) * i / d.steps;
  const int row = d.from_row + (d.to_row - d.from_row) * i / d.steps;
  return mouse(MouseButton::Left, MouseAction::Drag, col, row);
}

namespace {

// A script being played: the marker and the frame at the start and after each step, appended
// to the output as each is made.
class ScriptPlayer {
 public:
  ScriptPlayer(const Scene& scene, const ViewerSettings& settings, std::string& out)
      : viewer_(scene, settings), out_(out) {
    out_ += step_marker(0, "start") + encode_frame(viewer_.frame());
  }
  bool quit() const { return viewer_.quit_requested(); }
  void play(const ScriptStep& step) {
    if (step.resize) viewer_.resize(step.resize->columns, step.resize->rows);
    for (std::size_t k = 0; k < step_event_count(step); ++k) viewer_.handle(step_event(step, k));
    out_ += step_marker(++played_, step.text) + encode_frame(viewer_.frame());
  }

 private:
  Viewer viewer_;
  std::string& out_;
  int played_ = 0;  // a step a line: below kMaxLines
};

}  // namespace

std::string play_script(const Scene& scene, const ViewerSettings& settings,
                        const std::vector<ScriptStep>& steps) {
  std::string out;
  ScriptPlayer player(scene, settings, out);
  for (size_t i = 0; i < steps.size() && !player.quit(); ++i) player.play(steps[i]);
  return out;
}

std::optional<ParseError> play_script_file(const Scene& scene, const ViewerSettings& settings,
                                           SourceStream& in, const std::string& file,
                                           const std::function<bool(std::string_view)>& write) {
  // First the check: the same parser, so the same first error, and no step kept.
  const auto check = [&](LineBlocks& blocks) {
    return for_each_script_step(blocks, file, [](ScriptStep&&) { return true; });
  };
  if (std::optional<ParseError> e = check_then_rewind(in, file, check)) return e;
  // Then the playing, as the file is read again: the frames handed on a piece at a time.
  std::string out;
  ScriptPlayer player(scene, settings, out);
  PieceWriter pieces(out, kScriptOutputBytes, write);
  LineBlocks blocks(in);
  const std::optional<ParseError> e = for_each_script_step(blocks, file, [&](ScriptStep&& step) {
    if (player.quit()) return false;
    player.play(step);
    return pieces.step();
  });
  if (e) return e;
  pieces.flush();
  return std::nullopt;
}

std::vector<ScriptStep> key_script(std::string_view keys) {
  InputDecoder decoder;
  const Clock::time_point t0{};
  decoder.feed(keys, t0);
  decoder.timeout(t0 + 2 * kEscapeTimeout);  // a trailing ESC is the Escape key
  std::vector<ScriptStep> steps;
  for (const Event& e : decoder.take_events()) steps.push_back({event_name(e), {e}, {}, {}});
  return steps;
}

}  // namespace rt
