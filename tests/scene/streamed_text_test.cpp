// Tests of ASCII STL and ASCII PLY read a block of lines at a time (stl_loader, ply_loader,
// block_words.h): the same mesh and the same errors, at the same line and column, as their
// text in memory at every chunk size; the text caps once a file is known to be text; and the
// vertex and list caps, checked before room is made.
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <climits>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "fifo_feed.h"
#include "harness/test.h"
#include "model_bytes.h"
#include "scene/mesh_file.h"
#include "scene/model_file.h"
#include "scene/ply_loader.h"
#include "scene/source_file.h"
#include "scene/stl_loader.h"
#include "scene/word_reader.h"

namespace {

using rt::FileFormat;
using rt::MeshData;
using rt::ParseError;

constexpr std::size_t kChunks[] = {1, 2, 7, rt::kReadChunkBytes};

std::string error_of(const std::variant<MeshData, ParseError>& result) {
  if (const auto* e = std::get_if<ParseError>(&result)) return e->to_string();
  return "(no error)";
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / name).string();
}

std::string temp_file(const std::string& name, const std::string& bytes) {
  const std::string path = temp_path(name);
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

// The file at `path` read by the streaming reader of `format` with the caps of its name,
// changed by `change`; errors inside the file are named "f"; `read` is told the most bytes
// read.
template <class Change>
std::variant<MeshData, ParseError> streamed(const std::string& path, FileFormat format,
                                            std::size_t chunk, Change change,
                                            std::uint64_t* read = nullptr) {
  rt::ReadLimits limits = rt::read_limits(path);
  limits.chunk_bytes = chunk;
  change(limits);
  const rt::ReadProgress progress = [read](std::uint64_t done, std::uint64_t) {
    if (read) *read = std::max(*read, done);
  };
  auto opened = rt::SourceStream::open(path, "file", limits, progress);
  if (auto* e = std::get_if<ParseError>(&opened)) return *e;
  rt::SourceStream& in = std::get<rt::SourceStream>(opened);
  return format == FileFormat::Stl ? rt::load_stl(in, "f") : rt::load_ply(in, "f");
}

std::variant<MeshData, ParseError> streamed(const std::string& path, FileFormat format,
                                            std::size_t chunk, std::uint64_t* read = nullptr) {
  return streamed(
      path, format, chunk, [](rt::ReadLimits&) {}, read);
}

// The two results are the same mesh, or the same error.
void check_same(const std::variant<MeshData, ParseError>& got,
                const std::variant<MeshData, ParseError>& expected) {
  CHECK_EQ(error_of(got), error_of(expected));
  const auto* a = std::get_if<MeshData>(&got);
  const auto* b = std::get_if<MeshData>(&expected);
  if (!a || !b) return;
  REQUIRE(a->positions.size() == b->positions.size());
  REQUIRE(a->triangles.size() == b->triangles.size());
  CHECK(a->positions == b->positions);
  CHECK(a->normals == b->normals);
  CHECK(a->colors == b->colors);
  for (std::size_t i = 0; i < a->triangles.size(); ++i) {
    CHECK(a->triangles[i].v == b->triangles[i].v);
    CHECK(a->triangles[i].n == b->triangles[i].n);
    CHECK(a->triangles[i].part == b->triangles[i].part);
  }
  CHECK(a->part_names == b->part_names);
}

// An ASCII STL of `n` facets in solid "grid", one word per line when `tall`, so that its
// lines cross many chunk borders.
std::string ascii_stl(int n, bool tall = false) {
  std::string s = "solid grid\n";
  const char* gap = tall ? "\n" : " ";
  for (int k = 0; k < n; ++k) {
    const std::string x = std::to_string(k);
    s += std::string("facet") + gap + "normal 0 0 1\n  outer" + gap + "loop\n";
    s += "    vertex " + x + " 0 0\n    vertex " + x + ".5 1 0\n    vertex " + x + " 1e-3 2\n";
    s += "  endloop\nendfacet\n";
  }
  return s + "endsolid grid\n";
}

// An ASCII PLY of `n` vertices along x and the n - 2 triangles of a fan over them.
std::string ascii_ply(int n) {
  std::string s = "ply\nformat ascii 1.0\ncomment a fan\nelement vertex " + std::to_string(n) +
                  "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\n"
                  "property uchar green\nproperty uchar blue\nelement face " +
                  std::to_string(n - 2) + "\nproperty list uchar int vertex_indices\nend_header\n";
  for (int k = 0; k < n; ++k) {
    s += std::to_string(k) + " " + std::to_string(k % 3) + " 0.25 " + std::to_string(k % 256) +
         " 7 9\n";
  }
  for (int k = 1; k + 1 < n; ++k) {
    s += "3 0 " + std::to_string(k) + " " + std::to_string(k + 1) + "\n";
  }
  return s;
}

// `text` with the first `word` after byte `after` replaced by `by`.
std::string replaced(std::string text, std::size_t after, const std::string& word,
                     const std::string& by) {
  const std::size_t at = text.find(word, after);
  REQUIRE(at != std::string::npos);
  return text.replace(at, word.size(), by);
}

std::string crlf(const std::string& text) {
  std::string out;
  for (const char c : text) out += c == '\n' ? std::string("\r\n") : std::string(1, c);
  return out;
}

struct Case {
  const char* what;
  std::string bytes;
  FileFormat format;
};

std::vector<Case> text_cases() {
  const std::string stl = ascii_stl(40), tall = ascii_stl(30, true), ply = ascii_ply(60);
  return {
      {"STL", stl, FileFormat::Stl},
      {"STL, a word a line", tall, FileFormat::Stl},
      {"STL, CRLF and a UTF-8 mark", "\xEF\xBB\xBF" + crlf(stl), FileFormat::Stl},
      {"STL, no last endsolid", stl.substr(0, stl.rfind("endsolid")), FileFormat::Stl},
      {"STL, bad number late", replaced(stl, 3000, "0.5", "0.5x"), FileFormat::Stl},
      {"STL, stray word late", replaced(tall, 2500, "endfacet", "endfacets"), FileFormat::Stl},
      {"STL, ends in a facet", stl.substr(0, 3001), FileFormat::Stl},
      {"STL, a NUL late", replaced(stl, 2000, "vertex", std::string("ver\0ex", 6)),
       FileFormat::Stl},
      {"STL, a NUL after an error",
       replaced(replaced(stl, 100, "loop", "lop"), 2000, "vertex", std::string("ver\0ex", 6)),
       FileFormat::Stl},
      {"PLY", ply, FileFormat::Ply},
      {"PLY, text after the data", ply + "trailing words\n", FileFormat::Ply},
      {"PLY, a UTF-8 mark", "\xEF\xBB\xBF" + ply, FileFormat::Ply},
      {"PLY, bad number late", replaced(ply, 900, " 7 ", " seven "), FileFormat::Ply},
      {"PLY, index out of range late", replaced(ply, ply.size() - 30, "3 0 ", "3 60 "),
       FileFormat::Ply},
      {"PLY, ends in the faces", ply.substr(0, ply.size() - 10), FileFormat::Ply},
  };
}

}  // namespace

