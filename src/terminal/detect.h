// Which colour mode a terminal understands, from its environment. The caller reads the
// variables (library code touches no environment); an explicit --color wins over all this.
//
// Rules, first match wins:
//   1. stdout is not a terminal             -> Mono (plain ASCII: snapshot files stay diffable)
//   2. NO_COLOR set and not empty           -> Mono (https://no-color.org: the glyph ramp only)
//   3. TERM is "dumb"                       -> Mono (it interprets no escape sequences)
//   4. COLORTERM is "truecolor" or "24bit"  -> Truecolor
//   5. TERM unset or empty                  -> Mono
//   6. TERM ends in "-direct"               -> Truecolor (terminfo's 24-bit entries)
//   7. TERM ends in "-256color"             -> Ansi256
//   8. otherwise                            -> Ansi16
#pragma once

#include <optional>
#include <string>

#include "terminal/palette.h"

namespace rt {

struct Environment {
  std::optional<std::string> colorterm;  // COLORTERM
  std::optional<std::string> term;       // TERM
  std::optional<std::string> no_color;   // NO_COLOR
  bool is_tty = false;                   // stdout is a terminal
};

ColorMode detect_color_mode(const Environment& env);

}  // namespace rt
