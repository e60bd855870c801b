// The lexical rules OBJ and its material files (.mtl) share: statements of words, one per
// line. `#` starts a comment; `\r\n` and `\n` both end lines; a `\` at the end of a line
// (trailing blanks allowed) joins the next line to it, as if by a space (the rule is
// cut_statement_line, line_blocks.h); blank lines and a leading UTF-8 byte order mark are
// skipped.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "scene/limits.h"
#include "scene/line_blocks.h"
#include "scene/source_location.h"

namespace rt {

// A word of a statement and where it starts. Words never span physical lines, so a view
// into the text is enough; it lasts only as long as the statement's call (a block of a
// stream is gone after it), so anything kept is copied.
struct ObjWord {
  std::string_view text;
  int line = 0;
  int column = 0;  // 1-based, in bytes
};

using ObjStatement = std::vector<ObjWord>;

using ObjStatementFn = std::function<std::optional<ParseError>(const ObjStatement&)>;

// Calls `each` with the words of every statement (never empty) in order, and stops at the
// first error it returns. The blocks of a stream must be read with LineBlocks::Joins::
// Backslash, so that no statement spans two blocks; line numbers run on from block to block.
// A reading error ends the statements too: the caller checks blocks.error().
std::optional<ParseError> for_each_obj_statement(LineBlocks& blocks, const ObjStatementFn& each);
// The same over text in memory (LineBlocks' in-memory form: one code path).
std::optional<ParseError> for_each_obj_statement(std::string_view text, const ObjStatementFn& each);

// The words after the keyword as the file spells them: a name that may hold spaces
// (`newmtl my red`, `usemtl my red`). Blanks between words on one line are kept as written;
// words joined from continued lines are separated by one space. "" when there are none.
std::string rest_of_statement(const ObjStatement& words);

// A cheap pass over OBJ text before it is parsed, by the rules above but without reading a
// number: how many `v` and `vn` statements there are and how many triangles the `f` ones
// make (n - 2 for n corners), to size the mesh's vectors exactly; and the first statement at
// which the triangles pass `max_triangles`, or the vertices or the normals pass
// `max_vertices`, where the parser would refuse the file. It also marks the vertices that
// faces of more than kMaxConcaveFaceCorners corners name, whose positions decide whether such
// a face is convex (and so its error). The text may come in pieces split anywhere (add each,
// then finish()).
class ObjCounter {
 public:
  explicit ObjCounter(std::size_t max_triangles, std::size_t max_vertices = kMaxVertices)
      : max_triangles_(max_triangles), max_vertices_(max_vertices) {}
  void add(std::string_view piece);
  void finish();

  std::size_t positions = 0;
  std::size_t normals = 0;
  std::size_t triangles = 0;
  std::optional<SourceLocation> over_cap;  // the keyword of that statement (file left empty)
  std::string over_cap_message;            // the parser's words for it
  // One bit a vertex (bit v % 64 of word v / 64, v 0-based): set when a face of more than
  // kMaxConcaveFaceCorners corners names it; empty when no face does.
  std::vector<std::uint64_t> big_face_vertices;
  // Set before the first add: every face marks its vertices in `face_vertices` too, for a
  // mesh that may stand in (it keeps only those positions, ReadLimits::stands_in).
  bool mark_every_face = false;
  std::vector<std::uint64_t> face_vertices;  // as big_face_vertices, for faces of any size

 private:
  void line(std::string_view text);
  void face_corner(std::string_view word);
  void end_statement();
  void mark(std::vector<std::uint64_t>& marks) const;

  std::size_t max_triangles_;
  std::size_t max_vertices_;
  std::string carry_;  // the piece of a line not ended yet
  int line_no_ = 0;
  std::string keyword_;
  std::size_t words_ = 0;  // in the open statement
  SourceLocation keyword_at_;
  // The vertex indices of the open `f` statement, resolved as the parser resolves them
  // (0-based; negative ones against the positions so far); indices the parser would refuse
  // are left out, since it refuses the face before cutting it.
  std::vector<std::uint32_t> face_vertices_;
};

}  // namespace rt
