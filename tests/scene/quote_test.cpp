// Words of the user's input as error messages quote them: escaped and cut short.
#include "scene/quote.h"

#include <string>
#include <string_view>

#include "harness/test.h"

using namespace std::literals;

namespace {

struct QuoteCase {
  std::string_view word;
  std::string_view shown;  // quoted_word(word)
};

// Each byte class that escaped() treats on its own, alone and inside a word.
constexpr QuoteCase kQuoteCases[] = {
    {"sphere"sv, "'sphere'"sv},
    {""sv, "''"sv},
    {"it's"sv, "'it's'"sv},             // a quote inside stays: the length closes it
    {"\0Right"sv, "'\\0Right'"sv},      // NUL, which printf would stop at
    {"a\x1b[2Jb"sv, "'a\\x1b[2Jb'"sv},  // ESC: never sent to the terminal
    {"a\tb\nc\rd"sv, "'a\\tb\\nc\\rd'"sv},
    {"\x01\x1f\x7f"sv, "'\\x01\\x1f\\x7f'"sv},
    {"C:\\dir"sv, "'C:\\\\dir'"sv},  // the backslash, so every escape is unambiguous
    {"caf\xc3\xa9 \xe2\x80\xa6 \xf0\x9f\x99\x82"sv,  // valid UTF-8 of 2, 3 and 4 bytes: kept
     "'caf\xc3\xa9 \xe2\x80\xa6 \xf0\x9f\x99\x82'"sv},
    {"\xc2\x9b"
     "2J"sv,
     "'\\xc2\\x9b2J'"sv},            // U+009B, the C1 form of ESC [
    {"\xc2\xa0"sv, "'\xc2\xa0'"sv},  // U+00A0, the first character after C1: kept
    {"a\xff"
     "b"sv,
     "'a\\xffb'"sv},                                     // never valid in UTF-8
    {"\x80z"sv, "'\\x80z'"sv},                           // a stray continuation byte
    {"\xc3"sv, "'\\xc3'"sv},                             // cut short by the end
    {"\xe2\x80z"sv, "'\\xe2\\x80z'"sv},                  // cut short before an ASCII byte
    {"\xc0\xaf"sv, "'\\xc0\\xaf'"sv},                    // overlong '/'
    {"\xe0\x80\xaf"sv, "'\\xe0\\x80\\xaf'"sv},           // overlong '/' in three bytes
    {"\xed\xa0\x80"sv, "'\\xed\\xa0\\x80'"sv},           // a surrogate, U+D800
    {"\xf4\x90\x80\x80"sv, "'\\xf4\\x90\\x80\\x80'"sv},  // U+110000, beyond Unicode
    {"\xf4\x8f\xbf\xbf"sv, "'\xf4\x8f\xbf\xbf'"sv},      // U+10FFFF, the last: kept
};

}  // namespace

TEST(Quote, EscapesWhatIsNotPrintable) {
  for (const QuoteCase& c : kQuoteCases) {
    TEST_CONTEXT(std::string(c.shown));
    CHECK_EQ(rt::quoted_word(c.word), std::string(c.shown));
  }
}

TEST(Quote, KeepsAWordOfTheLimitWhole) {
  const std::string word(rt::kQuotedBytes, 'x');
  CHECK_EQ(rt::quoted_word(word), "'" + word + "'");
}

TEST(Quote, CutsALongWordAndGivesItsLength) {
  const std::string word(1 << 20, 'L');
  CHECK_EQ(rt::quoted_word(word),
           "'" + std::string(rt::kQuotedBytes, 'L') + "...' (1048576 bytes)");
  CHECK_EQ(rt::quoted_word(std::string(rt::kQuotedBytes + 1, 'x')),
           "'" + std::string(rt::kQuotedBytes, 'x') + "...' (65 bytes)");
}

TEST(Quote, CutsAtACharacterBoundary) {
  // 63 ASCII bytes then a 2-byte 'é': it would end at byte 65, so it is left out whole.
  const std::string word = std::string(rt::kQuotedBytes - 1, 'a') + "\xc3\xa9" + "zz";
  CHECK_EQ(rt::quoted_word(word), "'" + std::string(rt::kQuotedBytes - 1, 'a') + "...' (67 bytes)");
  // A broken byte is one byte long: it fills the limit exactly and is escaped.
  const std::string broken = std::string(rt::kQuotedBytes - 1, 'a') + "\xff" + "zz";
  CHECK_EQ(rt::quoted_word(broken),
           "'" + std::string(rt::kQuotedBytes - 1, 'a') + "\\xff...' (66 bytes)");
}

TEST(Quote, BoundsTheMessageOfAHostileWord) {
  // Every byte escaped at its widest (4 characters): the quote stays under 300 bytes.
  const std::string word(1 << 20, '\x1b');
  const std::string shown = rt::quoted_word(word);
  CHECK(shown.size() < 300);
  CHECK_EQ(shown.find('\x1b'), std::string::npos);
}
