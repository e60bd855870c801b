// Lines into tokens, tokens into numbers.
#include "scene/tokenizer.h"

#include <charconv>
#include <cmath>
#include <system_error>

namespace rt {

namespace {

constexpr bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

constexpr bool is_digit(char c) { return c >= '0' && c <= '9'; }

// The tokens of one line (without its '\n'), up to a '#'.
std::vector<Token> split_line(std::string_view line, std::size_t first) {
  std::vector<Token> tokens;
  std::size_t i = first;
  while (i < line.size()) {
    if (line[i] == '#') break;
    if (is_space(line[i])) {
      ++i;
      continue;
    }
    const std::size_t start = i;
    while (i < line.size() && !is_space(line[i]) && line[i] != '#') ++i;
    tokens.push_back({line.substr(start, i - start), static_cast<int>(start) + 1});
  }
  return tokens;
}

// For a token that std::from_chars read as a valid number out of the range of double: the
// sign of its decimal exponent tells an overflow (|x| >= 1e0) from an underflow. The two
// limits (about 1.8e308 and 4.9e-324) are so far apart that counting digits is enough.
bool overflows(std::string_view text) {
  std::size_t i = (text[0] == '-') ? 1 : 0;
  int integer_digits = 0;         // significant digits before the point
  int leading_zero_fraction = 0;  // zeros after the point before the first non-zero digit
  bool seen_nonzero = false;
  for (; i < text.size() && is_digit(text[i]); ++i) {
    if (text[i] != '0') seen_nonzero = true;
    if (seen_nonzero) ++integer_digits;
  }
  if (i < text.size() && text[i] == '.') {
    for (++i; i < text.size() && is_digit(text[i]); ++i) {
      if (text[i] != '0') seen_nonzero = true;
      if (!seen_nonzero) ++leading_zero_fraction;
    }
  }
  // The mantissa is about 10^magnitude.
  const long magnitude = integer_digits > 0 ? integer_digits - 1 : -(leading_zero_fraction + 1);
  long exponent = 0;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    const bool negative = i < text.size() && text[i] == '-';
    if (i < text.size() && (text[i] == '-' || text[i] == '+')) ++i;
    for (; i < text.size() && is_digit(text[i]); ++i) {
      if (exponent < 1'000'000) exponent = 10 * exponent + (text[i] - '0');
    }
    if (negative) exponent = -exponent;
  }
  return magnitude + exponent >= 0;
}

}  // namespace

std::vector<TokenLine> tokenize(std::string_view text, int first_line) {
  std::vector<TokenLine> lines;
  int number = first_line;
  std::size_t start = 0;
  while (start <= text.size()) {
    // An empty line, the commonest blank one, without a search.
    if (start < text.size() && text[start] == '\n') {
      ++number;
      ++start;
      continue;
    }
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(start, end - start);
    const bool has_bom = number == 1 && line.substr(0, 3) == "\xEF\xBB\xBF";
    std::vector<Token> tokens = split_line(line, has_bom ? 3 : 0);
    if (!tokens.empty()) lines.push_back({number, std::move(tokens)});
    ++number;
    start = end + 1;
  }
  return lines;
}

ParsedNumber parse_number(std::string_view text) {
  // std::from_chars takes no leading '+'; accept one before a digit or a point.
  std::string_view digits = text;
  if (digits.size() > 1 && digits[0] == '+' && (is_digit(digits[1]) || digits[1] == '.')) {
    digits.remove_prefix(1);
  }
  if (digits.empty()) return {};
  double value = 0.0;
  const char* end = digits.data() + digits.size();
  const std::from_chars_result r = std::from_chars(digits.data(), end, value);
  if (r.ptr != end) return {};  // trailing characters, or nothing read at all
  if (r.ec == std::errc::result_out_of_range) {
    if (overflows(digits)) return {NumberStatus::NotFinite, 0.0};
    return {NumberStatus::Ok, digits[0] == '-' ? -0.0 : 0.0};
  }
  if (r.ec != std::errc{}) return {};
  if (!std::isfinite(value)) return {NumberStatus::NotFinite, 0.0};
  return {NumberStatus::Ok, value};
}

}  // namespace rt
