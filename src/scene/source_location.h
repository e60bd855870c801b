// Where in a user's file something is, and the error reported about it.
#pragma once

#include <string>

#include "scene/quote.h"

namespace rt {

struct SourceLocation {
  std::string file;  // as the user named it
  int line = 0;      // 1-based
  int column = 0;    // 1-based, in bytes
};

// A user error: printed by main as "FILE:LINE:COL: error: MESSAGE"; a warning has the same
// type and is printed as "FILE:LINE:COL: warning: MESSAGE".
struct ParseError {
  SourceLocation where;
  std::string message;

  std::string to_string() const { return text("error"); }
  std::string warning_text() const { return text("warning"); }

  // The file name is escaped: a mesh file's name comes from a scene, which may be hostile.
  std::string text(const std::string& kind) const {
    return escaped(where.file) + ":" + std::to_string(where.line) + ":" +
           std::to_string(where.column) + ": " + kind + ": " + message;
  }
};

}  // namespace rt
