// The lexical rules OBJ and its material files (.mtl) share: statements of words, one per
// line. `#` starts a comment; `\r\n` and `\n` both end lines; a `\` at the end of a line
// (trailing blanks allowed) joins the next line to it, as if by a space; blank lines and a
// leading UTF-8 byte order mark are skipped.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "scene/source_location.h"

namespace rt {

// A word of a statement and where it starts. Words never span physical lines, so a view
// into the text is enough.
struct ObjWord {
  std::string_view text;
  int line = 0;
  int column = 0;  // 1-based, in bytes
};

using ObjStatement = std::vector<ObjWord>;

// Calls `each` with the words of every statement (never empty) in order, and stops at the
// first error it returns.
std::optional<ParseError> for_each_obj_statement(
    std::string_view text,
    const std::function<std::optional<ParseError>(const ObjStatement&)>& each);

// The words after the keyword as the file spells them: a name that may hold spaces
// (`newmtl my red`, `usemtl my red`). Blanks between words on one line are kept as written;
// words joined from continued lines are separated by one space. "" when there are none.
std::string rest_of_statement(const ObjStatement& words);

}  // namespace rt
