// Scripted interaction: the script parser's errors, and golden frame sequences played
// through the viewer (pick the nose, turn the hat by dragging, resize, explain the nose), the
// same function `rayterm render --events` uses. Regenerate with RAYTERM_UPDATE_GOLDEN=1
// (see golden_test).
#include <filesystem>
#include <string>
#include <variant>

#include "app/default_scene.h"
#include "app/script.h"
#include "golden.h"
#include "harness/test.h"
#include "scene/parser.h"

namespace fs = std::filesystem;

namespace {

struct ScriptErrorCase {
  const char* text;
  const char* error;
};

const ScriptErrorCase kErrors[] = {
    {"click 1\n", "s.events:1:1: error: 'click' takes COL ROW"},
    {"\n  click 1 x\n", "s.events:2:11: error: 'x' is not a cell number"},
    {"drag 1 2 3 4 0\n", "s.events:1:14: error: STEPS must be a number from 1 to 1000"},
    {"wheel sideways 1 2\n", "s.events:1:1: error: 'wheel' takes up|down COL ROW"},
    {"resize 80by24\n", "s.events:1:8: error: '80by24' is not COLSxROWS, e.g. 80x24"},
    {"Left\nHyper+Q\n", "s.events:2:1: error: unknown key or step 'Hyper+Q'"},
    {"q q\n", "s.events:1:3: error: a key step is one key name, e.g. 'Ctrl+Left'"},
};

void check_golden(const std::string& name, const std::string& script) {
  auto parsed = rt::parse_event_script(script, name + ".events");
  REQUIRE(std::holds_alternative<std::vector<rt::ScriptStep>>(parsed));
  auto scene = rt::parse_scene(rt::kDefaultSceneText, rt::kDefaultSceneName);
  REQUIRE(std::holds_alternative<rt::Scene>(scene));
  rt::ViewerSettings settings;  // 80x24, plain text: a diff-friendly golden
  const std::string out = rt::play_script(std::get<rt::Scene>(scene), settings,
                                          std::get<std::vector<rt::ScriptStep>>(parsed));
  CHECK_GOLDEN(fs::path(RAYTERM_GOLDEN_DIR) / ("script-" + name + ".txt"), out);
}

}  // namespace

TEST(Script, ErrorsWithLineAndColumn) {
  for (const ScriptErrorCase& c : kErrors) {
    TEST_CONTEXT("script " << test::to_text(c.text));
    auto r = rt::parse_event_script(c.text, "s.events");
    const auto* e = std::get_if<rt::ParseError>(&r);
    CHECK(e != nullptr);
    if (e) CHECK_EQ(e->to_string(), std::string(c.error));
  }
}

TEST(Script, StepsAndComments) {
  auto r = rt::parse_event_script("# a comment\nclick 3 4\n\ndrag 0 0 8 4 4  # turn\nEscape\n"
                                  "wheel down 1 1\nresize 100x30\nCtrl+Left\n",
                                  "s.events");
  REQUIRE(std::holds_alternative<std::vector<rt::ScriptStep>>(r));
  const auto& steps = std::get<std::vector<rt::ScriptStep>>(r);
  REQUIRE(steps.size() == 6u);
  CHECK_EQ(steps[0].events.size(), 2u);  // press, release
  CHECK_EQ(steps[1].events.size(), 6u);  // press, 4 drags, release
  CHECK_EQ(steps[1].text, std::string("drag 0 0 8 4 4"));
  CHECK(steps[4].resize.has_value());
  CHECK_EQ(steps[4].resize->columns, 100);
  CHECK_EQ(rt::event_name(steps[5].events[0]), std::string("Ctrl+Left"));
}

TEST(Script, KeysDecodeLikeATerminal) {
  const auto steps = rt::key_script("l\x1b[Aq");
  REQUIRE(steps.size() == 3u);
  CHECK_EQ(steps[1].text, std::string("Up"));
}

// The nose is at column 40, row 6 of the 80x24 picture: click it, then its group.
TEST(Script, GoldenPickTheNose) { check_golden("pick-nose", "click 40 6\nclick 40 6\nEscape\n"); }

// Click the crown twice (the hat), drag to turn it, then turn it by keys.
TEST(Script, GoldenTurnTheHat) {
  check_golden("turn-hat", "click 39 3\nclick 39 3\ndrag 39 3 47 6 6\ny\n1\n");
}

// Explain the nose: the `i` overlay, scrolled by line, page, to the end, sideways and
// home, then closed by Esc with the nose still selected.
TEST(Script, GoldenExplainOverlay) {
  check_golden("explain", "click 40 6\ni\nDown\nPageDown\nEnd\nRight\nHome\nEscape\n");
}

TEST(Script, GoldenResizeAndOrbit) {
  check_golden("resize", "Left\nresize 60x16\nk\n?\nEscape\n");
}