// A file read a block of lines at a time gives what its text in memory gives: the mesh, or
// the error at the same line and column, errors after chunk borders included.
TEST(StreamedText, SameAsTheTextInMemory) {
  for (const Case& c : text_cases()) {
    TEST_CONTEXT(c.what);
    const auto expected = rt::parse_mesh(c.bytes, c.format, "f");
    const std::string path =
        temp_file(c.format == FileFormat::Stl ? "rayterm_text.stl" : "rayterm_text.ply", c.bytes);
    for (const std::size_t chunk : kChunks) {
      TEST_CONTEXT("chunks of " << chunk);
      check_same(streamed(path, c.format, chunk), expected);
    }
    std::filesystem::remove(path);
  }
}

TEST(StreamedText, ExpectedErrors) {
  const std::string stl = ascii_stl(40);
  const std::string late = replaced(stl, 3000, "0.5", "0.5x");
  // The word "30.5x" of facet 30, on its line 4: line 1 + 7 * 30 + 4.
  const std::size_t at = late.find("30.5x");
  const std::size_t column = at - late.rfind('\n', at);
  CHECK_EQ(column, std::size_t{12});
  CHECK_EQ(error_of(rt::parse_stl(late, "f")), "f:215:12: error: bad number '30.5x'");
  // A NUL byte anywhere makes the file binary, of the wrong size.
  const std::string nul = replaced(stl, 2000, "vertex", std::string("ver\0ex", 6));
  CHECK_EQ(error_of(rt::parse_stl(nul, "f")),
           "f:1:1: error: at byte 80: the header counts 1981816864 triangles, which take "
           "99090843284 bytes, but the file has " +
               std::to_string(nul.size()));
}

