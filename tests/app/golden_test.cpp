// Golden frames: every scene in scenes/ rendered at 80x24 through render_frame (the function
// `rayterm render` uses) must equal tests/golden/NAME.txt byte for byte.
//
// To regenerate after an intended change of the picture (see golden.h; commit it on its own, saying
// why the picture changed):
//     RAYTERM_UPDATE_GOLDEN=1 ctest --test-dir build -R app
#include <algorithm>
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

#include "app/default_scene.h"
#include "app/frame.h"
#include "golden.h"
#include "harness/test.h"
#include "scene/parser.h"

namespace fs = std::filesystem;

namespace {

std::vector<fs::path> scene_files() { return golden::files_in(RAYTERM_SCENES_DIR, ".scene"); }

rt::FrameRequest options_80x24() {
  rt::FrameRequest o;
  o.render.columns = 80;
  o.render.rows = 24;
  return o;
}

}  // namespace

TEST(Golden, EveryScene80x24) {
  const std::vector<fs::path> files = scene_files();
  CHECK(files.size() >= 8);
  for (const fs::path& file : files) {
    auto loaded = rt::load_scene_file(file.string());
    if (const auto* e = std::get_if<rt::ParseError>(&loaded)) {
      test::report_failure(__FILE__, __LINE__, e->to_string());
      continue;
    }
    const std::string frame = rt::render_frame(std::get<rt::Scene>(loaded), options_80x24());
    // Exactly 24 lines of 80 characters, '\n' endings.
    CHECK_EQ(frame.size(), size_t{81 * 24});
    CHECK_EQ(std::count(frame.begin(), frame.end(), '\n'), 24);
    CHECK_GOLDEN(fs::path(RAYTERM_GOLDEN_DIR) / (file.stem().string() + ".txt"), frame);
  }
}

TEST(Golden, EmbeddedSceneIsTheSnowmanFile) {
  CHECK_EQ(std::string(rt::kDefaultSceneText),
           golden::read_file(fs::path(RAYTERM_SCENES_DIR) / "snowman.scene"));
}

TEST(Golden, SameFrameTwice) {
  auto loaded = rt::parse_scene(rt::kDefaultSceneText, rt::kDefaultSceneName);
  REQUIRE(std::holds_alternative<rt::Scene>(loaded));
  const rt::Scene& scene = std::get<rt::Scene>(loaded);
  CHECK_EQ(rt::render_frame(scene, options_80x24()), rt::render_frame(scene, options_80x24()));
}
