// Tests of src/scene/tokenizer.cpp: columns, comments, line endings, numbers.
#include "scene/tokenizer.h"

#include <string>

#include "harness/test.h"

namespace {

using rt::NumberStatus;

TEST(Tokenizer, WordsCarryLineAndColumn) {
  const auto lines = rt::tokenize("sphere  radius 1\n\n\tcone\tapex 0\n");
  REQUIRE(lines.size() == 2);
  CHECK_EQ(lines[0].number, 1);
  REQUIRE(lines[0].tokens.size() == 3);
  CHECK_EQ(std::string(lines[0].tokens[1].text), std::string("radius"));
  CHECK_EQ(lines[0].tokens[1].column, 9);
  CHECK_EQ(lines[1].number, 3);
  REQUIRE(lines[1].tokens.size() == 3);
  CHECK_EQ(lines[1].tokens[0].column, 2);  // a tab is one column
  CHECK_EQ(lines[1].tokens[1].column, 7);
}

TEST(Tokenizer, CommentsEndTheLineEvenInsideAWord) {
  const auto lines = rt::tokenize("# only a comment\nradius 1#two\n   # indented comment\n");
  REQUIRE(lines.size() == 1);
  CHECK_EQ(lines[0].number, 2);
  REQUIRE(lines[0].tokens.size() == 2);
  CHECK_EQ(std::string(lines[0].tokens[1].text), std::string("1"));
}

TEST(Tokenizer, CrlfAndNoFinalNewline) {
  const auto lines = rt::tokenize("a b\r\nc\r\nd");
  REQUIRE(lines.size() == 3);
  CHECK_EQ(std::string(lines[0].tokens[1].text), std::string("b"));
  CHECK_EQ(std::string(lines[1].tokens[0].text), std::string("c"));
  CHECK_EQ(lines[2].number, 3);
}

TEST(Tokenizer, ByteOrderMarkIsSkipped) {
  const auto lines = rt::tokenize("\xEF\xBB\xBFsphere");
  REQUIRE(lines.size() == 1);
  CHECK_EQ(std::string(lines[0].tokens[0].text), std::string("sphere"));
  CHECK_EQ(lines[0].tokens[0].column, 4);
}

struct NumberCase {
  const char* text;
  NumberStatus status;
  double value;
};

constexpr NumberCase kNumbers[] = {
    {"1", NumberStatus::Ok, 1.0},
    {"-2.5", NumberStatus::Ok, -2.5},
    {"+3", NumberStatus::Ok, 3.0},
    {"+.5", NumberStatus::Ok, 0.5},
    {".5", NumberStatus::Ok, 0.5},
    {"5.", NumberStatus::Ok, 5.0},
    {"1e-3", NumberStatus::Ok, 1e-3},
    {"1E2", NumberStatus::Ok, 100.0},
    {"1e-999", NumberStatus::Ok, 0.0},  // underflow: the nearest double
    {"0.0001e-400", NumberStatus::Ok, 0.0},
    {"1e999", NumberStatus::NotFinite, 0.0},
    {"-1e999", NumberStatus::NotFinite, 0.0},
    {"123456789e300", NumberStatus::Ok, 123456789e300},  // 1.2e308 < DBL_MAX
    {"123456789e305", NumberStatus::NotFinite, 0.0},
    {"0.0000001e316", NumberStatus::NotFinite, 0.0},
    {"nan", NumberStatus::NotFinite, 0.0},
    {"inf", NumberStatus::NotFinite, 0.0},
    {"-infinity", NumberStatus::NotFinite, 0.0},
    {"abc", NumberStatus::NotANumber, 0.0},
    {"x1", NumberStatus::NotANumber, 0.0},
    {"1x", NumberStatus::NotANumber, 0.0},
    {"1e", NumberStatus::NotANumber, 0.0},
    {"1.2.3", NumberStatus::NotANumber, 0.0},
    {"0x10", NumberStatus::NotANumber, 0.0},
    {"+", NumberStatus::NotANumber, 0.0},
    {"-", NumberStatus::NotANumber, 0.0},
    {"+-1", NumberStatus::NotANumber, 0.0},
    {"1,5", NumberStatus::NotANumber, 0.0},
};

TEST(Tokenizer, Numbers) {
  for (const NumberCase& c : kNumbers) {
    TEST_CONTEXT("number '" << c.text << "'");
    const rt::ParsedNumber n = rt::parse_number(c.text);
    CHECK(n.status == c.status);
    if (n.status == NumberStatus::Ok && c.status == NumberStatus::Ok) CHECK_EQ(n.value, c.value);
  }
}

}  // namespace
