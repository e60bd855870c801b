// Golden colour frames: the snowman at 80x24 in every colour mode and cell encoding, rendered
// through render_full (the function `rayterm render` uses), must equal
// tests/golden/snowman.MODE.CELLS.txt byte for byte. The goldens hold the frame with every
// ESC written as the text \x1B (show_escapes), so a diff of them is readable.
//
// To regenerate after an intended change of the picture or of the encoders (and commit it on
// its own, saying why the frames changed):
//     RAYTERM_UPDATE_GOLDEN=1 ctest --test-dir build -R app
#include <algorithm>
#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <variant>

#include "app/default_scene.h"
#include "app/frame.h"
#include "golden.h"
#include "harness/test.h"
#include "scene/parser.h"
#include "terminal/ansi.h"

namespace fs = std::filesystem;

namespace {

struct ModeCase {
  std::string_view name;  // in the golden's file name
  rt::ColorMode mode;
  bool dither;
};
constexpr std::array<ModeCase, 5> kModes = {{
    {"truecolor", rt::ColorMode::Truecolor, false},
    {"256", rt::ColorMode::Ansi256, false},
    {"256-dither", rt::ColorMode::Ansi256, true},
    {"16", rt::ColorMode::Ansi16, false},
    {"mono", rt::ColorMode::Mono, false},
}};
constexpr std::array<rt::CellEncoding, 4> kEncodings = {
    rt::CellEncoding::Glyphs, rt::CellEncoding::Blocks, rt::CellEncoding::Quadrants,
    rt::CellEncoding::Sextants};

const rt::Scene& snowman() {
  static const rt::Scene scene = [] {
    auto loaded = rt::parse_scene(rt::kDefaultSceneText, rt::kDefaultSceneName);
    return std::get<rt::Scene>(std::move(loaded));
  }();
  return scene;
}

rt::FrameRequest request(const ModeCase& m, rt::CellEncoding cells) {
  rt::FrameRequest r;
  r.render.columns = 80;
  r.render.rows = 24;
  r.color = m.mode;
  r.cells = cells;
  r.dither = m.dither;
  return r;
}

fs::path golden_path(const ModeCase& m, rt::CellEncoding cells) {
  return fs::path(RAYTERM_GOLDEN_DIR) /
         ("snowman." + std::string(m.name) + "." + std::string(rt::to_string(cells)) + ".txt");
}

}  // namespace

TEST(GoldenColor, EveryModeAndEncoding80x24) {
  for (const ModeCase& m : kModes) {
    for (const rt::CellEncoding cells : kEncodings) {
      const std::string frame = rt::render_full(snowman(), request(m, cells)).bytes;
      CHECK_EQ(std::count(frame.begin(), frame.end(), '\n'), 24);
      const std::string shown = rt::show_escapes(frame);
      CHECK_GOLDEN(golden_path(m, cells), shown);
    }
  }
}

// Mono glyphs is the plain ASCII frame of `rayterm render`, the plain golden of the snowman.
TEST(GoldenColor, MonoGlyphsIsThePlainFrame) {
  const std::string frame =
      rt::render_full(snowman(), request(kModes[4], rt::CellEncoding::Glyphs)).bytes;
  CHECK(frame == golden::read_file(fs::path(RAYTERM_GOLDEN_DIR) / "snowman.txt"));
}

// The same request twice gives the same bytes (threads, dithering and the fit are
// deterministic).
TEST(GoldenColor, SameColourFrameTwice) {
  const rt::FrameRequest r = request(kModes[2], rt::CellEncoding::Sextants);
  CHECK(rt::render_full(snowman(), r).bytes == rt::render_full(snowman(), r).bytes);
}

// The goldens show the encoders' frugality: no reset inside a row, at most one per row.
TEST(GoldenColor, AtMostOneResetPerRow) {
  const std::string frame =
      rt::render_full(snowman(), request(kModes[0], rt::CellEncoding::Quadrants)).bytes;
  const std::string reset = rt::sgr_reset();
  size_t row_start = 0;
  for (size_t end = frame.find('\n'); end != std::string::npos; end = frame.find('\n', end + 1)) {
    const std::string row = frame.substr(row_start, end - row_start);
    const size_t first = row.find(reset);
    CHECK(first == std::string::npos || first + reset.size() == row.size());
    row_start = end + 1;
  }
}
