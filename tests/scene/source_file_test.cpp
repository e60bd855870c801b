// Tests of src/scene/source_file.cpp: a file's bytes, and the same three errors for a missing
// path, a path that cannot be opened and a directory.
#include "scene/source_file.h"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "fifo_feed.h"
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

namespace {

// What a stream over a FIFO fed `bytes` gives after `step` (which may hold, read, rewind):
// the bytes it read, or its error.
template <class Step>
std::string through_fifo(const std::string& bytes, const rt::ReadLimits& limits, Step step) {
  const std::string path = "source_file_fifo";
  if (!rt_test::make_fifo(path)) return "no FIFO";
  const pid_t pid = rt_test::feed_fifo(path, bytes);
  auto opened = rt::SourceStream::open(path, "file", limits);
  std::string got = "not opened";
  if (auto* in = std::get_if<rt::SourceStream>(&opened)) {
    got = step(*in);
    if (in->error()) got = in->error()->to_string();
  }
  // The feeder writes all its bytes (or finds the FIFO closed) before it ends.
  opened = rt::ParseError{};
  rt_test::wait_for(pid);
  std::filesystem::remove(path);
  return got;
}

}  // namespace

// A pipe held (SourceStream::hold) is what a regular file is: its size known, read again from
// the first byte, the bytes looked at first handed back; in memory or, past the threshold
// (made small here), in a temporary file; at every chunk size.
TEST(SourceFile, HeldPipe) {
  const std::string bytes = "ab\ncdefgh\nij";
  for (const std::size_t memory : {std::size_t{3}, rt::kHoldMemoryBytes}) {
    for (std::size_t chunk = 1; chunk <= bytes.size() + 1; ++chunk) {
      TEST_CONTEXT("chunks of " << chunk << ", " << memory << " bytes in memory");
      rt::ReadLimits limits;
      limits.chunk_bytes = chunk;
      limits.hold_memory_bytes = memory;
      const auto twice = [](rt::SourceStream& in) {
        std::string out;
        in.read(out, 4);
        in.put_back(out);
        if (in.size() || !in.hold() || in.size() != 12u || in.bytes_read() != 4) return out;
        in.read_rest(out);
        if (!in.rewind() || in.bytes_read() != 4) return out;
        in.read_rest(out);
        return out;
      };
      CHECK_EQ(through_fifo(bytes, limits, twice), "ab\nc" + bytes + bytes);
      // Held at most 5 bytes past the 4 read: it has more, so no size, and no second pass.
      const auto partly = [](rt::SourceStream& in) {
        std::string out;
        in.read(out, 4);
        if (!in.hold(5) || in.size()) return std::string("held whole");
        in.read_rest(out);
        return out + (in.rewind() ? " rewound" : "");
      };
      CHECK_EQ(through_fifo(bytes, limits, partly), bytes);
      // Exactly 8 bytes past the 4 read: held whole.
      const auto exactly = [](rt::SourceStream& in) {
        std::string out;
        in.read(out, 4);
        return in.hold(8) ? std::to_string(in.size().value_or(0)) : "not held";
      };
      CHECK_EQ(through_fifo(bytes, limits, exactly), "12");
    }
  }
}

// A pipe teed (SourceStream::tee) keeps only what it reads after the tee began: a pass that
// stops early leaves the rest of the pipe unread, and a rewind serves the bytes kept (from
// memory or, past the threshold, the temporary file), then the pipe from where the pass
// stopped; its size is known only when the pass read to the end. At every chunk size.
TEST(SourceFile, TeedPipe) {
  const std::string bytes = "ab\ncdefgh\nij";
  for (const std::size_t memory : {std::size_t{0}, std::size_t{3}, rt::kHoldMemoryBytes}) {
    for (std::size_t chunk = 1; chunk <= bytes.size() + 1; ++chunk) {
      TEST_CONTEXT("chunks of " << chunk << ", " << memory << " bytes in memory");
      rt::ReadLimits limits;
      limits.chunk_bytes = chunk;
      limits.hold_memory_bytes = memory;
      // Two bytes read, two handed back: the tee begins with them waiting to be served.
      const auto early = [](rt::SourceStream& in) {
        std::string out;
        in.read(out, 4);
        in.put_back(out.substr(2));
        out.resize(2);
        if (!in.tee()) return out;
        std::string pass;
        in.read(pass, 5);
        if (!in.rewind() || in.size() || in.bytes_read() != 4) return out + " no rewind";
        in.read_rest(out);
        return out + (in.rewind() ? " rewound again" : "");
      };
      CHECK_EQ(through_fifo(bytes, limits, early), bytes);
      // Read to the end while teed: the size is known, and the stream rewinds as a file does.
      const auto whole = [](rt::SourceStream& in) {
        std::string out;
        in.read(out, 3);
        if (!in.tee()) return out;
        std::string pass;
        in.read_rest(pass);
        if (!in.rewind() || in.size() != 12u || in.bytes_read() != 3) return out + " no size";
        in.read_rest(out);
        if (!in.rewind()) return out + " no second rewind";
        std::string again;
        in.read_rest(again);
        return out + "|" + again;
      };
      CHECK_EQ(through_fifo(bytes, limits, whole), bytes + "|" + bytes.substr(3));
      // A tee ended keeps nothing more, and refuses a rewind.
      const auto ended = [](rt::SourceStream& in) {
        std::string out;
        if (!in.tee()) return out;
        in.read(out, 4);
        in.end_tee();
        in.read_rest(out);
        return out + (in.rewind() ? " rewound" : "");
      };
      CHECK_EQ(through_fifo(bytes, limits, ended), bytes);
    }
  }
}

