// Tests of src/scene/keywords.cpp: the README's keyword table ("Scene format") lists exactly
// the code's rows, keys, required keys, value counts and "builds" lines, in the same order;
// and every shape row builds the kind of shape it names.
#include "scene/keywords.h"

#include <filesystem>
#include <set>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "harness/test.h"
#include "scene/parser.h"
#include "scene/scene_builder.h"
#include "scene/source_file.h"

namespace {

// ---------------------------------------------------------------------------------------
// The README's side, read from the Markdown.

struct DocKey {
  std::string name;       // "" for values right after the keyword (background's `R G B`)
  int values = -1;        // the placeholders after the key (`eye X Y Z`: 3), -1 when none
  bool required = false;  // written in bold
};

struct DocRow {
  std::string keyword, kind;
  bool leading_name = false;  // `material NAME`
  std::vector<DocKey> keys;
  std::string builds;
};

std::string repo_file(const char* name) {
  return (std::filesystem::path(__FILE__).parent_path() / ".." / ".." / name).string();
}

std::vector<std::string> words_of(std::string_view text) {
  std::vector<std::string> words;
  for (const rt::TokenLine& line : rt::tokenize(text)) {
    for (const rt::Token& t : line.tokens) words.emplace_back(t.text);
  }
  return words;
}

bool is_placeholder(const std::string& word) {
  return !word.empty() && word[0] >= 'A' && word[0] <= 'Z';
}

// The cells of a table line, split at '|' but not at an escaped "\|".
std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> cells(1);
  for (std::size_t i = 1; i + 1 < line.size(); ++i) {
    if (line[i] == '\\' && line[i + 1] == '|') {
      cells.back() += '|';
      ++i;
    } else if (line[i] == '|') {
      cells.emplace_back();
    } else {
      cells.back() += line[i];
    }
  }
  for (std::string& c : cells) {
    const std::size_t first = c.find_first_not_of(' ');
    c = first == std::string::npos ? "" : c.substr(first, c.find_last_not_of(' ') - first + 1);
  }
  return cells;
}

// The contents of the `code spans` of a text.
std::vector<std::string> spans_of(std::string_view text) {
  std::vector<std::string> spans;
  for (std::size_t i = text.find('`'); i != std::string_view::npos; i = text.find('`', i + 1)) {
    const std::size_t end = text.find('`', i + 1);
    if (end == std::string_view::npos) break;
    spans.emplace_back(text.substr(i + 1, end - i - 1));
    i = end;
  }
  return spans;
}

// A keys cell: remarks in parentheses dropped, items separated by ", " or " *or* "; each
// item's first code span is the key and its placeholders, bold when required.
std::vector<DocKey> keys_of(std::string cell) {
  for (std::size_t open = cell.find('('); open != std::string::npos; open = cell.find('(')) {
    cell.erase(open, cell.find(')', open) - open + 1);
  }
  std::vector<DocKey> keys;
  std::size_t start = 0;
  while (start < cell.size()) {
    std::size_t end = std::min(cell.find(", ", start), cell.find(" *or* ", start));
    if (end == std::string::npos) end = cell.size();
    const std::string item = cell.substr(start, end - start);
    start = end + (cell.compare(end, 6, " *or* ") == 0 ? 6 : 2);
    const std::vector<std::string> spans = spans_of(item);
    if (spans.empty()) continue;
    const std::vector<std::string> words = words_of(spans[0]);
    DocKey key;
    key.required = item.find("**`") != std::string::npos;
    if (is_placeholder(words[0])) {
      key.values = static_cast<int>(words.size());
    } else {
      key.name = words[0];
      if (words.size() > 1) key.values = static_cast<int>(words.size()) - 1;
    }
    keys.push_back(key);
  }
  return keys;
}

// The lines of the table under "## Scene format" whose header is `| keyword | keys …`.
std::vector<DocRow> readme_rows(const std::string& readme) {
  const std::size_t section = readme.find("\n## Scene format");
  const std::size_t table = readme.find("\n| keyword | keys (required **bold**) |", section);
  REQUIRE(section != std::string::npos && table != std::string::npos);
  std::vector<DocRow> rows;
  std::size_t at = readme.find('\n', readme.find('\n', table + 1) + 1) + 1;  // past |---|
  while (at < readme.size() && readme[at] == '|') {
    const std::size_t end = readme.find('\n', at);
    const std::vector<std::string> cells = cells_of(readme.substr(at, end - at));
    at = end + 1;
    REQUIRE(cells.size() == 3u);
    const std::vector<std::string> head = words_of(spans_of(cells[0]).at(0));
    DocRow row;
    row.keyword = head[0];
    if (head.size() > 1 && head[1] == "NAME") row.leading_name = true;
    if (head.size() > 1 && !row.leading_name) row.kind = head[1];
    row.keys = keys_of(cells[1]);
    row.builds = cells[2];
    rows.push_back(row);
  }
  return rows;
}

// ---------------------------------------------------------------------------------------
// The code's side, in the README's terms.

