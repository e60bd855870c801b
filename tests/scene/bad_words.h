// Hostile and odd words, and how every error message quotes them (scene/quote.h): the rows
// that the scene, model, script and command-line tests feed through their own readers.
#pragma once

#include <string>
#include <vector>

namespace test {

struct BadWord {
  std::string what;
  std::string word;   // the bytes in the input
  std::string shown;  // the word as an error message quotes it
  bool splits;        // holds a byte that the line readers take as a word break
};

inline std::vector<BadWord> bad_words() {
  using namespace std::string_literals;
  return {
      {"NUL", "\0Right"s, "'\\0Right'", false},
      {"ESC", "a\x1b[2Jb", "'a\\x1b[2Jb'", false},
      {"tab", "a\tb", "'a\\tb'", true},
      {"invalid UTF-8", "caf\xc3\xa9\xff", "'caf\xc3\xa9\\xff'", false},
      {"valid UTF-8", "caf\xc3\xa9\xe2\x80\xa6", "'caf\xc3\xa9\xe2\x80\xa6'", false},
      {"1 MiB", std::string(1 << 20, 'L'), "'" + std::string(64, 'L') + "...' (1048576 bytes)",
       false},
  };
}

}  // namespace test
