#include "app/cli.h"

#include <charconv>
#include <limits>
#include <string_view>
#include <utility>

#include "scene/tokenizer.h"
#include "scene/quote.h"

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

// A side of COLSxROWS: a whole number, one too large for an int as INT_MAX, so that it is
// "too large" (size_too_large), not "not COLSxROWS".
std::optional<int> parse_side(const std::string& text) {
  int value = 0;
  const char* last = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), last, value);
  if (ptr != last || text.empty() || text.front() == '-') return std::nullopt;
  if (ec == std::errc::result_out_of_range) return std::numeric_limits<int>::max();
  if (ec != std::errc()) return std::nullopt;
  return value;
}

}  // namespace

std::optional<Size> parse_size(const std::string& text) {
  const size_t x = text.find('x');
  if (x == std::string::npos) return std::nullopt;
  const std::optional<int> cols = parse_side(text.substr(0, x));
  const std::optional<int> rows = parse_side(text.substr(x + 1));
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

using Result = std::optional<UsageError>;

// The subcommands an option applies to, as a bit set.
constexpr unsigned kView = 1, kRender = 2, kTrace = 4, kStats = 8, kExplain = 16,
                   kAll = kView | kRender | kTrace | kExplain;

unsigned command_bit(CommandKind kind) {
  switch (kind) {
    case CommandKind::View: return kView;
    case CommandKind::Render: return kRender;
    case CommandKind::Trace: return kTrace;
    case CommandKind::Stats: return kStats;
    case CommandKind::Explain: return kExplain;
    default: return 0;
  }
}

// The arguments after an option, taken one at a time.
class Values {
 public:
  Values(const std::vector<std::string>& args, size_t& i) : args_(args), i_(i) {}
  size_t left() const { return args_.size() - 1 - i_; }
  const std::string& take() { return args_[++i_]; }
  const std::string& peek() const { return args_[i_ + 1]; }  // the next value, not taken

 private:
  const std::vector<std::string>& args_;
  size_t& i_;  // the option's index, advanced past each value taken
};

// Where --help lists an option: on a line of its own, after the option above it ("--help,
// --version"), or not at all, because the usage lines at the top show it.
enum class Listed { Own, Beside, InUsage };

struct Option {
  std::string_view name;
  std::string_view value;  // the value's name in --help and the README ("COLSxROWS"); none: a flag
  unsigned commands;       // where it applies: kView, kRender, kTrace
  std::string_view help;   // --help's text; each '\n' starts an indented line
  Listed listed;
  Result (*set)(const Option&, Values&, Command&);
};

// A file name or a string: the next argument as it is.
template <class Out>
Result take_text(const Option& o, Values& v, std::string_view what, Out& out) {
  if (v.left() < 1) return UsageError{quoted_word(o.name) + " takes " + std::string(what)};
  out = v.take();
  return std::nullopt;
}

template <class Out>
Result take_int(const Option& o, Values& v, int lo, int hi, Out& out) {
  const std::string range = "a number from " + std::to_string(lo) + " to " + std::to_string(hi);
  if (v.left() < 1) return UsageError{quoted_word(o.name) + " takes " + range};
  const std::string& text = v.take();
  const std::optional<int> n = parse_int(text);
  if (!n || *n < lo || *n > hi)
    return UsageError{quoted_word(o.name) + ": " + quoted_word(text) + " is not " + range};
  out = *n;
  return std::nullopt;
}

// "a, b, c or d": the names of the choices as the messages list them.
template <class T, size_t N>
std::string choice_list(const Choice<T> (&choices)[N]) {
  std::string list;
  for (size_t k = 0; k < N; ++k)
    list.append(k == 0 ? "" : k + 1 == N ? " or " : ", ").append(choices[k].name);
  return list;
}

template <class T, size_t N, class Out>
Result take_choice(const Option& o, Values& v, const Choice<T> (&choices)[N], Out& out) {
  if (v.left() < 1) return UsageError{quoted_word(o.name) + " takes " + choice_list(choices)};
  const std::string& text = v.take();
  for (const Choice<T>& c : choices) {
    if (c.name == text) {
      out = c.value;
      return std::nullopt;
    }
  }
  return UsageError{quoted_word(o.name) + ": " + quoted_word(text) + " is not " +
                    choice_list(choices)};
}

// `count` finite numbers.
Result take_numbers(const Option& o, Values& v, int count, std::vector<double>& out) {
  for (int k = 0; k < count; ++k) {
    if (v.left() < 1)
      return UsageError{quoted_word(o.name) + " takes " + std::to_string(count) + " numbers"};
    const std::string& text = v.take();
    const std::optional<double> x = parse_finite(text);
    if (!x)
      return UsageError{quoted_word(o.name) + ": " + quoted_word(text) + " is not a finite number"};
    out.push_back(*x);
  }
  return std::nullopt;
}

// The setters of the table: which field of the Command an option sets, and how.
template <auto Field, auto Value>
Result flag(const Option&, Values&, Command& c) {
  c.*Field = Value;
  return std::nullopt;
}

template <auto Field>
Result file(const Option& o, Values& v, Command& c) {
  return take_text(o, v, "a file name", c.*Field);
}

template <auto Field, int Lo, int Hi>
Result number(const Option& o, Values& v, Command& c) {
  return take_int(o, v, Lo, Hi, c.*Field);
}

template <auto Field, const auto& Choices>
Result choice(const Option& o, Values& v, Command& c) {
  return take_choice(o, v, Choices, c.*Field);
}

Result set_keys(const Option& o, Values& v, Command& c) {
  return take_text(o, v, "a string of keys", c.keys);
}

Result set_size(const Option& o, Values& v, Command& c) {
  if (v.left() < 1) return UsageError{"'--size' takes COLSxROWS, e.g. 80x24"};
  const std::string& text = v.take();
  const std::optional<Size> s = parse_size(text);
  if (!s)
    return UsageError{quoted_word(o.name) + ": " + quoted_word(text) +
                      " is not COLSxROWS, e.g. 80x24"};
  if (const auto why = size_too_large(*s))
    return UsageError{quoted_word(o.name) + ": " + quoted_word(text) + " " + *why};
  c.size = s;
  return std::nullopt;
}

Result set_cell_aspect(const Option& o, Values& v, Command& c) {
  if (v.left() >= 1 && v.peek() == "auto") {
    v.take();
    c.cell_aspect.reset();
    return std::nullopt;
  }
  std::vector<double> n;
  if (Result e = take_numbers(o, v, 1, n)) return e;
  if (!(n[0] > 0.0)) return UsageError{"'--cell-aspect' must be greater than 0"};
  c.cell_aspect = n[0];
  return std::nullopt;
}

Result set_cast_step(const Option& o, Values& v, Command& c) {
  if (v.left() < 1) return UsageError{"'--cast-step' takes SECONDS, e.g. 0.5"};
  const std::string& text = v.take();
  const std::optional<double> s = parse_finite(text);
  if (!s || !(*s > 0.0) || *s > 60.0)
    return UsageError{quoted_word(o.name) + ": " + quoted_word(text) +
                      " is not a number of seconds above 0 and at most 60"};
  c.cast_step = std::chrono::duration<double>(*s);
  return std::nullopt;
}

Result set_ray(const Option& o, Values& v, Command& c) {
  std::vector<double> n;
  if (Result e = take_numbers(o, v, 6, n)) return e;
  c.ray = Ray{{n[0], n[1], n[2]}, {n[3], n[4], n[5]}};
  if (c.ray->direction == Vec3{}) return UsageError{"'--ray': the direction is zero"};
  return std::nullopt;
}

Result set_pixel(const Option&, Values& v, Command& c) {
  if (v.left() < 2) return UsageError{"'--pixel' takes COL ROW"};
  const std::optional<int> col = parse_int(v.take());
  const std::optional<int> row = parse_int(v.take());
  if (!col || !row || *col < 0 || *row < 0)
    return UsageError{"'--pixel' takes two whole numbers COL ROW, 0 or more"};
  c.pixel = Size{*col, *row};
  return std::nullopt;
}

Result set_light(const Option& o, Values& v, Command& c) {
  std::vector<double> n;
  if (Result e = take_numbers(o, v, 3, n)) return e;
  c.light = Point3{n[0], n[1], n[2]};
  return std::nullopt;
}

// The options in the order --help lists them.
constexpr Option kOptions[] = {
    {"--size", "COLSxROWS", kAll,
     "frame size in cells (default: the terminal's, or 80x24 when\n"
     "stdout is not a terminal)",
     Listed::Own, set_size},
    {"--cell-aspect", "A", kAll,
     "a cell's height over its width, or auto (default): the\n"
     "terminal's cell size in pixels when it tells it, else 2.0",
     Listed::Own, set_cell_aspect},
    {"--out", "FILE", kRender, "write the frame to FILE instead of stdout", Listed::Own,
     file<&Command::out_path>},
    {"--no-shadows", "", kAll, "do not cast shadow rays", Listed::Own,
     flag<&Command::shadows, false>},
    {"--color", "MODE", kAll,
     "auto, truecolor, 256, 16 or none (default: auto in a terminal,\n"
     "none when stdout is not a terminal)",
     Listed::Own, choice<&Command::color, kColorChoices>},
    {"--cells", "KIND", kAll,
     "glyphs, blocks, quadrants or sextants: how samples become cells\n"
     "(default: blocks in colour, glyphs without)",
     Listed::Own, choice<&Command::cells, kCellChoices>},
    {"--dither", "", kAll, "ordered dithering in 256 and 16 colours", Listed::Own,
     flag<&Command::dither, true>},
    {"--tolerance", "N", kAll,
     "keep the current colour when the next is within N units of\n"
     "8-bit sRGB in every channel: fewer bytes (default 0, exact)",
     Listed::Own, number<&Command::tolerance, 0, 64>},
    {"--image", "FILE.ppm", kRender, "(render) also write the rendered samples as a binary PPM",
     Listed::Own, file<&Command::image_path>},
    {"--events", "FILE", kRender,
     "(render) a script of events: key names, click COL ROW,\n"
     "drag COL ROW COL ROW [STEPS], wheel up|down COL ROW, resize CxR",
     Listed::Own, file<&Command::events_path>},
    {"--keys", "STRING", kRender, "(render) keys typed, as a terminal sends them", Listed::Own,
     set_keys},
    {"--record", "FILE.cast", kView,
     "(viewer) record the session as an asciicast v2 file, as it goes", Listed::Own,
     file<&Command::record_path>},
    {"--record-input", "", kView, "(viewer) also record the bytes typed (with --record)",
     Listed::Own, flag<&Command::record_input, true>},
    {"--cast", "FILE.cast", kRender,
     "(render) write the script (or the frame) as an asciicast v2\n"
     "recording with fixed times, instead of frames",
     Listed::Own, file<&Command::cast_path>},
    {"--cast-step", "SECONDS", kRender,
     "(render) the pause before each step of --cast (default 0.5;\n"
     "frames are 1/30 s apart)",
     Listed::Own, set_cast_step},
    {"--threads", "N", kAll, "render with N threads (default: one per core)", Listed::Own,
     number<&Command::threads, 1, 256>},
    {"--quality", "Q", kAll, "fast, balanced or best: the sampling preset", Listed::Own,
     choice<&Command::quality, kQualityChoices>},
    {"--spp", "N", kAll, "N uniform stratified samples per sample-point", Listed::Own,
     number<&Command::spp, 1, 256>},
    {"--adaptive", "", kAll, "adaptive supersampling where neighbouring samples differ",
     Listed::Own, flag<&Command::adaptive, true>},
    {"--stats", "", kRender | kView, "(render) counters and times as one JSON object on stderr",
     Listed::Own, flag<&Command::stats, true>},
    {"--view", "VIEW", kRender | kView,
     "shaded, normal, depth, object, shadow, cost or outside: a debug\n"
     "view instead of the shaded picture (README: Debug views)",
     Listed::Own, choice<&Command::view, kViewChoices>},
    {"--ground", "", kAll, "(model files) a ground plane under the model", Listed::Own,
     flag<&Command::ground, true>},
    {"--up", "AXIS", kAll, "(model files) y or z: the model's up axis (default y)", Listed::Own,
     choice<&Command::up, kUpChoices>},
    {"--smooth", "", kAll, "(model files) weld equal vertices and average their normals",
     Listed::Own, flag<&Command::smooth, true>},
    {"--ray", "OX OY OZ DX DY DZ", kTrace, "(trace) the ray from the origin O along D",
     Listed::InUsage, set_ray},
    {"--pixel", "COL ROW", kTrace | kRender | kExplain,
     "(trace, explain) the ray through that cell's centre (with --size);\n"
     "(render --view outside) the cell whose ray is drawn",
     Listed::InUsage, set_pixel},
    {"--rays", "FILE", kTrace, "(trace) one ray per line of FILE: OX OY OZ DX DY DZ",
     Listed::InUsage, file<&Command::rays_path>},
    {"--light", "X Y Z", kTrace, "(trace) also cast the shadow ray from the hit toward X Y Z",
     Listed::Own, set_light},
    {"--json", "", kStats | kExplain, "(stats) the statistics as one JSON object",
     Listed::InUsage, flag<&Command::json, true>},
    {"--help", "", kAll | kStats, "", Listed::Own, flag<&Command::kind, CommandKind::Help>},
    {"--version", "", kAll | kStats, "", Listed::Beside,
     flag<&Command::kind, CommandKind::Version>},
};

// Other spellings of some options.
constexpr std::pair<std::string_view, std::string_view> kAliases[] = {
    {"-h", "--help"},
    {"--colour", "--color"},
};

const Option* find_option(std::string_view name) {
  for (const auto& [alias, option] : kAliases)
    if (name == alias) name = option;
  for (const Option& o : kOptions)
    if (o.name == name) return &o;
  return nullptr;
}

// The checks that concern several options at once.
Result check_combination(const Command& cmd) {
  if (cmd.events_path && cmd.keys)
    return UsageError{"give either '--events' or '--keys', not both"};
  if (cmd.record_input && !cmd.record_path)
    return UsageError{"'--record-input' needs '--record FILE.cast'"};
  if (cmd.cast_step && !cmd.cast_path) return UsageError{"'--cast-step' needs '--cast FILE.cast'"};
  if (cmd.cast_path && cmd.out_path) return UsageError{"give either '--out' or '--cast', not both"};
  if (cmd.kind == CommandKind::Stats && !cmd.scene_path)
    return UsageError{"stats takes a scene: rayterm stats FILE.nff [--json]"};
  if (cmd.kind == CommandKind::Render && cmd.pixel && cmd.view != View::Outside)
    return UsageError{"'--pixel' in render picks the ray of '--view outside'"};
  if (cmd.kind == CommandKind::Render && cmd.pixel && cmd.size &&
      (cmd.pixel->columns >= cmd.size->columns || cmd.pixel->rows >= cmd.size->rows))
    return UsageError{"'--pixel' lies outside '--size'"};
  if (cmd.kind == CommandKind::Explain) {
    if (!cmd.pixel) return UsageError{"explain takes '--pixel COL ROW'"};
    const Size size = cmd.size.value_or(Size{80, 24});
    if (cmd.pixel->columns >= size.columns || cmd.pixel->rows >= size.rows)
      return UsageError{"'--pixel' lies outside '--size'"};
  }
  if (cmd.kind != CommandKind::Trace) return std::nullopt;
  const int modes = (cmd.ray ? 1 : 0) + (cmd.pixel ? 1 : 0) + (cmd.rays_path ? 1 : 0);
  if (modes != 1) return UsageError{"trace takes exactly one of --ray, --pixel or --rays"};
  if (cmd.pixel && !cmd.size) return UsageError{"'--pixel' needs '--size COLSxROWS'"};
  if (cmd.pixel && (cmd.pixel->columns >= cmd.size->columns || cmd.pixel->rows >= cmd.size->rows))
    return UsageError{"'--pixel' lies outside '--size'"};
  return std::nullopt;
}

}  // namespace

