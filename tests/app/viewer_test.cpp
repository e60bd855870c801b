// The viewer's logic without a terminal: picking every part and group of the snowman,
// drift-free arcball and key rotations, reversible camera moves, no render when nothing
// changed, and the `i` overlay (the text of `rayterm explain` for the cell, scrolled).
#include "app/viewer.h"

#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "app/default_scene.h"
#include "app/explain.h"
#include "harness/test.h"
#include "scene/parser.h"
#include "test_scenes.h"

namespace {

constexpr int kCols = 160, kRows = 50;

using test_scenes::snowman;

rt::Viewer make_viewer() {
  rt::ViewerSettings s;
  s.columns = kCols;
  s.rows = kRows;
  return rt::Viewer(snowman(), s);
}

rt::MouseEvent mouse(rt::MouseButton b, rt::MouseAction a, int col, int row) {
  return {b, a, col, row, rt::Modifiers::None};
}

void click(rt::Viewer& v, int col, int row) {
  v.handle(mouse(rt::MouseButton::Left, rt::MouseAction::Press, col, row));
  v.handle(mouse(rt::MouseButton::Left, rt::MouseAction::Release, col, row));
}

// A cell of the picture whose centre ray hits `path` first (the viewer's own window).
bool find_cell(const rt::Viewer& v, const std::string& path, int& col, int& row) {
  const rt::Scene& s = v.scene();
  const int node = s.find(path);
  const rt::Camera cam(s.camera);
  rt::RenderSettings rs;
  rs.columns = kCols;
  rs.rows = kRows - 1;
  const rt::Window win = rt::render_window(cam, rs);
  for (row = 0; row < kRows - 1; ++row)
    for (col = 0; col < kCols; ++col) {
      const auto hit = s.intersect(cam.ray_through(win, col, row), {1e-9, 1e300});
      if (hit && hit->node == node) return true;
    }
  return false;
}

double max_matrix_difference(const rt::Mat4& a, const rt::Mat4& b) {
  double d = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) d = std::fmax(d, std::fabs(a.m[i][j] - b.m[i][j]));
  return d;
}

}  // namespace

TEST(Viewer, PickEveryPartThenItsGroups) {
  const std::string parts[] = {"snowman/body",      "snowman/belly",     "snowman/head",
                               "snowman/left-eye",  "snowman/right-eye", "snowman/nose",
                               "snowman/hat/brim",  "snowman/hat/crown", "ground"};
  for (const std::string& part : parts) {
    TEST_CONTEXT("part " << part);
    rt::Viewer v = make_viewer();
    int col = 0, row = 0;
    const bool shown = find_cell(v, part, col, row);
    CHECK(shown);
    if (!shown) continue;
    click(v, col, row);
    CHECK_EQ(v.scene().path_name(v.selection()), part);
    REQUIRE(v.pick_info().has_value());
    CHECK(v.status_line().find(part) == 0);
    CHECK(v.status_line().find("t=") != std::string::npos);
    // A second click selects the group the part belongs to, and so on up to the top.
    const int parent = v.scene().nodes[static_cast<size_t>(v.selection())].parent;
    click(v, col, row);
    CHECK_EQ(v.selection(), parent >= 0 ? parent : v.scene().find(part));
  }
}

TEST(Viewer, NoseThenSnowmanAndClearing) {
  rt::Viewer v = make_viewer();
  int col = 0, row = 0;
  REQUIRE(find_cell(v, "snowman/nose", col, row));
  click(v, col, row);
  CHECK_EQ(v.scene().path_name(v.selection()), std::string("snowman/nose"));
  v.handle(rt::char_event(U'g'));
  CHECK_EQ(v.scene().path_name(v.selection()), std::string("snowman"));
  v.handle(rt::key_event(rt::Key::Escape));
  CHECK_EQ(v.selection(), -1);
  // A click on the sky clears too.
  click(v, col, row);
  click(v, 0, 0);
  CHECK_EQ(v.selection(), -1);
  // Tab cycles through the nodes in order.
  v.handle(rt::key_event(rt::Key::Tab));
  CHECK_EQ(v.selection(), 0);
  v.handle(rt::key_event(rt::Key::Tab));
  CHECK_EQ(v.selection(), 1);
  v.handle(rt::key_event(rt::Key::BackTab));
  CHECK_EQ(v.selection(), 0);
}

