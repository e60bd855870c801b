// How the viewer picks the cell aspect and the colour mode, and where each came from. Pure:
// the caller gathers the options, the environment and the terminal's replies.
//
// Cell aspect (a cell's height over its width), first match wins:
//   1. --cell-aspect A                          -> A                    (option)
//   2. the cell's pixel size, from TIOCGWINSZ   -> height / width       (terminal)
//      or the reply to CSI 16 t, when plausible
//   3. otherwise                                -> 2.0                  (default)
//
// Colour mode, first match wins:
//   1. --color MODE                             -> MODE                 (option)
//   2. detect_color_mode (terminal/detect.h) gives Truecolor, or says there is no colour
//      to be had (not a terminal, NO_COLOR, TERM=dumb)       -> that    (environment)
//   3. the terminal's XTGETTCAP reply has RGB or Tc          -> Truecolor (terminal)
//   4. otherwise                                -> detect_color_mode's  (environment)
// The reply matters because ssh forwards TERM but not COLORTERM: a truecolor terminal over
// ssh says xterm-256color and would otherwise get 256 colours.
#pragma once

#include <optional>
#include <string_view>

#include "input/terminal_reply.h"
#include "terminal/detect.h"
#include "terminal/palette.h"

namespace rt {

enum class SettingSource { Option, Environment, Terminal, Default };

// "option", "environment", "terminal", "default".
std::string_view source_name(SettingSource source);

// The aspect before the terminal says anything, and the range a reported one must be in to
// be believed (a real cell is about 1.2 to 3 times as high as wide).
inline constexpr double kDefaultCellAspect = 2.0;
inline constexpr double kMinCellAspect = 0.25, kMaxCellAspect = 8.0;

// height / width of a reported cell; nullopt outside [kMinCellAspect, kMaxCellAspect].
std::optional<double> aspect_of_cell(CellPixels cell);

struct DisplayInputs {
  std::optional<double> cell_aspect;  // --cell-aspect A; none: auto
  std::optional<ColorMode> color;     // --color MODE; none: auto
  Environment environment;
  TerminalAnswers answers;  // the pixel size from TIOCGWINSZ goes in `cell` too
};

struct DisplayChoice {
  double cell_aspect = kDefaultCellAspect;
  SettingSource aspect_source = SettingSource::Default;
  ColorMode color = ColorMode::Mono;
  SettingSource color_source = SettingSource::Environment;
};

DisplayChoice choose_display(const DisplayInputs& inputs);

}  // namespace rt