std::variant<Command, UsageError> parse_command_line(const std::vector<std::string>& args) {
  Command cmd;
  size_t i = 0;
  if (!args.empty() && args[0] == "bench") {
    cmd.kind = CommandKind::Bench;  // the benchmark parses its own options
    cmd.bench_args.assign(args.begin() + 1, args.end());
    return cmd;
  }
  if (!args.empty() && (args[0] == "render" || args[0] == "trace" || args[0] == "stats" ||
                        args[0] == "explain")) {
    cmd.kind = args[0] == "render"    ? CommandKind::Render
               : args[0] == "trace"   ? CommandKind::Trace
               : args[0] == "explain" ? CommandKind::Explain
                                      : CommandKind::Stats;
    i = 1;
  }
  for (; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (const Option* o = find_option(a)) {
      if (!(o->commands & command_bit(cmd.kind)))
        return UsageError{"option " + quoted_word(a) + " does not apply here (see rayterm --help)"};
      Values values(args, i);
      if (Result e = o->set(*o, values, cmd)) return *e;
      if (cmd.kind == CommandKind::Help || cmd.kind == CommandKind::Version) return cmd;
    } else if (a.size() > 1 && a[0] == '-') {
      return UsageError{"unknown option " + quoted_word(a) + " (see rayterm --help)"};
    } else if (!cmd.scene_path) {
      cmd.scene_path = a;
    } else {
      return UsageError{"unexpected argument " + quoted_word(a) + ": one scene at a time"};
    }
  }
  if (Result e = check_combination(cmd)) return *e;
  return cmd;
}

