// The viewer's controls as one table: which keys and mouse gestures do what, and the text
// that the `?` overlay and the README's key table show for them.
//
// Viewer::handle looks an event up with find_binding and carries out its Action;
// control_help() writes the overlay from the same rows, and a test checks README.md's
// "| keys | what they do |" table against readme_key_table(). A new key binding is one
// Binding in a row of controls() (and, for a new kind of deed, an Action and its case in
// Viewer::perform).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "input/event.h"

namespace rt {

// What a binding does; Viewer::perform carries it out. `axis` and `step` of the Binding
// say which way, as noted.
enum class Action {
  Orbit,           // axis 0: yaw, step +1 to the right; axis 1: pitch, +1 up
  Dolly,           // step +1 in (closer), -1 out
  Pan,             // axis 0: step +1 to the right; axis 1: +1 up
  Zoom,            // step +1 in, -1 out
  WheelZoom,       // as Zoom, and the picture is redrawn even when the zoom is at its limit
  ResetCamera,     // the scene's own camera
  SelectParent,    // the group of the selection
  CycleSelection,  // step +1 the next object, -1 the previous
  Escape,          // closes the help or the explanation if shown, else clears the selection
  TurnWorld,       // the selection about the world axis `axis` (0 x, 1 y, 2 z), step +1 or -1
  TurnLocal,       // the same about the selection's own axis
  ToggleShadows,
  NextColorMode,  // mono, 16, 256, truecolor
  NextCells,      // glyphs, blocks, quadrants, sextants
  NextView,       // shaded, normal, depth, object, shadow, cost, outside
  ToggleStats,    // the frame statistics in the status line
  ToggleHelp,     // the `?` overlay
  ToggleExplain,  // the `i` overlay: the explained cell, scrollable
  Repaint,        // the whole screen, for a garbled terminal
  Quit,
  Suspend,
};

// What sets a binding off. The rule, as the viewer has always read keys: a named key
// matches whatever modifiers come with it; a character matches when neither Ctrl nor Alt is
// held (Shift is in the character itself: `X`, `!`); Ctrl with a character matches only a
// CtrlChar trigger, with or without Alt; a wheel trigger matches any report of that wheel.
struct Trigger {
  enum class Kind { Key, Char, CtrlChar, Wheel };
  Kind kind = Kind::Char;
  Key key = Key::Char;                    // Kind::Key
  char32_t codepoint = 0;                 // Kind::Char and Kind::CtrlChar
  MouseButton wheel = MouseButton::None;  // Kind::Wheel

  bool matches(const Event& event) const;
};

struct Binding {
  Trigger trigger;
  Action action = Action::Quit;
  int axis = 0;
  int step = 0;
};

// One row of the help: one line of the overlay (or a part of one) and one row of the
// README's table, with the bindings it describes. The overlay is ASCII and fits 80 columns,
// so it has its own short text; the README's may say more, in Markdown.
struct Control {
  std::string_view keys;          // the overlay's key column
  std::string_view help;          // the overlay's text
  std::string_view doc_keys;      // the README's key column
  std::string_view doc;           // the README's text
  bool beside = false;            // on the overlay, after the text of the row above
  std::vector<Binding> bindings;  // none: a mouse gesture that Viewer handles itself
};

const std::vector<Control>& controls();

// The binding that `event` sets off, or nullptr. Each event sets off at most one.
const Binding* find_binding(const Event& event);

// The `?` overlay's lines, without the frame around them.
const std::vector<std::string>& control_help();

// The README's table of controls, header included, one row per Control, each line ending
// in '\n'.
std::string readme_key_table();

}  // namespace rt
