#include "app/cli.h"

#include "scene/tokenizer.h"

#include <charconv>
#include <cmath>
#include <cstdlib>

namespace rt {

std::optional<double> parse_finite(const std::string& text) {
  // The number grammar of the .scene format (no hex, no spaces, locale-independent).
  const ParsedNumber n = parse_number(text);
  if (n.status != NumberStatus::Ok) return std::nullopt;
  return n.value;
}

namespace {

std::optional<int> parse_int(const std::string& text) {
  int value = 0;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec != std::errc() || ptr != last) return std::nullopt;
  return value;
}

}  // namespace

std::optional<Size> parse_size(const std::string& text) {
  const size_t x = text.find('x');
  if (x == std::string::npos) return std::nullopt;
  const std::optional<int> cols = parse_int(text.substr(0, x));
  const std::optional<int> rows = parse_int(text.substr(x + 1));
  if (!cols || !rows || *cols < 1 || *rows < 1) return std::nullopt;
  return Size{*cols, *rows};
}

std::optional<std::string> size_too_large(const Size& size) {
  if (size.columns <= kMaxColumns && size.rows <= kMaxRows &&
      static_cast<long long>(size.columns) * size.rows <= kMaxCells)
    return std::nullopt;
  return "is too large (at most " + std::to_string(kMaxColumns) + " columns, " +
         std::to_string(kMaxRows) + " rows and " + std::to_string(kMaxCells) + " cells)";
}

namespace {

// Reads `count` numbers after option args[i]; advances i past them.
std::variant<std::vector<double>, UsageError> take_numbers(const std::vector<std::string>& args,
                                                           size_t& i, int count) {
  const std::string& option = args[i];
  std::vector<double> values;
  for (int k = 0; k < count; ++k) {
    if (i + 1 >= args.size())
      return UsageError{"'" + option + "' takes " + std::to_string(count) + " numbers"};
    const std::optional<double> x = parse_finite(args[++i]);
    if (!x) return UsageError{"'" + option + "': '" + args[i] + "' is not a finite number"};
    values.push_back(*x);
  }
  return values;
}

template <class T, size_t N>
std::optional<T> find_choice(const Choice<T> (&choices)[N], std::string_view name) {
  for (const Choice<T>& c : choices)
    if (c.name == name) return c.value;
  return std::nullopt;
}

bool accepts(CommandKind kind, std::initializer_list<CommandKind> kinds) {
  for (CommandKind k : kinds)
    if (k == kind) return true;
  return false;
}

}  // namespace