TEST(Viewer, ArcballKeepsCentreAndSize) {
  rt::Viewer v = make_viewer();
  int col = 0, row = 0;
  REQUIRE(find_cell(v, "snowman/hat/crown", col, row));
  click(v, col, row);
  click(v, col, row);  // the whole hat
  REQUIRE(v.scene().path_name(v.selection()) == "snowman/hat");
  const int hat = v.selection();
  const rt::Point3 centre = v.scene().world_centre(hat);
  const rt::Mat4 before = v.scene().world_from_node(hat).matrix();
  v.handle(mouse(rt::MouseButton::Left, rt::MouseAction::Press, col, row));
  for (int i = 1; i <= 20; ++i)
    v.handle(mouse(rt::MouseButton::Left, rt::MouseAction::Drag, col + i, row + i / 3));
  v.handle(mouse(rt::MouseButton::Left, rt::MouseAction::Release, col + 20, row + 6));
  const rt::Mat4 after = v.scene().world_from_node(hat).matrix();
  CHECK(max_matrix_difference(before, after) > 0.05);  // it turned
  // The pivot (the centre when first turned) stays where it was.
  const rt::Transform t = v.scene().world_from_node(hat);
  const rt::Transform t0(before, before.affine_inverse());
  const rt::Point3 moved = t.apply_point(t0.inverse().apply_point(centre));
  CHECK_NEAR(moved.x, centre.x, 1e-9);
  CHECK_NEAR(moved.y, centre.y, 1e-9);
  CHECK_NEAR(moved.z, centre.z, 1e-9);
  // A rotation keeps lengths: the linear part is still orthonormal.
  const rt::Mat3 l = after.linear();
  const rt::Mat3 should_be_identity = l.transposed() * l;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) CHECK_NEAR(should_be_identity.m[i][j], i == j ? 1 : 0, 1e-12);
  // The drag did not pick anything on release.
  CHECK_EQ(v.selection(), hat);
}

TEST(Viewer, FullTurnInStepsReturnsToStart) {
  for (char32_t key : {U'x', U'y', U'z', U'1', U'2', U'3'}) {
    rt::Viewer v = make_viewer();
    v.select(v.scene().find("snowman"));
    const rt::Mat4 start = v.scene().world_from_node(v.selection()).matrix();
    for (int i = 0; i < 24; ++i) v.handle(rt::char_event(key));  // 24 × 15° = 360°
    const rt::Mat4 end = v.scene().world_from_node(v.selection()).matrix();
    CHECK(max_matrix_difference(start, end) < 1e-9);
    // Half-way it is really turned.
    for (int i = 0; i < 12; ++i) v.handle(rt::char_event(key));
    CHECK(max_matrix_difference(start, v.scene().world_from_node(v.selection()).matrix()) > 0.5);
  }
}

TEST(Viewer, CameraMovesAreReversible) {
  const std::pair<rt::Event, rt::Event> pairs[] = {
      {rt::key_event(rt::Key::Left), rt::key_event(rt::Key::Right)},
      {rt::key_event(rt::Key::Up), rt::key_event(rt::Key::Down)},
      {rt::char_event(U'h'), rt::char_event(U'l')},
      {rt::char_event(U'k'), rt::char_event(U'j')},
      {rt::char_event(U'w'), rt::char_event(U's')},
      {rt::char_event(U'a'), rt::char_event(U'd')},
      {rt::key_event(rt::Key::PageUp), rt::key_event(rt::Key::PageDown)},
      {rt::char_event(U'+'), rt::char_event(U'-')},
      {mouse(rt::MouseButton::WheelUp, rt::MouseAction::Press, 3, 3),
       mouse(rt::MouseButton::WheelDown, rt::MouseAction::Press, 3, 3)},
  };
  for (const auto& [there, back] : pairs) {
    rt::Viewer v = make_viewer();
    const rt::CameraSpec c0 = v.camera();
    v.handle(there);
    CHECK(!(v.camera().eye == c0.eye && v.camera().at == c0.at &&
            v.camera().fov_degrees == c0.fov_degrees));
    v.handle(back);
    CHECK(rt::length(v.camera().eye - c0.eye) < 1e-12);
    CHECK(rt::length(v.camera().at - c0.at) < 1e-12);
    CHECK_NEAR(v.camera().fov_degrees, c0.fov_degrees, 1e-12);
  }
  // r resets whatever happened.
  rt::Viewer v = make_viewer();
  const rt::CameraSpec c0 = v.camera();
  for (int i = 0; i < 7; ++i) v.handle(rt::key_event(rt::Key::Left));
  v.handle(rt::char_event(U'w'));
  v.handle(rt::char_event(U'r'));
  CHECK(v.camera().eye == c0.eye);
}

