// A text file handed to its parser a block of whole lines at a time, so that no text format
// holds a whole file: at most one chunk (ReadLimits::chunk_bytes) and one line
// (ReadLimits::max_line_bytes) are in memory at once, whatever the file's size. A parser
// reads `for (auto block = blocks.next(); block; block = blocks.next())`, then checks
// `blocks.error()`; line numbers run on from block to block (first_line()).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "scene/source_file.h"
#include "scene/source_location.h"

namespace rt {

// OBJ's and MTL's rule for a line that continues (scene/obj_lines.h), here so that LineBlocks
// ends its blocks by the rule their parsers join by. A physical line (its '\n' left off)
// loses its `#` comment, then its trailing blanks (and the '\r' of "\r\n"); a `\` then at
// its end is taken off too, and joins the next line to it.
struct StatementLine {
  std::string_view text;  // what is left of the line: its words
  bool continues = false;
};
StatementLine cut_statement_line(std::string_view line);

class LineBlocks {
 public:
  // Where a block may end. Every line ends a block by default; OBJ and MTL join a line ending
  // in `\` (blanks after it allowed) to the next, so a block never ends after such a line.
  enum class Joins { None, Backslash };

  // The blocks of a text file being read (its limits must have a line cap). The first block
  // has its byte-order mark checked as read_source_file does: a UTF-8 one is skipped, a
  // UTF-16 or UTF-32 one is the error. A stream whose first lines were read already (to tell
  // its format) starts at `first_line` > 1, its mark checked then.
  explicit LineBlocks(SourceStream& in, Joins joins = Joins::None, int first_line = 1);
  // The rest of a text file whose start its reader has read itself (a header): `read` holds
  // the bytes read and not yet parsed, from the start of line `first_line`; no byte-order
  // mark is checked. The lines must be counted (SourceStream::count_lines).
  LineBlocks(SourceStream& in, std::string read, int first_line);
  // Text already in memory: one block, the whole text as given (an empty text has none), its
  // first line numbered `first_line`.
  explicit LineBlocks(std::string_view text, int first_line = 1);

  // The next block: one or more whole lines, each ending in '\n' except perhaps the file's
  // last; never empty. The view lasts until the next call. nullopt at the end of the file,
  // and when the reading stops on an error (see error()): an error at a line (a line cap) is
  // reported after the lines before it are handed out, whatever the chunk size, so that a
  // parser's own error in them comes first, as in reading order.
  std::optional<std::string_view> next();

  // The 1-based number of the first line of the block next() returned last.
  int first_line() const { return first_line_; }

  // Why the reading stopped early: a cap passed, the system's reason, a foreign byte-order
  // mark. nullopt while all goes well.
  const std::optional<ParseError>& error() const { return error_; }

  // Whether the lines come from a pipe or a device, so that asking for the next one may wait
  // for its writer (false for text in memory and for a regular file).
  bool may_wait() const { return in_ && !in_->size(); }

 private:
  void fill();
  void stop_before(int line, ParseError error);
  bool skip_mark();
  std::size_t block_end() const;

  SourceStream* in_ = nullptr;
  Joins joins_ = Joins::None;
  std::string buffer_;       // [taken_, size) is not handed out yet
  std::size_t taken_ = 0;    // bytes of buffer_ handed out by the last next()
  std::string_view memory_;  // the text of the in-memory form, until handed out
  bool started_ = false;
  bool ended_ = false;
  int first_line_ = 1;
  int next_line_ = 1;
  std::optional<ParseError> error_;
  std::optional<ParseError> stop_;  // met while reading; error_ once the lines before it are out
};

}  // namespace rt