std::variant<Command, UsageError> parse_command_line(const std::vector<std::string>& args) {
  Command cmd;
  size_t i = 0;
  if (!args.empty()) {
    if (args[0] == "render") {
      cmd.kind = CommandKind::Render;
      i = 1;
    } else if (args[0] == "trace") {
      cmd.kind = CommandKind::Trace;
      i = 1;
    } else if (args[0] == "bench") {
      cmd.kind = CommandKind::Bench;
      cmd.bench_args.assign(args.begin() + 1, args.end());
      return cmd;
    }
  }
  using K = CommandKind;
  for (; i < args.size(); ++i) {
    const std::string& a = args[i];
    const auto wrong_command = [&]() {
      return UsageError{"option '" + a + "' does not apply here (see rayterm --help)"};
    };
    if (a == "--help" || a == "-h") {
      cmd.kind = K::Help;
      return cmd;
    }
    if (a == "--version") {
      cmd.kind = K::Version;
      return cmd;
    }
    if (a == "--size") {
      if (i + 1 >= args.size()) return UsageError{"'--size' takes COLSxROWS, e.g. 80x24"};
      const std::optional<Size> s = parse_size(args[++i]);
      if (!s) return UsageError{"'--size': '" + args[i] + "' is not COLSxROWS, e.g. 80x24"};
      if (const auto why = size_too_large(*s))
        return UsageError{"'--size': '" + args[i] + "' " + *why};
      cmd.size = s;
    } else if (a == "--cell-aspect") {
      auto v = take_numbers(args, i, 1);
      if (auto* e = std::get_if<UsageError>(&v)) return *e;
      const double aspect = std::get<std::vector<double>>(v)[0];
      if (!(aspect > 0.0)) return UsageError{"'--cell-aspect' must be greater than 0"};
      cmd.cell_aspect = aspect;
    } else if (a == "--out") {
      if (!accepts(cmd.kind, {K::Render})) return wrong_command();
      if (i + 1 >= args.size()) return UsageError{"'--out' takes a file name"};
      cmd.out_path = args[++i];
    } else if (a == "--no-shadows") {
      cmd.shadows = false;
    } else if (a == "--threads") {
      if (i + 1 >= args.size()) return UsageError{"'--threads' takes a number from 1 to 256"};
      const std::optional<int> n = parse_int(args[++i]);
      if (!n || *n < 1 || *n > 256)
        return UsageError{"'--threads': '" + args[i] + "' is not a number from 1 to 256"};
      cmd.threads = n;
    } else if (a == "--quality") {
      if (i + 1 >= args.size()) return UsageError{"'--quality' takes fast, balanced or best"};
      const std::string& v = args[++i];
      const auto q = find_choice(kQualityChoices, v);
      if (!q) return UsageError{"'--quality': '" + v + "' is not fast, balanced or best"};
      cmd.quality = *q;
    } else if (a == "--spp") {
      if (i + 1 >= args.size()) return UsageError{"'--spp' takes a number from 1 to 256"};
      const std::optional<int> n = parse_int(args[++i]);
      if (!n || *n < 1 || *n > 256)
        return UsageError{"'--spp': '" + args[i] + "' is not a number from 1 to 256"};
      cmd.spp = n;
    } else if (a == "--adaptive") {
      cmd.adaptive = true;
    } else if (a == "--stats") {
      if (!accepts(cmd.kind, {K::Render, K::View})) return wrong_command();
      cmd.stats = true;
    } else if (a == "--tolerance") {
      if (i + 1 >= args.size()) return UsageError{"'--tolerance' takes a number from 0 to 64"};
      const std::optional<int> n = parse_int(args[++i]);
      if (!n || *n < 0 || *n > 64)
        return UsageError{"'--tolerance': '" + args[i] + "' is not a number from 0 to 64"};
      cmd.tolerance = *n;
    } else if (a == "--dither") {
      cmd.dither = true;
    } else if (a == "--color" || a == "--colour") {
      if (i + 1 >= args.size())
        return UsageError{"'--color' takes auto, truecolor, 256, 16 or none"};
      const std::string& v = args[++i];
      const auto mode = find_choice(kColorChoices, v);
      if (!mode) return UsageError{"'--color': '" + v + "' is not auto, truecolor, 256, 16 or none"};
      cmd.color = *mode;
    } else if (a == "--cells") {
      if (i + 1 >= args.size())
        return UsageError{"'--cells' takes glyphs, blocks, quadrants or sextants"};
      const std::string& v = args[++i];
      const auto cells = find_choice(kCellChoices, v);
      if (!cells)
        return UsageError{"'--cells': '" + v + "' is not glyphs, blocks, quadrants or sextants"};
      cmd.cells = *cells;
    } else if (a == "--image") {
      if (!accepts(cmd.kind, {K::Render})) return wrong_command();
      if (i + 1 >= args.size()) return UsageError{"'--image' takes a file name"};
      cmd.image_path = args[++i];
    } else if (a == "--events") {
      if (!accepts(cmd.kind, {K::Render})) return wrong_command();
      if (i + 1 >= args.size()) return UsageError{"'--events' takes a file name"};
      cmd.events_path = args[++i];
    } else if (a == "--keys") {
      if (!accepts(cmd.kind, {K::Render})) return wrong_command();
      if (i + 1 >= args.size()) return UsageError{"'--keys' takes a string of keys"};
      cmd.keys = args[++i];
    } else if (a == "--ray") {
      if (!accepts(cmd.kind, {K::Trace})) return wrong_command();
      auto v = take_numbers(args, i, 6);
      if (auto* e = std::get_if<UsageError>(&v)) return *e;
      const auto& n = std::get<std::vector<double>>(v);
      cmd.ray = Ray{{n[0], n[1], n[2]}, {n[3], n[4], n[5]}};
      if (cmd.ray->direction == Vec3{}) return UsageError{"'--ray': the direction is zero"};
    } else if (a == "--pixel") {
      if (!accepts(cmd.kind, {K::Trace})) return wrong_command();
      if (i + 2 >= args.size()) return UsageError{"'--pixel' takes COL ROW"};
      const std::optional<int> col = parse_int(args[i + 1]);
      const std::optional<int> row = parse_int(args[i + 2]);
      if (!col || !row || *col < 0 || *row < 0)
        return UsageError{"'--pixel' takes two whole numbers COL ROW, 0 or more"};
      cmd.pixel = Size{*col, *row};
      i += 2;
    } else if (a == "--rays") {
      if (!accepts(cmd.kind, {K::Trace})) return wrong_command();
      if (i + 1 >= args.size()) return UsageError{"'--rays' takes a file name"};
      cmd.rays_path = args[++i];
    } else if (a == "--light") {
      if (!accepts(cmd.kind, {K::Trace})) return wrong_command();
      auto v = take_numbers(args, i, 3);
      if (auto* e = std::get_if<UsageError>(&v)) return *e;
      const auto& n = std::get<std::vector<double>>(v);
      cmd.light = Point3{n[0], n[1], n[2]};
    } else if (a.size() > 1 && a[0] == '-') {
      return UsageError{"unknown option '" + a + "' (see rayterm --help)"};
    } else if (!cmd.scene_path) {
      cmd.scene_path = a;
    } else {
      return UsageError{"unexpected argument '" + a + "': one scene at a time"};
    }
  }
  if (cmd.events_path && cmd.keys)
    return UsageError{"give either '--events' or '--keys', not both"};
  if (cmd.kind == K::Trace) {
    const int modes = (cmd.ray ? 1 : 0) + (cmd.pixel ? 1 : 0) + (cmd.rays_path ? 1 : 0);
    if (modes != 1) return UsageError{"trace takes exactly one of --ray, --pixel or --rays"};
    if (cmd.pixel && !cmd.size) return UsageError{"'--pixel' needs '--size COLSxROWS'"};
    if (cmd.pixel && (cmd.pixel->columns >= cmd.size->columns || cmd.pixel->rows >= cmd.size->rows))
      return UsageError{"'--pixel' lies outside '--size'"};
  }
  return cmd;
}

