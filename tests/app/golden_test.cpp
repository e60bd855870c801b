// Golden frames: every scene in scenes/ rendered at 80x24 through render_frame (the function
// `rayterm render` uses) must equal tests/golden/NAME.txt byte for byte.
//
// To regenerate after an intended change of the picture (and commit it on its own, saying
// why the picture changed):
//     RAYTERM_UPDATE_GOLDEN=1 ctest --test-dir build -R app
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "app/default_scene.h"
#include "app/frame.h"
#include "harness/test.h"
#include "scene/parser.h"

namespace fs = std::filesystem;

namespace {

std::vector<fs::path> scene_files() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(RAYTERM_SCENES_DIR)) {
    if (entry.path().extension() == ".scene") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool updating() {
  const char* v = std::getenv("RAYTERM_UPDATE_GOLDEN");
  return v && *v && std::string(v) != "0";
}

// "row R, column C" of the first difference (1-based), for a readable failure.
std::string first_difference(const std::string& a, const std::string& b) {
  int row = 1, col = 1;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    if (a[i] != b[i]) {
      return "row " + std::to_string(row) + ", column " + std::to_string(col) + ": got '" +
             a[i] + "', golden '" + b[i] + "'";
    }
    if (a[i] == '\n') {
      ++row;
      col = 1;
    } else {
      ++col;
    }
  }
  return "lengths differ: " + std::to_string(a.size()) + " vs " + std::to_string(b.size());
}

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
    const fs::path golden = fs::path(RAYTERM_GOLDEN_DIR) / (file.stem().string() + ".txt");
    if (updating()) {
      std::ofstream(golden, std::ios::binary) << frame;
      continue;
    }
    if (!fs::exists(golden)) {
      test::report_failure(__FILE__, __LINE__, "no golden frame " + golden.string());
      continue;
    }
    const std::string expected = read_file(golden);
    if (frame != expected) {
      test::report_failure(__FILE__, __LINE__,
                           file.filename().string() + ": " + first_difference(frame, expected));
    }
  }
}

TEST(Golden, EmbeddedSceneIsTheSnowmanFile) {
  CHECK_EQ(std::string(rt::kDefaultSceneText),
           read_file(fs::path(RAYTERM_SCENES_DIR) / "snowman.scene"));
}

TEST(Golden, SameFrameTwice) {
  auto loaded = rt::parse_scene(rt::kDefaultSceneText, rt::kDefaultSceneName);
  REQUIRE(std::holds_alternative<rt::Scene>(loaded));
  const rt::Scene& scene = std::get<rt::Scene>(loaded);
  CHECK_EQ(rt::render_frame(scene, options_80x24()), rt::render_frame(scene, options_80x24()));
}
