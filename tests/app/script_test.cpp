// Scripted interaction: the script parser's errors, and golden frame sequences played
// through the viewer (pick the nose, turn the hat by dragging, resize, explain the nose), the
// same function `rayterm render --events` uses. Regenerate with RAYTERM_UPDATE_GOLDEN=1
// (see golden_test).
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "app/default_scene.h"
#include "app/script.h"
#include "golden.h"
#include "harness/test.h"
#include "scene/fifo_feed.h"
#include "scene/parser.h"
#include "scene/source_file.h"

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
    {"resize 99999999999x1\n",
     "s.events:1:8: error: '99999999999x1' is too large (at most 4096 columns, 2048 rows and "
     "1048576 cells)"},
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
  CHECK_EQ(rt::step_event_count(steps[1]), 6u);  // press, 4 drags, release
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

TEST(Script, DragIsPlayedNotStored) {
  // `drag … 1000` is one small step: its 1,002 events are made as it plays, the press, the
  // motion along the line (integer steps: cell 0 + 9·i/1000), the release.
  auto r = rt::parse_event_script("drag 0 0 9 9 1000\n", "s.events");
  REQUIRE(std::holds_alternative<std::vector<rt::ScriptStep>>(r));
  const rt::ScriptStep& step = std::get<std::vector<rt::ScriptStep>>(r).at(0);
  CHECK_EQ(step.events.size(), 0u);
  REQUIRE(rt::step_event_count(step) == 1002u);
  const auto at = [&](std::size_t k) { return std::get<rt::MouseEvent>(rt::step_event(step, k)); };
  CHECK(at(0).action == rt::MouseAction::Press);
  CHECK(at(0).button == rt::MouseButton::Left);
  CHECK_EQ(at(111).col, 0);   // 9·111/1000 = 0.999
  CHECK_EQ(at(112).col, 1);   // 9·112/1000 = 1.008
  CHECK_EQ(at(1000).col, 9);
  CHECK(at(500).action == rt::MouseAction::Drag);
  CHECK(at(1001).action == rt::MouseAction::Release);
  CHECK_EQ(at(1001).row, 9);
}

namespace {

// `render --events` of `text` through play_script_file, from a regular file or a FIFO: the
// pieces written, in order, and the error.
struct PlayedScript {
  std::vector<std::string> pieces;
  std::optional<rt::ParseError> error;
};

PlayedScript play_file(const rt::Scene& scene, const std::string& text, bool pipe) {
  const std::string path = (fs::temp_directory_path() /
                            (pipe ? "rayterm-script.fifo" : "rayterm-script.events"))
                               .string();
  pid_t feeder = 0;
  if (pipe) {
    REQUIRE(rt_test::make_fifo(path));
    feeder = rt_test::feed_fifo(path, text);
  } else {
    std::ofstream(path, std::ios::binary) << text;
  }
  PlayedScript played;
  auto opened = rt::SourceStream::open(path);
  REQUIRE(std::holds_alternative<rt::SourceStream>(opened));
  rt::ViewerSettings settings;
  settings.columns = 40;
  settings.rows = 12;
  played.error = rt::play_script_file(scene, settings, std::get<rt::SourceStream>(opened),
                                      "s.events", [&](std::string_view piece) {
                                        played.pieces.emplace_back(piece);
                                        return true;
                                      });
  if (pipe) rt_test::wait_for(feeder);
  fs::remove(path);
  return played;
}

rt::Scene snowman() {
  auto scene = rt::parse_scene(rt::kDefaultSceneText, rt::kDefaultSceneName);
  REQUIRE(std::holds_alternative<rt::Scene>(scene));
  return std::get<rt::Scene>(std::move(scene));
}

}  // namespace

TEST(Script, FileIsPlayedAsItIsReadInBoundedPieces) {
  // 200 steps of 40x12 frames (about 150 KB): handed on in pieces of about
  // kScriptOutputBytes (each less than that and one frame more), never held whole; the bytes
  // are play_script's.
  std::string text;
  for (int i = 0; i < 50; ++i) text += "Left\ndrag 5 5 20 8 3\nclick 20 6\nresize 40x12\n";
  auto parsed = rt::parse_event_script(text, "s.events");
  REQUIRE(std::holds_alternative<std::vector<rt::ScriptStep>>(parsed));
  const rt::Scene scene = snowman();
  rt::ViewerSettings settings;
  settings.columns = 40;
  settings.rows = 12;
  const std::string expected =
      rt::play_script(scene, settings, std::get<std::vector<rt::ScriptStep>>(parsed));
  for (const bool pipe : {false, true}) {
    TEST_CONTEXT((pipe ? "a FIFO" : "a regular file"));
    const PlayedScript played = play_file(scene, text, pipe);
    CHECK(!played.error);
    CHECK(played.pieces.size() > 1);
    std::string all;
    for (const std::string& piece : played.pieces) {
      CHECK(piece.size() < rt::kScriptOutputBytes + 4096);
      all += piece;
    }
    CHECK(all == expected);
  }
}

TEST(Script, FileRefusedAtItsEndPlaysNothing) {
  // Checked whole before the first step plays: a bad last line is its error and nothing else,
  // from a regular file as from a pipe; a quit stops the playing, not the check.
  std::string text;
  for (int i = 0; i < 3000; ++i) text += "drag 0 0 9 9 1000\n";
  const rt::Scene scene = snowman();
  for (const bool pipe : {false, true}) {
    TEST_CONTEXT((pipe ? "a FIFO" : "a regular file"));
    const PlayedScript bad = play_file(scene, text + "bogus\n", pipe);
    REQUIRE(bad.error.has_value());
    CHECK_EQ(bad.error->to_string(),
             std::string("s.events:3001:1: error: unknown key or step 'bogus'"));
    CHECK_EQ(bad.pieces.size(), 0u);
    const PlayedScript quit = play_file(scene, "q\nLeft\nbogus\n", pipe);
    REQUIRE(quit.error.has_value());
    CHECK_EQ(quit.error->to_string(),
             std::string("s.events:3:1: error: unknown key or step 'bogus'"));
    CHECK_EQ(quit.pieces.size(), 0u);
  }
}