// A UTF-8 byte-order mark then a UTF-16 one: the first is skipped, and what follows it is not
// a `ply` line, at every chunk size (found by fuzz_source: a chunk that took the UTF-8 mark
// off before the first line was refused read the UTF-16 one as the file's own mark).
TEST(StreamedText, PlyMarkAfterAMarkAtEveryChunk) {
  const std::string bytes = "\xEF\xBB\xBF\xFE\xFFply\nformat ascii 1.0\nend_header\n";
  const auto expected = rt::parse_ply(bytes, "f");
  CHECK_EQ(error_of(expected), "f:1:1: error: not a PLY file (the first line must be 'ply')");
  const std::string path = temp_file("rayterm_marks.ply", bytes);
  for (const std::size_t chunk : {std::size_t{1}, std::size_t{2}, std::size_t{4}, std::size_t{7},
                                  std::size_t{8}, rt::kReadChunkBytes}) {
    TEST_CONTEXT("chunks of " << chunk);
    check_same(streamed(path, FileFormat::Ply, chunk), expected);
  }
  std::filesystem::remove(path);
}

namespace {

std::variant<MeshData, ParseError> through_fifo(const std::string& name, FileFormat format,
                                                const std::string& bytes, const std::string& filler,
                                                std::size_t chunk, std::uint64_t* read = nullptr) {
  const std::string path = temp_path(name);
  std::filesystem::remove(path);
  if (!rt_test::make_fifo(path)) return ParseError{{path, 1, 1}, "no FIFO"};
  const pid_t pid = rt_test::feed_fifo(path, bytes, filler);
  auto result = streamed(path, format, chunk, read);
  rt_test::wait_for(pid);
  std::filesystem::remove(path);
  return result;
}

}  // namespace

// From a pipe the text gives what it gives from a file.
TEST(StreamedText, ThroughAPipe) {
  for (const Case& c : text_cases()) {
    TEST_CONTEXT(c.what);
    const auto expected = rt::parse_mesh(c.bytes, c.format, "f");
    const char* name = c.format == FileFormat::Stl ? "rayterm_text.stl" : "rayterm_text.ply";
    for (const std::size_t chunk : {std::size_t{7}, rt::kReadChunkBytes}) {
      TEST_CONTEXT("chunks of " << chunk);
      check_same(through_fifo(name, c.format, c.bytes, "", chunk), expected);
    }
  }
}

