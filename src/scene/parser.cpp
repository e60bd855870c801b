// The .scene parser: each line's keyword picks its row of the keyword table (keywords.h),
// the statement reader checks the line against the row's keys (statement.h), and the row's
// handler adds to the scene through the builder (scene_builder.h). The format is described in
// the README ("Scene format"); errors point at the offending word: the keyword for a missing
// key, the key for a wrong value count, the value for a bad number.
#include "scene/parser.h"

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "scene/keywords.h"
#include "scene/scene_builder.h"
#include "scene/source_file.h"
#include "scene/statement.h"
#include "scene/token_lines.h"
#include "scene/tokenizer.h"
#include "scene/quote.h"

namespace rt {

namespace {

// "(expected a, b or c)", the words that may stand where an unknown one was.
std::string expected(const std::vector<std::string_view>& words) {
  return "(expected " + or_list(words) + ")";
}

// The row a line's first words select: its keyword, and for keywords with kinds (light) the
// second word. Sets the statement's label ("light point") and the index of its first key.
std::variant<const KeywordRow*, ParseError> find_row(const SceneBuilder& b, const TokenLine& line,
                                                     Statement& s, std::size_t& first) {
  const Token& keyword = line.tokens[0];
  std::vector<const KeywordRow*> rows;
  std::vector<std::string_view> known;
  for (const KeywordRow& k : keyword_table()) {
    if (k.keyword == keyword.text) rows.push_back(&k);
    if (known.empty() || known.back() != k.keyword) known.push_back(k.keyword);
  }
  if (rows.empty()) {
    return b.error(line.number, keyword,
                   "unknown keyword " + quoted_word(keyword.text) + " " + expected(known));
  }
  first = 1;
  if (rows[0]->kind.empty()) return rows[0];
  std::vector<std::string_view> kinds;
  for (const KeywordRow* r : rows) kinds.push_back(r->kind);
  if (line.tokens.size() < 2) return s.error(keyword, "missing kind " + expected(kinds));
  const Token& kind = line.tokens[1];
  for (const KeywordRow* r : rows) {
    if (r->kind != kind.text) continue;
    s.label += " " + std::string(r->kind);
    first = 2;
    return r;
  }
  return s.error(kind, "unknown kind " + quoted_word(kind.text) + " " + expected(kinds));
}

// One line: find its row, read the line against the row's keys, hand it to the row's handler.
std::optional<ParseError> parse_line(SceneBuilder& b, const TokenLine& line) {
  Statement s;
  s.file = b.file();
  s.line = line.number;
  s.keyword = line.tokens[0];
  s.label = std::string(s.keyword.text);
  std::size_t first = 1;
  const auto found = find_row(b, line, s, first);
  if (const auto* e = std::get_if<ParseError>(&found)) return *e;
  const KeywordRow& row = *std::get<const KeywordRow*>(found);
  const std::span<const Token> words = std::span<const Token>(line.tokens).subspan(first);
  if (std::optional<ParseError> e = read_keys(words, row.form(), s)) return e;
  return row.handler(b, s, row);
}

}  // namespace

std::variant<Scene, ParseError> parse_scene(std::string_view text, const std::string& file_name) {
  return parse_scene(text, file_name, nullptr);
}

std::variant<Scene, ParseError> parse_scene(std::string_view text, const std::string& file_name,
                                            std::vector<ParseError>* warnings,
                                            const ProgressFor& progress) {
  return parse_scene(text, file_name, warnings, progress, MeshReading{});
}

std::variant<Scene, ParseError> parse_scene(std::string_view text, const std::string& file_name,
                                            std::vector<ParseError>* warnings,
                                            const ProgressFor& progress,
                                            const MeshReading& reading) {
  LineBlocks blocks(text);
  return parse_scene(blocks, file_name, warnings, progress, reading);
}

std::variant<Scene, ParseError> parse_scene(LineBlocks& blocks, const std::string& file_name,
                                            std::vector<ParseError>* warnings,
                                            const ProgressFor& progress,
                                            const MeshReading& reading) {
  SceneBuilder b(file_name);
  b.progress = progress;
  b.reading = reading;
  // One line at a time: the builder copies what it keeps (names, paths), never a token.
  TokenLines lines(blocks);
  // Whether the text goes on after the line being handled: the next line is peeked at (and
  // taken by the loop below), or the reading error met instead.
  b.statement_follows = [&lines] { return lines.peek() != nullptr || lines.error(); };
  b.text_may_wait = blocks.may_wait();
  for (const TokenLine* line = lines.take(); line; line = lines.take()) {
    if (std::optional<ParseError> e = parse_line(b, *line)) return *e;
    lines.release();
  }
  if (lines.error()) return *lines.error();
  // The meshes let go are stored once the whole text is accepted (a group left open is
  // refused by finish(), storing nothing).
  if (!b.unclosed_group()) {
    if (std::optional<ParseError> e = store_stood_in_meshes(b)) return *e;
  }
  if (warnings) *warnings = b.warnings;
  return b.finish();
}

std::variant<Scene, ParseError> load_scene_file(const std::string& path) {
  return load_scene_file(path, nullptr);
}

std::variant<Scene, ParseError> load_scene_file(const std::string& path,
                                                std::vector<ParseError>* warnings) {
  auto opened = SourceStream::open(path);
  if (auto* e = std::get_if<ParseError>(&opened)) return std::move(*e);
  LineBlocks blocks(std::get<SourceStream>(opened));
  return parse_scene(blocks, path, warnings);
}

}  // namespace rt
