// The command line: `rayterm [SCENE]`, `rayterm render …`, `rayterm trace …`,
// `rayterm stats …`.
// parse_command_line is pure: arguments in, a Command or a usage error out. It walks one
// table of options (cli.cpp: name, value, subcommands, help text, how it sets the Command),
// which also writes the options of --help; a test checks README's table of options
// against option_names().
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "math/ray.h"
#include "render/renderer.h"
#include "render/views.h"
#include "scene/model_file.h"
#include "terminal/cell_grid.h"
#include "terminal/palette.h"

namespace rt {

enum class CommandKind { View, Render, Trace, Stats, Bench, Help, Version, Explain };

struct Size {
  int columns = 0;
  int rows = 0;
};

struct Command {
  CommandKind kind = CommandKind::View;
  std::optional<std::string> scene_path;  // none: the embedded snowman
  std::optional<Size> size;               // --size COLSxROWS
  std::optional<double> cell_aspect;      // --cell-aspect A; none (auto): from the terminal
  std::optional<std::string> out_path;    // --out FILE
  bool shadows = true;                    // --no-shadows
  std::optional<ColorMode> color;         // --color; none (or `auto`): from the terminal
  std::optional<CellEncoding> cells;      // --cells; none: blocks in colour, glyphs without
  bool dither = false;                    // --dither (256 and 16 colours)
  int tolerance = 0;                      // --tolerance N: reuse a colour within N units
  std::optional<std::string> image_path;  // --image FILE.ppm
  std::optional<std::string> events_path; // --events FILE
  std::optional<std::string> keys;        // --keys STRING
  // recordings (asciicast v2)
  std::optional<std::string> record_path; // --record FILE.cast: the viewer session
  bool record_input = false;              // --record-input: the keys typed too
  std::optional<std::string> cast_path;   // --cast FILE.cast: a script's recording
  std::optional<std::chrono::duration<double>> cast_step;  // --cast-step SECONDS
  // sampling and performance
  std::optional<int> threads;             // --threads N (default: hardware concurrency)
  std::optional<Quality> quality;         // --quality fast|balanced|best
  std::optional<int> spp;                 // --spp N: samples per sample-point (uniform)
  bool adaptive = false;                  // --adaptive
  bool stats = false;                     // --stats: counters and times as JSON on stderr
  View view = View::Shaded;               // --view: shaded, or a debug view (render/views.h)
  // model files (OBJ, STL, PLY): the scene made around them
  bool ground = false;                    // --ground
  UpAxis up = UpAxis::Y;                  // --up y|z
  bool smooth = false;                    // --smooth
  // bench: everything after `bench`, for the benchmark's own parser
  std::vector<std::string> bench_args;
  // trace
  std::optional<Ray> ray;                 // --ray OX OY OZ DX DY DZ
  std::optional<Size> pixel;              // --pixel COL ROW (columns = COL, rows = ROW);
                                          // render: the outside view's ray
  std::optional<std::string> rays_path;   // --rays FILE
  std::optional<Point3> light;            // --light X Y Z
  // stats, explain
  bool json = false;                      // --json: the answer as one JSON object
};

// The named values of --color, --cells and --quality, in the order their messages list them.
template <class T>
struct Choice {
  std::string_view name;
  T value;
};
// `auto` leaves the mode to the terminal (see terminal/detect.h).
inline constexpr Choice<std::optional<ColorMode>> kColorChoices[] = {
    {"auto", std::nullopt},
    {"truecolor", ColorMode::Truecolor},
    {"256", ColorMode::Ansi256},
    {"16", ColorMode::Ansi16},
    {"none", ColorMode::Mono},
};
inline constexpr Choice<CellEncoding> kCellChoices[] = {
    {"glyphs", CellEncoding::Glyphs},
    {"blocks", CellEncoding::Blocks},
    {"quadrants", CellEncoding::Quadrants},
    {"sextants", CellEncoding::Sextants},
};
inline constexpr Choice<View> kViewChoices[] = {
    {"shaded", View::Shaded}, {"normal", View::Normal}, {"depth", View::Depth},
    {"object", View::Object}, {"shadow", View::Shadow}, {"cost", View::Cost},
    {"outside", View::Outside},
};
inline constexpr Choice<UpAxis> kUpChoices[] = {
    {"y", UpAxis::Y},
    {"z", UpAxis::Z},
};
inline constexpr Choice<Quality> kQualityChoices[] = {
    {"fast", Quality::Fast},
    {"balanced", Quality::Balanced},
    {"best", Quality::Best},
};

struct UsageError {
  std::string message;
};

std::variant<Command, UsageError> parse_command_line(const std::vector<std::string>& args);

// Every option of the table, as "--size" and the name of its value, "COLSxROWS" (empty for
// a flag); aliases (-h, --colour) are not listed.
struct OptionName {
  std::string_view name;
  std::string_view value;
};
std::vector<OptionName> option_names();

// Every option of the table with what the manual page and the shell completions need: where
// it applies, its --help text ('\n' between lines; empty for --help and --version), and the
// names its value may take (--color: auto, truecolor, …; empty when the value is free).
struct OptionDoc {
  std::string_view name;
  std::string_view value;
  std::string_view help;
  std::vector<CommandKind> commands;  // the subcommands it applies to (View, Render, …)
  std::vector<std::string_view> choices;
};
std::vector<OptionDoc> option_docs();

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
