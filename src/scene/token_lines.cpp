// Blocks of lines into token lines, one at a time.
#include "scene/token_lines.h"

#include <utility>
#include <vector>

namespace rt {

const TokenLine* TokenLines::peek() {
  if (held_.size() == taken_ && !read_line()) return nullptr;
  return &held_.back().line;
}

const TokenLine* TokenLines::take() {
  const TokenLine* line = peek();
  if (line) ++taken_;
  return line;
}

std::size_t TokenLines::skip(std::size_t n) {
  std::size_t skipped = 0;
  if (held_.size() > taken_ && skipped < n) {
    held_.pop_back();
    ++skipped;
  }
  while (skipped < n && read_line()) {
    held_.pop_back();
    ++skipped;
  }
  return skipped;
}

void TokenLines::release() {
  for (; taken_ > 0; --taken_) held_.pop_front();
}

void TokenLines::drop_last() {
  // Only the back of the deque: the lines before it stay where they are.
  if (taken_ > 0 && held_.size() == taken_) {
    held_.pop_back();
    --taken_;
  }
}

bool TokenLines::read_line() {
  for (;;) {
    if (block_.empty()) {
      const std::optional<std::string_view> next = blocks_->next();
      if (!next) return false;
      block_ = *next;
      block_line_ = blocks_->first_line();
    }
    // One line, without its '\n'.
    const std::size_t newline = block_.find('\n');
    const std::size_t end = newline == std::string_view::npos ? block_.size() : newline;
    const std::string_view text = block_.substr(0, end);
    const int number = block_line_;
    block_.remove_prefix(end == block_.size() ? end : end + 1);
    ++block_line_;
    // A blank or comment line, the commonest kind in a long file, needs no copy.
    const std::size_t first = text.find_first_not_of(" \t\r\v\f");
    if (first == std::string_view::npos || text[first] == '#') continue;
    // The tokens view the held copy, which stays where it is in the deque.
    Held& held = held_.emplace_back(Held{std::string(text), {}});
    std::vector<TokenLine> lines = tokenize(held.text, number);
    if (lines.empty()) {
      held_.pop_back();
      continue;
    }
    held.line = std::move(lines.front());
    return true;
  }
}

}  // namespace rt
