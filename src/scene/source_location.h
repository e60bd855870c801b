// Where in a user's file something is, and the error reported about it.
#pragma once

#include <string>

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

  std::string to_string() const {
    return where.file + ":" + std::to_string(where.line) + ":" + std::to_string(where.column) +
           ": error: " + message;
  }
};

}  // namespace rt
