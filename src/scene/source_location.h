// Where in a user's file something is, and the error reported about it.
#pragma once

#include <string>

#include "text/quote.h"

namespace rt {

struct SourceLocation {
  std::string file;  // as the user named it
  int line = 0;      // 1-based
  int column = 0;    // 1-based, in bytes
};

// A user error: printed by main as "FILE:LINE:COL: error: MESSAGE".
struct ParseError {
  SourceLocation where;
  std::string message;

  // The file name is escaped: a mesh file's name comes from a scene, which may be hostile.
  std::string to_string() const {
    return escaped(where.file) + ":" + std::to_string(where.line) + ":" +
           std::to_string(where.column) + ": error: " + message;
  }
};

}  // namespace rt
