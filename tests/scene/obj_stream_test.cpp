// Tests of load_obj over a stream (src/scene/obj_loader.cpp, obj_lines.cpp): a regular file
// (counted, then parsed again from its start) and a FIFO (held, in memory or spilled to a
// temporary file, then the same) give what parse_obj_model gives for the same text in memory,
// at every chunk size, and both are refused at the statement that passes a cap.
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <variant>

#include "fifo_feed.h"
#include "harness/test.h"
#include "scene/limits.h"
#include "scene/line_blocks.h"
#include "scene/mesh_file.h"
#include "scene/mtl_loader.h"
#include "scene/obj_loader.h"
#include "scene/source_file.h"

namespace {

using rt::ParseError;

// Everything a load gives, as text, so two loads compare with one CHECK_EQ that prints both.
std::string dump(const std::variant<rt::ObjModel, ParseError>& result) {
  if (const auto* e = std::get_if<ParseError>(&result)) return "error " + e->to_string();
  const rt::ObjModel& m = std::get<rt::ObjModel>(result);
  std::ostringstream out;
  out.precision(17);
  for (const rt::Point3& p : m.mesh.positions)
    out << "v " << p.x << ' ' << p.y << ' ' << p.z << '\n';
  for (const rt::Vec3& n : m.mesh.normals) out << "vn " << n.x << ' ' << n.y << ' ' << n.z << '\n';
  for (const rt::Color& c : m.mesh.colors) out << "c " << c.x << ' ' << c.y << ' ' << c.z << '\n';
  for (const rt::MeshTriangle& t : m.mesh.triangles) {
    out << "f";
    for (int k = 0; k < 3; ++k) out << ' ' << t.v[k] << '/' << t.n[k];
    out << " part " << t.part << " material " << t.material << '\n';
  }
  for (const std::string& name : m.mesh.part_names) out << "part '" << name << "'\n";
  for (const std::string& name : m.mesh.material_names) out << "material '" << name << "'\n";
  for (const auto& mtl : m.materials) out << "mtl " << (mtl ? mtl->name : "-") << '\n';
  for (const rt::SourceLocation& at : m.first_use)
    out << "use " << at.line << ':' << at.column << '\n';
  for (const ParseError& w : m.warnings) out << "warning " << w.to_string() << '\n';
  return out.str();
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / name).string();
}

void write_file(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

// load_obj over the file at `path` read in chunks of `chunk` bytes; a pipe is held in memory
// up to `hold_memory` bytes, past them in a temporary file.
std::variant<rt::ObjModel, ParseError> streamed(const std::string& path, std::size_t chunk,
                                                const rt::ObjCaps& caps = {},
                                                bool* read_failed = nullptr,
                                                std::size_t hold_memory = rt::kHoldMemoryBytes) {
  rt::ReadLimits limits;
  limits.chunk_bytes = chunk;
  limits.hold_memory_bytes = hold_memory;
  auto opened = rt::SourceStream::open(path, "file", limits);
  if (auto* e = std::get_if<ParseError>(&opened)) return *e;
  return rt::load_obj(std::get<rt::SourceStream>(opened), path, caps, read_failed);
}

// The same through a FIFO of that name, fed `bytes` by a child process.
std::variant<rt::ObjModel, ParseError> through_fifo(
    const std::string& path, const std::string& bytes, std::size_t chunk,
    const rt::ObjCaps& caps = {}, std::size_t hold_memory = rt::kHoldMemoryBytes) {
  if (!rt_test::make_fifo(path)) return ParseError{{path, 1, 1}, "no FIFO"};
  const pid_t pid = rt_test::feed_fifo(path, bytes);
  auto result = streamed(path, chunk, caps, nullptr, hold_memory);
  rt_test::wait_for(pid);
  std::filesystem::remove(path);
  return result;
}

// Every border a block may fall on: a BOM, CRLF, comments, a face continued over three lines
// (one of them blank after its `\`), negative indices reaching back over many lines, names
// with spaces (usemtl, mtllib, o, g), vertex colours, skipped statements, no final newline.
const std::string kValid =
    "\xEF\xBB\xBF# made by hand\r\nmtllib my lib.mtl\r\nv 0 0 0\r\nv 1 0 0 0.5 0.25 1\n"
    "v 1 1 0\nv 0 1 0\nvn 0 0 1\nvt 0 0\n\n\no the part\nusemtl warm red\n"
    "f 1//1 2//1 3//1 \\\n 4//1\ns off\ng left  side\nusemtl\nf -4 -3 \\   \n\\\n -2\n"
    "l 1 2\nusemtl plain\nf 1/1 3/1 4/1 # a comment\nusemtl warm red\nf 2 3 4";

const std::string kMtl = "newmtl warm red\nKd 0.9 0.2 0.1\nillum 2\nnewmtl plain\nKd 0.5\n";

}  // namespace

