// rayterm's entry point: the only place besides platform/ that touches files and the tty.
// Exit status: 0 success, 2 bad input or usage, 1 other failures.
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iostream>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "app/cast_recorder.h"
#include "app/cli.h"
#include "app/default_scene.h"
#include "app/display_choice.h"
#include "app/explain.h"
#include "app/frame.h"
#include "app/load_progress.h"
#include "app/script.h"
#include "app/script_cast.h"
#include "app/spd_report.h"
#include "app/stats.h"
#include "app/terminal_query.h"
#include "app/trace.h"
#include "app/viewer.h"
#include "bench/bench.h"
#include "input/input_decoder.h"
#include "input/terminfo.h"
#include "platform/output_file.h"
#include "platform/terminfo_file.h"
#include "platform/tty.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "render/spd_stats.h"
#include "scene/mesh_file.h"
#include "scene/model_file.h"
#include "scene/nff_loader.h"
#include "scene/parser.h"
#include "scene/source_file.h"
#include "terminal/detect.h"
#include "terminal/frame_encoder.h"
#include "scene/quote.h"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitBadInput = 2;

using Millis = std::chrono::duration<double, std::milli>;

// The terminal's size in cells, or 80x24 when stdout is not a terminal.
rt::Size output_size() {
  if (const auto size = rt::terminal_size(STDOUT_FILENO)) return {size->cols, size->rows};
  return {80, 24};
}

std::optional<std::string> env(const char* name) {
  const char* v = std::getenv(name);
  return v ? std::optional<std::string>(v) : std::nullopt;
}

// The cell aspect and colour mode from the options, the environment (COLORTERM, TERM,
// NO_COLOR; not a terminal: no colour) and what the terminal answered (display_choice.h).
rt::DisplayChoice display_choice(const rt::Command& cmd, const rt::TerminalAnswers& answers) {
  const rt::Environment e{env("COLORTERM"), env("TERM"), env("NO_COLOR"),
                          rt::is_terminal(STDOUT_FILENO)};
  return rt::choose_display({cmd.cell_aspect, cmd.color, e, answers});
}

// --cell-aspect, else (where the terminal is not asked) the default.
double cell_aspect(const rt::Command& cmd) {
  return cmd.cell_aspect.value_or(rt::kDefaultCellAspect);
}

// --cells, or blocks when there is colour to show and glyphs when there is not.
rt::CellEncoding cell_encoding(const rt::Command& cmd, rt::ColorMode mode) {
  if (cmd.cells) return *cmd.cells;
  return mode == rt::ColorMode::Mono ? rt::CellEncoding::Glyphs : rt::CellEncoding::Blocks;
}

std::string scene_label(const rt::Command& cmd) {
  if (!cmd.scene_path) return "snowman";
  const size_t slash = cmd.scene_path->find_last_of('/');
  return slash == std::string::npos ? *cmd.scene_path : cmd.scene_path->substr(slash + 1);
}

// --threads, --quality, --spp, --adaptive into the render settings.
void apply_sampling(const rt::Command& cmd, rt::RenderSettings& rs) {
  if (cmd.quality) rt::apply_quality(rs, *cmd.quality);
  if (cmd.spp) rs.spp = *cmd.spp;
  if (cmd.adaptive) rs.adaptive = true;
  if (cmd.threads) rs.threads = *cmd.threads;
}

rt::ViewerSettings viewer_settings(const rt::Command& cmd, rt::Size size,
                                   const rt::TerminalAnswers& answers = {}) {
  rt::ViewerSettings vs;
  vs.columns = size.columns;
  vs.rows = size.rows;
  const rt::DisplayChoice choice = display_choice(cmd, answers);
  vs.cell_aspect = choice.cell_aspect;
  vs.aspect_source = choice.aspect_source;
  vs.color = choice.color;
  vs.color_source = choice.color_source;
  vs.cells = cell_encoding(cmd, vs.color);
  vs.shadows = cmd.shadows;
  vs.dither = cmd.dither;
  vs.scene_name = scene_label(cmd);
  vs.view = cmd.view;
  apply_sampling(cmd, vs.sampling);
  return vs;
}

