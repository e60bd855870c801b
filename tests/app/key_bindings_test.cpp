// The table of controls: every binding reaches Viewer::handle and does something you can
// see, the `?` overlay is the one the viewer has always shown, and README.md's key table is
// the one the table writes.
#include "app/key_bindings.h"

#include <fstream>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "app/default_scene.h"
#include "app/viewer.h"
#include "harness/test.h"
#include "scene/parser.h"

namespace {

// The event that a trigger stands for, as the decoder would report it.
rt::Event event_for(const rt::Trigger& t) {
  switch (t.kind) {
    case rt::Trigger::Kind::Key:
      return rt::key_event(t.key);
    case rt::Trigger::Kind::Char:
      return rt::char_event(t.codepoint);
    case rt::Trigger::Kind::CtrlChar:
      return rt::char_event(t.codepoint, rt::Modifiers::Ctrl);
    case rt::Trigger::Kind::Wheel:
      break;
  }
  return rt::MouseEvent{t.wheel, rt::MouseAction::Press, 3, 3, rt::Modifiers::None};
}

// A viewer with something selected that has a group above it (the hat of the snowman) and
// a camera moved off the scene's own, so that every control has something to change.
rt::Viewer prepared_viewer() {
  auto parsed = rt::parse_scene(rt::kDefaultSceneText, rt::kDefaultSceneName);
  REQUIRE(std::holds_alternative<rt::Scene>(parsed));
  rt::ViewerSettings s;
  s.columns = 60;
  s.rows = 20;
  rt::Viewer v(std::get<rt::Scene>(std::move(parsed)), s);
  v.select(v.scene().find("snowman/hat"));
  REQUIRE(v.selection() >= 0);
  v.handle(rt::key_event(rt::Key::Left));
  v.frame();
  return v;
}

bool same_cells(const rt::CellGrid& a, const rt::CellGrid& b) {
  if (a.cols != b.cols || a.rows != b.rows) return false;
  for (int row = 0; row < a.rows; ++row)
    for (int col = 0; col < a.cols; ++col)
      if (!(a.at(col, row) == b.at(col, row))) return false;
  return true;
}

std::string readme_text() {
  std::ifstream in(RAYTERM_README);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The README's table that starts with `header`, up to the first line that is not a row.
std::string readme_table(const std::string& readme, const std::string& header) {
  const size_t start = readme.find("\n" + header + "\n");
  if (start == std::string::npos) return "";
  std::istringstream lines(readme.substr(start + 1));
  std::string line, table;
  while (std::getline(lines, line) && !line.empty() && line[0] == '|') table += line + "\n";
  return table;
}

}  // namespace

TEST(KeyBindings, EveryBindingReachesHandleAndShows) {
  for (const rt::Control& c : rt::controls()) {
    for (const rt::Binding& b : c.bindings) {
      const rt::Event e = event_for(b.trigger);
      TEST_CONTEXT(rt::event_name(e) << " (" << std::string(c.keys) << ")");
      // The lookup finds this very binding: no row above takes its event.
      CHECK(rt::find_binding(e) == &b);
      rt::Viewer v = prepared_viewer();
      const rt::CellGrid before = v.frame();
      const rt::Mat4 turned_from = v.scene().world_from_node(v.selection()).matrix();
      v.handle(e);
      const bool requested = v.quit_requested() || v.suspend_requested() || v.repaint_requested();
      // A turn about the hat's own axis of symmetry changes its transform, not its look.
      const bool turned =
          v.selection() >= 0 && !(v.scene().world_from_node(v.selection()).matrix() == turned_from);
      const bool shows = v.dirty() && (turned || !same_cells(before, v.frame()));
      CHECK(requested || shows);
    }
  }
}

TEST(KeyBindings, ModifiersAsTheViewerReadsThem) {
  using rt::Modifiers;
  // A named key matches whatever the modifiers; a character needs neither Ctrl nor Alt.
  CHECK(rt::find_binding(rt::key_event(rt::Key::Left, Modifiers::Ctrl)) != nullptr);
  CHECK(rt::find_binding(rt::char_event(U'X', Modifiers::Shift)) != nullptr);
  CHECK(rt::find_binding(rt::char_event(U'q', Modifiers::Alt)) == nullptr);
  // Ctrl with a character is a binding of its own, with or without Alt.
  const rt::Binding* quit =
      rt::find_binding(rt::char_event(U'c', Modifiers::Ctrl | Modifiers::Alt));
  REQUIRE(quit != nullptr);
  CHECK(quit->action == rt::Action::Quit);
  CHECK(rt::find_binding(rt::char_event(U'q', Modifiers::Ctrl)) == nullptr);
  CHECK(rt::find_binding(rt::char_event(U'C', Modifiers::Ctrl)) == nullptr);
  // Unbound keys and mouse buttons other than the wheel.
  CHECK(rt::find_binding(rt::key_event(rt::Key::F7)) == nullptr);
  CHECK(rt::find_binding(rt::char_event(U'u')) == nullptr);
  CHECK(rt::find_binding(rt::MouseEvent{rt::MouseButton::Left, rt::MouseAction::Press, 1, 1,
                                        Modifiers::None}) == nullptr);
}

// The overlay exactly as the viewer showed it before the table existed, with the `v` and
// `i` rows since (the goldens and scripted frames show it too).
TEST(KeyBindings, OverlayLines) {
  const std::vector<std::string> expected = {
      "arrows, h j k l   orbit the camera around its target",
      "w s               dolly in, out",
      "a d PgUp PgDn     pan left, right, up, down",
      "+ = -  wheel      zoom in, in, out",
      "r                 reset the camera",
      "click             select the part under the mouse; again: its group",
      "g                 select the group of the selection",
      "Tab  Shift+Tab    select the next, previous object",
      "Esc  click sky    clear the selection",
      "drag              turn the selection (arcball); without one, orbit",
      "x y z   X Y Z     turn the selection 15 deg about the world x y z (X: back)",
      "1 2 3   ! @ #     turn the selection 15 deg about its own x y z (!: back)",
      "o                 shadows on, off",
      "c                 colour mode: mono, 16, 256, truecolor",
      "e                 cells: glyphs, blocks, quadrants, sextants",
      "v                 view: shaded normal depth object shadow cost outside",
      "i                 explain the clicked cell (arrows scroll, i Esc close)",
      "f                 frame statistics; colour and aspect, and their source",
      "Ctrl+L            redraw the whole screen",
      "?                 this help         q  quit",
  };
  const std::vector<std::string>& lines = rt::control_help();
  CHECK_EQ(lines.size(), expected.size());
  for (size_t i = 0; i < lines.size() && i < expected.size(); ++i) CHECK_EQ(lines[i], expected[i]);
}

TEST(KeyBindings, ReadmeTableIsTheTable) {
  const std::string table = readme_table(readme_text(), "| keys | what they do |");
  REQUIRE(!table.empty());
  CHECK_EQ(table, rt::readme_key_table());
}