// Once a file is known to be text, the text caps apply to it: a line past the line cap, or a
// line past the most lines, stops the reading there.
TEST(StreamedText, LineCaps) {
  const std::string long_line = "solid x\nfacet normal 0 0 " + std::string(rt::kMaxLineBytes, '1');
  const std::string stl = temp_file("rayterm_long.stl", long_line + "\n");
  std::uint64_t read = 0;
  CHECK_EQ(error_of(streamed(stl, FileFormat::Stl, 4096, &read)),
           stl +
               ":2:1: error: cannot read file: line 2 is longer than 1 MiB, the longest line "
               "rayterm reads");
  CHECK(read <= rt::kMaxLineBytes + 4096 + 84);
  std::filesystem::remove(stl);

  const auto few_lines = [](rt::ReadLimits& limits) { limits.max_lines = 20; };
  const std::string many = temp_file("rayterm_many.stl", ascii_stl(10));
  CHECK_EQ(error_of(streamed(many, FileFormat::Stl, 7, few_lines)),
           many +
               ":21:1: error: cannot read file: more than 20 lines, the most rayterm reads in "
               "one file");
  std::filesystem::remove(many);
  const std::string ply = temp_file("rayterm_many.ply", ascii_ply(20));
  CHECK_EQ(error_of(streamed(ply, FileFormat::Ply, 7, few_lines)),
           ply +
               ":21:1: error: cannot read file: more than 20 lines, the most rayterm reads in "
               "one file");
  // The header's lines count too: 12 lines are a header without its end.
  CHECK_EQ(error_of(streamed(ply, FileFormat::Ply, 7,
                             [](rt::ReadLimits& limits) { limits.max_lines = 12; })),
           ply +
               ":13:1: error: cannot read file: more than 12 lines, the most rayterm reads in "
               "one file");
  // A file shorter than a chunk is read whole at once, under the same caps.
  std::ofstream(ply, std::ios::binary) << ascii_ply(3) << std::string(rt::kMaxLineBytes + 1, ' ');
  CHECK_EQ(error_of(streamed(ply, FileFormat::Ply, rt::kReadChunkBytes)),
           ply +
               ":18:1: error: cannot read file: line 18 is longer than 1 MiB, the longest line "
               "rayterm reads");
  std::filesystem::remove(ply);

  // A binary STL has no lines: 2 MiB without a newline, and 200,000 newlines, read.
  // (Their floats, 0x61616161 and 0x0A0A0A0A, are in range.)
  std::string binary = model_bytes::binary_stl("x", {});
  const std::uint32_t n = 50'000;
  std::string count;
  model_bytes::put(count, n);
  binary.replace(80, 4, count);
  binary += std::string(50 * n / 2, 'a') + std::string(50 * n / 2, '\n');
  const std::string bin = temp_file("rayterm_lines.stl", binary);
  const auto mesh = streamed(bin, FileFormat::Stl, rt::kReadChunkBytes, few_lines);
  CHECK_EQ(error_of(mesh), std::string("(no error)"));
  if (const auto* m = std::get_if<MeshData>(&mesh)) CHECK_EQ(m->triangles.size(), std::size_t{n});
  std::filesystem::remove(bin);
}

// Line and column numbers stop at INT_MAX rather than overflow.
TEST(StreamedText, WordReaderNumbersSaturate) {
  rt::WordReader words("a\n\n\nb c", INT_MAX - 1);
  const std::optional<rt::Word> a = words.next(), b = words.next(), c = words.next();
  REQUIRE(a && b && c);
  CHECK_EQ(a->line, INT_MAX - 1);
  CHECK_EQ(b->line, INT_MAX);
  CHECK_EQ(b->column, 1);
  CHECK_EQ(c->line, INT_MAX);
  CHECK_EQ(c->column, 3);
}

namespace {

const std::string kBinaryVertices =
    "ply\nformat binary_little_endian 1.0\nelement vertex N\nproperty float x\n"
    "property float y\nproperty float z\nelement face 1\n"
    "property list uchar int vertex_indices\nend_header\n";
const std::string kAsciiVertices =
    "ply\nformat ascii 1.0\nelement vertex N\nproperty float x\nproperty float y\n"
    "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";

std::string with_count(const std::string& head, const std::string& n) {
  return replaced(head, 0, "vertex N", "vertex " + n);
}

}  // namespace

