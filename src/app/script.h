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

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "app/cli.h"
#include "app/viewer.h"
#include "input/event.h"
#include "scene/line_blocks.h"
#include "scene/scene.h"
#include "scene/source_file.h"
#include "scene/source_location.h"

namespace rt {

// A drag as written: a left press at the start, `steps` motion events at evenly spaced cells
// along the straight line to the end, a release there. Its events are made as it plays
// (step_event), not stored: a step stays small whatever its STEPS.
struct DragStroke {
  int from_col = 0;
  int from_row = 0;
  int to_col = 0;
  int to_row = 0;
  int steps = 8;
};

struct ScriptStep {
  std::string text;                // as written, for the marker line
  std::vector<Event> events;       // played in order, then one frame
  std::optional<Size> resize;      // or a resize
  std::optional<DragStroke> drag;  // or a drag, played after `events`
};

// How many events `step` plays (its events, then its drag's), and the k-th of them, for
// k < step_event_count(step).
std::size_t step_event_count(const ScriptStep& step);
Event step_event(const ScriptStep& step, std::size_t k);

std::variant<std::vector<ScriptStep>, ParseError> parse_event_script(std::string_view text,
                                                                     const std::string& file);
// The same for a file being read (LineBlocks over a SourceStream), a line at a time; an
// error of the reading comes back as it is.
std::variant<std::vector<ScriptStep>, ParseError> parse_event_script(LineBlocks& blocks,
                                                                     const std::string& file);
// The same, each step handed to `each` as it is read and none stored; the first error stops
// the reading and comes back, and so does `each` returning false (then nullopt).
std::optional<ParseError> for_each_script_step(LineBlocks& blocks, const std::string& file,
                                               const std::function<bool(ScriptStep&&)>& each);
// The steps of a script file being read, checked whole first (app/checked_file.h), so that
// a script refused at its end stores none of its steps.
std::variant<std::vector<ScriptStep>, ParseError> read_event_script(SourceStream& in,
                                                                    const std::string& file);
// --keys: the bytes of STRING decoded as a terminal would send them; one step per event.
std::vector<ScriptStep> key_script(std::string_view keys);

std::string step_marker(int step, const std::string& text);

// Plays the steps through a Viewer: the marker and the frame (status line included, rows
// ended by '\n') at the start and after each step; stops early when a step quits.
std::string play_script(const Scene& scene, const ViewerSettings& settings,
                        const std::vector<ScriptStep>& steps);

// How much of the frames `play_script_file` gathers before it hands them on (a frame larger
// than that goes in one piece).
inline constexpr std::size_t kScriptOutputBytes = std::size_t{64} << 10;  // 64 KiB

// `render --events FILE` over the file being read, in bounded memory: the script is checked
// whole first, storing nothing and playing nothing, so that a bad script gives its error
// alone; then it is read again (app/checked_file.h) and each step played as it is read, the
// bytes of play_script handed to `write` in pieces of about kScriptOutputBytes. `write`
// returns false to stop (it could not write). The error of the check or of the reading comes
// back; nullopt otherwise.
std::optional<ParseError> play_script_file(const Scene& scene, const ViewerSettings& settings,
                                           SourceStream& in, const std::string& file,
                                           const std::function<bool(std::string_view)>& write);

}  // namespace rt