TEST(Viewer, RendersOnlyWhenSomethingChanged) {
  rt::Viewer v = make_viewer();
  CHECK(v.dirty());
  v.frame();
  CHECK_EQ(v.frames_rendered(), 1u);
  CHECK(!v.dirty());
  v.frame();
  CHECK_EQ(v.frames_rendered(), 1u);  // cached: nothing changed
  // Events that change nothing visible leave it clean.
  v.handle(mouse(rt::MouseButton::None, rt::MouseAction::Move, 5, 5));
  v.handle(rt::char_event(U'!'));  // a rotation with nothing selected
  v.handle(rt::key_event(rt::Key::F7));
  CHECK(!v.dirty());
  // The help overlay changes the screen, not the picture: no new render.
  v.handle(rt::char_event(U'?'));
  CHECK(v.dirty());
  v.frame();
  CHECK_EQ(v.frames_rendered(), 1u);
  v.handle(rt::key_event(rt::Key::Left));
  v.frame();
  CHECK_EQ(v.frames_rendered(), 2u);
}

TEST(Viewer, QuitSuspendResize) {
  rt::Viewer v = make_viewer();
  v.handle(rt::char_event(U'z', rt::Modifiers::Ctrl));
  CHECK(v.suspend_requested());
  CHECK(!v.suspend_requested());
  v.resize(40, 12);
  const rt::CellGrid& g = v.frame();
  CHECK_EQ(g.cols, 40);
  CHECK_EQ(g.rows, 12);
  CHECK(!v.quit_requested());
  v.handle(rt::char_event(U'c', rt::Modifiers::Ctrl));
  CHECK(v.quit_requested());
}

namespace {

// The `i` overlay's lines as one text, as explain_text wrote them.
std::string joined(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& l : lines) text += l + "\n";
  return text;
}

// The request `rayterm explain snowman --pixel COL ROW` makes for the viewer's picture:
// the terminal less its status line, the viewer's defaults otherwise.
rt::ExplainRequest viewer_request(int cols, int rows, int col, int row) {
  rt::ExplainRequest r;
  r.scene_label = "snowman";
  r.columns = cols;
  r.rows = rows - 1;
  r.col = col;
  r.row = row;
  return r;
}

// The text in row `row` of the grid, its trailing blanks dropped.
std::string grid_row(const rt::CellGrid& g, int row) {
  std::string s;
  for (int col = 0; col < g.cols; ++col) s += g.at(col, row).glyph.view();
  return s.substr(0, s.find_last_not_of(' ') + 1);
}

}  // namespace

TEST(Viewer, ExplainShowsTheClickedCell) {
  rt::Viewer v = make_viewer();
  int col = 0, row = 0;
  REQUIRE(find_cell(v, "snowman/nose", col, row));
  click(v, col, row);
  v.frame();
  const std::uint64_t renders = v.frames_rendered();
  v.handle(rt::char_event(U'i'));
  REQUIRE(v.explaining());
  CHECK(v.dirty());
  const rt::Explanation e = rt::explain_cell(v.scene(), viewer_request(kCols, kRows, col, row));
  CHECK_EQ(joined(v.explain_lines()), rt::explain_text(e));
  CHECK(v.explain_lines()[0].find("cell (" + std::to_string(col) + ", " + std::to_string(row) +
                                  ") of 160x49") != std::string::npos);
  // The text covers the picture, one column in; the picture itself is not rendered again.
  const rt::CellGrid& g = v.frame();
  CHECK_EQ(grid_row(g, 0), " " + v.explain_lines()[0]);
  CHECK_EQ(v.frames_rendered(), renders);
  CHECK(grid_row(g, kRows - 1).find("explain (") == 0);
}

