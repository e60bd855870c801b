// What the fuzz targets share: the input as text, a check that aborts (so libFuzzer and the
// replay driver both report it as a crash), and the scene file name that keeps a fuzzed
// `mesh file` line inside tests/fuzz/meshes/.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "scene/source_location.h"

namespace fuzz {

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// A broken promise of the code under test: print it and abort, which libFuzzer reports as
// a crash and saves the input.
#define FUZZ_CHECK(condition)                                                                 \
  do {                                                                                        \
    if (!(condition)) {                                                                       \
      std::fprintf(stderr, "%s:%d: FUZZ_CHECK failed: %s\n", __FILE__, __LINE__, #condition); \
      std::abort();                                                                           \
    }                                                                                         \
  } while (false)

// The file name fuzzed scene text is parsed as: relative mesh paths resolve next to it, in
// tests/fuzz/meshes/, which holds one small mesh of each format.
inline const std::string kSceneFile = RAYTERM_FUZZ_DIR "/meshes/fuzz.scene";

// Whether the text could name a file outside tests/fuzz/meshes/ (an absolute path, or one
// through a parent folder): such inputs are skipped, so that a fuzzed `mesh file /dev/zero`
// tests the read caps of the machine rather than the parser.
inline bool names_other_files(std::string_view text) {
  return text.find('/') != std::string_view::npos || text.find('\\') != std::string_view::npos;
}

// Every error is located: a file, a 1-based line and column, and a message.
inline void check_error(const rt::ParseError& e) {
  FUZZ_CHECK(!e.where.file.empty());
  FUZZ_CHECK(e.where.line >= 1);
  FUZZ_CHECK(e.where.column >= 1);
  FUZZ_CHECK(!e.message.empty());
}

// The bytes taken from the front of an input to choose options, the rest left as text.
class Options {
 public:
  Options(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  // The next byte modulo `n` (0 once the input is used up).
  int pick(int n) {
    if (size_ == 0) return 0;
    --size_;
    return *data_++ % n;
  }
  // The next `n` bytes, or as many as are left.
  std::string_view take(std::size_t n) {
    n = n < size_ ? n : size_;
    const std::string_view bytes = as_text(data_, n);
    data_ += n;
    size_ -= n;
    return bytes;
  }
  bool empty() const { return size_ == 0; }
  std::string_view rest() const { return as_text(data_, size_); }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
};

}  // namespace fuzz
