// The golden-file helpers shared by the golden tests: read a golden, compare a frame with it
// (printing the first differing row and column), or rewrite it when RAYTERM_UPDATE_GOLDEN
// is set (to anything but 0):
//     RAYTERM_UPDATE_GOLDEN=1 ctest --test-dir build -R app
#pragma once

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "harness/test.h"

namespace golden {

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The files of `dir` whose name ends in `extension` (".scene", ".nff"), sorted, so that a
// loop over them runs in the same order on every file system.
inline std::vector<std::filesystem::path> files_in(const std::filesystem::path& dir,
                                                   const std::string& extension) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() == extension) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

inline bool updating() {
  const char* v = std::getenv("RAYTERM_UPDATE_GOLDEN");
  return v && *v && std::string(v) != "0";
}

// "row R, column C" (1-based, columns in bytes of the stored text) of the first difference,
// with the text from there on in both, for a readable failure.
inline std::string first_difference(const std::string& got, const std::string& expected) {
  size_t i = 0;
  while (i < got.size() && i < expected.size() && got[i] == expected[i]) ++i;
  if (i == got.size() && i == expected.size()) return "equal";
  const size_t line_start = i == 0 ? 0 : expected.rfind('\n', i - 1) + 1;  // npos + 1 == 0
  const long row = std::count(expected.begin(), expected.begin() + long(i), '\n') + 1;
  const auto excerpt = [i](const std::string& s) {
    return i >= s.size() ? std::string("(end)") : "'" + s.substr(i, 40) + "'";
  };
  return "row " + std::to_string(row) + ", column " + std::to_string(i - line_start + 1) +
         ": got " + excerpt(got) + ", golden " + excerpt(expected);
}

// `got` must equal the golden file byte for byte (or becomes it when updating). A failure is
// reported at the caller's file and line.
inline void check(const std::filesystem::path& path, const std::string& got, const char* file,
                  int line) {
  if (updating()) {
    std::ofstream(path, std::ios::binary) << got;
    return;
  }
  if (!std::filesystem::exists(path)) {
    test::report_failure(file, line, "no golden frame " + path.string());
    return;
  }
  const std::string expected = read_file(path);
  if (got != expected) {
    test::report_failure(file, line,
                         path.filename().string() + ": " + first_difference(got, expected));
  }
}

}  // namespace golden

#define CHECK_GOLDEN(path, got) ::golden::check((path), (got), __FILE__, __LINE__)
