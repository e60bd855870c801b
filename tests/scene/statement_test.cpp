// Tests of src/scene/statement.cpp alone: a made-up keyword's key table, read without any
// scene, so the grammar is checked apart from what the keywords build.
#include "scene/statement.h"

#include <string>
#include <string_view>

#include "harness/test.h"

namespace {

// A made-up keyword: `probe NAME at X Y Z  size S  [tag WORD]  [hollow]  [step X Y Z]…`,
// with the shared key `turn A` that `pivot X Y Z` may directly follow.
constexpr rt::KeySpec kProbeKeys[] = {
    rt::word_key("name", 1),
    rt::number_key("at", 3, rt::Rule::Any, 1),
    rt::number_key("size", 1, rt::Rule::Positive),
    rt::word_key("tag"),
    rt::flag_key("hollow"),
    {"step", rt::Values::Numbers, 3, -1, rt::Rule::Any, 0, 2, {}},
};
constexpr rt::KeySpec kSharedKeys[] = {
    {"turn", rt::Values::Numbers, 1, -1, rt::Rule::Any, 0, rt::kUnlimited, {}},
    {"pivot", rt::Values::Numbers, 3, -1, rt::Rule::Any, 0, rt::kUnlimited, "turn"},
};
constexpr rt::StatementForm kProbe{kProbeKeys, kSharedKeys, true};

struct Read {
  rt::Statement statement;
  std::string error;  // "" when the line was read
};

// `text` must outlive the statement, whose tokens view it.
Read read(std::string_view text) {
  const std::vector<rt::TokenLine> lines = rt::tokenize(text);
  Read r;
  r.statement.file = "p.txt";
  r.statement.line = lines[0].number;
  r.statement.keyword = lines[0].tokens[0];
  r.statement.label = "probe";
  const std::span<const rt::Token> words = std::span<const rt::Token>(lines[0].tokens).subspan(1);
  if (auto e = rt::read_keys(words, kProbe, r.statement)) r.error = e->to_string();
  return r;
}

std::string error_of(std::string_view text) { return read(text).error; }

TEST(Statement, ReadsKeysInAnyOrderWithTheirValues) {
  const std::string_view text = "probe p1 hollow size 2.5 at 1 -2 +3e1 turn 90 pivot 0 1 0 tag x";
  const Read r = read(text);
  REQUIRE(r.error.empty());
  const rt::Statement& s = r.statement;
  CHECK_EQ(s.word("name"), std::string("p1"));
  CHECK_EQ(s.number("size", 0), 2.5);
  CHECK_EQ(s.vec3("at", {}).z, 30.0);
  CHECK(s.has("hollow"));
  CHECK_EQ(s.word("tag"), std::string("x"));
  CHECK_EQ(s.number("missing", 7), 7.0);
  REQUIRE(s.entries.size() == 7u);
  CHECK_EQ(std::string(s.entries[5].spec->name), std::string("pivot"));
  CHECK_EQ(s.where("size").column, 17);
  CHECK_EQ(s.where("step").column, 1);  // not written: the keyword
}

TEST(Statement, ANameIsTheNextWordWhateverItIs) {
  const Read r = read("probe name at at 0 0 0 tag 5");
  REQUIRE(r.error.empty());
  CHECK_EQ(r.statement.word("name"), std::string("at"));
  CHECK_EQ(r.statement.word("tag"), std::string("5"));
}

struct ErrorCase {
  const char* text;
  const char* expected;
};

const ErrorCase kErrors[] = {
    {"probe p at 0 0 0 colour 1",
     "p.txt:1:18: error: probe: unknown key 'colour' (expected name, at, size, tag, hollow, "
     "step, turn or pivot)"},
    {"probe p at 0 0 0 size 1 2 wide",
     "p.txt:1:27: error: probe: unknown key 'wide' (expected name, at, size, tag, hollow, step, "
     "turn or pivot)"},
    {"probe p", "p.txt:1:1: error: probe: missing key 'at'"},
    {"probe at 0 0 0", "p.txt:1:1: error: probe: missing key 'name'"},
    {"probe p at 0 0", "p.txt:1:9: error: probe: 'at' takes 3 numbers, got 2"},
    {"probe p at 0 0 0 size", "p.txt:1:18: error: probe: 'size' takes 1 number, got 0"},
    {"probe p at 0 0 0 tag", "p.txt:1:18: error: probe: 'tag' takes 1 word, got 0"},
    {"probe p at 0 0 0 hollow 1", "p.txt:1:18: error: probe: 'hollow' takes no values, got 1"},
    {"probe p at 0 0 0 at 1 1 1", "p.txt:1:18: error: probe: repeated key 'at'"},
    {"probe p at 0 0 0 step 1 1 1 step 2 2 2 step 3 3 3",
     "p.txt:1:40: error: probe: 'step' may be given at most 2 times"},
    {"probe p at 0 0 x", "p.txt:1:16: error: probe: 'x' is not a number"},
    {"probe p at 0 0 1e999", "p.txt:1:16: error: probe: '1e999' is not a finite number"},
    {"probe p at 0 0 -2e30",
     "p.txt:1:16: error: probe: '-2e30' is beyond ±1e30, the largest number a scene may use"},
    {"probe p at 0 0 0 size 0", "p.txt:1:23: error: probe: 'size' must be positive, got 0"},
    {"probe p at 0 0 0 pivot 1 1 1",
     "p.txt:1:18: error: probe: 'pivot' must directly follow the values of a 'turn'"},
    {"probe p at 0 0 0 turn 1 size 1 pivot 1 1 1",
     "p.txt:1:32: error: probe: 'pivot' must directly follow the values of a 'turn'"},
};

TEST(Statement, EveryErrorAtItsWord) {
  for (const ErrorCase& c : kErrors) {
    TEST_CONTEXT("line: " << c.text);
    CHECK_EQ(error_of(c.text), std::string(c.expected));
  }
}

TEST(Statement, OrList) {
  CHECK_EQ(rt::or_list({}), std::string(""));
  CHECK_EQ(rt::or_list({"a"}), std::string("a"));
  CHECK_EQ(rt::or_list({"a", "b"}), std::string("a or b"));
  CHECK_EQ(rt::or_list({"a", "b", "c"}), std::string("a, b or c"));
}

// Each key is counted as it is read, not by scanning the entries so far: a line of 100,000
// keys is read whole, and the counts still hold at its end (a key over its cap, a missing
// one). Counting anew for each key was quadratic: 65,000 transforms on one line took 4.5 s.
TEST(Statement, ManyKeysOnOneLineAreEachCountedOnce) {
  std::string many = "probe p";
  for (int i = 0; i < 50'000; ++i) many += " turn 1 pivot 0 0 0";
  const std::string accepted = many + " at 0 0 0";
  const Read r = read(accepted);
  REQUIRE(r.error.empty());
  CHECK_EQ(r.statement.entries.size(), std::size_t{100'002});
  const std::string repeated = accepted + " step 1 1 1 step 2 2 2 step 3 3 3";
  CHECK_EQ(error_of(repeated), "p.txt:1:" + std::to_string(accepted.size() + 24) +
                                   ": error: probe: 'step' may be given at most 2 times");
  CHECK_EQ(error_of(many), std::string("p.txt:1:1: error: probe: missing key 'at'"));
}

}  // namespace
