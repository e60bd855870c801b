// Tests of src/app/display_choice.cpp and the query batch of terminal_query.cpp: scripted
// replies of xterm-, kitty- and tmux-like terminals, a silent one and garbage, decoded as
// the viewer decodes them, choose the cell aspect and colour mode; options and NO_COLOR win;
// the viewer shows the choice and its sources under `f`.
#include "app/display_choice.h"

#include <string>
#include <variant>
#include <vector>

#include "app/default_scene.h"
#include "app/terminal_query.h"
#include "app/viewer.h"
#include "harness/test.h"
#include "input/input_decoder.h"
#include "scene/parser.h"
#include "test_scenes.h"

namespace {

using rt::ColorMode;
using rt::SettingSource;

const std::string kEsc = "\x1b";
const std::string kCsi = kEsc + "[";
const std::string kDcs = kEsc + "P";
const std::string kSt = kEsc + "\\";

// What each kind of terminal sends back to the batch (query_batch's order).
const std::string kXterm = kCsi + "6;19;9t" + kDcs + "1+r524742" + kSt + kDcs + "0+r" + kSt +
                           kCsi + "?64;1;2;6;9;15;16;17;18;21;22;28c";
// kitty reports its pixels through TIOCGWINSZ, so it is not asked for the cell size.
const std::string kKitty = kDcs + "0+r524742" + kSt + kDcs + "1+r5463" + kSt + kCsi + "?62;c";
const std::string kTmux = kCsi + "?1;2c";
const std::string kGarbage = kCsi + "6;0;0t" + kDcs + "1+rXYZ" + kSt + kCsi + "6;1;100t";

rt::TerminalAnswers answers(const std::string& replies,
                            std::optional<rt::CellPixels> ioctl_pixels = std::nullopt) {
  rt::InputDecoder decoder;
  rt::TerminalAnswers a;
  a.cell = ioctl_pixels;
  decoder.feed(replies, rt::Clock::time_point{});
  for (const rt::TerminalReply& r : decoder.take_replies()) a.add(r);
  CHECK(decoder.take_events().empty());  // no reply byte is a key
  return a;
}

// Over ssh: TERM is forwarded, COLORTERM is not.
rt::Environment ssh_environment() { return {std::nullopt, "xterm-256color", std::nullopt, true}; }

struct Case {
  const char* what;
  rt::DisplayInputs inputs;
  double aspect;
  SettingSource aspect_source;
  ColorMode color;
  SettingSource color_source;
};

std::vector<Case> cases() {
  const rt::Environment ssh = ssh_environment();
  rt::Environment no_color = ssh;
  no_color.no_color = "1";
  rt::Environment colorterm = ssh;
  colorterm.colorterm = "truecolor";
  rt::Environment dumb = ssh;
  dumb.term = "dumb";
  constexpr auto kOpt = SettingSource::Option, kEnv = SettingSource::Environment,
                 kTerm = SettingSource::Terminal, kDef = SettingSource::Default;
  // clang-format off
  return {
      {"xterm-like", {{}, {}, ssh, answers(kXterm)}, 19.0 / 9.0, kTerm, ColorMode::Truecolor,
       kTerm},
      {"kitty-like", {{}, {}, ssh, answers(kKitty, rt::CellPixels{18, 37})}, 37.0 / 18.0, kTerm,
       ColorMode::Truecolor, kTerm},
      {"tmux-like", {{}, {}, ssh, answers(kTmux)}, 2.0, kDef, ColorMode::Ansi256, kEnv},
      {"silent", {{}, {}, ssh, answers("")}, 2.0, kDef, ColorMode::Ansi256, kEnv},
      // 0x0 is no size, and 1x100 (aspect 100) is not a cell.
      {"garbage", {{}, {}, ssh, answers(kGarbage)}, 2.0, kDef, ColorMode::Ansi256, kEnv},
      {"--cell-aspect and --color win", {1.5, ColorMode::Ansi16, ssh, answers(kXterm)}, 1.5,
       kOpt, ColorMode::Ansi16, kOpt},
      {"NO_COLOR wins over a truecolor reply", {{}, {}, no_color, answers(kXterm)}, 19.0 / 9.0,
       kTerm, ColorMode::Mono, kEnv},
      {"TERM=dumb wins too", {{}, {}, dumb, answers(kXterm)}, 19.0 / 9.0, kTerm, ColorMode::Mono,
       kEnv},
      {"COLORTERM says truecolor first", {{}, {}, colorterm, answers(kXterm)}, 19.0 / 9.0, kTerm,
       ColorMode::Truecolor, kEnv},
  };
  // clang-format on
}

using test_scenes::snowman;

}  // namespace

TEST(DisplayChoice, RepliesOptionsAndEnvironment) {
  for (const Case& c : cases()) {
    TEST_CONTEXT(c.what);
    const rt::DisplayChoice d = rt::choose_display(c.inputs);
    CHECK_NEAR(d.cell_aspect, c.aspect, 1e-12);
    CHECK_EQ(rt::source_name(d.aspect_source), rt::source_name(c.aspect_source));
    CHECK_EQ(static_cast<int>(d.color), static_cast<int>(c.color));
    CHECK_EQ(rt::source_name(d.color_source), rt::source_name(c.color_source));
  }
}

TEST(DisplayChoice, ImplausibleCellsAreIgnored) {
  CHECK(!rt::aspect_of_cell({0, 20}));
  CHECK(!rt::aspect_of_cell({10, 0}));
  CHECK(!rt::aspect_of_cell({-3, 20}));
  CHECK(!rt::aspect_of_cell({1, 1000000}));  // 1e6: far past kMaxCellAspect
  CHECK(!rt::aspect_of_cell({1000000, 1}));
  CHECK_NEAR(rt::aspect_of_cell({8, 16}).value_or(0.0), 2.0, 0.0);
  CHECK_NEAR(rt::aspect_of_cell({1, 8}).value_or(0.0), 8.0, 0.0);  // the range's ends are in
}

TEST(DisplayChoice, QueryBatchAsksTheSentinelLast) {
  const std::string tail = kDcs + "+q524742" + kSt + kDcs + "+q5463" + kSt + kCsi + "c";
  CHECK_EQ(rt::show_escapes(rt::query_batch(true)), rt::show_escapes(kCsi + "16t" + tail));
  CHECK_EQ(rt::show_escapes(rt::query_batch(false)), rt::show_escapes(tail));
}

TEST(DisplayChoice, ViewerShowsTheChoiceAndItsSourcesUnderF) {
  const rt::DisplayChoice d = rt::choose_display({{}, {}, ssh_environment(), answers(kXterm)});
  rt::ViewerSettings s;
  s.columns = 120;
  s.rows = 20;
  s.cell_aspect = d.cell_aspect;
  s.aspect_source = d.aspect_source;
  s.color = d.color;
  s.color_source = d.color_source;
  rt::Viewer viewer(snowman(), s);
  viewer.handle(rt::char_event(U'f'));
  const std::string line = viewer.status_line();
  CHECK(line.find("truecolor (terminal)") != std::string::npos);
  CHECK(line.find("aspect 2.11 (terminal)") != std::string::npos);
  // A cell size that comes later (after a resize) changes the aspect and redraws.
  viewer.frame();
  CHECK(!viewer.dirty());
  viewer.set_cell_aspect(2.5, SettingSource::Terminal);
  CHECK(viewer.dirty());
  CHECK_EQ(viewer.settings().cell_aspect, 2.5);
  CHECK(viewer.status_line().find("aspect 2.50 (terminal)") != std::string::npos);
}
