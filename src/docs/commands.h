// The subcommands of rayterm as the manual page and the shell completions describe them, and
// the file names a SCENE argument may have. parse_command_line (app/cli.cpp) is the
// authority; a test checks that every row here is a subcommand it accepts.
#pragma once

#include <algorithm>
#include <string>
#include <string_view>

#include "app/cli.h"

namespace rt {

struct Subcommand {
  std::string_view name;      // the word after `rayterm`; "" for the viewer
  CommandKind kind;           // which options apply (OptionDoc::commands)
  std::string_view synopsis;  // what follows `rayterm NAME` in the manual's SYNOPSIS
  std::string_view description;
};

inline constexpr Subcommand kSubcommands[] = {
    {"", CommandKind::View, "[OPTIONS] [SCENE]",
     "The interactive viewer: draws SCENE (default: the embedded snowman) in the terminal and "
     "moves the camera and the objects with the keys and the mouse (see VIEWER KEYS). When "
     "standard input or output is not a terminal it writes one frame, as render does."},
    {"render", CommandKind::Render, "[SCENE] [OPTIONS] [--events FILE | --keys STRING]",
     "Writes one frame and exits: exactly ROWS lines of COLS characters. With --events or "
     "--keys it plays viewer interactions and writes a frame after the start and after each "
     "step. The same scene, size and options always give the same bytes."},
    {"trace", CommandKind::Trace,
     "SCENE (--ray OX OY OZ DX DY DZ | --pixel COL ROW --size COLSxROWS | --rays FILE) "
     "[--light X Y Z]",
     "Traces one ray (or one per line of FILE) and prints the hit as one JSON object per ray: "
     "t, the object, the point and the normal, every number with 17 significant digits."},
    {"explain", CommandKind::Explain, "SCENE --pixel COL ROW [--size COLSxROWS] [--json]",
     "Explains one cell in the handout's symbols: the camera basis and the window, the ray, "
     "every object's equation and roots (accepted or rejected, and why), the nearest hit (as "
     "trace prints it), each light's Phong terms and shadow ray, and how the colour became a "
     "glyph and an SGR colour. --size defaults to 80x24; --json prints one JSON object."},
    {"stats", CommandKind::Stats, "SCENE [--json]",
     "Casts the Standard Procedural Databases' eye rays (513x513 through the pixel corners of "
     "a 512x512 image, the scene's own view) and prints the eye-ray hits, the coverage, the "
     "shadow rays cast and blocked, and the times, as a table or as one JSON object."},
    {"bench", CommandKind::Bench, "[WHAT] [OPTIONS]",
     "Runs a benchmark and prints its figures; `rayterm bench WHAT --help` lists its options."},
};

// The endings of the files a SCENE argument may name, without the dot.
inline constexpr std::string_view kSceneExtensions[] = {"scene", "obj", "stl", "ply", "nff"};

// Whether an option applies to a subcommand.
inline bool applies(const OptionDoc& o, CommandKind kind) {
  return std::find(o.commands.begin(), o.commands.end(), kind) != o.commands.end();
}

// An option's text on one line: its --help text without the "(render) " that says where it
// applies (the manual and the completions say that otherwise), or for --help and --version
// (which --help lists without a text) what they do.
inline std::string option_summary(const OptionDoc& o) {
  if (o.name == "--help") return "print the usage and the options, and exit";
  if (o.name == "--version") return "print the version, and exit";
  std::string text;
  for (const char c : o.help) text += c == '\n' ? ' ' : c;
  if (text.starts_with("(") && text.find(") ") != std::string::npos)
    text.erase(0, text.find(") ") + 2);
  return text;
}

}  // namespace rt
