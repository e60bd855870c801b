// The command line as a data table: arguments in, a command or a usage error out.
#include "app/cli.h"

#include <string>
#include <variant>
#include <vector>

#include "harness/test.h"

namespace {

struct UsageCase {
  std::vector<std::string> args;
  std::string error;  // empty: must parse
};

const UsageCase kUsage[] = {
    {{}, ""},
    {{"scenes/snowman.scene"}, ""},
    {{"render", "x.scene", "--size", "100x30", "--out", "f.txt"}, ""},
    {{"render", "--size", "80"}, "'--size': '80' is not COLSxROWS, e.g. 80x24"},
    {{"render", "--size", "0x24"}, "'--size': '0x24' is not COLSxROWS, e.g. 80x24"},
    {{"render", "--size"}, "'--size' takes COLSxROWS, e.g. 80x24"},
    {{"render", "--size", "10000x10000"},
     "'--size': '10000x10000' is too large (at most 4096 columns, 2048 rows and 1048576 cells)"},
    {{"render", "--size", "4096x2048"},
     "'--size': '4096x2048' is too large (at most 4096 columns, 2048 rows and 1048576 cells)"},
    {{"render", "--size", "4096x256"}, ""},
    {{"trace", "s.scene", "--stats", "--ray", "0", "0", "0", "0", "0", "1"},
     "option '--stats' does not apply here (see rayterm --help)"},
    {{"render", "--bogus"}, "unknown option '--bogus' (see rayterm --help)"},
    {{"render", "a.scene", "b.scene"}, "unexpected argument 'b.scene': one scene at a time"},
    {{"render", "--cell-aspect", "0"}, "'--cell-aspect' must be greater than 0"},
    {{"render", "--cell-aspect", "nan"}, "'--cell-aspect': 'nan' is not a finite number"},
    {{"trace", "s.scene"}, "trace takes exactly one of --ray, --pixel or --rays"},
    {{"trace", "s.scene", "--ray", "0", "0", "0", "0", "0"}, "'--ray' takes 6 numbers"},
    {{"trace", "s.scene", "--ray", "0", "0", "0", "0", "0", "0"}, "'--ray': the direction is zero"},
    {{"trace", "s.scene", "--pixel", "1", "2"}, "'--pixel' needs '--size COLSxROWS'"},
    {{"trace", "s.scene", "--pixel", "80", "2", "--size", "80x24"},
     "'--pixel' lies outside '--size'"},
    {{"trace", "s.scene", "--pixel", "-1", "2", "--size", "80x24"},
     "'--pixel' takes two whole numbers COL ROW, 0 or more"},
    {{"render", "--color", "purple"},
     "'--color': 'purple' is not auto, truecolor, 256, 16 or none"},
    {{"render", "--colour"}, "'--color' takes auto, truecolor, 256, 16 or none"},
    {{"render", "--cells", "hex"}, "'--cells': 'hex' is not glyphs, blocks, quadrants or sextants"},
    {{"render", "--quality"}, "'--quality' takes fast, balanced or best"},
    {{"render", "--quality", "ok"}, "'--quality': 'ok' is not fast, balanced or best"},
    {{"render", "--ray", "0", "0", "0", "0", "0", "1"},
     "option '--ray' does not apply here (see rayterm --help)"},
};

}  // namespace

TEST(Cli, UsageTable) {
  for (const UsageCase& c : kUsage) {
    const auto r = rt::parse_command_line(c.args);
    if (c.error.empty()) {
      CHECK(std::holds_alternative<rt::Command>(r));
    } else if (const auto* e = std::get_if<rt::UsageError>(&r)) {
      CHECK_EQ(e->message, c.error);
    } else {
      test::report_failure(__FILE__, __LINE__, "expected usage error: " + c.error);
    }
  }
}

TEST(Cli, ValuesAreKept) {
  const auto r = rt::parse_command_line(
      {"trace", "s.scene", "--pixel", "3", "4", "--size", "10x5", "--cell-aspect", "1.5"});
  REQUIRE(std::holds_alternative<rt::Command>(r));
  const rt::Command& c = std::get<rt::Command>(r);
  CHECK(c.kind == rt::CommandKind::Trace);
  CHECK_EQ(*c.scene_path, std::string("s.scene"));
  CHECK_EQ(c.pixel->columns, 3);
  CHECK_EQ(c.pixel->rows, 4);
  CHECK_EQ(c.size->columns, 10);
  CHECK_EQ(c.size->rows, 5);
  CHECK_EQ(c.cell_aspect, 1.5);
}

TEST(Cli, HelpAndVersion) {
  CHECK(std::get<rt::Command>(rt::parse_command_line({"--help"})).kind == rt::CommandKind::Help);
  CHECK(std::get<rt::Command>(rt::parse_command_line({"render", "--version"})).kind ==
        rt::CommandKind::Version);
  CHECK(rt::help_text().find("rayterm trace") != std::string::npos);
}

// Every name of --color, --cells and --quality becomes its value in the Command, and every
// value of the enums has a name.
TEST(Cli, ChoicesRoundTrip) {
  for (const auto& c : rt::kColorChoices) {
    const auto r = rt::parse_command_line({"render", "--color", std::string(c.name)});
    REQUIRE(std::holds_alternative<rt::Command>(r));
    CHECK(std::get<rt::Command>(r).color == c.value);
  }
  for (const auto& c : rt::kCellChoices) {
    const auto r = rt::parse_command_line({"render", "--cells", std::string(c.name)});
    REQUIRE(std::holds_alternative<rt::Command>(r));
    CHECK(std::get<rt::Command>(r).cells == c.value);
  }
  for (const auto& c : rt::kQualityChoices) {
    const auto r = rt::parse_command_line({"render", "--quality", std::string(c.name)});
    REQUIRE(std::holds_alternative<rt::Command>(r));
    CHECK(std::get<rt::Command>(r).quality == c.value);
  }
  const auto named = [](const auto& choices, auto value) {
    for (const auto& c : choices)
      if (c.value == value) return true;
    return false;
  };
  using rt::ColorMode, rt::CellEncoding, rt::Quality;
  for (ColorMode m : {ColorMode::Mono, ColorMode::Ansi16, ColorMode::Ansi256, ColorMode::Truecolor})
    CHECK(named(rt::kColorChoices, std::optional<ColorMode>(m)));
  for (CellEncoding e : {CellEncoding::Glyphs, CellEncoding::Blocks, CellEncoding::Quadrants,
                         CellEncoding::Sextants})
    CHECK(named(rt::kCellChoices, e));
  for (Quality q : {Quality::Fast, Quality::Balanced, Quality::Best})
    CHECK(named(rt::kQualityChoices, q));
  // Given or not, `auto` leaves the colours to the terminal.
  CHECK(!std::get<rt::Command>(rt::parse_command_line({"--colour", "auto"})).color);
}