// A pipe's record (ReadLimits::record) keeps each byte of the source once, in order, whatever
// holds, tees and rewinds a reader makes above it, at every chunk size; open_record reads them
// back as a regular file of their size (a rewind goes to its first byte). Without a temporary
// file the record is lost and the reading goes on; reading it back says why.
TEST(SourceFile, RecordKeepsEachByteOnce) {
  const std::string bytes = "ab\ncdefgh\nij";
  for (std::size_t chunk = 1; chunk <= bytes.size() + 1; ++chunk) {
    TEST_CONTEXT("chunks of " << chunk);
    rt::ReadLimits limits;
    limits.chunk_bytes = chunk;
    limits.hold_memory_bytes = 3;
    const auto teed = [](rt::SourceStream& in) {
      std::string out;
      in.read(out, 4);
      in.put_back(out);
      if (!in.tee()) return std::string("no tee");
      std::string pass;
      in.read(pass, 6);
      if (!in.rewind()) return std::string("no rewind");
      out.clear();
      in.read_rest(out);
      return out;
    };
    const auto held = [](rt::SourceStream& in) {
      std::string out;
      in.read(out, 4);
      in.put_back(out);
      if (!in.hold()) return std::string("no hold");
      out.clear();
      in.read_rest(out);
      return in.rewind() ? out : std::string("no rewind");
    };
    limits.record = std::make_shared<rt::SourceRecord>();
    CHECK_EQ(through_fifo(bytes, limits, held), bytes);
    CHECK_EQ(limits.record->size(), std::uint64_t{bytes.size()});
    limits.record = std::make_shared<rt::SourceRecord>();
    CHECK_EQ(through_fifo(bytes, limits, teed), bytes);
    rt::SourceRecord& record = *limits.record;
    CHECK(!record.lost());
    CHECK_EQ(record.size(), std::uint64_t{bytes.size()});
    auto again = rt::SourceStream::open_record(record, "source_file_fifo", "file", limits);
    REQUIRE(std::holds_alternative<rt::SourceStream>(again));
    rt::SourceStream& in = std::get<rt::SourceStream>(again);
    CHECK_EQ(in.size(), std::optional<std::uint64_t>(bytes.size()));
    std::string first, second;
    CHECK(in.read_rest(first) && in.rewind() && in.read_rest(second));
    CHECK_EQ(first, bytes);
    CHECK_EQ(second, bytes);
  }
  rt::ReadLimits no_file;
  no_file.no_temporary_file = true;
  no_file.record = std::make_shared<rt::SourceRecord>();
  const auto whole = [](rt::SourceStream& in) {
    std::string out;
    in.read_rest(out);
    return out;
  };
  CHECK_EQ(through_fifo(bytes, no_file, whole), bytes);
  REQUIRE(no_file.record->lost().has_value());
  const auto lost = rt::SourceStream::open_record(*no_file.record, "p", "file", no_file);
  REQUIRE(std::holds_alternative<rt::ParseError>(lost));
  CHECK_EQ(std::get<rt::ParseError>(lost).to_string(),
           std::string("p:1:1: error: cannot read file: cannot keep the pipe in a temporary "
                       "file: No space left on device"));
}