std::vector<OptionName> option_names() {
  std::vector<OptionName> names;
  for (const Option& o : kOptions) names.push_back({o.name, o.value});
  return names;
}

namespace {

template <class T, size_t N>
std::vector<std::string_view> choice_names(const Choice<T> (&choices)[N]) {
  std::vector<std::string_view> names;
  for (const Choice<T>& c : choices) names.push_back(c.name);
  return names;
}

// The named values of an option, known by its setter.
std::vector<std::string_view> option_choices(const Option& o) {
  if (o.set == choice<&Command::color, kColorChoices>) return choice_names(kColorChoices);
  if (o.set == choice<&Command::cells, kCellChoices>) return choice_names(kCellChoices);
  if (o.set == choice<&Command::quality, kQualityChoices>) return choice_names(kQualityChoices);
  if (o.set == choice<&Command::view, kViewChoices>) return choice_names(kViewChoices);
  return {};
}

}  // namespace

std::vector<OptionDoc> option_docs() {
  std::vector<OptionDoc> docs;
  for (const Option& o : kOptions) {
    std::vector<CommandKind> commands;
    for (const CommandKind k :
         {CommandKind::View, CommandKind::Render, CommandKind::Trace, CommandKind::Stats,
          CommandKind::Explain}) {
      if ((o.commands & command_bit(k)) != 0) commands.push_back(k);
    }
    docs.push_back({o.name, o.value, o.help, std::move(commands), option_choices(o)});
  }
  return docs;
}