// A regular file and a FIFO each read at chunks of 1, 2, 7 bytes and the default: the same
// mesh, names, materials and warnings (with their lines and columns) as the text in memory.
TEST(ObjStream, SameAsTextInMemory) {
  const std::string dir = temp_path("rayterm_obj_stream");
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/m.obj";
  write_file(dir + "/my lib.mtl", kMtl);
  write_file(path, kValid);
  const std::string expected = dump(rt::parse_obj_model(kValid, path));
  CHECK(expected.find("material 'warm red'") != std::string::npos);
  CHECK(expected.find("mtl warm red") != std::string::npos);
  CHECK(expected.find("warning " + path + ":21:1: error: 'l' ignored") != std::string::npos);
  for (const std::size_t chunk :
       {std::size_t{1}, std::size_t{2}, std::size_t{7}, rt::kReadChunkBytes}) {
    TEST_CONTEXT("chunks of " << chunk);
    CHECK_EQ(dump(streamed(path, chunk)), expected);
    CHECK_EQ(dump(through_fifo(dir + "/fifo.obj", kValid, chunk)),
             dump(rt::parse_obj_model(kValid, dir + "/fifo.obj")));
  }
  std::filesystem::remove_all(dir);
}

// Errors deep in the file keep their line and column however the blocks fall.
TEST(ObjStream, ErrorsAtTheirLineAndColumn) {
  const std::string path = temp_path("rayterm_obj_errors.obj");
  const std::string lines = "v 0 0 0\r\nv 1 0 0\nv 0 1 \\\n 0\n";
  struct Case {
    const char* tail;  // line 5 on
    const char* at;    // where its error is, worked out by hand
  };
  const Case cases[] = {{"f 1 2 \\\n 9\n", ":6:2: error: vertex index 9 is out of range"},
                        {"v 1 2 x3\n", ":5:7: error: bad number 'x3'"},
                        {"vn 1 2\n", ":5:1: error: a normal needs 3 numbers"},
                        {"what 1\n", ":5:1: error: unknown statement 'what'"},
                        {"f 1 2 3 0\n", ":5:9: error: face index 0 is not valid"}};
  for (const Case& c : cases) {
    const std::string text = lines + c.tail;
    const std::string expected = dump(rt::parse_obj_model(text, path));
    CHECK_EQ(expected.substr(0, 6 + path.size() + std::string(c.at).size()),
             "error " + path + c.at);
    for (const std::size_t chunk :
         {std::size_t{1}, std::size_t{2}, std::size_t{7}, rt::kReadChunkBytes}) {
      TEST_CONTEXT(c.tail << " in chunks of " << chunk);
      write_file(path, text);
      bool read_failed = true;
      CHECK_EQ(dump(streamed(path, chunk, {}, &read_failed)), expected);
      CHECK(!read_failed);
      CHECK_EQ(dump(through_fifo(path, text, chunk)), expected);
      // Past 5 bytes held in memory, the pipe spills to a temporary file.
      CHECK_EQ(dump(through_fifo(path, text, chunk, {}, 5)), expected);
    }
  }
  std::filesystem::remove(path);
}

