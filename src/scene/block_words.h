// Words of a text read a block of whole lines at a time (LineBlocks), for the ASCII bodies of
// STL and PLY: the text is never held whole. A word never spans lines, so each block's words
// are those of a WordReader over it, its line numbers running on from the block before.
#pragma once

#include <cstring>
#include <optional>
#include <string_view>

#include "scene/line_blocks.h"
#include "scene/word_reader.h"

namespace rt {

class BlockWords {
 public:
  // What a NUL byte in the text does: nothing (it is part of a word), or end the words, for
  // a format to which a NUL byte means binary (STL); saw_nul() then tells.
  enum class Nul { InWord, Stops };

  // The words of `blocks`, the first of whose lines is `first_line`.
  BlockWords(LineBlocks& blocks, int first_line, Nul nul = Nul::InWord)
      : blocks_(blocks), words_(std::string_view{}, first_line), nul_(nul) {}

  // The next word, across line ends and blocks; nullopt at the end of the text, when the
  // reading stops (see LineBlocks::error()), or at a NUL byte that stops the words. The
  // word's text lasts until the next call.
  std::optional<Word> next() {
    for (;;) {
      if (saw_nul_ && nul_ == Nul::Stops) return std::nullopt;
      if (std::optional<Word> w = words_.next()) return w;
      if (!advance()) return std::nullopt;
    }
  }

  // What is left of the current line (WordReader::rest_of_line). Only after a word of that
  // line: a block holds whole lines, so the line is in it.
  std::string_view rest_of_line() { return words_.rest_of_line(); }

  // Where the reader stands: after the last word or line read.
  int line() const { return words_.line(); }
  int column() const { return words_.column(); }

  // Whether a block read so far held a NUL byte.
  bool saw_nul() const { return saw_nul_; }

  // Reads the blocks left, unparsed, to the end of the file or an error (each checked for a
  // NUL byte): for a format whose verdict depends on all its bytes.
  void drain() {
    while (advance()) {
    }
  }

 private:
  bool advance() {
    if (ended_) return false;
    const std::optional<std::string_view> block = blocks_.next();
    if (!block) {
      ended_ = true;
      return false;
    }
    if (!saw_nul_ && std::memchr(block->data(), '\0', block->size()) != nullptr) saw_nul_ = true;
    words_ = WordReader(*block, blocks_.first_line());
    return true;
  }

  LineBlocks& blocks_;
  WordReader words_;
  Nul nul_;
  bool saw_nul_ = false;
  bool ended_ = false;
};

}  // namespace rt