// Warnings (e.g. degenerate mesh triangles skipped) go to stderr as FILE:LINE:COL: warning: …
void print_warnings(const std::vector<rt::ParseError>& warnings) {
  for (const rt::ParseError& w : warnings) {
    std::fprintf(stderr, "%s\n", w.warning_text().c_str());
  }
}

// The scene or model file (or the embedded snowman), its warnings printed.
std::variant<rt::Scene, rt::ParseError> load(const rt::Command& cmd) {
  if (!cmd.scene_path) return rt::parse_scene(rt::kDefaultSceneText, rt::kDefaultSceneName);
  std::vector<rt::ParseError> warnings;
  rt::ModelOptions model;
  model.ground = cmd.ground;
  model.up = cmd.up;
  model.smooth = cmd.smooth;
  auto scene = [&] {
    // The bar is erased (its thread ended) before any warning is printed.
    auto progress = rt::LoadProgress::on_stderr(scene_label(cmd));
    model.progress = progress.files();
    return rt::load_scene_or_model(*cmd.scene_path, model, &warnings);
  }();
  print_warnings(warnings);
  return scene;
}

// The bytes to `path` (replaced whole or left as it was) or to standard output; false after
// the reason is printed (a full disk, a closed pipe).
bool write_output(const std::string& bytes, const std::optional<std::string>& path) {
  const std::optional<std::string> failure =
      path ? rt::write_file_replacing(*path, bytes) : rt::write_standard_output(bytes);
  if (!failure) return true;
  if (path) {
    std::fprintf(stderr, "rayterm: error: cannot write %s: %s\n",
                 rt::quoted_word(*path, rt::kQuotedPathBytes).c_str(), failure->c_str());
  } else {
    std::fprintf(stderr, "rayterm: error: cannot write to standard output: %s\n",
                 failure->c_str());
  }
  return false;
}

// The --rays or --events file opened for reading, or nullopt after its error is printed as
// FILE:LINE:COL: error: ….
std::optional<rt::SourceStream> open_input(const std::string& path) {
  auto file = rt::SourceStream::open(path);
  if (const auto* e = std::get_if<rt::ParseError>(&file)) {
    std::fprintf(stderr, "%s\n", e->to_string().c_str());
    return std::nullopt;
  }
  return std::get<rt::SourceStream>(std::move(file));
}

// Prints a --rays or --events file's error, if there is one; false then.
bool input_read(const rt::ParseError* error) {
  if (error) std::fprintf(stderr, "%s\n", error->to_string().c_str());
  return !error;
}

// `trace --rays FILE`: the whole file is checked before anything is printed, then traced and
// printed as it is read again.
int trace_file(const rt::Scene& scene, const rt::Command& cmd) {
  std::optional<rt::SourceStream> file = open_input(*cmd.rays_path);
  if (!file) return kExitBadInput;
  bool written = true;
  const auto error = rt::trace_rays(
      scene, *file, *cmd.rays_path, rt::TraceOptions{cmd.light},
      [&](std::string_view piece) { return written = write_output(std::string(piece), {}); });
  if (!input_read(error ? &*error : nullptr)) return kExitBadInput;
  return written ? kExitOk : kExitFailure;
}

// The steps of --events FILE or --keys STRING (none without either), or nullopt after the
// script's error is printed.
std::optional<std::vector<rt::ScriptStep>> script_steps(const rt::Command& cmd) {
  if (cmd.events_path) {
    std::optional<rt::SourceStream> file = open_input(*cmd.events_path);
    if (!file) return std::nullopt;
    auto steps = rt::read_event_script(*file, *cmd.events_path);
    if (!input_read(std::get_if<rt::ParseError>(&steps))) return std::nullopt;
    return std::get<std::vector<rt::ScriptStep>>(std::move(steps));
  }
  if (cmd.keys) return rt::key_script(*cmd.keys);
  return std::vector<rt::ScriptStep>{};
}