// The vertex and normal caps, small here: refused at the `v` or `vn` that passes the cap. A
// file is counted first, so it is refused there even when a statement before it is wrong
// (nothing was parsed); a FIFO too, held to be counted as the regular file is.
TEST(ObjStream, VertexAndNormalCaps) {
  const std::string path = temp_path("rayterm_obj_caps.obj");
  rt::ObjCaps caps;
  caps.vertices = 3;
  const std::string four = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nv 1 1 0\nf 1 2 3\n";
  const std::string over = "more than 3 vertices in one mesh, the most rayterm reads";
  for (const std::size_t chunk : {std::size_t{2}, rt::kReadChunkBytes}) {
    TEST_CONTEXT("chunks of " << chunk);
    write_file(path, four);
    CHECK_EQ(dump(streamed(path, chunk, caps)), "error " + path + ":5:1: error: " + over);
    CHECK_EQ(dump(through_fifo(path, four, chunk, caps)), "error " + path + ":5:1: error: " + over);
    CHECK_EQ(dump(rt::parse_obj_model(four, path, caps)), "error " + path + ":5:1: error: " + over);
    // Three vertices are within the cap.
    const std::string three = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    write_file(path, three);
    CHECK_EQ(dump(streamed(path, chunk, caps)), dump(rt::parse_obj_model(three, path)));
    // A bad statement before the cap: the count refuses a regular file first.
    const std::string bad = "v 0 0 0\nf 7 8 9\nv 1 0 0\nv 0 1 0\nv 1 1 0\n";
    write_file(path, bad);
    CHECK_EQ(dump(streamed(path, chunk, caps)), "error " + path + ":5:1: error: " + over);
    CHECK_EQ(dump(through_fifo(path, bad, chunk, caps)), "error " + path + ":5:1: error: " + over);
    CHECK_EQ(dump(through_fifo(path, bad, chunk, caps, 5)),
             "error " + path + ":5:1: error: " + over);
    // Normals have the same cap, counted apart from the vertices.
    caps.vertices = 1;
    const std::string normals = "v 0 0 0\nvn 0 0 1\n# two\nvn 0 1 0\n";
    write_file(path, normals);
    const std::string n_over = "error " + path +
                               ":4:1: error: more than 1 normals in one mesh, the most rayterm "
                               "reads";
    CHECK_EQ(dump(streamed(path, chunk, caps)), n_over);
    CHECK_EQ(dump(through_fifo(path, normals, chunk, caps)), n_over);
    caps.vertices = 3;
  }
  // The triangle cap as given, in the counter and in the parser.
  caps.triangles = 1;
  const std::string two = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 3 2 1\n";
  write_file(path, two);
  const std::string t_over = "error " + path +
                             ":5:1: error: more than 1 triangles in one mesh, the most rayterm "
                             "reads";
  CHECK_EQ(dump(streamed(path, 7, caps)), t_over);
  CHECK_EQ(dump(through_fifo(path, two, 7, caps)), t_over);
  std::filesystem::remove(path);
}

// The counter stops at the first cap passed and says which, at every split of the text.
TEST(ObjStream, CounterNamesTheCapPassed) {
  const std::string text = "v 0 0 0\nvn 0 0 1\nvn 0 \\\n 1 0\nv 1 0 0\n";
  for (std::size_t split = 0; split <= text.size(); ++split) {
    TEST_CONTEXT("split at " << split);
    rt::ObjCounter counter(100, 1);
    counter.add(std::string_view(text).substr(0, split));
    counter.add(std::string_view(text).substr(split));
    counter.finish();
    REQUIRE(counter.over_cap.has_value());
    CHECK_EQ(counter.over_cap->line, 3);
    CHECK_EQ(counter.over_cap->column, 1);
    CHECK_EQ(counter.over_cap_message, std::string("more than 1 normals in one mesh, the most "
                                                   "rayterm reads"));
  }
}

// `mesh file x.obj` and `rayterm x.obj` read a FIFO named .obj through load_streamed_mesh_file:
// the same mesh as from the regular file, and a read error is told from a parse error.
TEST(ObjStream, PipeNamedObjStreamed) {
  const std::string path = temp_path("rayterm_pipe.obj");
  const std::string regular = temp_path("rayterm_regular.obj");
  const std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 4 3\n";
  write_file(regular, text);
  bool read_failed = true;
  auto from_file = rt::load_streamed_mesh_file(regular, "file", {}, read_failed);
  REQUIRE(from_file.has_value());
  REQUIRE(std::holds_alternative<rt::MeshFile>(*from_file));
  CHECK(!read_failed);
  CHECK_EQ(std::get<rt::MeshFile>(*from_file).data.triangles.size(), std::size_t{2});
  REQUIRE(rt_test::make_fifo(path));
  const pid_t pid = rt_test::feed_fifo(path, text);
  auto from_pipe = rt::load_streamed_mesh_file(path, "file", {}, read_failed);
  rt_test::wait_for(pid);
  REQUIRE(from_pipe.has_value());
  REQUIRE(std::holds_alternative<rt::MeshFile>(*from_pipe));
  const rt::MeshData& a = std::get<rt::MeshFile>(*from_file).data;
  const rt::MeshData& b = std::get<rt::MeshFile>(*from_pipe).data;
  REQUIRE(a.triangles.size() == b.triangles.size());
  CHECK(a.positions == b.positions);
  for (std::size_t i = 0; i < a.triangles.size(); ++i) CHECK(a.triangles[i].v == b.triangles[i].v);
  // A directory named .obj is the reading's error.
  const std::string dir = temp_path("rayterm_dir.obj");
  std::filesystem::create_directories(dir);
  auto from_dir = rt::load_streamed_mesh_file(dir, "file", {}, read_failed);
  REQUIRE(from_dir.has_value());
  CHECK(std::holds_alternative<ParseError>(*from_dir));
  CHECK(read_failed);
  std::filesystem::remove(dir);
  std::filesystem::remove(path);
  std::filesystem::remove(regular);
}

