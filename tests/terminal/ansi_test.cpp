// The named escape sequences, byte for byte. Expected bytes are written with ESC as the
// text \x1B (show_escapes), as in the golden files.
#include "terminal/ansi.h"

#include <string>
#include <vector>

#include "harness/test.h"

namespace {

struct Case {
  std::string got;
  std::string expected;  // ESC written as \x1B
};

}  // namespace

TEST(Ansi, Sequences) {
  const std::vector<Case> cases = {
      {rt::sgr_reset(), R"(\x1B[0m)"},
      {rt::sgr_fg({1, 2, 3}), R"(\x1B[38;2;1;2;3m)"},
      {rt::sgr_bg({255, 0, 128}), R"(\x1B[48;2;255;0;128m)"},
      {rt::sgr_fg_bg({1, 2, 3}, {4, 5, 6}), R"(\x1B[38;2;1;2;3;48;2;4;5;6m)"},
      {rt::sgr_fg256(16), R"(\x1B[38;5;16m)"},
      {rt::sgr_bg256(255), R"(\x1B[48;5;255m)"},
      {rt::sgr_fg_bg256(196, 232), R"(\x1B[38;5;196;48;5;232m)"},
      {rt::sgr_fg16(0), R"(\x1B[30m)"},
      {rt::sgr_fg16(7), R"(\x1B[37m)"},
      {rt::sgr_fg16(8), R"(\x1B[90m)"},
      {rt::sgr_fg16(15), R"(\x1B[97m)"},
      {rt::sgr_bg16(1), R"(\x1B[41m)"},
      {rt::sgr_bg16(9), R"(\x1B[101m)"},
      {rt::sgr_fg_bg16(2, 12), R"(\x1B[32;104m)"},
      {rt::sgr_default_fg(), R"(\x1B[39m)"},
      {rt::sgr_default_bg(), R"(\x1B[49m)"},
      {rt::sgr(rt::TermColor::terminal_default(), rt::TermColor::rgb24({9, 9, 9})),
       R"(\x1B[39;48;2;9;9;9m)"},
      {rt::sgr(std::nullopt, std::nullopt), ""},
      {rt::cursor_to(0, 0), R"(\x1B[1;1H)"},
      {rt::cursor_to(79, 23), R"(\x1B[24;80H)"},
      {rt::cursor_home(), R"(\x1B[H)"},
      {rt::cursor_forward(1), R"(\x1B[C)"},
      {rt::cursor_forward(12), R"(\x1B[12C)"},
      {rt::clear_screen(), R"(\x1B[2J)"},
      {rt::sync_begin(), R"(\x1B[?2026h)"},
      {rt::sync_end(), R"(\x1B[?2026l)"},
      {rt::dec_set(rt::DecMode::MouseSgr), R"(\x1B[?1006h)"},
      {rt::dec_reset(rt::DecMode::CursorVisible), R"(\x1B[?25l)"},
  };
  for (const Case& c : cases) CHECK_EQ(rt::show_escapes(c.got), c.expected);
}

TEST(Ansi, ShowEscapesLeavesOtherBytes) {
  CHECK_EQ(rt::show_escapes(std::string("a") + rt::kEsc + "b\n"), std::string(R"(a\x1Bb)") + "\n");
}

namespace {

// sgr_size counts what sgr_bytes writes, for every kind of colour and every number of
// digits, foreground, background and both.
TEST(Ansi, SgrSizeIsTheLengthOfTheSgr) {
  std::vector<std::optional<rt::TermColor>> colors{std::nullopt,
                                                   rt::TermColor::terminal_default()};
  for (int i : {0, 7, 8, 15}) colors.push_back(rt::TermColor::ansi16(i));
  for (int i : {0, 9, 10, 99, 100, 255}) colors.push_back(rt::TermColor::ansi256(i));
  for (std::uint8_t v : {0, 5, 10, 99, 100, 255}) {
    colors.push_back(rt::TermColor::rgb24({v, 7, 200}));
    colors.push_back(rt::TermColor::rgb24({12, v, 3}));
  }
  int wrong = 0, compared = 0;
  for (const auto& fg : colors) {
    for (const auto& bg : colors) {
      ++compared;
      if (rt::sgr_size(fg, bg) != rt::sgr_bytes(fg, bg).size) ++wrong;
    }
  }
  CHECK_EQ(wrong, 0);
  CHECK_EQ(compared, 24 * 24);
}

}  // namespace