// `render --cast FILE.cast`: the script as a recording with fixed times; 256 colours unless
// --color says otherwise, so that the file does not depend on the terminal it is made in.
std::string script_recording(const rt::Scene& scene, const rt::Command& cmd,
                             const std::vector<rt::ScriptStep>& steps) {
  rt::Command cast_cmd = cmd;
  if (!cast_cmd.color) cast_cmd.color = rt::ColorMode::Ansi256;
  rt::ScriptCastOptions options;
  const double step = cmd.cast_step ? cmd.cast_step->count() : 0.5;
  options.step_frames = std::max(1, static_cast<int>(std::lround(step * rt::kCastFramesPerSecond)));
  options.enter = rt::tty::session_enter_sequence();
  options.leave = rt::tty::session_leave_sequence();
  options.frame.color_tolerance = cmd.tolerance;
  const rt::Size size = cmd.size ? *cmd.size : rt::Size{80, 24};
  return rt::script_cast(scene, viewer_settings(cast_cmd, size), steps, options);
}

// `explain SCENE --pixel COL ROW`: the cell's computation as text, or as JSON.
int run_explain(const rt::Scene& scene, const rt::Command& cmd) {
  rt::ExplainRequest request;
  request.scene_label = scene_label(cmd);
  const rt::Size size = cmd.size.value_or(rt::Size{80, 24});
  request.columns = size.columns;
  request.rows = size.rows;
  request.col = cmd.pixel->columns;
  request.row = cmd.pixel->rows;
  request.cell_aspect = cell_aspect(cmd);
  request.shadows = cmd.shadows;
  request.color = cmd.color.value_or(rt::ColorMode::Mono);
  rt::RenderSettings sampling;
  apply_sampling(cmd, sampling);
  request.spp = sampling.spp;
  request.adaptive = sampling.adaptive;
  request.adaptive_max = sampling.adaptive_max;
  const rt::Explanation e = rt::explain_cell(scene, request);
  return write_output(cmd.json ? rt::explain_json(e) + "\n" : rt::explain_text(e), {})
             ? kExitOk
             : kExitFailure;
}

// `render --events FILE`: each step played as it is read, once the whole script is checked;
// the frames go out as they are made, or with --out to the file once all are made.
int play_events_file(const rt::Scene& scene, const rt::Command& cmd) {
  std::optional<rt::SourceStream> file = open_input(*cmd.events_path);
  if (!file) return kExitBadInput;
  std::string held;
  bool written = true;
  const auto error = rt::play_script_file(
      scene, viewer_settings(cmd, cmd.size ? *cmd.size : rt::Size{80, 24}), *file,
      *cmd.events_path, [&](std::string_view piece) {
        if (cmd.out_path) {
          held += piece;
          return true;
        }
        return written = write_output(std::string(piece), {});
      });
  if (!input_read(error ? &*error : nullptr)) return kExitBadInput;
  if (cmd.out_path) written = write_output(held, cmd.out_path);
  return written ? kExitOk : kExitFailure;
}

// `render --events FILE` / `--keys STRING`: the marker line, then the frame, after the start
// and after each step, all through the viewer's own logic (status line included); or, with
// --cast, the recording.
int run_script(const rt::Scene& scene, const rt::Command& cmd) {
  if (cmd.events_path && !cmd.cast_path) return play_events_file(scene, cmd);
  const auto steps = script_steps(cmd);
  if (!steps) return kExitBadInput;
  if (cmd.cast_path) {
    return write_output(script_recording(scene, cmd, *steps), cmd.cast_path) ? kExitOk
                                                                             : kExitFailure;
  }
  const std::string out = rt::play_script(
      scene, viewer_settings(cmd, cmd.size ? *cmd.size : rt::Size{80, 24}), *steps);
  return write_output(out, cmd.out_path) ? kExitOk : kExitFailure;
}

