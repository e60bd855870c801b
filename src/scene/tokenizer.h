// The lexical layer shared by rayterm's line-based text formats: text split into lines, each
// line into whitespace-separated tokens that remember their 1-based column, `#` comments
// dropped; and a locale-independent number reader that tells a bad number from a
// non-finite one.
#pragma once

#include <string_view>
#include <vector>

namespace rt {

// One word of a line. `text` views the caller's buffer, which must outlive the token.
struct Token {
  std::string_view text;
  int column = 0;  // 1-based, in bytes (a tab counts as one)
};

// The tokens of one line; lines with no tokens (blank or comment only) are not returned.
struct TokenLine {
  int number = 0;  // 1-based
  std::vector<Token> tokens;
};

// Lines end at '\n'; a '\r' before it (CRLF) is whitespace like ' ', '\t', '\v' and '\f'.
// '#' starts a comment wherever it appears, also inside a word. A UTF-8 byte order mark at
// the start of the text is skipped (the columns still count its bytes). `first_line` numbers
// the text's first line: a block of a longer file (LineBlocks) starts where the last ended.
std::vector<TokenLine> tokenize(std::string_view text, int first_line = 1);

enum class NumberStatus { Ok, NotANumber, NotFinite };

struct ParsedNumber {
  NumberStatus status = NumberStatus::NotANumber;
  double value = 0.0;  // meaningful only when status is Ok
};

// Reads a whole token as a decimal number ("1", "-2.5", "+3", ".5", "1e-3"), independent of
// the C locale. "nan", "inf" and values beyond the range of double ("1e999") are NotFinite;
// a value too small for a double ("1e-999") reads as zero, the nearest double.
ParsedNumber parse_number(std::string_view text);

}  // namespace rt