// A pipe with a record holds no more than kStoringHoldMemoryBytes in memory, whatever its
// hold_memory_bytes: the record has every byte on disk already, and a mesh kept up to the
// budget may be held beside it. Without a record the same pipe is held in memory.
TEST(SourceFile, RecordedPipeHoldsLittleInMemory) {
  std::string bytes;
  while (bytes.size() <= rt::kStoringHoldMemoryBytes) bytes += "v 1 2 3\n";
  const auto held = [](rt::SourceStream& in) {
    if (!in.hold()) return std::string("no hold");
    return std::to_string(in.held_in_memory());
  };
  rt::ReadLimits limits;
  CHECK_EQ(through_fifo(bytes, limits, held), std::to_string(bytes.size()));
  limits.record = std::make_shared<rt::SourceRecord>();
  CHECK_EQ(through_fifo(bytes, limits, held), "0");
  CHECK_EQ(limits.record->size(), std::uint64_t{bytes.size()});
}

// A teed pass is read under the caps in force: a line too long stops it there.
TEST(SourceFile, TeeStopsAtTheCaps) {
  rt::ReadLimits lines{100, 5};
  lines.chunk_bytes = 2;
  lines.hold_memory_bytes = 1;
  const auto teed = [](rt::SourceStream& in) {
    std::string out;
    if (!in.tee() || !in.read_rest(out)) return std::string("stopped");
    return out;
  };
  CHECK_EQ(through_fifo("ab\ncdefgh\n", lines, teed),
           std::string("source_file_fifo:2:1: error: cannot read file: line 2 is longer than 5 "
                       "bytes, the longest line rayterm reads"));
  rt::ReadLimits no_file;
  no_file.hold_memory_bytes = 3;
  no_file.no_temporary_file = true;
  CHECK_EQ(through_fifo("ab\ncd\n", no_file, teed),
           std::string("source_file_fifo:1:1: error: cannot read file: cannot hold the pipe in a "
                       "temporary file: No space left on device"));
}

// Held under the caps in force, as read: a line too long or a pipe too large stops the hold
// there; /dev/zero as text stops at its 1 MiB line, not at 2 GiB. No temporary file is the
// error saying so.
TEST(SourceFile, HoldStopsAtTheCaps) {
  const auto hold = [](rt::SourceStream& in) { return std::string(in.hold() ? "held" : "no"); };
  rt::ReadLimits lines{100, 5};
  lines.chunk_bytes = 2;
  lines.hold_memory_bytes = 1;
  CHECK_EQ(through_fifo("ab\ncdefgh\n", lines, hold),
           std::string("source_file_fifo:2:1: error: cannot read file: line 2 is longer than 5 "
                       "bytes, the longest line rayterm reads"));
  CHECK_EQ(through_fifo("ab\ncdefgh\n", {9, 0}, hold),
           std::string("source_file_fifo:1:1: error: cannot read file: larger than 9 bytes, the "
                       "largest file rayterm reads"));
  rt::ReadLimits no_file;
  no_file.hold_memory_bytes = 3;
  no_file.no_temporary_file = true;
  CHECK_EQ(through_fifo("ab\ncd\n", no_file, hold),
           std::string("source_file_fifo:1:1: error: cannot read file: cannot hold the pipe in a "
                       "temporary file: No space left on device"));
  no_file.hold_memory_bytes = 6;
  CHECK_EQ(through_fifo("ab\ncd\n", no_file, hold), std::string("held"));
  auto zero = rt::SourceStream::open("/dev/zero");
  REQUIRE(std::holds_alternative<rt::SourceStream>(zero));
  rt::SourceStream& in = std::get<rt::SourceStream>(zero);
  CHECK(!in.hold());
  CHECK(in.bytes_read() <= rt::kMaxLineBytes + rt::kReadChunkBytes);
  REQUIRE(in.error().has_value());
  CHECK_EQ(in.error()->to_string(),
           std::string("/dev/zero:1:1: error: cannot read file: line 1 is longer than 1 MiB, the "
                       "longest line rayterm reads"));
}

// Newlines handed back are served first, before the bytes handed back, as a count.
TEST(SourceFile, NewlinesHandedBack) {
  const auto back = [](rt::SourceStream& in) {
    std::string out;
    in.read(out, 2);
    in.put_back(out);
    in.put_back_newlines(3);
    out.clear();
    in.read(out, 4);
    in.read_rest(out);
    return out;
  };
  CHECK_EQ(through_fifo("ab\ncd", {}, back), std::string("\n\n\nab\ncd"));
}
