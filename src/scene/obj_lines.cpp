// Physical lines into statements of words, for OBJ and MTL.
#include "scene/obj_lines.h"

#include <algorithm>
#include <charconv>
#include <utility>

namespace rt {

namespace {

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// The statements of one block of whole lines whose first line is `first_line`; `words` is
// empty between statements. A line continued at the block's end (only at the file's end)
// ends its statement there.
std::optional<ParseError> block_statements(std::string_view text, int first_line,
                                           ObjStatement& words, const ObjStatementFn& each) {
  int line_no = first_line - 1;
  std::size_t pos = 0;
  while (pos < text.size()) {
    // An empty line between statements, the commonest blank one, without a search.
    if (text[pos] == '\n' && words.empty()) {
      ++line_no;
      ++pos;
      continue;
    }
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    std::string_view line = text.substr(pos, end - pos);
    const std::size_t line_start = pos;
    pos = end + 1;
    ++line_no;
    // The comment and trailing blanks go; a final backslash continues the statement.
    const auto [words_text, continued] = cut_statement_line(line);
    line = words_text;
    // Split into words; a column counts bytes from the physical line's start.
    for (std::size_t i = 0; i < line.size();) {
      if (is_blank(line[i])) {
        ++i;
        continue;
      }
      std::size_t j = i;
      while (j < line.size() && !is_blank(line[j])) ++j;
      words.push_back({text.substr(line_start + i, j - i), line_no, static_cast<int>(i) + 1});
      i = j;
    }
    if (continued && pos < text.size()) continue;
    if (!words.empty()) {
      if (auto err = each(words)) return err;
      words.clear();
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<ParseError> for_each_obj_statement(LineBlocks& blocks, const ObjStatementFn& each) {
  ObjStatement words;
  bool first = true;
  for (auto block = blocks.next(); block; block = blocks.next()) {
    std::string_view text = *block;
    // A UTF-8 byte order mark is not part of the first statement.
    if (first && text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
    first = false;
    if (auto err = block_statements(text, blocks.first_line(), words, each)) return err;
  }
  return std::nullopt;
}

std::optional<ParseError> for_each_obj_statement(std::string_view text,
                                                 const ObjStatementFn& each) {
  LineBlocks blocks(text);
  return for_each_obj_statement(blocks, each);
}

void ObjCounter::add(std::string_view piece) {
  for (std::size_t start = 0;;) {
    const std::size_t end = piece.find('\n', start);
    if (end == std::string_view::npos) {
      carry_.append(piece.substr(start));
      return;
    }
    if (carry_.empty()) {
      line(piece.substr(start, end - start));
    } else {
      carry_.append(piece.substr(start, end - start));
      line(carry_);
      carry_.clear();
    }
    start = end + 1;
  }
}

void ObjCounter::finish() {
  if (!carry_.empty()) line(carry_);
  carry_.clear();
  end_statement();
}

// One physical line, as for_each_obj_statement splits it.
void ObjCounter::line(std::string_view text) {
  ++line_no_;
  if (line_no_ == 1 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  const auto [words_text, continued] = cut_statement_line(text);
  text = words_text;
  // A face of more than kMaxConcaveFaceCorners corners takes a word and a blank a corner: only
  // a line that long, or a statement continued over lines, may be one. Every face's corners
  // are read when every face marks its vertices.
  const bool may_be_big = mark_every_face || continued || words_ > 0 ||
                          text.size() > 2 * kMaxConcaveFaceCorners;
  for (std::size_t i = 0; i < text.size();) {
    if (is_blank(text[i])) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < text.size() && !is_blank(text[j])) ++j;
    if (words_ == 0) {
      keyword_.assign(text.substr(i, j - i));
      keyword_at_ = {"", line_no_, static_cast<int>(i) + 1};
    } else if (may_be_big && keyword_ == "f") {
      face_corner(text.substr(i, j - i));
    }
    ++words_;
    i = j;
  }
  if (!continued) end_statement();
}

// The vertex index of one corner (`v`, `v/vt`, `v//vn`, `v/vt/vn`), kept when it is one the
// parser accepts: 1-based, or negative counting back from the last position so far.
void ObjCounter::face_corner(std::string_view word) {
  const std::string_view v_text = word.substr(0, word.find('/'));
  long long value = 0;
  const auto [end, ec] = std::from_chars(v_text.data(), v_text.data() + v_text.size(), value);
  if (v_text.empty() || ec != std::errc{} || end != v_text.data() + v_text.size()) return;
  const long long count = static_cast<long long>(positions);
  const long long resolved = value > 0 ? value - 1 : count + value;
  if (value == 0 || resolved < 0 || resolved >= count) return;
  face_vertices_.push_back(static_cast<std::uint32_t>(resolved));
}

void ObjCounter::end_statement() {
  if (words_ == 0) return;
  // A face that may need ear clipping marks its vertices; the bitmap grows with the positions
  // named, all defined before the face.
  if (keyword_ == "f" && words_ - 1 > kMaxConcaveFaceCorners) mark(big_face_vertices);
  if (keyword_ == "f" && mark_every_face) mark(face_vertices);
  face_vertices_.clear();
  // Only what the parser could accept makes room: a bare `v` (2 bytes) must not reserve 24.
  std::string over;
  if (keyword_ == "v" && words_ >= 4) {
    if (++positions > max_vertices_) {
      over = too_many_vertices_message("vertices", "in one mesh", max_vertices_);
    }
  } else if (keyword_ == "vn" && words_ >= 4) {
    if (++normals > max_vertices_) {
      over = too_many_vertices_message("normals", "in one mesh", max_vertices_);
    }
  } else if (keyword_ == "f" && words_ >= 4) {
    triangles += words_ - 3;
    if (triangles > max_triangles_)
      over = too_many_triangles_message("in one mesh", max_triangles_);
  }
  if (!over_cap && !over.empty()) {
    over_cap = keyword_at_;
    over_cap_message = std::move(over);
  }
  words_ = 0;
}

// The open face's vertices, set in `marks`.
void ObjCounter::mark(std::vector<std::uint64_t>& marks) const {
  for (const std::uint32_t v : face_vertices_) {
    const std::size_t word = v / 64;
    if (word >= marks.size()) marks.resize(positions / 64 + 1, 0);
    marks[word] |= std::uint64_t{1} << (v % 64);
  }
}

std::string rest_of_statement(const ObjStatement& words) {
  std::string out;
  for (std::size_t i = 1; i < words.size(); ++i) {
    const ObjWord& w = words[i];
    if (i == 1) {
      out = w.text;
      continue;
    }
    // On the same line as the word before: the blanks between them, as written.
    const ObjWord& before = words[i - 1];
    if (w.line == before.line) {
      const char* gap = before.text.data() + before.text.size();
      out.append(gap, w.text.data() + w.text.size());
    } else {
      out.append(" ").append(w.text);
    }
  }
  return out;
}

}  // namespace rt
