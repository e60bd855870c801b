// The command line as a data table: arguments in, a command or a usage error out.
#include "app/cli.h"

#include <fstream>
#include <set>
#include <sstream>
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
    // Past an int: too large, not malformed.
    {{"render", "--size", "99999999999x1"},
     "'--size': '99999999999x1' is too large (at most 4096 columns, 2048 rows and 1048576 cells)"},
    {{"render", "--size", "1x99999999999999999999"},
     "'--size': '1x99999999999999999999' is too large (at most 4096 columns, 2048 rows and "
     "1048576 cells)"},
    {{"render", "--size", "-99999999999x1"},
     "'--size': '-99999999999x1' is not COLSxROWS, e.g. 80x24"},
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
  CHECK_EQ(c.cell_aspect.value_or(0.0), 1.5);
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

namespace {

std::string readme_text() {
  std::ifstream in(RAYTERM_README);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The `code` spans of the first cell of each row of the README's table that starts with
// `header`: "--size COLSxROWS", "--spp N", "--adaptive", ...
std::vector<std::string> readme_first_column(const std::string& header) {
  const std::string readme = readme_text();
  const size_t start = readme.find("\n" + header + "\n");
  if (start == std::string::npos) return {};
  std::istringstream lines(readme.substr(start + 1));
  std::string line;
  std::getline(lines, line);  // the header
  std::getline(lines, line);  // |---|---|
  std::vector<std::string> spans;
  while (std::getline(lines, line) && line.size() > 1 && line[0] == '|') {
    const std::string cell = line.substr(1, line.find('|', 1) - 1);
    for (size_t open = cell.find('`'); open != std::string::npos; open = cell.find('`', open)) {
      const size_t close = cell.find('`', open + 1);
      spans.push_back(cell.substr(open + 1, close - open - 1));
      open = close + 1;
    }
  }
  return spans;
}

}  // namespace

// README's table of options names every option of the table once, with its value's name.
TEST(Cli, ReadmeListsEveryOption) {
  std::set<std::string> in_table;
  for (const rt::OptionName& o : rt::option_names()) {
    in_table.insert(std::string(o.name) + (o.value.empty() ? "" : " ") + std::string(o.value));
  }
  std::set<std::string> in_readme;
  for (const std::string& span : readme_first_column("| option | meaning (default) |")) {
    TEST_CONTEXT("README lists " << span << " twice");
    CHECK(in_readme.insert(span).second);
  }
  REQUIRE(!in_readme.empty());
  for (const std::string& o : in_table) {
    TEST_CONTEXT("README lacks " << o);
    CHECK(in_readme.count(o) == 1);
  }
  for (const std::string& o : in_readme) {
    TEST_CONTEXT("the option table lacks " << o);
    CHECK(in_table.count(o) == 1);
  }
}

// --help shows every option, in its list or in the usage lines.
TEST(Cli, HelpShowsEveryOption) {
  const std::string help = rt::help_text();
  for (const rt::OptionName& o : rt::option_names()) {
    const std::string with_value =
        std::string(o.name) + (o.value.empty() ? "" : " ") + std::string(o.value);
    TEST_CONTEXT("--help lacks " << with_value);
    CHECK(help.find(with_value) != std::string::npos);
  }
}

// `stats SCENE [--json]`: a scene is required; only --json (and --help) apply.
TEST(Cli, Stats) {
  const auto ok = rt::parse_command_line({"stats", "balls.nff", "--json"});
  REQUIRE(std::holds_alternative<rt::Command>(ok));
  const rt::Command& cmd = std::get<rt::Command>(ok);
  CHECK(cmd.kind == rt::CommandKind::Stats);
  CHECK(cmd.json);
  CHECK_EQ(*cmd.scene_path, std::string("balls.nff"));
  const auto none = rt::parse_command_line({"stats"});
  REQUIRE(std::holds_alternative<rt::UsageError>(none));
  CHECK_EQ(std::get<rt::UsageError>(none).message,
           std::string("stats takes a scene: rayterm stats FILE.nff [--json]"));
  const auto size = rt::parse_command_line({"stats", "a.nff", "--size", "10x10"});
  REQUIRE(std::holds_alternative<rt::UsageError>(size));
  CHECK(std::holds_alternative<rt::UsageError>(rt::parse_command_line({"render", "--json"})));
}

// Every option applies to some subcommand, and one that takes a value says so when the
// value is missing, naming itself.
TEST(Cli, EveryOptionParses) {
  for (const rt::OptionName& o : rt::option_names()) {
    const std::string name(o.name);
    TEST_CONTEXT("option " << name);
    bool applies = false;
    for (const char* sub : {"", "render", "trace", "stats"}) {
      // "": the viewer, which takes no subcommand.
      const auto r = *sub ? rt::parse_command_line({sub, name}) : rt::parse_command_line({name});
      const auto* e = std::get_if<rt::UsageError>(&r);
      if (e && e->message == "option '" + name + "' does not apply here (see rayterm --help)")
        continue;
      applies = true;
      if (!o.value.empty()) {
        REQUIRE(e != nullptr);
        CHECK_EQ(e->message.substr(0, name.size() + 8), "'" + name + "' takes");
      }
    }
    CHECK(applies);
  }
  CHECK(std::get<rt::Command>(rt::parse_command_line({"-h"})).kind == rt::CommandKind::Help);
}
