#include "app/key_bindings.h"

#include <variant>

namespace rt {

bool Trigger::matches(const Event& event) const {
  if (const MouseEvent* m = std::get_if<MouseEvent>(&event))
    return kind == Kind::Wheel && m->button == wheel;
  const KeyEvent& k = std::get<KeyEvent>(event);
  if (k.key != Key::Char) return kind == Kind::Key && k.key == key;
  if (has(k.modifiers, Modifiers::Ctrl)) return kind == Kind::CtrlChar && k.codepoint == codepoint;
  if (has(k.modifiers, Modifiers::Alt)) return false;
  return kind == Kind::Char && k.codepoint == codepoint;
}

namespace {

// The triggers, as the table spells them.
constexpr Trigger named_key(Key key) { return {Trigger::Kind::Key, key, 0, MouseButton::None}; }
constexpr Trigger character(char32_t c) { return {Trigger::Kind::Char, Key::Char, c, {}}; }
constexpr Trigger ctrl(char32_t c) { return {Trigger::Kind::CtrlChar, Key::Char, c, {}}; }
constexpr Trigger wheel(MouseButton b) { return {Trigger::Kind::Wheel, Key::Char, 0, b}; }

}  // namespace

const std::vector<Control>& controls() {
  using A = Action;
  using MB = MouseButton;
  static const std::vector<Control> rows = {
      {.keys = "arrows, h j k l",
       .help = "orbit the camera around its target",
       .doc_keys = "arrows, `h` `j` `k` `l`",
       .doc = "orbit the camera around its target (5° a step)",
       .bindings = {{named_key(Key::Left), A::Orbit, 0, -1},
                    {named_key(Key::Right), A::Orbit, 0, 1},
                    {named_key(Key::Up), A::Orbit, 1, 1},
                    {named_key(Key::Down), A::Orbit, 1, -1},
                    {character(U'h'), A::Orbit, 0, -1},
                    {character(U'l'), A::Orbit, 0, 1},
                    {character(U'k'), A::Orbit, 1, 1},
                    {character(U'j'), A::Orbit, 1, -1}}},
      {.keys = "w s",
       .help = "dolly in, out",
       .doc_keys = "`w` `s`",
       .doc = "dolly in, out (10%)",
       .bindings = {{character(U'w'), A::Dolly, 0, 1}, {character(U's'), A::Dolly, 0, -1}}},
      {.keys = "a d PgUp PgDn",
       .help = "pan left, right, up, down",
       .doc_keys = "`a` `d`, `PageUp` `PageDown`",
       .doc = "pan left, right, up, down (5% of the distance to the target)",
       .bindings = {{character(U'a'), A::Pan, 0, -1},
                    {character(U'd'), A::Pan, 0, 1},
                    {named_key(Key::PageUp), A::Pan, 1, 1},
                    {named_key(Key::PageDown), A::Pan, 1, -1}}},
      {.keys = "+ = -  wheel",
       .help = "zoom in, in, out",
       .doc_keys = "`+` (or `=`) `-`, mouse wheel",
       .doc = "zoom in, out: the field of view (or, with a `window`, the distance `d`)",
       .bindings = {{character(U'+'), A::Zoom, 0, 1},
                    {character(U'='), A::Zoom, 0, 1},
                    {character(U'-'), A::Zoom, 0, -1},
                    {wheel(MB::WheelUp), A::WheelZoom, 0, 1},
                    {wheel(MB::WheelDown), A::WheelZoom, 0, -1}}},
      {.keys = "r",
       .help = "reset the camera",
       .doc_keys = "`r`",
       .doc = "reset the scene's camera",
       .bindings = {{character(U'r'), A::ResetCamera}}},
      {.keys = "click",
       .help = "select the part under the mouse; again: its group",
       .doc_keys = "left click",
       .doc = "pick: the ray through the clicked cell (the window formula) selects the part hit; "
              "a second click on it selects its group (nose → snowman), and so on up",
       .bindings = {}},  // a gesture, in Viewer::handle_mouse
      {.keys = "g",
       .help = "select the group of the selection",
       .doc_keys = "`g`",
       .doc = "select the group of the selection",
       .bindings = {{character(U'g'), A::SelectParent}}},
      {.keys = "Tab  Shift+Tab",
       .help = "select the next, previous object",
       .doc_keys = "`Tab`, `Shift+Tab`",
       .doc = "select the next, previous object",
       .bindings = {{named_key(Key::Tab), A::CycleSelection, 0, 1},
                    {named_key(Key::BackTab), A::CycleSelection, 0, -1}}},
      {.keys = "Esc  click sky",
       .help = "clear the selection",
       .doc_keys = "`Esc`, click on the background",
       .doc = "clear the selection (`Esc` also closes the help and the explanation)",
       .bindings = {{named_key(Key::Escape), A::Escape}}},
      {.keys = "drag",
       .help = "turn the selection (arcball); without one, orbit",
       .doc_keys = "drag",
       .doc = "with a selection: turn it about its centre with an arcball quaternion; "
              "without one: orbit the camera",
       .bindings = {}},  // a gesture, in Viewer::handle_mouse
      {.keys = "x y z   X Y Z",
       .help = "turn the selection 15 deg about the world x y z (X: back)",
       .doc_keys = "`x` `y` `z` / `X` `Y` `Z`",
       .doc = "turn the selection 15° about the world x, y, z axis / back",
       .bindings = {{character(U'x'), A::TurnWorld, 0, 1},
                    {character(U'y'), A::TurnWorld, 1, 1},
                    {character(U'z'), A::TurnWorld, 2, 1},
                    {character(U'X'), A::TurnWorld, 0, -1},
                    {character(U'Y'), A::TurnWorld, 1, -1},
                    {character(U'Z'), A::TurnWorld, 2, -1}}},
      {.keys = "1 2 3   ! @ #",
       .help = "turn the selection 15 deg about its own x y z (!: back)",
       .doc_keys = "`1` `2` `3` / `!` `@` `#`",
       .doc = "turn the selection 15° about its own (local) x, y, z axis / back",
       .bindings = {{character(U'1'), A::TurnLocal, 0, 1},
                    {character(U'2'), A::TurnLocal, 1, 1},
                    {character(U'3'), A::TurnLocal, 2, 1},
                    {character(U'!'), A::TurnLocal, 0, -1},
                    {character(U'@'), A::TurnLocal, 1, -1},
                    {character(U'#'), A::TurnLocal, 2, -1}}},
      {.keys = "o",
       .help = "shadows on, off",
       .doc_keys = "`o`",
       .doc = "shadows on, off",
       .bindings = {{character(U'o'), A::ToggleShadows}}},
      {.keys = "c",
       .help = "colour mode: mono, 16, 256, truecolor",
       .doc_keys = "`c`",
       .doc = "colour mode: mono, 16, 256, truecolor",
       .bindings = {{character(U'c'), A::NextColorMode}}},
      {.keys = "e",
       .help = "cells: glyphs, blocks, quadrants, sextants",
       .doc_keys = "`e`",
       .doc = "cells: glyphs, blocks, quadrants, sextants",
       .bindings = {{character(U'e'), A::NextCells}}},
      {.keys = "v",
       .help = "view: shaded normal depth object shadow cost outside",
       .doc_keys = "`v`",
       .doc = "the next view: shaded, normal, depth, object, shadow, cost, outside "
              "(see *Debug views*); camera moves in the outside view turn its own camera",
       .bindings = {{character(U'v'), A::NextView}}},
      {.keys = "i",
       .help = "explain the clicked cell (arrows scroll, i Esc close)",
       .doc_keys = "`i`",
       .doc = "explain the cell of the last click (else the selection's centre, else the "
              "centre cell) as `rayterm explain` does, in an overlay: arrows, `PageUp` "
              "`PageDown`, `Home` `End` and the wheel scroll it; `i` or `Esc` closes it",
       .bindings = {{character(U'i'), A::ToggleExplain}}},
      {.keys = "f",
       .help = "frame statistics; colour and aspect, and their source",
       .doc_keys = "`f`",
       .doc = "frame statistics in the status line: render ms, rays, bytes sent; then the "
              "colour mode and cell aspect in use, each with where it came from (option, "
              "environment, terminal, default)",
       .bindings = {{character(U'f'), A::ToggleStats}}},
      {.keys = "Ctrl+L",
       .help = "redraw the whole screen",
       .doc_keys = "`Ctrl+L`",
       .doc = "repaint the whole screen",
       .bindings = {{ctrl(U'l'), A::Repaint}}},
      {.keys = "?",
       .help = "this help",
       .doc_keys = "`?`",
       .doc = "this help as an overlay",
       .bindings = {{character(U'?'), A::ToggleHelp}}},
      {.keys = "q",
       .help = "quit",
       .doc_keys = "`q`, `Ctrl+C`",
       .doc = "quit; `Ctrl+Z` suspends (the terminal is restored; `fg` redraws)",
       .beside = true,
       .bindings = {{character(U'q'), A::Quit}, {ctrl(U'c'), A::Quit}, {ctrl(U'z'), A::Suspend}}},
  };
  return rows;
}

const Binding* find_binding(const Event& event) {
  for (const Control& c : controls())
    for (const Binding& b : c.bindings)
      if (b.trigger.matches(event)) return &b;
  return nullptr;
}

namespace {

// The overlay's columns: the text starts in column 18 of a line, and a row beside the one
// above starts in column 36, its text two spaces after its keys.
constexpr std::size_t kHelpColumn = 18;
constexpr std::size_t kBesideColumn = 36;

void pad_to(std::string& s, std::size_t column) {
  if (s.size() < column) s.append(column - s.size(), ' ');
}

}  // namespace

const std::vector<std::string>& control_help() {
  static const std::vector<std::string> lines = [] {
    std::vector<std::string> out;
    for (const Control& c : controls()) {
      if (c.beside && !out.empty()) {
        std::string& line = out.back();
        pad_to(line, kBesideColumn);
        line.append(c.keys).append("  ").append(c.help);
        continue;
      }
      std::string line(c.keys);
      pad_to(line, kHelpColumn);
      out.push_back(line.append(c.help));
    }
    return out;
  }();
  return lines;
}

std::string readme_key_table() {
  std::string out = "| keys | what they do |\n|---|---|\n";
  for (const Control& c : controls())
    out.append("| ").append(c.doc_keys).append(" | ").append(c.doc).append(" |\n");
  return out;
}

}  // namespace rt