std::string version_text() { return std::string("rayterm ") + RAYTERM_VERSION + "\n"; }

std::string help_text() {
  return R"(rayterm: a raycaster that draws 3-D scenes in the terminal

usage:
  rayterm [SCENE]                 draw SCENE (default: the embedded snowman)
  rayterm render [SCENE] [--size COLSxROWS] [--out FILE] [--image FILE.ppm]
                                  write one frame and exit
  rayterm render [SCENE] --events FILE | --keys STRING
                                  play viewer interactions, a frame after each step
  rayterm trace SCENE --ray OX OY OZ DX DY DZ
  rayterm trace SCENE --pixel COL ROW --size COLSxROWS
  rayterm trace SCENE --rays FILE  one ray per line: OX OY OZ DX DY DZ
                                  print the hit as JSON, one object per ray
  rayterm bench [WHAT] [...]      benchmarks (rayterm bench --help)

options:
  --size COLSxROWS   frame size in cells (default: the terminal's, or 80x24 when
                     stdout is not a terminal)
  --cell-aspect A    a cell's height over its width (default 2.0)
  --out FILE         write the frame to FILE instead of stdout
  --no-shadows       do not cast shadow rays
  --color MODE       auto, truecolor, 256, 16 or none (default: auto in a terminal,
                     none when stdout is not a terminal)
  --cells KIND       glyphs, blocks, quadrants or sextants: how samples become cells
                     (default: blocks in colour, glyphs without)
  --dither           ordered dithering in 256 and 16 colours
  --tolerance N      keep the current colour when the next is within N units of
                     8-bit sRGB in every channel: fewer bytes (default 0, exact)
  --image FILE.ppm   (render) also write the rendered samples as a binary PPM
  --events FILE      (render) a script of events: key names, click COL ROW,
                     drag COL ROW COL ROW [STEPS], wheel up|down COL ROW, resize CxR
  --keys STRING      (render) keys typed, as a terminal sends them
  --threads N        render with N threads (default: one per core)
  --quality Q        fast, balanced or best: the sampling preset
  --spp N            N uniform stratified samples per sample-point
  --adaptive         adaptive supersampling where neighbouring samples differ
  --stats            (render) counters and times as one JSON object on stderr
  --light X Y Z      (trace) also cast the shadow ray from the hit toward X Y Z
  --help, --version

exit status: 0 success, 2 bad input or usage, 1 other failures.
)";
}

}  // namespace rt
