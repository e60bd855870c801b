// Golden frames of the small SPD scenes: every scenes/spd/*.nff loaded by the NFF reader and
// rendered at 80x24 through render_frame (the function `rayterm render` uses) must equal
// tests/golden/spd-NAME.txt byte for byte. Regenerate as golden_test.cpp says.
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

#include "app/frame.h"
#include "golden.h"
#include "harness/test.h"
#include "scene/nff_loader.h"

namespace fs = std::filesystem;

TEST(Golden, EverySpdScene80x24) {
  const std::vector<fs::path> files =
      golden::files_in(fs::path(RAYTERM_SCENES_DIR) / "spd", ".nff");
  CHECK_EQ(files.size(), 7u);
  rt::FrameRequest request;
  request.render.columns = 80;
  request.render.rows = 24;
  for (const fs::path& file : files) {
    TEST_CONTEXT(file.filename().string());
    auto loaded = rt::load_nff(file.string());
    if (const auto* e = std::get_if<rt::ParseError>(&loaded)) {
      test::report_failure(__FILE__, __LINE__, e->to_string());
      continue;
    }
    const std::string frame = rt::render_frame(std::get<rt::NffScene>(loaded).scene, request);
    CHECK_EQ(frame.size(), size_t{81 * 24});
    CHECK_GOLDEN(fs::path(RAYTERM_GOLDEN_DIR) / ("spd-" + file.stem().string() + ".txt"), frame);
  }
}
