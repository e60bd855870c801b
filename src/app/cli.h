// The command line: `rayterm [SCENE]`, `rayterm render …`, `rayterm trace …`.
// parse_command_line is pure: arguments in, a Command or a usage error out.
#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "math/ray.h"

namespace rt {

enum class CommandKind { View, Render, Trace, Help, Version };

struct Size {
  int columns = 0;
  int rows = 0;
};

struct Command {
  CommandKind kind = CommandKind::View;
  std::optional<std::string> scene_path;  // none: the embedded snowman
  std::optional<Size> size;               // --size COLSxROWS
  double cell_aspect = 2.0;               // --cell-aspect A
  std::optional<std::string> out_path;    // --out FILE
  bool shadows = true;                    // --no-shadows
  // trace
  std::optional<Ray> ray;                 // --ray OX OY OZ DX DY DZ
  std::optional<Size> pixel;              // --pixel COL ROW (columns = COL, rows = ROW)
  std::optional<std::string> rays_path;   // --rays FILE
  std::optional<Point3> light;            // --light X Y Z
};

struct UsageError {
  std::string message;
};

std::variant<Command, UsageError> parse_command_line(const std::vector<std::string>& args);

// "80x24" -> {80, 24}; both at least 1 and at most 10000.
std::optional<Size> parse_size(const std::string& text);
// A finite double, the whole text.
std::optional<double> parse_number(const std::string& text);

std::string help_text();
std::string version_text();

}  // namespace rt
