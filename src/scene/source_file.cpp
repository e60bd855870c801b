// Files into bytes, with the reasons of the C library.
#include "scene/source_file.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace rt {

namespace {

// "2 GiB", "1 MiB", or a count of bytes for the smaller caps tests use.
std::string size_text(std::uint64_t bytes) {
  if (bytes >= (1u << 30) && bytes % (1u << 30) == 0) return std::to_string(bytes >> 30) + " GiB";
  if (bytes >= (1u << 20) && bytes % (1u << 20) == 0) return std::to_string(bytes >> 20) + " MiB";
  return std::to_string(bytes) + " bytes";
}

// The line structure of the bytes read so far: which line is open and how long it is. Lines
// are found with memchr, and an empty line without a call, so that neither long lines nor
// many blank ones cost more than a pass over their bytes.
struct LineCounter {
  int line = 1;
  std::size_t length = 0;
  // Counts `chunk`; false as soon as a line passes `max` bytes (0: no limit).
  bool add(const char* chunk, std::size_t n, std::size_t max) {
    if (max == 0) return true;
    const char* const end = chunk + n;
    for (const char* at = chunk; at < end;) {
      if (*at == '\n') {
        ++line;
        length = 0;
        ++at;
        continue;
      }
      const void* found = std::memchr(at, '\n', static_cast<std::size_t>(end - at));
      const char* stop = found ? static_cast<const char*>(found) : end;
      length += static_cast<std::size_t>(stop - at);
      if (length > max) return false;
      if (!found) break;
      ++line;
      length = 0;
      at = stop + 1;
    }
    return true;
  }
};

struct ByteOrderMark {
  std::string_view bytes;
  const char* encoding;
};

// UTF-32 before UTF-16: FF FE 00 00 begins with FF FE.
constexpr ByteOrderMark kForeignMarks[] = {
    {{"\xFF\xFE\x00\x00", 4}, "UTF-32 (little-endian)"},
    {{"\x00\x00\xFE\xFF", 4}, "UTF-32 (big-endian)"},
    {{"\xFF\xFE", 2}, "UTF-16 (little-endian)"},
    {{"\xFE\xFF", 2}, "UTF-16 (big-endian)"},
};

}  // namespace

std::variant<std::string_view, ParseError> skip_byte_order_mark(std::string_view text,
                                                                const std::string& file) {
  if (text.starts_with("\xEF\xBB\xBF")) return text.substr(3);
  for (const ByteOrderMark& mark : kForeignMarks) {
    if (text.starts_with(mark.bytes)) {
      return ParseError{{file, 1, 1}, "the file is in " + std::string(mark.encoding) +
                                          " (by its byte-order mark): rayterm reads UTF-8 text; "
                                          "convert it, e.g. with iconv -t UTF-8"};
    }
  }
  return text;
}

std::variant<std::string, ParseError> read_source_file(const std::string& path,
                                                       std::string_view what,
                                                       const ReadLimits& limits,
                                                       const ReadProgress& progress) {
  const auto fail = [&](std::string_view step, const std::string& reason, int line = 1) {
    return ParseError{{path, line, 1}, std::string(step) + " " + std::string(what) + ": " + reason};
  };
  const auto fail_errno = [&](std::string_view step, std::error_code reason) {
    return fail(step, reason.message());
  };
  const std::string too_large = "larger than " + size_text(limits.max_bytes) +
                                ", the largest file rayterm reads";
  // A directory opens without complaint on some systems and fails only when read: say so
  // before opening, the same way everywhere. A regular file too large is refused unread; one
  // of a known size gets its room at once, so the text is not copied as it grows.
  std::error_code ignored;
  if (std::filesystem::is_directory(path, ignored)) {
    return fail_errno("cannot read", std::make_error_code(std::errc::is_a_directory));
  }
  std::uint64_t total = 0;  // the size of a regular file: its room, and the progress' total
  if (std::filesystem::is_regular_file(path, ignored)) {
    const std::uintmax_t size = std::filesystem::file_size(path, ignored);
    if (!ignored && size > limits.max_bytes) return fail("cannot read", too_large);
    if (!ignored) total = size;
  }
  errno = 0;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return fail_errno("cannot open", {errno, std::generic_category()});
  // Devices, pipes and files that grow are read up to the same caps, never further: each
  // chunk is checked before the next is read.
  // The room for a file of known size includes the last read, which finds its end.
  const std::size_t chunk = std::max<std::size_t>(limits.chunk_bytes, 1);
  std::string text;
  if (total > 0) text.reserve(static_cast<std::size_t>(total) + chunk);
  LineCounter lines;
  for (;;) {
    const std::size_t before = text.size();
    text.resize(before + chunk);
    const std::size_t n = std::fread(text.data() + before, 1, chunk, f);
    text.resize(before + n);
    if (n == 0) break;
    if (text.size() > limits.max_bytes) {
      std::fclose(f);
      return fail("cannot read", too_large);
    }
    if (!lines.add(text.data() + before, n, limits.max_line_bytes)) {
      std::fclose(f);
      return fail("cannot read", "line " + std::to_string(lines.line) + " is longer than " +
                                     size_text(limits.max_line_bytes) +
                                     ", the longest line rayterm reads",
                  lines.line);
    }
    if (progress) progress(text.size(), total);  // once a chunk
  }
  if (progress) progress(text.size(), total);
  const bool read_failed = std::ferror(f) != 0;
  const int read_error = errno;
  std::fclose(f);
  if (read_failed) return fail_errno("cannot read", {read_error, std::generic_category()});
  if (limits.max_line_bytes > 0) {
    auto checked = skip_byte_order_mark(text, path);
    if (auto* e = std::get_if<ParseError>(&checked)) return std::move(*e);
    text.erase(0, text.size() - std::get<std::string_view>(checked).size());
  }
  return text;
}

}  // namespace rt
