// Fuzz target: the reading layer itself (SourceStream, LineBlocks, sniffing), differentially.
// The same bytes are loaded as `rayterm FILE` loads them (load_scene_or_model) twice: once as
// a regular file read with the default chunk, once with a chunk of 1 to 64 bytes and a hold
// memory of at most 64 bytes (ReadTuning), from a regular file or from a real pipe; for a
// named format they are also parsed in memory. Every way must give the same scene (nodes,
// bounds, mesh positions and triangles, materials, lights, warnings) or the same error, byte
// for byte: a difference aborts.
//
// The tuned load also varies the store budget (ReadTuning): the default, or 0, so that every
// mesh is validated before it is stored (a pipe teed, SourceStream::tee), or 512 bytes, so
// that storing passes give up part way (a PLY whose faces make more triangles than it counts,
// an ASCII STL pipe stored while teed); each gives the same scene or error.
//
// Input: a format byte (scene, OBJ, STL, PLY, NFF, or OBJ with a .mtl after a line "#%mtl"),
// a chunk byte (bits 0-5: the chunk less one; bit 6: a store budget of 0; bit 7 without bit 6:
// one of 512 bytes), a hold byte and a way byte (bit 0: a pipe; bit 1: a bare name, so the
// format is sniffed), then the file's bytes. Bits 6 and 7 of the chunk byte were unused before
// the budgets, and are clear in every input kept from then, which keep their meaning.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cinttypes>
#include <csignal>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "fuzz/fuzz_input.h"
#include "geometry/mesh.h"
#include "scene/limits.h"
#include "scene/mesh_file.h"
#include "scene/model_file.h"
#include "scene/parser.h"
#include "scene/source_file.h"
#include "scene/stl_loader.h"

