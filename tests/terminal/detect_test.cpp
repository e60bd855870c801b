// The colour-mode detection rules (terminal/detect.h) as a table of environments.
#include "terminal/detect.h"

#include <optional>
#include <string>
#include <vector>

#include "harness/test.h"

namespace {

using rt::ColorMode;
using Var = std::optional<std::string>;
const Var unset = std::nullopt;

struct Case {
  Var colorterm;
  Var term;
  Var no_color;
  bool is_tty;
  ColorMode expected;
};

}  // namespace

TEST(Detect, EnvironmentTable) {
  const std::vector<Case> cases = {
      // COLORTERM      TERM                NO_COLOR  tty    mode
      {"truecolor", "xterm-256color", unset, true, ColorMode::Truecolor},
      {"24bit", "xterm", unset, true, ColorMode::Truecolor},
      {"truecolor", unset, unset, true, ColorMode::Truecolor},
      {unset, "xterm-256color", unset, true, ColorMode::Ansi256},
      {unset, "tmux-256color", unset, true, ColorMode::Ansi256},
      {unset, "screen-256color", unset, true, ColorMode::Ansi256},
      {unset, "xterm-direct", unset, true, ColorMode::Truecolor},
      {unset, "xterm", unset, true, ColorMode::Ansi16},
      {unset, "linux", unset, true, ColorMode::Ansi16},
      {unset, "vt100", unset, true, ColorMode::Ansi16},
      {"yes", "xterm", unset, true, ColorMode::Ansi16},  // COLORTERM other than the two
      {unset, "dumb", unset, true, ColorMode::Mono},
      {"truecolor", "dumb", unset, true, ColorMode::Mono},  // dumb reads no escapes at all
      {unset, "", unset, true, ColorMode::Mono},
      {unset, unset, unset, true, ColorMode::Mono},
      {"truecolor", "xterm-256color", "1", true, ColorMode::Mono},
      {unset, "xterm", "yes", true, ColorMode::Mono},
      {"truecolor", "xterm-256color", "", true, ColorMode::Truecolor},  // empty: not set
      {"truecolor", "xterm-256color", unset, false, ColorMode::Mono},   // not a terminal
      {unset, "xterm-256color", unset, false, ColorMode::Mono},
  };
  for (const Case& c : cases) {
    const rt::Environment env{c.colorterm, c.term, c.no_color, c.is_tty};
    const ColorMode got = rt::detect_color_mode(env);
    if (got != c.expected) {
      CHECK_EQ(std::string(rt::to_string(got)) + " for COLORTERM=" + c.colorterm.value_or("-") +
                   " TERM=" + c.term.value_or("-") + " NO_COLOR=" + c.no_color.value_or("-") +
                   (c.is_tty ? " tty" : " pipe"),
               std::string(rt::to_string(c.expected)));
    }
  }
}
