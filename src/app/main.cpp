// rayterm's entry point: the only place besides platform/ that touches files and the tty.
// Exit status: 0 success, 2 bad input or usage, 1 other failures.
#include <sys/ioctl.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "app/cli.h"
#include "app/default_scene.h"
#include "app/frame.h"
#include "app/trace.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "scene/parser.h"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitBadInput = 2;

// The terminal's size in cells, or 80x24 when stdout is not a terminal.
rt::Size output_size() {
  winsize ws{};
  if (isatty(STDOUT_FILENO) && ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0 &&
      ws.ws_row > 0) {
    return {ws.ws_col, ws.ws_row};
  }
  return {80, 24};
}

std::variant<rt::Scene, rt::ParseError> load(const rt::Command& cmd) {
  if (cmd.scene_path) return rt::load_scene_file(*cmd.scene_path);
  return rt::parse_scene(rt::kDefaultSceneText, rt::kDefaultSceneName);
}

bool write_output(const std::string& bytes, const std::optional<std::string>& path) {
  if (path) {
    std::ofstream out(*path, std::ios::binary);
    out << bytes;
    out.close();
    if (!out) {
      std::fprintf(stderr, "rayterm: error: cannot write '%s'\n", path->c_str());
      return false;
    }
    return true;
  }
  std::fwrite(bytes.data(), 1, bytes.size(), stdout);
  return std::fflush(stdout) == 0;
}

// `trace --rays FILE`: one ray per line (OX OY OZ DX DY DZ), blank lines and # comments
// skipped. The whole file is checked before anything is printed.
int trace_file(const rt::Scene& scene, const rt::Command& cmd) {
  std::ifstream in(*cmd.rays_path, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "%s:1:1: error: cannot open file\n", cmd.rays_path->c_str());
    return kExitBadInput;
  }
  std::vector<rt::Ray> rays;
  std::string line;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::vector<std::pair<std::string, int>> words;  // word, 1-based column
    for (size_t pos = 0; pos < line.size();) {
      if (line[pos] == '#') break;
      if (line[pos] == ' ' || line[pos] == '\t') {
        ++pos;
        continue;
      }
      const size_t end = line.find_first_of(" \t#", pos);
      const size_t stop = end == std::string::npos ? line.size() : end;
      words.emplace_back(line.substr(pos, stop - pos), static_cast<int>(pos) + 1);
      pos = stop;
    }
    if (words.empty()) continue;
    const auto fail = [&](int col, const std::string& msg) {
      std::fprintf(stderr, "%s:%d:%d: error: %s\n", cmd.rays_path->c_str(), line_no, col,
                   msg.c_str());
      return kExitBadInput;
    };
    if (words.size() != 6)
      return fail(words.front().second, "a ray takes 6 numbers (OX OY OZ DX DY DZ), got " +
                                            std::to_string(words.size()));
    double v[6];
    for (int k = 0; k < 6; ++k) {
      const std::optional<double> x = rt::parse_number(words[k].first);
      if (!x) return fail(words[k].second, "'" + words[k].first + "' is not a finite number");
      v[k] = *x;
    }
    if (v[3] == 0.0 && v[4] == 0.0 && v[5] == 0.0)
      return fail(words[3].second, "the ray's direction is zero");
    rays.push_back({{v[0], v[1], v[2]}, {v[3], v[4], v[5]}});
  }
  std::string out;
  const rt::TraceOptions options{cmd.light};
  for (const rt::Ray& ray : rays) out += rt::trace_json(scene, ray, options) + "\n";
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

  auto loaded = load(cmd);
  if (const auto* e = std::get_if<rt::ParseError>(&loaded)) {
    std::fprintf(stderr, "%s\n", e->to_string().c_str());
    return kExitBadInput;
  }
  const rt::Scene& scene = std::get<rt::Scene>(loaded);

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
      settings.cell_aspect = cmd.cell_aspect;
      ray = camera.ray_through(rt::render_window(camera, settings), cmd.pixel->columns,
                               cmd.pixel->rows);
    }
    return write_output(rt::trace_json(scene, ray, {cmd.light}) + "\n", {}) ? kExitOk
                                                                            : kExitFailure;
  }

  // render, and for now the viewer: one frame at the requested or the terminal's size.
  const rt::Size size = cmd.size ? *cmd.size : output_size();
  rt::FrameOptions options;
  options.render.columns = size.columns;
  options.render.rows = size.rows;
  options.render.cell_aspect = cmd.cell_aspect;
  options.render.shadows = cmd.shadows;
  return write_output(rt::render_frame(scene, options), cmd.out_path) ? kExitOk : kExitFailure;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rayterm: error: %s\n", e.what());
    return kExitFailure;
  }
}
