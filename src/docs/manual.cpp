#include "docs/manual.h"

#include <string_view>

#include "app/cli.h"
#include "app/key_bindings.h"
#include "bench/bench.h"
#include "docs/commands.h"
#include "docs/roff.h"
#include "scene/keywords.h"

namespace rt {

namespace {

std::string bold(std::string_view code) { return "\\fB" + roff_code(code) + "\\fR"; }
std::string italic(std::string_view text) { return "\\fI" + roff_escape(text) + "\\fR"; }

// "--size COLSxROWS": the option in bold, its value's words in italics.
std::string option_term(const OptionDoc& o) {
  std::string term = bold(o.name);
  size_t start = 0;
  while (start < o.value.size()) {
    const size_t end = std::min(o.value.find(' ', start), o.value.size());
    term += " " + italic(o.value.substr(start, end - start));
    start = end + 1;
  }
  return term;
}

std::string header(const ManualInfo& info) {
  return ".TH RAYTERM 1 \"" + info.date + "\" \"rayterm " + info.version +
         "\" \"User Commands\"\n"
         ".SH NAME\n"
         "rayterm \\- a raycaster that draws 3\\-D scenes in the terminal\n";
}

std::string synopsis() {
  std::string out = ".SH SYNOPSIS\n";
  for (const Subcommand& s : kSubcommands) {
    out += ".SY rayterm\n";
    if (!s.name.empty()) out += bold(s.name) + "\n";
    out += roff_code(s.synopsis) + "\n.YS\n";
  }
  return out + ".SY rayterm\n" + bold("--help") + " | " + bold("--version") + "\n.YS\n";
}

std::string description() {
  return ".SH DESCRIPTION\n"
         "rayterm casts one ray per sample through a projection window, intersects analytic "
         "shapes and triangle meshes, shades them with the Phong model and hard shadows, and "
         "writes the picture to the terminal as glyphs or block characters in colour.\n"
         ".PP\n"
         "A SCENE is a text file in the format below (\\fI.scene\\fR); without one, rayterm "
         "draws its embedded snowman.\n";
}

std::string commands() {
  std::string out = ".SH COMMANDS\n";
  for (const Subcommand& s : kSubcommands) {
    out += ".TP\n" + (s.name.empty() ? std::string("(none)") : bold(s.name)) + "\n" +
           roff_from_markdown(s.description) + "\n";
    if (s.kind != CommandKind::Bench) continue;
    out += ".RS\n";
    for (const BenchInfo& b : benchmarks())
      out += ".TP\n" + bold(b.name) + "\n" + roff_escape(b.what) + "\n";
    out += ".RE\n";
  }
  return out;
}

std::string options() {
  std::string out = ".SH OPTIONS\n";
  for (const OptionDoc& o : option_docs()) {
    std::string where;
    const bool everywhere = applies(o, CommandKind::View) && applies(o, CommandKind::Render) &&
                            applies(o, CommandKind::Trace);
    if (!everywhere) {
      for (const CommandKind k : o.commands) {
        for (const Subcommand& s : kSubcommands) {
          if (s.kind == k) where += " " + std::string(s.name.empty() ? "viewer" : s.name);
        }
      }
      where = " [" + where.substr(1) + "]";
    }
    out += ".TP\n" + option_term(o) + "\n" + roff_escape(option_summary(o) + where) + "\n";
  }
  return out + ".PP\nOptions marked with subcommands in brackets apply to those only.\n";
}

std::string scene_format() {
  std::string out =
      ".SH SCENE FORMAT\n"
      "A scene file is line-based: each line is a keyword followed by \\fIkey value\\fR "
      "pairs in any order; \\(aq#\\(aq starts a comment. Colours are linear RGB, 0 to 1. "
      "Objects take \\fBname\\fR and \\fBmaterial\\fR, and transforms (scale, rotate, "
      "translate); \\fBgroup\\fR ... \\fBend\\fR nests them. Required keys are in bold. "
      "The keywords:\n";
  for (const KeywordRow& row : keyword_table()) {
    out += ".TP\n" + bold(row.keyword);
    if (!row.kind.empty()) out += " " + bold(row.kind);
    if (row.leading_name) out += " " + italic("NAME");
    std::string keys;
    for (const KeySpec& k : row.keys) {
      if (k.name.empty() || (row.leading_name && k.name == "name")) continue;
      keys += (keys.empty() ? "" : ", ") + (k.min_times > 0 ? bold(k.name) : roff_code(k.name));
    }
    out += "\n" + roff_escape(row.builds) + (keys.empty() ? "" : "; keys: " + keys) + "\n";
  }
  return out;
}

std::string viewer_keys() {
  std::string out = ".SH VIEWER KEYS\n";
  for (const Control& c : controls())
    out += ".TP\n" + roff_from_markdown(c.doc_keys) + "\n" + roff_from_markdown(c.doc) + "\n";
  return out;
}

// The rules of terminal/detect.h, in its order; an explicit --color wins over all of them.
std::string environment() {
  return ".SH ENVIRONMENT\n"
         "With \\fB\\-\\-color auto\\fR (the default) and standard output a terminal, the "
         "colour mode comes from these, first match wins (not a terminal: no colour):\n"
         ".TP\n.B NO_COLOR\n"
         "set and not empty: no colour, the glyph ramp only.\n"
         ".TP\n.B TERM\n"
         "\\fBdumb\\fR: no colour.\n"
         ".TP\n.B COLORTERM\n"
         "\\fBtruecolor\\fR or \\fB24bit\\fR: 24\\-bit colour.\n"
         ".TP\n.B TERM\n"
         "unset or empty: no colour; ending in \\fB\\-direct\\fR: 24\\-bit colour; in "
         "\\fB\\-256color\\fR: 256 colours; otherwise 16 colours.\n";
}

std::string exit_status() {
  return ".SH EXIT STATUS\n"
         ".TP\n.B 0\nsuccess\n"
         ".TP\n.B 1\nother failures (a file that cannot be written, no terminal)\n"
         ".TP\n.B 2\nbad input or usage: the error goes to standard error as "
         "\\fIFILE\\fR:\\fILINE\\fR:\\fICOL\\fR: error: ..., and no frame is written\n";
}

std::string examples() {
  const auto example = [](std::string_view line, std::string_view what) {
    return ".PP\n" + roff_escape(what) + "\n.PP\n.RS\n.EX\n" + roff_code(line) + "\n.EE\n.RE\n";
  };
  return ".SH EXAMPLES\n" + std::string(".RS 0\n") +
         example("rayterm /usr/share/rayterm/scenes/mesh.scene",
                 "View an installed example scene:") +
         example("rayterm render --size 80x24 --color none --out frame.txt",
                 "Write one frame of the snowman, without colour, to a file:") +
         example("rayterm render --keys lll --size 100x30",
                 "Orbit the camera three steps, a frame after each key:") +
         example("rayterm trace scenes/sphere.scene --ray 0 0 6 0 0 -1",
                 "Trace one ray and print the hit as JSON:") +
         ".RE\n";
}

std::string files() {
  return ".SH FILES\n"
         ".TP\n.I PREFIX/share/rayterm/scenes/\n"
         "the example scenes, one per feature, and the meshes they load (\\fImodels/\\fR); "
         "PREFIX is \\fI/usr\\fR for the Debian package, \\fI/usr/local\\fR for "
         "\\fBcmake \\-\\-install\\fR by default.\n"
         ".TP\n.I PREFIX/share/doc/rayterm/README.md\n"
         "the full documentation: the scene format, the accuracy and the performance.\n";
}

// Text lines broken at spaces to at most 80 columns where a word allows (lint's style);
// requests are left whole. A piece that would start with a control character is guarded.
std::string filled(const std::string& page) {
  constexpr size_t kWidth = 80;
  std::string out;
  size_t start = 0;
  while (start < page.size()) {
    const size_t end = page.find('\n', start);
    std::string line = page.substr(start, end - start);
    start = end + 1;
    while (line.size() > kWidth && line[0] != '.') {
      const size_t space = line.rfind(' ', kWidth);
      if (space == std::string::npos || space == 0) break;
      out += line.substr(0, space) + "\n";
      line.erase(0, space + 1);
      if (line[0] == '.' || line[0] == '\'') line.insert(0, "\\&");
    }
    out += line + "\n";
  }
  return out;
}

}  // namespace

std::string manual_page(const ManualInfo& info) {
  return filled(header(info) + synopsis() + description() + commands() + options() +
                scene_format() + viewer_keys() + environment() + exit_status() + examples() +
                files());
}

}  // namespace rt