// A vertex count over the cap is refused at the header's count, before room is made or the
// data read: from a file, a pipe, or a pipe of endless data.
TEST(StreamedText, VertexCap) {
  const std::string message =
      "f:3:16: error: more than 32000000 vertices in one mesh, the most rayterm reads";
  for (const std::string& head : {kBinaryVertices, kAsciiVertices}) {
    TEST_CONTEXT(head.substr(4, 20));
    const std::string over = with_count(head, "32000001");
    CHECK_EQ(error_of(rt::parse_ply(over + "0 0 0\n", "f")), message);
    const std::string path = temp_file("rayterm_vertices.ply", over + "0 0 0\n");
    std::uint64_t read = 0;
    CHECK_EQ(error_of(streamed(path, FileFormat::Ply, 64, &read)), message);
    CHECK(read <= over.size() + 64);
    std::filesystem::remove(path);
    const std::string most = with_count(head, "2147483647");
    for (const std::string& filler : {std::string(4096, '\0'), std::string("1 2 3\n")}) {
      read = 0;
      CHECK_EQ(error_of(through_fifo("rayterm_vertices.ply", FileFormat::Ply, most, filler,
                                     rt::kReadChunkBytes, &read)),
               message);
      CHECK(read <= most.size() + rt::kReadChunkBytes);
    }
  }
  // At the cap, a file too small for its vertices: binary refused at the byte where the
  // reading would stop, before the data is read; ASCII where its text ends.
  const std::string binary = with_count(kBinaryVertices, "32000000");
  const std::string small = temp_file("rayterm_small.ply", binary + std::string(30, '\0'));
  std::uint64_t read = 0;
  CHECK_EQ(error_of(streamed(small, FileFormat::Ply, 64, &read)),
           "f:1:1: error: at byte " + std::to_string(binary.size() + 28) +
               ": the file ends inside the data");
  CHECK(read <= binary.size() + 64);
  const std::string ascii = with_count(kAsciiVertices, "32000000");
  std::ofstream(small, std::ios::binary) << ascii << "0 0 0\n1 0 0\n";
  CHECK_EQ(error_of(streamed(small, FileFormat::Ply, 64)),
           "f:12:1: error: the file ends inside the data");
  std::filesystem::remove(small);
}

// A binary PLY from a pipe is held as far as its fixed-size elements go (its vertices, here),
// a binary STL as far as its count gives, in memory or spilled to a temporary file: one whose
// data ends there is refused at the byte a regular file is, before room is made; a valid one
// is the same mesh.
TEST(StreamedText, BinaryPipesHeld) {
  std::string valid = with_count(kBinaryVertices, "3");
  for (int k = 0; k < 9; ++k) model_bytes::put(valid, k == 3 || k == 7 ? 1.0f : 0.0f);
  valid += '\3';
  for (const std::uint32_t v : {0u, 1u, 2u}) model_bytes::put(valid, v);
  const std::string stl = model_bytes::binary_stl(
      "x", {{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}}, {{{1, 0, 0}, {1, 1, 0}, {0, 1, 0}}}});
  std::string short_stl = stl;
  short_stl.replace(80, 4, std::string("\x00\x48\xE8\x01", 4));  // 32,000,000 triangles
  const std::string cut = with_count(kBinaryVertices, "32000000") + std::string(30, '\0');
  const std::string cut_error =
      "f:1:1: error: at byte " + std::to_string(cut.size() - 2) + ": the file ends inside the data";
  for (const std::size_t memory : {std::size_t{16}, rt::kHoldMemoryBytes}) {
    for (const std::size_t chunk : {std::size_t{7}, rt::kReadChunkBytes}) {
      TEST_CONTEXT(memory << " bytes in memory, chunks of " << chunk);
      const auto through = [&](const std::string& bytes, std::uint64_t* read,
                               FileFormat format = FileFormat::Ply) {
        const std::string path = temp_path("rayterm_held.ply");
        std::filesystem::remove(path);
        if (!rt_test::make_fifo(path)) return std::variant<MeshData, ParseError>(ParseError{});
        const pid_t pid = rt_test::feed_fifo(path, bytes);
        auto result = streamed(
            path, format, chunk,
            [memory](rt::ReadLimits& limits) { limits.hold_memory_bytes = memory; }, read);
        rt_test::wait_for(pid);
        std::filesystem::remove(path);
        return result;
      };
      check_same(through(valid, nullptr), rt::parse_ply(valid, "f"));
      std::uint64_t read = 0;
      CHECK_EQ(error_of(through(cut, &read)), cut_error);
      CHECK_EQ(read, cut.size());
      check_same(through(stl, nullptr, FileFormat::Stl), rt::parse_stl(stl, "f"));
      CHECK_EQ(error_of(through(short_stl, nullptr, FileFormat::Stl)),
               "f:1:1: error: at byte 80: the header counts 32000000 triangles, which take "
               "1600000084 bytes, but the file has 184");
      CHECK_EQ(error_of(through(stl + "more", nullptr, FileFormat::Stl)),
               "f:1:1: error: at byte 80: the header counts 2 triangles, which take 184 bytes, "
               "but the file has more");
    }
  }
}

