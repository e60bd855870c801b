// Tests of src/scene/source_file.cpp: a file's bytes, and the same three errors for a missing
// path, a path that cannot be opened and a directory.
#include "scene/source_file.h"

#include <cstdio>
#include <string>
#include <variant>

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
