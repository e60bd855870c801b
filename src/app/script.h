// Event scripts for `render --events FILE` and `--keys STRING`: interaction as data, played
// through the same Viewer logic as the interactive loop, a frame written after each step.
//
// Script lines (one step each; `#` comments and blank lines skipped):
//   KEY                          a key name: a, Space, Enter, Tab, Escape, Left, Ctrl+Left, F5…
//   click COL ROW                left press and release on a cell (0-based)
//   drag COL ROW COL ROW [STEPS] left press, STEPS motion events (default 8), release
//   wheel up|down COL ROW        one wheel step
//   resize COLSxROWS             the terminal changes size
// Output: before each frame a marker line "=== step N: TEXT ===" (step 0 is the start).
#pragma once

#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "app/cli.h"
#include "app/viewer.h"
#include "input/event.h"
#include "scene/line_blocks.h"
#include "scene/scene.h"
#include "scene/source_location.h"

namespace rt {

struct ScriptStep {
  std::string text;           // as written, for the marker line
  std::vector<Event> events;  // played in order, then one frame
  std::optional<Size> resize; // or a resize
};

std::variant<std::vector<ScriptStep>, ParseError> parse_event_script(std::string_view text,
                                                                     const std::string& file);
// The same for a file being read (LineBlocks over a SourceStream), a line at a time; an
// error of the reading comes back as it is.
std::variant<std::vector<ScriptStep>, ParseError> parse_event_script(LineBlocks& blocks,
                                                                     const std::string& file);
// --keys: the bytes of STRING decoded as a terminal would send them; one step per event.
std::vector<ScriptStep> key_script(std::string_view keys);

std::string step_marker(int step, const std::string& text);

// Plays the steps through a Viewer: the marker and the frame (status line included, rows
// ended by '\n') at the start and after each step; stops early when a step quits.
std::string play_script(const Scene& scene, const ViewerSettings& settings,
                        const std::vector<ScriptStep>& steps);

}  // namespace rt
