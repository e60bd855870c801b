// Tests of src/docs: the manual page and the completions say what the tables say (every
// option, keyword, control, subcommand and choice), and the roff escapes.
#include <string>
#include <variant>

#include "app/cli.h"
#include "app/key_bindings.h"
#include "docs/commands.h"
#include "docs/completion.h"
#include "docs/manual.h"
#include "docs/roff.h"
#include "harness/test.h"
#include "scene/keywords.h"

namespace {

const std::string& page() {
  static const std::string text = rt::manual_page({"9.9.9", "2026-01-02"});
  return text;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace

TEST(Roff, Escapes) {
  const struct {
    std::string in, escaped, code;
  } cases[] = {
      {"a-b", "a-b", "a\\-b"},
      {"back\\slash", "back\\eslash", "back\\eslash"},
      {".start", "\\&.start", "\\&.start"},
      {"5\xC2\xB0 \xE2\x86\x92", "5\\[u00B0] \\[u2192]", "5\\[u00B0] \\[u2192]"},
  };
  for (const auto& c : cases) {
    TEST_CONTEXT("case " << c.in);
    CHECK_EQ(rt::roff_escape(c.in), c.escaped);
    CHECK_EQ(rt::roff_code(c.in), c.code);
  }
  CHECK_EQ(rt::roff_from_markdown("`q`, `Ctrl+C` quit"), "\\fBq\\fR, \\fBCtrl+C\\fR quit");
}

TEST(Manual, HasTheSections) {
  for (const char* s : {"NAME", "SYNOPSIS", "DESCRIPTION", "COMMANDS", "OPTIONS", "SCENE FORMAT",
                        "VIEWER KEYS", "ENVIRONMENT", "EXIT STATUS", "EXAMPLES", "FILES"}) {
    TEST_CONTEXT("section " << s);
    CHECK(contains(page(), std::string("\n.SH ") + s + "\n"));
  }
  CHECK(contains(page(), ".TH RAYTERM 1 \"2026-01-02\" \"rayterm 9.9.9\""));
}

TEST(Manual, ListsEveryOptionKeywordAndControl) {
  for (const rt::OptionDoc& o : rt::option_docs()) {
    TEST_CONTEXT("option " << o.name);
    CHECK(contains(page(), ".TP\n\\fB" + rt::roff_code(o.name) + "\\fR"));
    CHECK(!rt::option_summary(o).empty());
  }
  for (const rt::KeywordRow& row : rt::keyword_table()) {
    TEST_CONTEXT("keyword " << row.keyword << " " << row.kind);
    CHECK(contains(page(), rt::roff_escape(row.builds).substr(0, 20)));
  }
  for (const rt::Control& c : rt::controls()) {
    TEST_CONTEXT("control " << c.doc_keys);
    CHECK(contains(page(), rt::roff_from_markdown(c.doc_keys)));
  }
}

TEST(Manual, LinesFitEightyColumnsWhereTheyCan) {
  size_t start = 0;
  while (start < page().size()) {
    const size_t end = page().find('\n', start);
    const std::string line = page().substr(start, end - start);
    start = end + 1;
    TEST_CONTEXT("line " << line);
    CHECK(line.size() <= 80 || line[0] == '.' || line.find(' ') == std::string::npos);
  }
}

// Every subcommand the docs describe is one that the command line accepts.
TEST(Commands, AreTheParsersSubcommands) {
  for (const rt::Subcommand& s : rt::kSubcommands) {
    TEST_CONTEXT("subcommand " << s.name);
    if (s.name.empty()) continue;
    auto parsed = rt::parse_command_line({std::string(s.name), "--help"});
    if (s.kind == rt::CommandKind::Bench) {
      REQUIRE(std::holds_alternative<rt::Command>(parsed));
      CHECK(std::get<rt::Command>(parsed).kind == rt::CommandKind::Bench);
      continue;
    }
    std::vector<std::string> args{std::string(s.name), "x.scene"};
    // explain also needs its cell.
    if (s.kind == rt::CommandKind::Explain) args.insert(args.end(), {"--pixel", "0", "0"});
    parsed = rt::parse_command_line(args);
    REQUIRE(std::holds_alternative<rt::Command>(parsed) ||
            s.kind == rt::CommandKind::Trace);  // trace also needs a ray
    if (s.kind != rt::CommandKind::Trace) CHECK(std::get<rt::Command>(parsed).kind == s.kind);
  }
}

TEST(Completion, OffersEveryOptionAndChoice) {
  const std::string bash = rt::bash_completion();
  const std::string zsh = rt::zsh_completion();
  for (const rt::OptionDoc& o : rt::option_docs()) {
    TEST_CONTEXT("option " << o.name);
    CHECK(contains(bash, std::string(o.name)));
    CHECK(contains(zsh, "'" + std::string(o.name) + "["));
    std::string words;
    for (const std::string_view c : o.choices) words.append(words.empty() ? "" : " ").append(c);
    if (!words.empty()) CHECK(contains(bash, "'" + words + "'"));
  }
  for (const std::string_view e : rt::kSceneExtensions)
    CHECK(contains(bash, "*." + std::string(e)));
  CHECK(contains(bash, "complete -F _rayterm rayterm"));
  CHECK(zsh.starts_with("#compdef rayterm\n"));
}