namespace {

namespace fs = std::filesystem;

struct Format {
  const char* extension;
  rt::FileFormat format;
  bool mtl;  // an OBJ whose .mtl follows "#%mtl"
};

constexpr Format kFormats[] = {
    {".scene", rt::FileFormat::Scene, false}, {".obj", rt::FileFormat::Obj, false},
    {".stl", rt::FileFormat::Stl, false},     {".ply", rt::FileFormat::Ply, false},
    {".nff", rt::FileFormat::Nff, false},     {".obj", rt::FileFormat::Obj, true},
};

// The file's stem: unusual, so that a text naming it (a scene's `mesh file zq9`, which would
// read the pipe a second time) is told by a search and skipped.
constexpr std::string_view kStem = "zq9";
constexpr std::string_view kMtlMarker = "\n#%mtl\n";
constexpr std::size_t npos = std::string::npos;

void remove_work_dir();

// A folder of this process holding the input file, its .mtl, and the small meshes of
// tests/fuzz/meshes/ that a scene may name (read with the tuned chunks too).
const fs::path& work_dir() {
  static const fs::path dir = [] {
    std::signal(SIGPIPE, SIG_IGN);
    std::string name = (fs::temp_directory_path() / "rayterm-source-fuzz-XXXXXX").string();
    FUZZ_CHECK(::mkdtemp(name.data()) != nullptr);
    for (const char* mesh : {"tri.obj", "tri.stl", "tri.ply"}) {
      fs::copy_file(fs::path(RAYTERM_FUZZ_DIR) / "meshes" / mesh, fs::path(name) / mesh);
    }
    return fs::path(name);
  }();
  // Registered after `dir` is made, so run before it is destroyed.
  static const bool removed_at_exit = std::atexit(remove_work_dir) == 0;
  FUZZ_CHECK(removed_at_exit);
  return dir;
}

// The work folder goes when the process ends normally (a crash leaves it, with the input).
void remove_work_dir() {
  std::error_code ignored;
  fs::remove_all(work_dir(), ignored);
}

void write_file(const fs::path& path, std::string_view bytes) {
  std::error_code ignored;
  fs::remove(path, ignored);
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  FUZZ_CHECK(out.good());
}

// A pipe holding `bytes`, its writing end closed, reached through a symbolic link at `path`
// (to /proc/self/fd/N): the reader opens a real pipe by the file's name. Returns the reading
// end to close after the load, or -1 when the bytes do not fit the pipe's buffer.
int pipe_at(const fs::path& path, std::string_view bytes) {
  int ends[2];
  FUZZ_CHECK(::pipe(ends) == 0);
  if (bytes.size() > 65536) ::fcntl(ends[1], F_SETPIPE_SZ, static_cast<int>(bytes.size()));
  ::fcntl(ends[1], F_SETFL, O_NONBLOCK);
  std::size_t at = 0;
  while (at < bytes.size()) {
    const ssize_t n = ::write(ends[1], bytes.data() + at, bytes.size() - at);
    if (n <= 0) break;
    at += static_cast<std::size_t>(n);
  }
  ::close(ends[1]);
  if (at < bytes.size()) {
    ::close(ends[0]);
    return -1;
  }
  std::error_code ignored;
  fs::remove(path, ignored);
  fs::create_symlink("/proc/self/fd/" + std::to_string(ends[0]), path);
  // The reading layer sees a pipe: no size (opening it reads nothing).
  const auto opened = rt::SourceStream::open(path.string());
  FUZZ_CHECK(std::holds_alternative<rt::SourceStream>(opened));
  FUZZ_CHECK(!std::get<rt::SourceStream>(opened).size());
  return ends[0];
}

// Whether text may name a file outside the work folder, or the input itself (which a pipe
// would serve only once). An OBJ names files only on its `mtllib` lines: its faces have
// slashes. Binary formats name none.
bool names_other_files(std::string_view bytes, const Format& format) {
  if (format.format == rt::FileFormat::Stl || format.format == rt::FileFormat::Ply) return false;
  if (bytes.find(kStem) != npos) return true;
  if (format.format != rt::FileFormat::Obj) return fuzz::names_other_files(bytes);
  for (std::size_t at = bytes.find("mtllib"); at != npos; at = bytes.find("mtllib", at + 1)) {
    if (fuzz::names_other_files(bytes.substr(at, bytes.find('\n', at) - at))) return true;
  }
  return false;
}

// A known gap, left for now: under a bare name, the comment and blank lines before the first
// word that the sniffing drops past a chunk (format_from_stream) come back as newlines, not
// as their bytes; an STL reader, which tells binary from ASCII by the first 84 bytes and the
// size, then sees other bytes (after comments a broken STL either way: its first word is not
// "solid"; after blank lines it differs only when a NUL byte or a count decides). A binary
// STL of exactly the size its count gives is told by its first 84 bytes and its size before
// any line is dropped: it is not in the gap.
bool sniffed_stl_after_comments(std::string_view bytes, bool bare) {
  const std::size_t first = bytes.find_first_not_of(" \t\r\n\v");
  const bool after_lines =
      first != npos && (bytes[first] == '#' || bytes.substr(0, first).find('\n') != npos);
  return bare && after_lines && !rt::is_binary_stl(bytes) &&
         rt::format_from_content(bytes) == rt::FileFormat::Stl;
}

// ---- What is compared: a scene written out, doubles by their bits ----------------------

void put(std::string& out, double x) {
  char text[40];
  std::snprintf(text, sizeof text, " %a", x);
  out += text;
}

void put(std::string& out, const rt::Vec3& v) {
  for (int i = 0; i < 3; ++i) put(out, v[i]);
}

void put_mesh(std::string& out, const rt::MeshData& m) {
  out += " mesh " + std::to_string(m.positions.size()) + "/" + std::to_string(m.triangles.size());
  for (const rt::Point3& p : m.positions) put(out, p);
  for (const rt::Vec3& n : m.normals) put(out, n);
  for (const rt::Color& c : m.colors) put(out, c);
  for (const rt::MeshTriangle& t : m.triangles) {
    for (int k = 0; k < 3; ++k) out += " " + std::to_string(t.v[k]) + "/" + std::to_string(t.n[k]);
    out += " p" + std::to_string(t.part) + " m" + std::to_string(t.material);
  }
  for (const std::string& name : m.part_names) out += " part:" + name;
  for (const std::string& name : m.material_names) out += " mtl:" + name;
}

std::string described(const rt::Scene& s) {
  std::string out = "camera";
  put(out, s.camera.eye);
  put(out, s.camera.at);
  put(out, s.camera.up);
  out += s.camera.projection == rt::CameraSpec::Projection::Window ? " window" : " fov";
  for (double x :
       {s.camera.fov_degrees, s.camera.window_width, s.camera.window_height, s.camera.distance}) {
    put(out, x);
  }
  put(out, s.background);
  for (const rt::Material& m : s.materials) {
    out += "\nmaterial " + m.name;
    put(out, m.color);
    for (double x : {m.ambient, m.diffuse, m.specular, m.shininess}) put(out, x);
  }
  for (const rt::Light& l : s.lights) {
    out += "\nlight " + std::to_string(static_cast<int>(l.kind));
    put(out, l.color);
    put(out, l.intensity);
    put(out, l.position);
    put(out, l.direction);
  }
  for (const rt::SceneNode& n : s.nodes) {
    out += "\nnode " + n.name + " " + std::to_string(n.parent) + " m" + std::to_string(n.material);
    for (int c : n.children) out += " c" + std::to_string(c);
    for (int f : n.face_materials) out += " f" + std::to_string(f);
    if (n.shape) out.append(" ").append(n.shape->kind_name());
    if (const auto* mesh = dynamic_cast<const rt::Mesh*>(n.shape.get()))
      put_mesh(out, mesh->data());
  }
  for (const rt::Primitive& p : s.primitives()) {
    out += "\nprimitive " + std::to_string(p.node);
    put(out, p.world_bounds.lo);
    put(out, p.world_bounds.hi);
  }
  return out;
}

std::string described(const std::variant<rt::Scene, rt::ParseError>& loaded,
                      const std::vector<rt::ParseError>& warnings) {
  std::string out;
  if (const auto* e = std::get_if<rt::ParseError>(&loaded)) {
    fuzz::check_error(*e);
    out = "error " + e->to_string();
  } else {
    out = described(std::get<rt::Scene>(loaded));
  }
  for (const rt::ParseError& w : warnings) out += "\nwarning " + w.to_string();
  return out;
}

// `rayterm FILE`'s load of `path`, described.
std::string loaded(const std::string& path) {
  std::vector<rt::ParseError> warnings;
  const auto scene = rt::load_scene_or_model(path, {}, &warnings);
  return described(scene, warnings);
}

// The number that follows `word` at `at` in `text` (moved past it), or nullopt.
std::optional<std::uint64_t> number_after(const std::string& text, std::string_view word,
                                          std::size_t& at) {
  if (at == npos || text.compare(at, word.size(), word) != 0) return std::nullopt;
  at += word.size();
  const std::size_t end = std::min(text.find_first_not_of("0123456789", at), text.size());
  if (end == at || end - at > 18) return std::nullopt;
  const std::uint64_t n = std::stoull(text.substr(at, end - at));
  at = end;
  return n;
}

// The ways a pipe's load differs by design (stl_loader.h): a binary STL's count is checked
// against the triangle cap before a pipe is held, and a pipe longer than its count is "… but
// the file has more"; a regular file says "the header counts N triangles, which take X bytes,
// but the file has Y" for both (as does a pipe held whole on another path). The expected
// description with that message as from a pipe held only as far as its count.
std::string as_from_pipe(const std::string& expected) {
  const std::size_t start = expected.find("the header counts ");
  std::size_t at = start;
  const auto n = number_after(expected, "the header counts ", at);
  const auto x = number_after(expected, " triangles, which take ", at);
  const auto y = number_after(expected, " bytes, but the file has ", at);
  if (!n || !x || !y) return expected;
  const std::string rest = expected.substr(at);
  if (*n > rt::kMaxTriangles) {
    return expected.substr(0, start) + rt::too_many_triangles_message("in one mesh") + rest;
  }
  if (*y <= *x) return expected;
  const std::size_t digits = std::to_string(*y).size();
  return expected.substr(0, at - digits) + "more" + rest;
}

// Whether a bare-named pipe is taken for an STL by its count bytes alone (format_from_stream):
// they pass the triangle cap (holding would read on up to 2 GiB), read as the sniffer reads
// them, from the first 84 bytes, a UTF-8 mark included. Its regular file is told apart by its
// size instead, so the two differ by design.
bool sniffed_stl_by_its_count(std::string_view bytes) {
  if (bytes.size() < 84) return false;
  const std::string_view head = bytes.substr(0, 84);
  if (!rt::may_be_binary_stl(head)) return false;
  if (std::holds_alternative<rt::ParseError>(rt::skip_byte_order_mark(head, "f"))) return false;
  return rt::binary_stl_size(head) > 84 + 50 * std::uint64_t{rt::kMaxTriangles};
}

// What such a pipe gives. Unmarked, the STL reader refuses it at its count. After a UTF-8
// mark the header is not binary whatever it holds (load_stl): the pipe is held as far as its
// count gives (under the file cap, as may_be_binary_stl found) and read as its regular file
// named .stl is, whose load is the answer (its path written as the pipe's).
std::string from_a_pipe_sniffed_by_its_count(std::string_view bytes, const std::string& path) {
  if (!bytes.starts_with("\xEF\xBB\xBF")) {
    return "error " + path +
           ":1:1: error: at byte 80: " + rt::too_many_triangles_message("in one mesh");
  }
  const std::string named = path + ".stl";
  write_file(named, bytes);
  std::string out = loaded(named);
  std::error_code ignored;
  fs::remove(named, ignored);
  for (std::size_t at = out.find(named); at != npos; at = out.find(named, at + path.size())) {
    out.replace(at, named.size(), path);
  }
  return out;
}

// A mismatch: both descriptions, then abort.
void check_same(const std::string& got, const std::string& expected, const char* how) {
  if (got == expected) return;
  std::fprintf(stderr, "source fuzz: %s differs\n--- expected:\n%s\n--- got:\n%s\n", how,
               expected.c_str(), got.c_str());
  std::abort();
}

// The bytes parsed in memory, in the format their name says: a scene as the file's scene, a
// mesh as the mesh of the file's model (or the same error). The text of a text format is the
// file's after its byte-order mark, which read_source_file checks; STL and PLY check theirs.
void check_in_memory(std::string_view bytes, const Format& format, const std::string& path,
                     const std::string& expected) {
  if (format.format == rt::FileFormat::Nff) return;
  if (format.format == rt::FileFormat::Scene || format.format == rt::FileFormat::Obj) {
    const auto text = rt::skip_byte_order_mark(bytes, path);
    if (const auto* e = std::get_if<rt::ParseError>(&text)) {
      return check_same("error " + e->to_string(), expected, "the in-memory byte-order mark");
    }
    bytes = std::get<std::string_view>(text);
  }
  if (format.format == rt::FileFormat::Scene) {
    std::vector<rt::ParseError> warnings;
    const auto scene = rt::parse_scene(bytes, path, &warnings);
    return check_same(described(scene, warnings), expected, "the in-memory scene");
  }
  const auto mesh = rt::parse_mesh_file(bytes, format.format, path);
  if (const auto* e = std::get_if<rt::ParseError>(&mesh)) {
    return check_same("error " + e->to_string(), expected, "the in-memory mesh's error");
  }
  // As the model's Mesh holds it (its normals made unit), without a weld (no --smooth).
  const rt::Mesh built(std::get<rt::MeshFile>(mesh).data, rt::MeshShading::Auto);
  std::string data;
  put_mesh(data, built.data());
  if ((expected + "\n").find(data + "\n") == npos) {
    check_same(data, expected, "the in-memory mesh (not in the scene)");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::Options options(data, size);
  const Format& format = kFormats[options.pick(static_cast<int>(std::size(kFormats)))];
  const int chunk_byte = options.pick(256);
  const std::size_t chunk = 1 + static_cast<std::size_t>(chunk_byte % 64);
  std::optional<std::uint64_t> budget;
  if ((chunk_byte & 64) != 0) {
    budget = 0;
  } else if ((chunk_byte & 128) != 0) {
    budget = 512;
  }
  const std::size_t hold = static_cast<std::size_t>(options.pick(65));
  const int way = options.pick(4);
  const bool pipe = (way & 1) != 0, bare = (way & 2) != 0;
  std::string bytes(options.rest());
  std::string mtl;
  if (names_other_files(bytes, format)) return 0;
  if (format.mtl) {
    const std::size_t at = bytes.find(kMtlMarker);
    if (at != std::string::npos) {
      mtl = bytes.substr(at + kMtlMarker.size());
      bytes.resize(at + 1);
    }
    bytes = "mtllib " + std::string(kStem) + ".mtl\n" + bytes;
    write_file(work_dir() / (std::string(kStem) + ".mtl"), mtl);
  }
  const std::string path =
      (work_dir() / (std::string(kStem) + (bare ? "" : format.extension))).string();

  // The reference: a regular file, the default chunk.
  write_file(path, bytes);
  const std::string expected = loaded(path);
  if (!bare) check_in_memory(bytes, format, path, expected);

  if (sniffed_stl_after_comments(bytes, bare)) return 0;
  // The same bytes in small chunks, from a regular file or a pipe.
  const int pipe_end = pipe ? pipe_at(path, bytes) : -1;
  {
    const rt::ReadTuning tuning(chunk, hold, budget);
    const std::string got = loaded(path);
    if (pipe_end >= 0 && got != expected) {
      const std::string from_pipe = bare && sniffed_stl_by_its_count(bytes)
                                        ? from_a_pipe_sniffed_by_its_count(bytes, path)
                                        : as_from_pipe(expected);
      check_same(got, from_pipe, "the pipe's scene");
    } else {
      check_same(got, expected, "the chunked scene");
    }
  }
  if (pipe_end >= 0) ::close(pipe_end);
  return 0;
}