TEST(Viewer, ExplainScrollsAndArrowsDoNotOrbit) {
  rt::ViewerSettings s;  // 80x24: the text is longer than the 23 rows of the picture
  rt::Viewer v(snowman(), s);
  const rt::CameraSpec before = v.camera();
  v.handle(rt::char_event(U'i'));
  REQUIRE(v.explaining());
  const int lines = static_cast<int>(v.explain_lines().size());
  REQUIRE(lines > 2 * 23);
  v.frame();
  v.handle(rt::key_event(rt::Key::Up));  // already at the top
  CHECK(!v.dirty());
  v.handle(rt::key_event(rt::Key::Down));
  CHECK_EQ(v.explain_scroll(), 1);
  CHECK_EQ(grid_row(v.frame(), 1), " " + v.explain_lines()[2].substr(0, 79));
  v.handle(rt::key_event(rt::Key::PageDown));  // a page is the picture less one line
  CHECK_EQ(v.explain_scroll(), 1 + 22);
  v.handle(rt::key_event(rt::Key::PageUp));
  CHECK_EQ(v.explain_scroll(), 1);
  v.handle(rt::key_event(rt::Key::End));  // the last line at the foot of the picture
  CHECK_EQ(v.explain_scroll(), lines - 23);
  v.handle(
      rt::MouseEvent{rt::MouseButton::WheelUp, rt::MouseAction::Press, 3, 3, rt::Modifiers::None});
  CHECK_EQ(v.explain_scroll(), lines - 23 - 3);
  v.handle(rt::key_event(rt::Key::Home));
  CHECK_EQ(v.explain_scroll(), 0);
  // Sideways, the arrows show the ends of lines wider than the terminal.
  v.handle(rt::key_event(rt::Key::Left));
  v.handle(rt::key_event(rt::Key::Right));
  CHECK(v.camera().eye == before.eye);
  CHECK(v.camera().at == before.at);
  // Keys other than scrolling and closing wait until the overlay is closed.
  v.handle(rt::char_event(U'w'));
  v.handle(rt::char_event(U'?'));
  CHECK(v.camera().eye == before.eye);
  CHECK(v.explaining());
}

TEST(Viewer, ExplainClosesWithIOrEscapeKeepingTheSelection) {
  rt::Viewer v = make_viewer();
  int col = 0, row = 0;
  REQUIRE(find_cell(v, "snowman/head", col, row));
  click(v, col, row);
  const int selected = v.selection();
  v.handle(rt::char_event(U'i'));
  v.handle(rt::char_event(U'i'));
  CHECK(!v.explaining());
  v.handle(rt::char_event(U'i'));
  v.handle(rt::key_event(rt::Key::Escape));
  CHECK(!v.explaining());
  CHECK_EQ(v.selection(), selected);  // the first Esc closes the overlay only
  v.handle(rt::key_event(rt::Key::Escape));
  CHECK_EQ(v.selection(), -1);
  // Closed, the arrows orbit again.
  const rt::CameraSpec before = v.camera();
  v.handle(rt::key_event(rt::Key::Left));
  CHECK(!(v.camera().eye == before.eye));
}

TEST(Viewer, ExplainWithoutAClickTakesTheSelectionOrTheCentre) {
  rt::Viewer v = make_viewer();
  CHECK(v.explained_cell() == std::pair(kCols / 2, (kRows - 1) / 2));
  // A selection by Tab (no click): the cell where its centre is seen, so the ray through
  // that cell's centre passes within a cell's width of it.
  v.select(v.scene().find("snowman/head"));
  const auto [col, row] = v.explained_cell();
  const rt::Camera cam(v.scene().camera);
  rt::RenderSettings rs;
  rs.columns = kCols;
  rs.rows = kRows - 1;
  const rt::Window win = rt::render_window(cam, rs);
  const rt::Ray ray = cam.ray_through(win, col, row);
  const rt::Vec3 to_centre = v.scene().world_centre(v.selection()) - ray.origin;
  const rt::Vec3 dir = rt::normalize(ray.direction);
  const double off_ray = rt::length(to_centre - rt::dot(to_centre, dir) * dir);
  CHECK(off_ray < rt::length(to_centre) * (win.dx + win.dy) / win.distance);
  // A resize while open explains the same choice for the new window.
  v.handle(rt::char_event(U'i'));
  v.resize(80, 24);
  CHECK(v.explain_lines()[0].find(" of 80x23") != std::string::npos);
}