// The keys of $TERM's terminfo entry that the decoder's tables do not know.
std::vector<rt::KeySequence> terminfo_keys() {
  const char* term = std::getenv("TERM");
  if (term == nullptr) return {};
  const std::optional<std::string> entry =
      rt::read_terminfo_entry(term, rt::terminfo_environment(), rt::kMaxTerminfoBytes);
  return entry ? rt::terminfo_key_sequences(rt::parse_terminfo_keys(*entry))
               : std::vector<rt::KeySequence>{};
}

// --record: the recorder, its header from the terminal and the environment; nullopt after
// the error is printed when the file cannot be created (or without --record: an empty one).
std::optional<std::optional<rt::CastRecorder>> open_recording(const rt::Command& cmd) {
  if (!cmd.record_path) return std::optional<rt::CastRecorder>{};
  const rt::Size size = output_size();
  rt::CastHeader header{size.columns, size.rows, static_cast<long long>(std::time(nullptr)),
                        env("TERM").value_or(""), env("SHELL")};
  auto opened = rt::CastRecorder::open(*cmd.record_path, header);
  if (const auto* e = std::get_if<std::string>(&opened)) {
    std::fprintf(stderr, "rayterm: error: %s\n", e->c_str());
    return std::nullopt;
  }
  return std::optional<rt::CastRecorder>(std::get<rt::CastRecorder>(std::move(opened)));
}

// One event into the recording, if there is one; false when writing it failed.
bool recorded(std::optional<rt::CastRecorder>& recording, rt::CastCode code,
              std::string_view data) {
  return !recording || recording->record(code, data);
}

// Replies that come during the session: a cell size (asked after a resize, or late) sets
// the aspect when it is auto; anything else, a late DA1 included, is swallowed.
void apply_replies(rt::InputDecoder& decoder, rt::Viewer& viewer, const rt::Command& cmd) {
  for (const rt::TerminalReply& reply : decoder.take_replies()) {
    if (reply.kind != rt::ReplyKind::CellSize || cmd.cell_aspect) continue;
    if (const auto aspect = rt::aspect_of_cell(reply.cell))
      viewer.set_cell_aspect(*aspect, rt::SettingSource::Terminal);
  }
}

// After a resize the font may be another: the cell size from TIOCGWINSZ at once, else asked
// again with CSI 16 t, whose reply comes as input (apply_replies).
void requery_cell_size(rt::Viewer& viewer) {
  if (const std::optional<rt::CellPixels> cell = rt::reported_cell_pixels(STDOUT_FILENO)) {
    if (const auto aspect = rt::aspect_of_cell(*cell))
      viewer.set_cell_aspect(*aspect, rt::SettingSource::Terminal);
    return;
  }
  rt::write_all(STDOUT_FILENO, rt::query_cell_size());
}

// What the terminal answers to the queries, when anything is left to ask.
rt::TerminalAnswers ask_terminal(const rt::Command& cmd, rt::InputDecoder& decoder) {
  if (cmd.cell_aspect && cmd.color) return {};
  return rt::query_terminal(STDIN_FILENO, STDOUT_FILENO, decoder);
}

// `render` to a terminal with a terminal on standard input asks it as the viewer does, in
// raw mode for the moment of the queries only; otherwise (nullopt) nothing is asked.
std::optional<rt::TerminalAnswers> render_answers(const rt::Command& cmd) {
  if (!rt::is_terminal(STDIN_FILENO) || !rt::is_terminal(STDOUT_FILENO)) return std::nullopt;
  if (cmd.cell_aspect && cmd.color) return std::nullopt;
  try {
    rt::SessionOptions raw_only;
    raw_only.screen_modes = false;
    const rt::TerminalSession raw(STDIN_FILENO, STDOUT_FILENO, raw_only);
    rt::InputDecoder decoder;
    return ask_terminal(cmd, decoder);
  } catch (const std::exception&) {
    return std::nullopt;  // No raw mode, no questions: the replies would be echoed.
  }
}