// Part and material names are capped together, in count and in bytes: a file of a new name
// on every line is refused at the name that passes, not held at several times its size.
TEST(ObjStream, NameCaps) {
  CHECK(!rt::passes_name_caps(0, 0, rt::kMaxNameBytes));
  CHECK(rt::passes_name_caps(0, 0, rt::kMaxNameBytes + 1));
  CHECK(rt::passes_name_caps(0, rt::kMaxNameBytes, 1));
  CHECK(!rt::passes_name_caps(0, rt::kMaxNameBytes - 1, 1));
  CHECK(!rt::passes_name_caps(rt::kMaxNames - 1, 0, 1));
  CHECK(rt::passes_name_caps(rt::kMaxNames, 0, 0));
  // Half the names parts, half materials: index 0 of each list is the unnamed one, so the
  // (kMaxNames - 1)th line is the first refused.
  std::string text;
  for (std::size_t i = 0; i < rt::kMaxNames / 2; ++i) text += "o p" + std::to_string(i) + "\n";
  for (std::size_t i = 0; i < rt::kMaxNames / 2; ++i) text += "usemtl m" + std::to_string(i) + "\n";
  const auto r = rt::parse_obj_model(text, "f");
  REQUIRE(std::holds_alternative<ParseError>(r));
  CHECK_EQ(std::get<ParseError>(r).to_string(),
           "f:" + std::to_string(rt::kMaxNames - 1) + ":1: error: " + rt::too_many_names_message());
  CHECK_EQ(rt::too_many_names_message(),
           std::string("more than 1000000 part and material names, or more than 64 MiB of them, "
                       "in one mesh: the most rayterm reads"));
}

// A `\` before a comment still joins the next line (the comment goes first), while a comment
// that ends in `\` joins nothing: a block border after either line must not change the mesh.
TEST(ObjStream, JoinsAcrossBlocksByTheParsersRule) {
  const std::string path = temp_path("rayterm_obj_joins.obj");
  const std::string text =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 \\ # more\n 3\n# a note \\\nf 1 2 3\n";
  write_file(path, text);
  const std::string expected = dump(rt::parse_obj_model(text, path));
  CHECK(expected.find("error") == std::string::npos);
  for (const std::size_t chunk : {std::size_t{1}, std::size_t{2}, std::size_t{7}}) {
    TEST_CONTEXT("chunks of " << chunk);
    CHECK_EQ(dump(streamed(path, chunk)), expected);
  }
  auto model = rt::parse_obj_model(text, path);
  REQUIRE(std::holds_alternative<rt::ObjModel>(model));
  CHECK_EQ(std::get<rt::ObjModel>(model).mesh.triangles.size(), std::size_t{2});
  std::filesystem::remove(path);
}