// A binary STL from a pipe counting more triangles than the cap is refused at its count, before
// anything is held: the feeder never stops, and no more than a chunk past the header is read.
TEST(StreamedText, BinaryStlPipeOverTheCapIsNotHeld) {
  std::string head(80, '\0');
  model_bytes::put(head, std::uint32_t{40'000'000});  // 2,000,000,084 bytes: under the file cap
  const std::string path = temp_path("rayterm_capped.stl");
  std::filesystem::remove(path);
  REQUIRE(rt_test::make_fifo(path));
  const pid_t pid = rt_test::feed_fifo(path, head, std::string(4096, '\0'));
  std::uint64_t read = 0;
  const auto result = streamed(path, FileFormat::Stl, rt::kReadChunkBytes, &read);
  rt_test::wait_for(pid);
  std::filesystem::remove(path);
  CHECK_EQ(error_of(result),
           "f:1:1: error: at byte 80: more than 32000000 triangles in one mesh, the most rayterm "
           "reads");
  CHECK(read <= 84 + rt::kReadChunkBytes);
}

// A bare-named pipe whose count bytes could make it a binary STL is held to be told apart,
// but not when its first bytes already decide (found by review: a never-closing feeder was
// read on to the 2 GiB cap, into a temporary file, before a refusal that main gave at once):
// a count over the triangle cap is refused at its count, a foreign byte-order mark as such.
TEST(StreamedText, BarePipeRefusedByItsFirstBytesIsNotHeld) {
  std::string head(80, '\0');
  model_bytes::put(head, std::uint32_t{40'000'000});
  std::string utf16 = "\xFF\xFE";
  for (const char c : std::string(100, 'a')) utf16 += std::string{c, '\0'};
  struct Case {
    std::string bytes, filler, message;
  };
  const Case cases[] = {
      {head, std::string(4096, '\0'),
       ":1:1: error: at byte 80: more than 32000000 triangles in one mesh, the most rayterm "
       "reads"},
      {utf16, std::string("a\0", 2), ""},
  };
  for (const Case& c : cases) {
    const std::string path = temp_path("rayterm_bare_pipe");
    REQUIRE(rt_test::make_fifo(path));
    const pid_t pid = rt_test::feed_fifo(path, c.bytes, c.filler);
    std::vector<ParseError> warnings;
    const auto result = rt::load_scene_or_model(path, {}, &warnings);
    rt_test::wait_for(pid);
    std::filesystem::remove(path);
    REQUIRE(std::holds_alternative<ParseError>(result));
    const std::string message = std::get<ParseError>(result).to_string();
    TEST_CONTEXT(message);
    if (!c.message.empty()) {
      CHECK(message.ends_with(c.message));
    } else {
      CHECK(message.find("UTF-16") != std::string::npos);
    }
  }
}

