// The lines of a text file one at a time, as tokens (tokenizer.h), read through LineBlocks:
// what the line-based formats (.scene, NFF, event scripts, ray lists) parse, holding only the
// lines of the statement they are reading. Each line's tokens view a copy of its own text,
// so they last until release(), whatever block the reading has reached.
#pragma once

#include <cstddef>
#include <deque>
#include <optional>
#include <string>
#include <string_view>

#include "scene/line_blocks.h"
#include "scene/source_location.h"
#include "scene/tokenizer.h"

namespace rt {

class TokenLines {
 public:
  explicit TokenLines(LineBlocks& blocks) : blocks_(&blocks) {}

  // The next line with tokens (blank and comment lines are skipped), or nullptr at the end
  // of the file and when the reading stops on an error (see error()). take() moves past it;
  // peek() does not. The line lasts until release().
  const TokenLine* peek();
  const TokenLine* take();
  // Reads on past up to `n` more lines without holding them, for a message that says how many
  // lines follow; returns how many there were. The lines taken so far stay.
  std::size_t skip(std::size_t n);
  // The lines taken so far are done with: their text may go (a peeked line stays).
  void release();
  // The line taken last is done with, and none is peeked after it: its text goes, the lines
  // taken before it stay (an NFF polygon's corner lines, one at a time, under its keyword's).
  void drop_last();
  // The lines held now, taken and peeked: for tests.
  std::size_t held() const { return held_.size(); }

  // Why the reading stopped early (LineBlocks::error()); nullopt while all goes well.
  const std::optional<ParseError>& error() const { return blocks_->error(); }

 private:
  struct Held {
    std::string text;
    TokenLine line;
  };
  bool read_line();

  LineBlocks* blocks_;
  std::string_view block_;  // what is left of the current block
  int block_line_ = 1;      // the number of block_'s first line
  std::deque<Held> held_;   // [0, taken_) taken, then at most one peeked line
  std::size_t taken_ = 0;
};

}  // namespace rt