// An MTL read in blocks looks for a byte-order mark at the file's start only, as in memory.
TEST(ObjStream, MtlMarkOnlyAtTheStart) {
  const std::string path = temp_path("rayterm_mark.mtl");
  const std::string text = "# a.mtl\n\xEF\xBB\xBFnewmtl red\nKd 1 0 0\nnewmtl blue\nKd 0 0 1\n";
  write_file(path, text);
  std::set<std::string> warned;
  const rt::MtlLibrary whole = rt::parse_mtl(text, path, warned);
  for (const std::size_t chunk : {std::size_t{1}, std::size_t{8}, rt::kReadChunkBytes}) {
    TEST_CONTEXT("chunks of " << chunk);
    rt::ReadLimits limits;
    limits.chunk_bytes = chunk;
    auto opened = rt::SourceStream::open(path, "file", limits);
    REQUIRE(std::holds_alternative<rt::SourceStream>(opened));
    rt::LineBlocks blocks(std::get<rt::SourceStream>(opened), rt::LineBlocks::Joins::Backslash);
    std::set<std::string> warned_too;
    const rt::MtlLibrary lib = rt::parse_mtl(blocks, path, warned_too);
    REQUIRE(lib.materials.size() == whole.materials.size());
    for (std::size_t i = 0; i < lib.materials.size(); ++i)
      CHECK_EQ(lib.materials[i].name, whole.materials[i].name);
    REQUIRE(lib.warnings.size() == whole.warnings.size());
    for (std::size_t i = 0; i < lib.warnings.size(); ++i)
      CHECK_EQ(lib.warnings[i].to_string(), whole.warnings[i].to_string());
  }
  std::filesystem::remove(path);
}

// An OBJ regular file told apart by its first bytes (no .obj name) is counted first like a
// named one, so the caps refuse it at the same statement.
TEST(ObjStream, SniffedRegularFileIsCountedToo) {
  const std::string text = "# made\nv 0 0\nv 0 0 0\nv 1 0 0\nv 0 1 0\n";
  rt::ObjCaps caps;
  caps.vertices = 2;
  for (const char* name : {"rayterm_sniffed.obj", "rayterm_sniffed.dat"}) {
    TEST_CONTEXT(name);
    const std::string path = temp_path(name);
    write_file(path, text);
    auto opened = rt::SourceStream::open(path, "file");
    REQUIRE(std::holds_alternative<rt::SourceStream>(opened));
    rt::SourceStream& in = std::get<rt::SourceStream>(opened);
    if (std::string(name).ends_with(".dat")) {
      const auto sniffed = rt::format_from_stream(in);
      REQUIRE(std::holds_alternative<rt::SniffedFormat>(sniffed));
      CHECK(std::get<rt::SniffedFormat>(sniffed).format == rt::FileFormat::Obj);
    }
    CHECK_EQ(dump(rt::load_obj(in, path, caps)),
             "error " + path + ":5:1: error: more than 2 vertices in one mesh, the most "
                               "rayterm reads");
    std::filesystem::remove(path);
  }
}

// An OBJ pipe told apart by its first bytes, after more than a chunk of blank and comment
// lines: held (spilled past 16 bytes here) and counted as the regular file, its lines
// numbered as in the file, the caps refusing it at the same statement.
TEST(ObjStream, SniffedPipeAfterManyCommentLines) {
  std::string text;
  for (int k = 0; k < 40; ++k) text += k % 2 ? "\n" : "# c\n";
  text += "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nv 1 1 0\n";
  const std::string path = temp_path("rayterm_sniffed_pipe");
  const auto load = [&](const rt::ObjCaps& caps, std::size_t memory) {
    if (!rt_test::make_fifo(path)) return std::string("no FIFO");
    const pid_t pid = rt_test::feed_fifo(path, text);
    rt::ReadLimits limits;
    limits.chunk_bytes = 8;
    limits.hold_memory_bytes = memory;
    auto opened = rt::SourceStream::open(path, "file", limits);
    std::string got = "not opened";
    if (auto* in = std::get_if<rt::SourceStream>(&opened)) {
      const auto sniffed = rt::format_from_stream(*in);
      const auto* f = std::get_if<rt::SniffedFormat>(&sniffed);
      got = f && f->format == rt::FileFormat::Obj && f->first_line == 1
                ? dump(rt::load_obj(*in, path, caps))
                : std::string("not sniffed as OBJ");
    }
    opened = ParseError{};
    rt_test::wait_for(pid);
    std::filesystem::remove(path);
    return got;
  };
  rt::ObjCaps caps;
  caps.vertices = 3;
  for (const std::size_t memory : {std::size_t{16}, rt::kHoldMemoryBytes}) {
    TEST_CONTEXT(memory << " bytes in memory");
    CHECK_EQ(load({}, memory), dump(rt::parse_obj_model(text, path)));
    CHECK_EQ(load(caps, memory), "error " + path +
                                     ":45:1: error: more than 3 vertices in one mesh, the most "
                                     "rayterm reads");
  }
}
