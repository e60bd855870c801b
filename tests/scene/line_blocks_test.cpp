// Tests of src/scene/line_blocks.cpp: a text file in blocks of whole lines, at every chunk
// size, with line numbers running on, lines joined by `\` kept together, and the caps.
#include "scene/line_blocks.h"

#include <algorithm>
#include <cstdio>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "harness/test.h"
#include "scene/token_lines.h"

namespace {

struct Block {
  std::string text;
  int first_line = 0;
};

struct Blocks {
  std::vector<Block> blocks;
  std::string error;  // "" when the reading went well
};

void write_file(const char* path, const std::string& bytes) {
  std::FILE* f = std::fopen(path, "wb");
  REQUIRE(f != nullptr);
  std::fwrite(bytes.data(), 1, bytes.size(), f);
  std::fclose(f);
}

// Every block of `path` read with `limits`, or the error that stopped the reading.
Blocks read_blocks(const std::string& path, rt::ReadLimits limits,
                   rt::LineBlocks::Joins joins = rt::LineBlocks::Joins::None) {
  Blocks out;
  auto opened = rt::SourceStream::open(path, "file", limits);
  if (const auto* e = std::get_if<rt::ParseError>(&opened)) {
    out.error = e->to_string();
    return out;
  }
  rt::LineBlocks blocks(std::get<rt::SourceStream>(opened), joins);
  for (auto b = blocks.next(); b; b = blocks.next()) {
    out.blocks.push_back({std::string(*b), blocks.first_line()});
  }
  if (blocks.error()) out.error = blocks.error()->to_string();
  return out;
}

std::string joined(const Blocks& b) {
  std::string all;
  for (const Block& block : b.blocks) all += block.text;
  return all;
}

// Each block holds whole lines, numbered from where the last one ended.
void check_whole_lines(const Blocks& b, const std::string& text) {
  CHECK_EQ(joined(b), text);
  int line = 1;
  for (std::size_t i = 0; i < b.blocks.size(); ++i) {
    const std::string& t = b.blocks[i].text;
    CHECK(!t.empty());
    if (i + 1 < b.blocks.size()) CHECK_EQ(t.back(), '\n');
    CHECK_EQ(b.blocks[i].first_line, line);
    line += static_cast<int>(std::count(t.begin(), t.end(), '\n'));
  }
}

}  // namespace

TEST(LineBlocks, WholeLinesAtEveryChunkSize) {
  const std::string text = "first line\n\n  x 1 2\r\nlonger line with words\nno newline at end";
  write_file("line_blocks_tmp.txt", text);
  for (std::size_t chunk : {1u, 2u, 3u, 7u, 11u, 4096u}) {
    const Blocks b = read_blocks("line_blocks_tmp.txt", {1000, 100, chunk});
    CHECK_EQ(b.error, std::string());
    check_whole_lines(b, text);
    // No block is longer than the chunk it came from plus the line left open before it.
    for (const Block& block : b.blocks) CHECK(block.text.size() <= chunk + 100);
  }
  std::remove("line_blocks_tmp.txt");
}

TEST(LineBlocks, BackslashJoinsLinesIntoOneBlock) {
  const std::string text = "f 1 2 \\\n3 4\nv 1 \\  \r\n  2 \\\n 3\nend\n";
  write_file("line_blocks_tmp.txt", text);
  for (std::size_t chunk : {1u, 2u, 5u, 4096u}) {
    const Blocks b = read_blocks("line_blocks_tmp.txt", {1000, 100, chunk},
                                 rt::LineBlocks::Joins::Backslash);
    CHECK_EQ(b.error, std::string());
    check_whole_lines(b, text);
    // A block never ends after a line that a `\` joins to the next.
    for (const Block& block : b.blocks) {
      const std::size_t last = block.text.find_last_not_of(" \t\r\n");
      CHECK(last == std::string::npos || block.text[last] != '\\');
    }
  }
  // Without joins the same text splits after the first line at a small chunk.
  const Blocks plain = read_blocks("line_blocks_tmp.txt", {1000, 100, 1});
  CHECK_EQ(plain.blocks.front().text, std::string("f 1 2 \\\n"));
  std::remove("line_blocks_tmp.txt");
}

// The one rule by which OBJ and MTL lines continue, for LineBlocks and both parsers alike:
// the comment goes first, then the trailing blanks, then a final `\`.
TEST(LineBlocks, StatementLineRule) {
  struct Case {
    std::string_view line, text;
    bool continues;
  };
  const Case cases[] = {
      {"f 1 2 3", "f 1 2 3", false},
      {"f 1 2 \\", "f 1 2 ", true},
      {"f 1 2 \\ \t\r", "f 1 2 ", true},
      {"f 1 2 \\ # more", "f 1 2 ", true},
      {"f 1 2 # a note \\", "f 1 2", false},
      {"# a note \\", "", false},
      {"\\", "", true},
      {"a\\b", "a\\b", false},
      {"  \r", "", false},
      {"", "", false},
  };
  for (const Case& c : cases) {
    TEST_CONTEXT("line '" << c.line << "'");
    const rt::StatementLine got = rt::cut_statement_line(c.line);
    CHECK_EQ(got.text, c.text);
    CHECK_EQ(got.continues, c.continues);
  }
}

TEST(LineBlocks, JoinedLinesAreCappedAsOneLine) {
  write_file("line_blocks_tmp.txt", "ok\nab \\\ncd \\\nef\n");
  const Blocks b =
      read_blocks("line_blocks_tmp.txt", {1000, 6, 2}, rt::LineBlocks::Joins::Backslash);
  CHECK_EQ(b.error, std::string("line_blocks_tmp.txt:2:1: error: cannot read file: line 2 and "
                                "the lines joined to it by '\\' are longer than 6 bytes, the "
                                "longest line rayterm reads"));
  CHECK_EQ(joined(b), std::string("ok\n"));
  std::remove("line_blocks_tmp.txt");
}