// The keys the README lists in a row: not the ones every object takes (name, material: said
// once below the table), nor a leading name (in the keyword cell).
DocRow code_row(const rt::KeywordRow& row) {
  DocRow out;
  out.keyword = row.keyword;
  out.kind = row.kind;
  out.leading_name = row.leading_name;
  out.builds = row.builds;
  for (const rt::KeySpec& k : row.keys) {
    if ((row.transformable || row.leading_name) && k.name == "name") continue;
    if (row.transformable && k.name == "material") continue;
    const int values = k.values == rt::Values::Numbers ? k.count
                       : k.values == rt::Values::Word  ? 1
                                                       : 0;
    out.keys.push_back({std::string(k.name), values, k.min_times > 0});
  }
  return out;
}

std::string describe(const DocRow& row) {
  std::string out = row.keyword + (row.kind.empty() ? "" : " " + row.kind) +
                    (row.leading_name ? " NAME" : "") + " |";
  for (const DocKey& k : row.keys) {
    out += " " + std::string(k.required ? "**" : "") + k.name + "/" + std::to_string(k.values);
  }
  return out + " | " + row.builds;
}

// The README row with the code's value counts where the README gives none.
DocRow with_counts_from(DocRow doc, const DocRow& code) {
  for (std::size_t i = 0; i < doc.keys.size() && i < code.keys.size(); ++i) {
    if (doc.keys[i].values < 0) doc.keys[i].values = code.keys[i].values;
  }
  return doc;
}

TEST(Keywords, ReadmeTableListsTheCodesRows) {
  const auto readme = rt::read_source_file(repo_file("README.md"));
  REQUIRE(std::holds_alternative<std::string>(readme));
  const std::vector<DocRow> doc = readme_rows(std::get<std::string>(readme));
  const std::span<const rt::KeywordRow> table = rt::keyword_table();
  CHECK_EQ(doc.size(), table.size());
  for (std::size_t i = 0; i < doc.size() && i < table.size(); ++i) {
    const DocRow code = code_row(table[i]);
    CHECK_EQ(describe(with_counts_from(doc[i], code)), describe(code));
  }
}

TEST(Keywords, ReadmeListsTheKeysEveryObjectTakes) {
  const auto readme = rt::read_source_file(repo_file("README.md"));
  REQUIRE(std::holds_alternative<std::string>(readme));
  const std::string& text = std::get<std::string>(readme);
  const std::size_t start = text.find("Every object and group line also takes");
  REQUIRE(start != std::string::npos);
  // Each span's first word is a key, and so is a word opening an optional part ("[about").
  std::set<std::string> doc;
  for (const std::string& span : spans_of(text.substr(start, text.find("\n\n", start) - start))) {
    const std::vector<std::string> words = words_of(span);
    if (!is_placeholder(words[0])) doc.insert(words[0]);
    for (const std::string& word : words) {
      if (word[0] == '[') doc.insert(word.substr(1));
    }
  }
  std::set<std::string> code{"name", "material"};
  for (const rt::KeySpec& k : rt::transform_keys()) code.emplace(k.name);
  CHECK(doc == code);
}

// One line per shape row, and the kind of shape it must build.
TEST(Keywords, ShapeRowsNameTheKindTheirShapeReports) {
  // Each shape row's example, parsed as a scene in scenes/ (so `models/cube.obj` is found).
  const std::string scene_file = repo_file("scenes/k.scene");
  for (const rt::KeywordRow& row : rt::keyword_table()) {
    if (row.shape_kind.empty()) {
      CHECK(row.example.empty());
      continue;
    }
    TEST_CONTEXT("row " << row.keyword << ": " << row.example);
    CHECK_EQ(std::string(row.shape_kind), std::string(row.keyword));
    REQUIRE(row.example.starts_with(row.keyword));
    const auto parsed = rt::parse_scene(row.example, scene_file);
    REQUIRE(std::holds_alternative<rt::Scene>(parsed));
    const rt::Scene& scene = std::get<rt::Scene>(parsed);
    REQUIRE(scene.nodes.size() == 1u);
    CHECK_EQ(std::string(scene.nodes[0].shape->kind_name()), std::string(row.shape_kind));
  }
}

// The kinds of shape are the shape rows, in table order; a name without a row has no index.
TEST(Keywords, ShapeKindsAreTheShapeRowsInOrder) {
  std::vector<std::string_view> rows;
  for (const rt::KeywordRow& row : rt::keyword_table()) {
    if (!row.shape_kind.empty()) rows.push_back(row.shape_kind);
  }
  const auto kinds = rt::shape_kinds();
  REQUIRE(kinds.size() == rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    TEST_CONTEXT(rows[k]);
    CHECK(kinds[k] == rows[k]);
    CHECK_EQ(rt::shape_kind_index(rows[k]), static_cast<int>(k));
  }
  CHECK_EQ(rt::shape_kind_index("torus"), -1);
  CHECK(kinds.size() <= rt::kMaxShapeKinds);
}

}  // namespace
