// Words of a text format read one at a time across lines (ASCII STL, the PLY header and its
// ASCII body), each with its 1-based line and byte column for error messages.
#pragma once

#include <algorithm>
#include <climits>
#include <cstddef>
#include <optional>
#include <string_view>

namespace rt {

struct Word {
  std::string_view text;
  int line = 0;
  int column = 0;
};

class WordReader {
 public:
  // The words of `text`, whose first line is line `first_line` of its file (a block of whole
  // lines, LineBlocks).
  explicit WordReader(std::string_view text, int first_line = 1) : text_(text), line_(first_line) {}

  // The next word, across line ends; nullopt at the end of the text.
  std::optional<Word> next() {
    skip_blanks(true);
    if (pos_ >= text_.size()) return std::nullopt;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !is_blank(text_[pos_]) && text_[pos_] != '\n') ++pos_;
    return Word{text_.substr(start, pos_ - start), line_, column(start)};
  }

  // What is left of the current line without its surrounding blanks (a name with spaces),
  // moving to the start of the next line.
  std::string_view rest_of_line() {
    skip_blanks(false);
    const std::size_t start = pos_;
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    std::size_t end = pos_;
    while (end > start && is_blank(text_[end - 1])) --end;
    if (pos_ < text_.size()) new_line();
    return text_.substr(start, end - start);
  }

  // Where the reader stands: after the last word or line read.
  int line() const { return line_; }
  int column() const { return column(pos_); }
  std::size_t offset() const { return pos_; }

 private:
  static bool is_blank(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
  }
  // Both numbers stop at INT_MAX: a text that is not capped (2^30 lines of 1 MiB, as
  // source_file.h caps files) has them wrong there, but never overflows.
  int column(std::size_t at) const {
    return static_cast<int>(std::min<std::size_t>(at - line_start_, INT_MAX - 1)) + 1;
  }
  void new_line() {
    ++pos_;
    if (line_ < INT_MAX) ++line_;
    line_start_ = pos_;
  }
  void skip_blanks(bool lines_too) {
    while (pos_ < text_.size()) {
      if (is_blank(text_[pos_])) {
        ++pos_;
      } else if (lines_too && text_[pos_] == '\n') {
        new_line();
      } else {
        break;
      }
    }
  }

  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t line_start_ = 0;
  int line_ = 1;
};

}  // namespace rt