// --stats output to stderr; false after the reason is printed, as far as stderr still takes
// it (a full device takes nothing; a closed pipe's reader is gone), like write_output's.
bool write_stats(const std::string& text) {
  const std::optional<std::string> failure = rt::write_standard_error(text);
  if (!failure) return true;
  std::fprintf(stderr, "rayterm: error: cannot write to standard error: %s\n", failure->c_str());
  return false;
}

// --stats: what the terminal answered and how long the wait was.
bool print_answers(const rt::TerminalAnswers& a, Millis waited) {
  const std::string cell =
      a.cell ? std::to_string(a.cell->width) + "x" + std::to_string(a.cell->height) : "unknown";
  char waited_ms[32];
  std::snprintf(waited_ms, sizeof waited_ms, "%.1f", waited.count());
  return write_stats(std::string("rayterm: terminal ") +
                     (a.complete ? "answered" : "did not answer") + " in " + waited_ms +
                     " ms: cell " + cell + " px, direct colour " +
                     (a.direct_colour ? "yes" : "no") + "\n");
}

// The bytes of the frame being sent and how far the terminal has taken them.
struct FrameOutput {
  rt::CellGrid shown;    // what the terminal shows once `pending` is out; empty: repaint all
  std::string pending;   // the last frame's bytes
  std::size_t sent = 0;  // how many of them the terminal has taken
  bool between_frames() const { return sent == pending.size(); }
};

// The viewer's loop (run_viewer), one step a function: resizes, the next frame, its bytes,
// the wait for input, the input and the events it makes.
class ViewerLoop {
 public:
  ViewerLoop(rt::TerminalSession& session, rt::InputDecoder& decoder, rt::Viewer& viewer,
             std::optional<rt::CastRecorder>& recording, const rt::Command& cmd)
      : session_(session), decoder_(decoder), viewer_(viewer), recording_(recording), cmd_(cmd) {}

  void run() {
    while (!viewer_.quit_requested() && (!recording_ || recording_->ok())) {
      take_resize_and_redraw();
      if (!draw() || !send()) break;
      // Sleep until input arrives (or a pending lone ESC is due, or the terminal has room for
      // the rest of a frame).
      const rt::WaitResult r =
          session_.wait_for_input(decoder_.poll_timeout(rt::Clock::now()), !out_.between_frames());
      if (r == rt::WaitResult::Error) break;
      const bool ended = r == rt::WaitResult::Input && !read_input();
      decoder_.timeout(rt::Clock::now());
      apply_replies(decoder_, viewer_, cmd_);
      handle_events();
      if (ended) break;
    }
  }

 private:
  // A resize re-renders at the new size and, once the output is between frames, asks the
  // cell size again; a redraw (after SIGCONT) repaints everything.
  void take_resize_and_redraw() {
    if (session_.take_resized()) {
      const rt::Size size = output_size();
      viewer_.resize(size.columns, size.rows);
      recorded(recording_, rt::CastCode::Resize,
               std::to_string(size.columns) + "x" + std::to_string(size.rows));
      cell_query_due_ = !cmd_.cell_aspect;
    }
    if (cell_query_due_ && out_.between_frames()) {
      cell_query_due_ = false;
      requery_cell_size(viewer_);
    }
    if (session_.take_redraw()) {
      out_.shown = rt::CellGrid{};
      viewer_.mark_dirty();
    }
  }