// A face's list of more corners than the triangle cap allows is refused at its count, before
// its corners are held; records of no property cost nothing, however many.
TEST(StreamedText, ListAndElementCaps) {
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement nothing 4294967295\nelement face 1\n"
      "property list uint uint vertex_indices\nend_header\n";
  const std::size_t data = ply.size();
  for (int k = 0; k < 9; ++k) model_bytes::put(ply, k == 3 || k == 7 ? 1.0f : 0.0f);
  model_bytes::put(ply, std::uint32_t{4'000'000'000});
  CHECK_EQ(error_of(rt::parse_ply(ply + std::string(64, '\0'), "f")),
           "f:1:1: error: at byte " + std::to_string(data + 36) +
               ": more than 32000000 triangles in one mesh, the most rayterm reads");
  const std::string path = temp_file("rayterm_list.ply", ply);
  CHECK_EQ(error_of(streamed(path, FileFormat::Ply, 64)),
           "f:1:1: error: at byte " + std::to_string(data + 36) +
               ": more than 32000000 triangles in one mesh, the most rayterm reads");
  CHECK_EQ(error_of(through_fifo("rayterm_list.ply", FileFormat::Ply, ply, std::string(4096, '\1'),
                                 rt::kReadChunkBytes)),
           "f:1:1: error: at byte " + std::to_string(data + 36) +
               ": more than 32000000 triangles in one mesh, the most rayterm reads");
  std::filesystem::remove(path);
}

// A pipe whose count bytes could make it a binary STL is held whole to be told apart; as
// text it still gets the text caps, as the same bytes in a regular file do.
TEST(StreamedText, StlPipeThatMayBeBinaryKeepsTheLineCap) {
  std::string text = "solid x";
  text.resize(80, ' ');
  text += std::string("   \x01", 4);
  text += "\nfacet normal 0 0 " + std::string((std::size_t{1} << 20) + 10, '1') + "\n";
  const std::string tail =
      ":2:1: error: cannot read file: line 2 is longer than 1 MiB, the longest line rayterm reads";
  const std::string regular = temp_file("rayterm_maybe.stl", text);
  CHECK_EQ(error_of(streamed(regular, FileFormat::Stl, rt::kReadChunkBytes)), regular + tail);
  CHECK_EQ(error_of(through_fifo("rayterm_maybe_fifo.stl", FileFormat::Stl, text, "",
                                 rt::kReadChunkBytes)),
           temp_path("rayterm_maybe_fifo.stl") + tail);
  std::filesystem::remove(regular);
}

// A UTF-8 mark before a header that is not ASCII STL's (NUL bytes here) makes it neither the
// binary file nor the streamed text: it is read whole to be told apart, with the line caps on
// before the rest is read (found by review: a marked pipe of zeros was held whole, 528 MB for
// 300 MB, before "line 1 is longer"). A file and a pipe that never ends stop at the first line
// too long, a chunk past it at most, with the same message.
TEST(StreamedText, MarkedStlStopsAtItsFirstLongLine) {
  const std::string mark = "\xEF\xBB\xBF";
  constexpr std::size_t kLine = 1000, kChunk = 64;
  const auto small_caps = [](rt::ReadLimits& limits) {
    limits.max_line_bytes = kLine;
    limits.max_bytes = std::uint64_t{1} << 20;  // where a pipe read whole first would stop
  };
  const std::string tail =
      ":1:1: error: cannot read file: line 1 is longer than 1000 bytes, the "
      "longest line rayterm reads";
  const std::string regular = temp_file("rayterm_marked.stl", mark + std::string(500'000, '\0'));
  std::uint64_t read = 0;
  CHECK_EQ(error_of(streamed(regular, FileFormat::Stl, kChunk, small_caps, &read)), regular + tail);
  CHECK(read <= kLine + kChunk + 87);
  std::filesystem::remove(regular);

  const std::string path = temp_path("rayterm_marked_fifo.stl");
  REQUIRE(rt_test::make_fifo(path));
  const pid_t pid = rt_test::feed_fifo(path, mark, std::string(4096, '\0'));
  read = 0;
  const auto piped = streamed(path, FileFormat::Stl, kChunk, small_caps, &read);
  rt_test::wait_for(pid);
  std::filesystem::remove(path);
  CHECK_EQ(error_of(piped), path + tail);
  CHECK(read <= kLine + kChunk + 87);
}

// A header of blanks only (its count bytes too: at least 0x09090909 triangles, a binary size
// past the file cap) says nothing; what follows decides, as parse_stl finds: text beginning
// with "solid" and holding no NUL is ASCII STL, anything else a binary file of the wrong
// size. A regular file and a pipe read it as the bytes in memory are read, at every chunk and
// whether validated first or not (before, a pipe of such a header was read whole first: a
// 300 MB FIFO peaked at 528 MB). A pipe refused begins no storing pass when validated first;
// under the usual budget an ASCII one is stored as it is read (teed), and refused by that pass.
TEST(StreamedText, BlankHeaderStlToldApartByWhatFollows) {
  const std::string blank = std::string(40, ' ') + "\t\r\n" + std::string(41, ' ');
  const std::string facets = ascii_stl(3).substr(std::string("solid grid\n").size());
  const struct {
    const char* what;
    std::string bytes;
    bool ascii;  // read by the ASCII reader
  } cases[] = {
      {"ASCII after blank lines", blank + "\n \n\n\t\n  solid x\n" + facets, true},
      {"ASCII right after the header", blank + "SOLID x\n" + facets, true},
      {"ASCII, a bad last facet", blank + "\n\nsolid x\n" + facets + "facet normal 0 0 y\n", true},
      {"ASCII with a NUL further on", blank + "\nsolid x\n" + facets + std::string(3, '\0'), true},
      {"NUL bytes after blank lines", blank + "\n   \n" + std::string(300, '\0'), false},
      {"another word", blank + "\n\n  hello\n", false},
      {"a short word", blank + "\n\nsoli", false},
      {"blanks only", blank + std::string(5000, ' ') + "\n\n", false},
  };
  for (const auto& c : cases) {
    TEST_CONTEXT(c.what);
    const auto expected = rt::parse_mesh(c.bytes, FileFormat::Stl, "f");
    const bool refused = std::holds_alternative<ParseError>(expected);
    for (const std::uint64_t budget : {std::uint64_t{0}, rt::kStoreBudgetBytes}) {
      TEST_CONTEXT("budget " << budget);
      int stores = 0;
      const auto tuned = [&](rt::ReadLimits& limits) {
        limits.store_budget_bytes = budget;
        limits.on_store = [&stores] { ++stores; };
      };
      const std::string regular = temp_file("rayterm_blank.stl", c.bytes);
      for (const std::size_t chunk : kChunks) {
        TEST_CONTEXT("chunks of " << chunk);
        check_same(streamed(regular, FileFormat::Stl, chunk, tuned), expected);
      }
      std::filesystem::remove(regular);
      for (const std::size_t chunk : {std::size_t{5}, rt::kReadChunkBytes}) {
        TEST_CONTEXT("a pipe, chunks of " << chunk);
        const std::string path = temp_path("rayterm_blank_fifo.stl");
        REQUIRE(rt_test::make_fifo(path));
        const pid_t pid = rt_test::feed_fifo(path, c.bytes);
        stores = 0;
        const auto piped = streamed(path, FileFormat::Stl, chunk, tuned);
        rt_test::wait_for(pid);
        std::filesystem::remove(path);
        check_same(piped, expected);
        CHECK_EQ(stores, !refused || (c.ascii && budget > 0) ? 1 : 0);
      }
    }
  }
}
