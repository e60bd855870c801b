// Files into bytes, with the reasons of the C library.
#include "scene/source_file.h"

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <system_error>

namespace rt {

std::variant<std::string, ParseError> read_source_file(const std::string& path,
                                                       std::string_view what) {
  const auto fail = [&](std::string_view step, std::error_code reason) {
    return ParseError{{path, 1, 1},
                      std::string(step) + " " + std::string(what) + ": " + reason.message()};
  };
  // A directory opens without complaint on some systems and fails only when read: say so
  // before opening, the same way everywhere.
  std::error_code ignored;
  if (std::filesystem::is_directory(path, ignored)) {
    return fail("cannot read", std::make_error_code(std::errc::is_a_directory));
  }
  errno = 0;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return fail("cannot open", {errno, std::generic_category()});
  std::string text;
  char buffer[1 << 14];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0) text.append(buffer, n);
  const bool read_failed = std::ferror(f) != 0;
  const int read_error = errno;
  std::fclose(f);
  if (read_failed) return fail("cannot read", {read_error, std::generic_category()});
  return text;
}

}  // namespace rt