  // A new frame, as the difference from what is shown, only once the last is out; false
  // when the recording failed.
  bool draw() {
    if (!viewer_.dirty() || !out_.between_frames()) return true;
    const auto t0 = std::chrono::steady_clock::now();
    const std::uint64_t before = viewer_.frames_rendered();
    const rt::CellGrid& grid = viewer_.frame();
    const double ms = Millis(std::chrono::steady_clock::now() - t0).count();
    rt::FrameOptions frame_options;
    frame_options.color_tolerance = cmd_.tolerance;
    out_.pending = rt::encode_diff(out_.shown, grid, frame_options);
    out_.sent = 0;
    if (!out_.pending.empty() && !recorded(recording_, rt::CastCode::Output, out_.pending))
      return false;
    out_.shown = grid;
    if (viewer_.frames_rendered() != before) viewer_.report_frame(ms, out_.pending.size());
    return true;
  }

  // As much of the frame as the terminal takes now; false when it cannot be written.
  bool send() {
    if (out_.between_frames()) return true;
    const std::optional<std::size_t> n =
        rt::write_available(STDOUT_FILENO, std::string_view(out_.pending).substr(out_.sent));
    if (!n) return false;
    out_.sent += *n;
    return true;
  }

  // Everything that is ready before drawing again, so a burst of drag events costs one
  // frame; false at the end of input (which quits like `q`).
  bool read_input() {
    for (int reads = 0; reads < 64; ++reads) {
      const std::optional<std::string> bytes = rt::read_input(STDIN_FILENO);
      if (!bytes) return false;
      if (cmd_.record_input && !bytes->empty()) recorded(recording_, rt::CastCode::Input, *bytes);
      decoder_.feed(*bytes, rt::Clock::now());
      if (session_.wait_for_input(std::chrono::milliseconds(0)) != rt::WaitResult::Input) break;
    }
    return true;
  }

  void handle_events() {
    for (const rt::Event& e : decoder_.take_events()) {
      viewer_.handle(e);
      if (viewer_.repaint_requested()) out_.shown = rt::CellGrid{};
      if (viewer_.suspend_requested()) {
        // The terminal gets the leaving bytes on suspending and the entering ones on return.
        recorded(recording_, rt::CastCode::Output, rt::tty::session_leave_sequence());
        session_.suspend();
        recorded(recording_, rt::CastCode::Output, rt::tty::session_enter_sequence());
        out_.shown = rt::CellGrid{};
        viewer_.mark_dirty();
      }
    }
  }

  rt::TerminalSession& session_;
  rt::InputDecoder& decoder_;
  rt::Viewer& viewer_;
  std::optional<rt::CastRecorder>& recording_;
  const rt::Command& cmd_;
  FrameOutput out_;
  bool cell_query_due_ = false;  // after a resize, until the output is between frames
};

// The interactive viewer: raw mode, alternate screen and mouse on for the session's life;
// sleep in poll until input, a resize or a pending Escape; render only when something
// changed; send each frame as the difference from the last. A terminal that reads slowly
// takes a frame in pieces, between which input is handled as ever; a new frame is made only
// once the last is out, so the frames it could not take are dropped, never queued. With
// --record, every frame (and with --record-input every read) goes into the recording too; a
// failed recording ends the session, and its error is printed once the terminal is restored.
int run_viewer(const rt::Scene& scene, const rt::Command& cmd) {
  auto recording = open_recording(cmd);
  if (!recording) return kExitFailure;
  std::optional<rt::TerminalSession> session;
  try {
    session.emplace(STDIN_FILENO, STDOUT_FILENO);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rayterm: error: cannot start the viewer: %s\n", e.what());
    return kExitFailure;
  }
  recorded(*recording, rt::CastCode::Output, rt::tty::session_enter_sequence());
  rt::InputDecoder decoder(terminfo_keys());
  rt::Viewer viewer(scene, viewer_settings(cmd, output_size(), ask_terminal(cmd, decoder)));
  ViewerLoop(*session, decoder, viewer, *recording, cmd).run();
  recorded(*recording, rt::CastCode::Output, rt::tty::session_leave_sequence());
  session.reset();  // the terminal restored before any message
  if (*recording && !(*recording)->ok()) {
    std::fprintf(stderr, "rayterm: error: %s\n", (*recording)->error().c_str());
    return kExitFailure;
  }
  return kExitOk;
}

