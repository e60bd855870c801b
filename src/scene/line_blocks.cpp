// Text into blocks of whole lines, read a chunk at a time.
#include "scene/line_blocks.h"

#include <algorithm>
#include <utility>
#include <variant>

namespace rt {

namespace {

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// Whether the line of `text` that ends at text[newline] == '\n' joins the next one to it.
bool joins_next(std::string_view text, std::size_t newline) {
  const std::size_t before = newline == 0 ? std::string_view::npos : text.rfind('\n', newline - 1);
  const std::size_t start = before == std::string_view::npos ? 0 : before + 1;
  return cut_statement_line(text.substr(start, newline - start)).continues;
}

}  // namespace

StatementLine cut_statement_line(std::string_view line) {
  if (const std::size_t hash = line.find('#'); hash != std::string_view::npos) {
    line = line.substr(0, hash);
  }
  while (!line.empty() && is_blank(line.back())) line.remove_suffix(1);
  if (line.empty() || line.back() != '\\') return {line, false};
  line.remove_suffix(1);
  return {line, true};
}

LineBlocks::LineBlocks(SourceStream& in, Joins joins, int first_line)
    : in_(&in), joins_(joins), started_(first_line > 1), next_line_(first_line) {}

LineBlocks::LineBlocks(SourceStream& in, std::string read, int first_line)
    : in_(&in),
      buffer_(std::move(read)),
      started_(true),
      first_line_(first_line),
      next_line_(first_line) {}

LineBlocks::LineBlocks(std::string_view text, int first_line)
    : memory_(text),
      started_(true),
      ended_(true),
      first_line_(first_line),
      next_line_(first_line) {}

std::optional<std::string_view> LineBlocks::next() {
  first_line_ = next_line_;
  if (in_ == nullptr) {
    if (memory_.empty()) return std::nullopt;
    return std::exchange(memory_, std::string_view{});
  }
  // What the last call handed out is done with: keep only the line it left open.
  buffer_.erase(0, taken_);
  taken_ = 0;
  if (error_) return std::nullopt;
  if (!started_) {
    started_ = true;
    if (!skip_mark()) return std::nullopt;
  }
  for (;;) {
    std::size_t end = block_end();
    if (end == 0 && ended_ && !stop_) end = buffer_.size();
    if (end > 0) {
      taken_ = end;
      const std::string_view block(buffer_.data(), end);
      next_line_ = first_line_ + static_cast<int>(std::count(block.begin(), block.end(), '\n'));
      return block;
    }
    if (stop_) {
      error_ = std::exchange(stop_, std::nullopt);
      return std::nullopt;
    }
    if (ended_) return std::nullopt;
    fill();
  }
}

// The reading stops on `error`, once the lines before `line` are handed out: a parser then
// meets the first error in reading order (its own in those lines, else this one), whatever
// the chunk that brought both. The lines from `line` on are dropped.
void LineBlocks::stop_before(int line, ParseError error) {
  std::size_t keep = 0;
  for (int n = next_line_; n < line; ++n) {
    const std::size_t newline = buffer_.find('\n', keep);
    if (newline == std::string::npos) break;
    keep = newline + 1;
  }
  buffer_.resize(keep);
  stop_ = std::move(error);
  ended_ = true;
}

void LineBlocks::fill() {
  const std::size_t chunk = in_->chunk_bytes();
  const std::size_t got = in_->read(buffer_, chunk);
  if (const auto& e = in_->error()) {
    // A line cap names the line it stopped at; the size cap and the system's errors stop at
    // 1:1, before every line this chunk brought.
    stop_before(e->where.line, *e);
    return;
  }
  if (got < chunk) ended_ = true;
  // A line is capped by the stream; lines joined by `\` are capped here, as one line.
  const std::size_t cap = in_->max_line_bytes();
  const std::size_t end = block_end();
  if (joins_ == Joins::Backslash && cap > 0 && buffer_.size() - end > cap) {
    // The joined lines start after the last line that may end a block.
    const int line = first_line_ + static_cast<int>(std::count(buffer_.begin(),
                                                               buffer_.begin() + end, '\n'));
    stop_before(line, ParseError{{in_->path(), line, 1},
                                 "cannot read " + in_->what() + ": line " + std::to_string(line) +
                                     " and the lines joined to it by '\\' are longer than " +
                                     byte_size_text(cap) + ", the longest line rayterm reads"});
  }
}

bool LineBlocks::skip_mark() {
  // Enough bytes to tell the longest mark (four bytes), or the whole of a shorter file.
  while (buffer_.size() < 4 && !ended_) fill();
  auto checked = skip_byte_order_mark(buffer_, in_->path());
  if (auto* e = std::get_if<ParseError>(&checked)) {
    error_ = std::move(*e);
    return false;
  }
  buffer_.erase(0, buffer_.size() - std::get<std::string_view>(checked).size());
  return true;
}

std::size_t LineBlocks::block_end() const {
  std::size_t newline = buffer_.rfind('\n');
  if (joins_ == Joins::Backslash) {
    while (newline != std::string::npos && joins_next(buffer_, newline)) {
      newline = newline == 0 ? std::string::npos : buffer_.rfind('\n', newline - 1);
    }
  }
  return newline == std::string::npos ? 0 : newline + 1;
}

}  // namespace rt
