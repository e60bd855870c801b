// The command line: `rayterm [SCENE]`, `rayterm render …`, `rayterm trace …`.
// parse_command_line is pure: arguments in, a Command or a usage error out.
#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "math/ray.h"

namespace rt {

enum class CommandKind { View, Render, Trace, Bench, Help, Version };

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
  std::optional<std::string> color;       // --color auto|truecolor|256|16|none (as given)
  std::optional<std::string> cells;       // --cells glyphs|blocks|quadrants|sextants
  bool dither = false;                    // --dither (256 and 16 colours)
  int tolerance = 0;                      // --tolerance N: reuse a colour within N units
  std::optional<std::string> image_path;  // --image FILE.ppm
  std::optional<std::string> events_path; // --events FILE
  std::optional<std::string> keys;        // --keys STRING
  // sampling and performance
  std::optional<int> threads;             // --threads N (default: hardware concurrency)
  std::optional<std::string> quality;     // --quality fast|balanced|best
  std::optional<int> spp;                 // --spp N: samples per sample-point (uniform)
  bool adaptive = false;                  // --adaptive
  bool stats = false;                     // --stats: counters and times as JSON on stderr
  // bench: everything after `bench`, for the benchmark's own parser
  std::vector<std::string> bench_args;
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

// "80x24" -> {80, 24}: whole numbers, at least 1 each.
std::optional<Size> parse_size(const std::string& text);
// The largest frame: enough for any screen, small enough that the samples of the finest
// cell encoding fit in memory (6 per cell: 6.3 M samples).
inline constexpr int kMaxColumns = 4096, kMaxRows = 2048, kMaxCells = 1 << 20;
// Why a parsed size is refused, or nullopt when it is within the limits.
std::optional<std::string> size_too_large(const Size& size);
// A finite number, the whole text, in the grammar of the .scene format.
std::optional<double> parse_finite(const std::string& text);

std::string help_text();
std::string version_text();

}  // namespace rt