// `stats SCENE [--json]`: the scene loaded (an NFF file counts its own primitives), then SPD's
// eye rays cast and counted, on one thread.
int run_stats(const rt::Command& cmd) {
  const std::string& path = *cmd.scene_path;
  rt::SpdReport report;
  report.scene = scene_label(cmd);
  const auto t0 = std::chrono::steady_clock::now();
  std::variant<rt::Scene, rt::ParseError> loaded = rt::ParseError{};
  if (rt::format_from_name(path) == rt::FileFormat::Nff) {
    auto nff = [&] {
      auto progress = rt::LoadProgress::on_stderr(scene_label(cmd));
      return rt::load_nff(path, progress.reporter());
    }();
    if (auto* n = std::get_if<rt::NffScene>(&nff)) {
      print_warnings(n->warnings);
      report.primitives = n->primitives;
      loaded = std::move(n->scene);
    } else {
      loaded = std::get<rt::ParseError>(std::move(nff));
    }
  } else {
    loaded = load(cmd);
  }
  const auto t1 = std::chrono::steady_clock::now();
  if (const auto* e = std::get_if<rt::ParseError>(&loaded)) {
    std::fprintf(stderr, "%s\n", e->to_string().c_str());
    return kExitBadInput;
  }
  const rt::Scene& scene = std::get<rt::Scene>(loaded);
  if (report.primitives == 0) report.primitives = static_cast<long long>(scene.primitives().size());
  report.counts = rt::cast_spd_eye_rays(scene);
  report.cast = std::chrono::steady_clock::now() - t1;
  report.build = scene.build_time();
  report.parse = rt::SpdReport::Millis(t1 - t0) - report.build;
  const std::string out = cmd.json ? rt::spd_report_json(report) : rt::spd_report_text(report);
  return write_output(out, std::nullopt) ? kExitOk : kExitFailure;
}

