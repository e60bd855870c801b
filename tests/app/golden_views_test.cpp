// Golden debug views: the snowman at 80x24 in every --view, plain (--color none, glyphs) and
// truecolor (blocks, ESC written as \x1B), rendered through render_full (the function
// `rayterm render` uses); the outside view with a picked ray; `v` played through the viewer.
// They must equal tests/golden/view-VIEW.MODE.txt byte for byte. To regenerate after an
// intended change (see golden.h):
//     RAYTERM_UPDATE_GOLDEN=1 ctest --test-dir build -R app
#include <algorithm>
#include <filesystem>
#include <string>
#include <variant>

#include "app/cli.h"
#include "app/default_scene.h"
#include "app/frame.h"
#include "app/script.h"
#include "app/viewer.h"
#include "golden.h"
#include "harness/test.h"
#include "scene/parser.h"
#include "terminal/ansi.h"

namespace fs = std::filesystem;

namespace {

const rt::Scene& snowman() {
  static const rt::Scene scene = [] {
    auto loaded = rt::parse_scene(rt::kDefaultSceneText, rt::kDefaultSceneName);
    return std::get<rt::Scene>(std::move(loaded));
  }();
  return scene;
}

// As `rayterm render --view VIEW --size 80x24`: the outside view's ray through the centre.
rt::FrameRequest request(rt::View view, bool color) {
  rt::FrameRequest r;
  r.render.columns = 80;
  r.render.rows = 24;
  r.color = color ? rt::ColorMode::Truecolor : rt::ColorMode::Mono;
  r.cells = color ? rt::CellEncoding::Blocks : rt::CellEncoding::Glyphs;
  r.view.view = view;
  r.view.ray_column = 40;
  r.view.ray_row = 12;
  return r;
}

fs::path golden_path(const std::string& name) { return fs::path(RAYTERM_GOLDEN_DIR) / name; }

}  // namespace

TEST(GoldenViews, EveryViewPlainAndTruecolor) {
  for (const rt::ViewName& v : rt::kViewNames) {
    if (v.view == rt::View::Shaded) continue;  // the snowman goldens
    TEST_CONTEXT("view " << std::string(v.name));
    const std::string plain = rt::render_frame(snowman(), request(v.view, false));
    CHECK_EQ(plain.size(), size_t{81 * 24});  // the frame only: stdout stays ROWS lines
    CHECK_GOLDEN(golden_path("view-" + std::string(v.name) + ".plain.txt"), plain);
    const std::string color = rt::render_frame(snowman(), request(v.view, true));
    CHECK_EQ(std::count(color.begin(), color.end(), '\n'), 24);
    CHECK_GOLDEN(golden_path("view-" + std::string(v.name) + ".truecolor.txt"),
                 rt::show_escapes(color));
  }
}

TEST(GoldenViews, ShadedIsTheUsualFrame) {
  CHECK_EQ(rt::render_frame(snowman(), request(rt::View::Shaded, false)),
           golden::read_file(golden_path("snowman.txt")));
  CHECK_EQ(rt::show_escapes(rt::render_frame(snowman(), request(rt::View::Shaded, true))),
           golden::read_file(golden_path("snowman.truecolor.blocks.txt")));
}

// The ray of cell (36, 16), on the body's lower left, drawn from the eye to its hit.
TEST(GoldenViews, OutsideWithAPickedRay) {
  rt::FrameRequest r = request(rt::View::Outside, true);
  r.view.ray_column = 36;
  r.view.ray_row = 16;
  CHECK_GOLDEN(golden_path("view-outside-pixel-36-16.truecolor.txt"),
               rt::show_escapes(rt::render_frame(snowman(), r)));
}

// `v` through every view and back to shaded, with a click on the body (the object view names it)
// and an orbit in the outside view (its own camera turns; the user's does not).
TEST(GoldenViews, ScriptCyclesTheViews) {
  auto parsed =
      rt::parse_event_script("v\nv\nv\nclick 40 14\nv\nv\nv\nLeft\nv\nLeft\n", "views.events");
  REQUIRE(std::holds_alternative<std::vector<rt::ScriptStep>>(parsed));
  rt::ViewerSettings settings;  // 80x24, plain text
  const std::string out =
      rt::play_script(snowman(), settings, std::get<std::vector<rt::ScriptStep>>(parsed));
  CHECK(out.find("\ndepth ") != std::string::npos);
  CHECK(out.find("\nobject: snowman/body  | snowman/body  t=") != std::string::npos);
  CHECK(out.find("\ncost 0 (black) to ") != std::string::npos);
  CHECK_GOLDEN(golden_path("script-views.txt"), out);
}

TEST(GoldenViews, ChoicesAreTheViewTable) {
  REQUIRE(std::size(rt::kViewChoices) == std::size(rt::kViewNames));
  for (size_t k = 0; k < std::size(rt::kViewNames); ++k) {
    CHECK_EQ(rt::kViewChoices[k].name, rt::kViewNames[k].name);
    CHECK(rt::kViewChoices[k].value == rt::kViewNames[k].view);
  }
}

// Orbiting in the outside view turns the second camera and leaves the user's where it was;
// back in the shaded view the same key turns the user's camera.
TEST(GoldenViews, OutsideOrbitTurnsTheSecondCamera) {
  rt::Viewer viewer(snowman(), rt::ViewerSettings{});
  while (viewer.view() != rt::View::Outside) viewer.handle(rt::char_event(U'v'));
  const rt::CameraSpec user = viewer.camera();
  const rt::CameraSpec placed = rt::outside_camera(user);
  CHECK(viewer.outside_camera_spec().eye == placed.eye);
  viewer.handle(rt::key_event(rt::Key::Left));
  CHECK(viewer.camera().eye == user.eye);
  CHECK(!(viewer.outside_camera_spec().eye == placed.eye));
  CHECK(viewer.outside_camera_spec().at == placed.at);  // an orbit keeps its target
  viewer.handle(rt::char_event(U'v'));
  CHECK(viewer.view() == rt::View::Shaded);
  viewer.handle(rt::key_event(rt::Key::Left));
  CHECK(!(viewer.camera().eye == user.eye));
}