std::string version_text() { return std::string("rayterm ") + RAYTERM_VERSION + "\n"; }

namespace {

// --help's options: the option and its value, then the text from column 21.
std::string options_help() {
  constexpr size_t kTextColumn = 21;
  std::string out;
  for (const Option& o : kOptions) {
    if (o.listed == Listed::InUsage) continue;
    if (o.listed == Listed::Beside) {
      out.insert(out.size() - 1, ", " + std::string(o.name));
      continue;
    }
    std::string line = "  " + std::string(o.name);
    if (!o.value.empty()) line.append(" ").append(o.value);
    if (!o.help.empty()) {
      line.append(line.size() + 2 < kTextColumn ? kTextColumn - line.size() : 2, ' ');
      for (const char ch : o.help)
        line += ch == '\n' ? "\n" + std::string(kTextColumn, ' ') : std::string(1, ch);
    }
    out += line + "\n";
  }
  return out;
}

}  // namespace

std::string help_text() {
  return R"(rayterm: a raycaster that draws 3-D scenes in the terminal

usage:
  rayterm [SCENE]                 draw SCENE (default: the embedded snowman); SCENE
                                  may also be a model file (README: Model files)
  rayterm render [SCENE] [--size COLSxROWS] [--out FILE] [--image FILE.ppm]
                                  write one frame and exit
  rayterm render [SCENE] --events FILE | --keys STRING
                                  play viewer interactions, a frame after each step
  rayterm trace SCENE --ray OX OY OZ DX DY DZ
  rayterm trace SCENE --pixel COL ROW --size COLSxROWS
  rayterm trace SCENE --rays FILE  one ray per line: OX OY OZ DX DY DZ
                                  print the hit as JSON, one object per ray
  rayterm explain SCENE --pixel COL ROW [--size COLSxROWS] [--json]
                                  the whole computation of one cell, step by step
  rayterm stats SCENE [--json]    cast SPD's 513x513 eye rays from the scene's view:
                                  hits, coverage, shadow rays, times
  rayterm bench [WHAT] [...]      benchmarks (rayterm bench --help)

options:
)" + options_help() +
         R"(
exit status: 0 success, 2 bad input or usage, 1 other failures.
)";
}

}  // namespace rt