TEST(LineBlocks, ByteOrderMarks) {
  write_file("line_blocks_tmp.txt", "\xEF\xBB\xBFsphere\nx\n");
  const Blocks utf8 = read_blocks("line_blocks_tmp.txt", {1000, 100, 1});
  check_whole_lines(utf8, "sphere\nx\n");
  write_file("line_blocks_tmp.txt", std::string("\xFF\xFEs\0", 4));
  CHECK_EQ(read_blocks("line_blocks_tmp.txt", {1000, 100, 3}).error,
           std::string("line_blocks_tmp.txt:1:1: error: the file is in UTF-16 (little-endian) "
                       "(by its byte-order mark): rayterm reads UTF-8 text; convert it, e.g. "
                       "with iconv -t UTF-8"));
  write_file("line_blocks_tmp.txt", "a");  // shorter than any mark
  check_whole_lines(read_blocks("line_blocks_tmp.txt", {1000, 100, 1}), "a");
  write_file("line_blocks_tmp.txt", "");
  const Blocks empty = read_blocks("line_blocks_tmp.txt", {1000, 100, 1});
  CHECK_EQ(empty.blocks.size(), std::size_t{0});
  CHECK_EQ(empty.error, std::string());
  std::remove("line_blocks_tmp.txt");
}

TEST(LineBlocks, StopsAtTheStreamsCaps) {
  write_file("line_blocks_tmp.txt", "ab\ncdefgh\nij\n");
  const Blocks long_line = read_blocks("line_blocks_tmp.txt", {1000, 5, 2});
  CHECK_EQ(long_line.error, std::string("line_blocks_tmp.txt:2:1: error: cannot read file: line "
                                        "2 is longer than 5 bytes, the longest line rayterm "
                                        "reads"));
  CHECK_EQ(joined(long_line), std::string("ab\n"));  // the lines before it, never a part
  std::remove("line_blocks_tmp.txt");
  // /dev/zero: no newline, so the line cap stops it after a few chunks.
  const Blocks zero = read_blocks("/dev/zero", {1 << 20, 64, 16});
  CHECK_EQ(zero.blocks.size(), std::size_t{0});
  CHECK_EQ(zero.error, std::string("/dev/zero:1:1: error: cannot read file: line 1 is longer "
                                   "than 64 bytes, the longest line rayterm reads"));
}

// The line count is capped so that every line number fits an int: a file of 2 GiB of
// newlines would otherwise pass INT_MAX.
TEST(LineBlocks, LineCountCap) {
  const auto error_of = [](const std::string& text) {
    write_file("line_blocks_tmp.txt", text);
    const Blocks b = read_blocks("line_blocks_tmp.txt", {1000, 100, 1, 2});
    std::remove("line_blocks_tmp.txt");
    return b.error;
  };
  CHECK_EQ(error_of("a\nb\n"), std::string());
  CHECK_EQ(error_of("a\nb"), std::string());
  const std::string refused = "line_blocks_tmp.txt:3:1: error: cannot read file: more than 2 "
                              "lines, the most rayterm reads in one file";
  CHECK_EQ(error_of("a\nb\nc"), refused);
  CHECK_EQ(error_of("a\nb\n\n"), refused);
  CHECK_EQ(error_of("\n\n\n\n"), refused);
  CHECK_EQ(rt::kMaxLines, 1 << 30);
}

TEST(LineBlocks, TextInMemoryIsOneBlock) {
  rt::LineBlocks blocks(std::string_view("a\nb"));
  const auto b = blocks.next();
  REQUIRE(b.has_value());
  CHECK_EQ(std::string(*b), std::string("a\nb"));
  CHECK_EQ(blocks.first_line(), 1);
  CHECK(!blocks.next().has_value());
  CHECK(!blocks.error().has_value());
  rt::LineBlocks none(std::string_view{});
  CHECK(!none.next().has_value());
}

// TokenLines::drop_last lets a statement of many lines (an NFF polygon's corners) hold one line
// at a time: the line taken last goes, the statement's first line stays, and a peeked line
// keeps the one before it (the deque's back only).
TEST(TokenLines, DropLastKeepsTheLinesBeforeIt) {
  std::string text = "p 1000\n";
  for (int i = 0; i < 1000; ++i) text += std::to_string(i) + " 0 0\n\n# c\n";
  text += "s 0 0 0 1\n";
  rt::LineBlocks blocks{std::string_view(text)};
  rt::TokenLines lines(blocks);
  const rt::TokenLine* keyword = lines.take();
  REQUIRE(keyword != nullptr);
  for (int i = 0; i < 1000; ++i) {
    const rt::TokenLine* corner = lines.take();
    REQUIRE(corner != nullptr);
    CHECK_EQ(corner->tokens[0].text, std::to_string(i));
    CHECK_EQ(corner->number, 2 + 3 * i);
    CHECK_EQ(lines.held(), std::size_t{2});
    lines.drop_last();
    CHECK_EQ(lines.held(), std::size_t{1});
  }
  CHECK_EQ(keyword->tokens[1].text, std::string_view("1000"));
  CHECK_EQ(keyword->number, 1);
  const rt::TokenLine* next = lines.peek();
  REQUIRE(next != nullptr);
  lines.drop_last();  // the peeked line follows the keyword's: both stay
  CHECK_EQ(lines.held(), std::size_t{2});
  CHECK_EQ(lines.take(), next);
  lines.release();
  CHECK_EQ(lines.held(), std::size_t{0});
}
