// Tests of src/scene/source_file.cpp: a file's bytes, and the same three errors for a missing
// path, a path that cannot be opened and a directory.
#include "scene/source_file.h"

#include <cstdio>
#include <string>
#include <variant>
#include <vector>

#include "harness/test.h"

namespace {

// The error text of reading `path`, or "read" when it could be read.
std::string error_of(const std::string& path, std::string_view what = "file") {
  const auto result = rt::read_source_file(path, what);
  if (const auto* e = std::get_if<rt::ParseError>(&result)) return e->to_string();
  return "read";
}

TEST(SourceFile, ReadsEveryByte) {
  const std::string bytes("a\r\nb\0c\n\xEF\xBB\xBF", 9);
  std::FILE* f = std::fopen("source_file_tmp.txt", "wb");
  REQUIRE(f != nullptr);
  std::fwrite(bytes.data(), 1, bytes.size(), f);
  std::fclose(f);
  const auto result = rt::read_source_file("source_file_tmp.txt");
  std::remove("source_file_tmp.txt");
  REQUIRE(std::holds_alternative<std::string>(result));
  CHECK_EQ(std::get<std::string>(result), bytes);
}

TEST(SourceFile, MissingPath) {
  CHECK_EQ(error_of("/nonexistent/dir/x.scene"),
           std::string("/nonexistent/dir/x.scene:1:1: error: cannot open file: "
                       "No such file or directory"));
}

TEST(SourceFile, PathThatCannotBeOpened) {
  // A file used as a folder: the open fails whatever the user's permissions (root included).
  std::FILE* f = std::fopen("source_file_tmp.obj", "wb");
  REQUIRE(f != nullptr);
  std::fclose(f);
  const std::string got = error_of("source_file_tmp.obj/inner.obj", "mesh file 'inner.obj'");
  std::remove("source_file_tmp.obj");
  CHECK_EQ(got, std::string("source_file_tmp.obj/inner.obj:1:1: error: cannot open mesh file "
                            "'inner.obj': Not a directory"));
}

TEST(SourceFile, Directory) {
  CHECK_EQ(error_of("/"), std::string("/:1:1: error: cannot read file: Is a directory"));
  CHECK_EQ(error_of(".", "mesh file '.'"),
           std::string(".:1:1: error: cannot read mesh file '.': Is a directory"));
}

}  // namespace

// The caps, made small: a regular file too large is refused unread, a device or a line
// too long as soon as the reading passes the cap, at the line's start.
TEST(SourceFile, Limits) {
  std::FILE* f = std::fopen("source_file_cap.txt", "wb");
  REQUIRE(f != nullptr);
  std::fputs("ab\ncdefgh\n", f);
  std::fclose(f);
  const auto read = [](const std::string& path, rt::ReadLimits limits) {
    const auto result = rt::read_source_file(path, "file", limits);
    if (const auto* e = std::get_if<rt::ParseError>(&result)) return e->to_string();
    return std::get<std::string>(result);
  };
  CHECK_EQ(read("source_file_cap.txt", {9, 0}),
           std::string("source_file_cap.txt:1:1: error: cannot read file: larger than 9 bytes, "
                       "the largest file rayterm reads"));
  CHECK_EQ(read("source_file_cap.txt", {100, 5}),
           std::string("source_file_cap.txt:2:1: error: cannot read file: line 2 is longer than "
                       "5 bytes, the longest line rayterm reads"));
  CHECK_EQ(read("source_file_cap.txt", {10, 6}), std::string("ab\ncdefgh\n"));
  std::remove("source_file_cap.txt");
  // /dev/zero has no end and no newline: the default line cap stops it at 1 MiB.
  CHECK_EQ(read("/dev/zero", {}),
           std::string("/dev/zero:1:1: error: cannot read file: line 1 is longer than 1 MiB, "
                       "the longest line rayterm reads"));
  CHECK_EQ(read("/dev/zero", {1u << 16, 0}),
           std::string("/dev/zero:1:1: error: cannot read file: larger than 65536 bytes, the "
                       "largest file rayterm reads"));
}

// Every chunk size reads the same bytes and stops at the same cap with the same location: a
// line, a CRLF and a byte-order mark split between two reads are still one.
TEST(SourceFile, ChunkBorders) {
  struct Case {
    const char* what;
    std::string bytes;
    rt::ReadLimits limits;
    std::string expected;  // the text read, or the error
  };
  const std::string path = "source_file_chunks.txt";
  const std::vector<Case> cases = {
      {"a line over the cap",
       "ab\r\ncdefgh\n",
       {100, 5},
       path + ":2:1: error: cannot read file: line 2 is longer than 5 bytes, the longest line "
              "rayterm reads"},
      {"lines at the cap", "abcde\r\nfghij\n\n", {100, 6}, "abcde\r\nfghij\n\n"},
      {"a file over the cap",
       "ab\ncdefgh\n",
       {9, 0},
       path + ":1:1: error: cannot read file: larger than 9 bytes, the largest file rayterm "
              "reads"},
      {"a UTF-8 mark", "\xEF\xBB\xBFsphere\n", {}, "sphere\n"},
      {"a UTF-16 mark",
       "\xFF\xFEs",
       {},
       path + ":1:1: error: the file is in UTF-16 (little-endian) (by its byte-order mark): "
              "rayterm reads UTF-8 text; convert it, e.g. with iconv -t UTF-8"},
  };
  for (const Case& c : cases) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    REQUIRE(f != nullptr);
    std::fwrite(c.bytes.data(), 1, c.bytes.size(), f);
    std::fclose(f);
    for (std::size_t chunk = 1; chunk <= c.bytes.size() + 1; ++chunk) {
      TEST_CONTEXT(c.what << ", chunks of " << chunk);
      rt::ReadLimits limits = c.limits;
      limits.chunk_bytes = chunk;
      const auto result = rt::read_source_file(path, "file", limits);
      const auto* e = std::get_if<rt::ParseError>(&result);
      CHECK_EQ(e ? e->to_string() : std::get<std::string>(result), c.expected);
    }
  }
  std::remove(path.c_str());
}