int run(const std::vector<std::string>& args) {
  const auto parsed = rt::parse_command_line(args);
  if (const auto* e = std::get_if<rt::UsageError>(&parsed)) {
    std::fprintf(stderr, "rayterm: error: %s\n", e->message.c_str());
    return kExitBadInput;
  }
  const rt::Command& cmd = std::get<rt::Command>(parsed);
  if (cmd.kind == rt::CommandKind::Help) return write_output(rt::help_text(), {}) ? 0 : 1;
  if (cmd.kind == rt::CommandKind::Version) return write_output(rt::version_text(), {}) ? 0 : 1;

  if (cmd.kind == rt::CommandKind::Bench) return rt::run_bench(cmd.bench_args);
  if (cmd.kind == rt::CommandKind::Stats) return run_stats(cmd);

  const auto parse_start = std::chrono::steady_clock::now();
  auto loaded = load(cmd);
  const double parse_ms = Millis(std::chrono::steady_clock::now() - parse_start).count();
  if (const auto* e = std::get_if<rt::ParseError>(&loaded)) {
    std::fprintf(stderr, "%s\n", e->to_string().c_str());
    return kExitBadInput;
  }
  const rt::Scene& scene = std::get<rt::Scene>(loaded);

  if (cmd.kind == rt::CommandKind::Explain) return run_explain(scene, cmd);
  if (cmd.kind == rt::CommandKind::Trace) {
    if (cmd.rays_path) return trace_file(scene, cmd);
    rt::Ray ray;
    if (cmd.ray) {
      ray = *cmd.ray;
    } else {
      const rt::Camera camera(scene.camera);
      rt::RenderSettings settings;
      settings.columns = cmd.size->columns;
      settings.rows = cmd.size->rows;
      settings.cell_aspect = cell_aspect(cmd);
      ray = camera.ray_through(rt::render_window(camera, settings), cmd.pixel->columns,
                               cmd.pixel->rows);
    }
    return write_output(rt::trace_json(scene, ray, {cmd.light}) + "\n", {}) ? kExitOk
                                                                            : kExitFailure;
  }

  const bool interactive =
      cmd.kind == rt::CommandKind::View && rt::is_terminal(STDIN_FILENO) &&
      rt::is_terminal(STDOUT_FILENO);
  if (cmd.record_path && !interactive) {
    std::fprintf(stderr, "rayterm: error: '--record' records the viewer, which needs a terminal "
                         "on standard input and output\n");
    return kExitBadInput;
  }
  if (cmd.kind == rt::CommandKind::View && !interactive) {
    std::fprintf(stderr, "rayterm: %s is not a terminal, so the viewer needs no input: "
                         "writing one frame (as `rayterm render`)\n",
                 rt::is_terminal(STDIN_FILENO) ? "standard output" : "standard input");
  }
  if (interactive) return run_viewer(scene, cmd);
  if (cmd.events_path || cmd.keys || cmd.cast_path) return run_script(scene, cmd);

  const rt::Size size = cmd.size ? *cmd.size : output_size();
  const auto asked = std::chrono::steady_clock::now();
  const std::optional<rt::TerminalAnswers> answers = render_answers(cmd);
  if (answers && cmd.stats && !print_answers(*answers, std::chrono::steady_clock::now() - asked)) {
    return kExitFailure;
  }
  const rt::DisplayChoice display = display_choice(cmd, answers.value_or(rt::TerminalAnswers{}));
  rt::FrameRequest request;
  request.render.columns = size.columns;
  request.render.rows = size.rows;
  request.render.cell_aspect = display.cell_aspect;
  request.render.shadows = cmd.shadows;
  apply_sampling(cmd, request.render);
  request.color = display.color;
  request.cells = cell_encoding(cmd, request.color);
  request.dither = cmd.dither;
  request.tolerance = cmd.tolerance;
  request.view.view = cmd.view;
  if (cmd.pixel && (cmd.pixel->columns >= size.columns || cmd.pixel->rows >= size.rows)) {
    std::fprintf(stderr, "rayterm: error: '--pixel' lies outside the %dx%d frame\n",
                 size.columns, size.rows);
    return kExitBadInput;
  }
  // The outside view's ray: the --pixel cell, or the centre cell.
  request.view.ray_column = cmd.pixel ? cmd.pixel->columns : size.columns / 2;
  request.view.ray_row = cmd.pixel ? cmd.pixel->rows : size.rows / 2;
  const auto t0 = std::chrono::steady_clock::now();
  const rt::RenderedFrame frame = rt::render_full(scene, request);
  const auto t1 = std::chrono::steady_clock::now();
  if (cmd.image_path && !write_output(rt::encode_ppm(frame.image), cmd.image_path)) {
    return kExitFailure;
  }
  if (cmd.stats) {
    // The parse includes the BVH builds, and render_full both renders and encodes.
    const rt::FrameTimes times = rt::split_times(Millis(parse_ms), scene.build_time(),
                                                 Millis(t1 - t0), frame.stats.elapsed);
    const long long cells = static_cast<long long>(size.columns) * size.rows;
    // A debug view's scale has no status line in a frame: it goes here, before the JSON.
    std::string text;
    if (!frame.view.summary.empty()) text = "rayterm: view " + frame.view.summary + "\n";
    text += rt::stats_json(frame.stats, times, cells) + "\n";
    if (!write_stats(text)) return kExitFailure;
  }
  return write_output(frame.bytes, cmd.out_path) ? kExitOk : kExitFailure;
}

}  // namespace

int main(int argc, char** argv) {
  rt::ignore_write_fault_signals();
  try {
    return run(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rayterm: error: %s\n", e.what());
    return kExitFailure;
  }
}
