// A text file that must be checked whole before anything is made of it (a `--rays` or an
// `--events` file: a bad line at its end gives its error and no output), read twice: first by
// a check that stores nothing, then again from the start by the parse that acts. A regular
// file is simply read again; a pipe's or a device's bytes are kept as the check reads them
// (SourceStream::tee: in memory up to kHoldMemoryBytes, then in a temporary file), so memory
// stays bounded whatever the file's length.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "scene/line_blocks.h"
#include "scene/source_file.h"
#include "scene/source_location.h"

namespace rt {

// Reads `in` through `check` (its error or the reading's comes back, the reading stopped
// there), then brings `in` back to its first byte for the second reading: nullopt when ready.
inline std::optional<ParseError> check_then_rewind(
    SourceStream& in, const std::string& file,
    const std::function<std::optional<ParseError>(LineBlocks&)>& check) {
  if (!in.tee()) return *in.error();
  {
    LineBlocks blocks(in);
    if (std::optional<ParseError> e = check(blocks)) {
      in.end_tee();
      return e;
    }
  }
  if (in.rewind()) return std::nullopt;
  if (in.error()) return *in.error();
  return ParseError{{file, 1, 1}, "cannot read " + in.what() + " twice"};
}

// What the second reading makes, handed on a piece at a time: `out` (which the reading appends
// to) goes to `write` each time it holds `piece` bytes or more, and what is left at flush().
// Once `write` returns false (it could not write), nothing more is handed on.
class PieceWriter {
 public:
  PieceWriter(std::string& out, std::size_t piece,
              const std::function<bool(std::string_view)>& write)
      : out_(out), piece_(piece), write_(write) {}
  // After the reading appended to `out`: false once writing failed (the reading stops).
  bool step() {
    if (out_.size() < piece_) return true;
    writing_ = write_(out_);
    out_.clear();
    return writing_;
  }
  void flush() {
    if (writing_ && !out_.empty()) writing_ = write_(out_);
    out_.clear();
  }

 private:
  std::string& out_;
  std::size_t piece_;
  const std::function<bool(std::string_view)>& write_;
  bool writing_ = true;
};

}  // namespace rt
