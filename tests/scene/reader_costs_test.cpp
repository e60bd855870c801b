// What the model readers do with inputs whose cost would grow faster than their text: material
// files named again and again, material files of many blocks, many non-convex faces, many
// warnings of one kind, and PLY headers declaring more data than a file may hold.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <variant>
#include <vector>

#include "fifo_feed.h"
#include "harness/test.h"
#include "scene/limits.h"
#include "scene/mesh_file.h"
#include "scene/model_file.h"
#include "scene/mtl_loader.h"
#include "scene/obj_loader.h"
#include "scene/warning_tally.h"

namespace {

namespace fs = std::filesystem;
using rt::ParseError;

// A folder of its own under the test run's temporary folder, emptied.
fs::path folder(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

const std::string kFace = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

// The model of an OBJ text at `path` (written there), or a failed REQUIRE.
rt::ObjModel load_model(const fs::path& path, const std::string& text) {
  write(path, text);
  auto opened = rt::SourceStream::open(path.string(), "mesh file");
  REQUIRE(std::holds_alternative<rt::SourceStream>(opened));
  auto result = rt::load_obj(std::get<rt::SourceStream>(opened), path.string());
  if (const auto* e = std::get_if<ParseError>(&result)) {
    test::report_failure(__FILE__, __LINE__, "unexpected error: " + e->to_string());
    throw test::RequireFailed{};
  }
  return std::get<rt::ObjModel>(std::move(result));
}

std::vector<std::string> warnings(const rt::ObjModel& m) {
  std::vector<std::string> out;
  for (const ParseError& w : m.warnings) out.push_back(w.to_string());
  return out;
}

// A material file named again, under its name or another spelling of it, is read once: its
// warnings come once, and its blocks keep their place (the first block of a name wins, here
// a.mtl's x over b.mtl's). A file that cannot be read is warned about at every naming.
TEST(ReaderCosts, MaterialFileNamedAgainIsReadOnce) {
  const fs::path dir = folder("mtl_again");
  write(dir / "a.mtl", "Kd 1 1 1\nnewmtl x\nKd 1 0 0\n");
  write(dir / "b.mtl", "newmtl x\nKd 0 1 0\nnewmtl y\nKd 0 0 1\n");
  const rt::ObjModel m = load_model(
      dir / "m.obj", "mtllib a.mtl\nmtllib b.mtl a.mtl\nmtllib ./a.mtl\nmtllib none.mtl\n"
                     "mtllib none.mtl\nusemtl x\n" + kFace + "usemtl y\nf 1 2 3\n");
  REQUIRE(m.materials.size() == 3);
  REQUIRE(m.materials[1].has_value());
  CHECK(m.materials[1]->kd == (rt::Color{1, 0, 0}));
  REQUIRE(m.materials[2].has_value());
  CHECK(m.materials[2]->kd == (rt::Color{0, 0, 1}));
  const std::string missing = "cannot open material file '" + (dir / "none.mtl").string() +
                              "': No such file or directory (its materials are left out)";
  const std::string obj = (dir / "m.obj").string();
  const std::vector<std::string> expected{
      (dir / "a.mtl").string() + ":1:1: error: 'Kd' before any newmtl: ignored",
      obj + ":4:8: error: " + missing, obj + ":5:8: error: " + missing};
  CHECK(warnings(m) == expected);
  fs::remove_all(dir);
}

// A FIFO gives its bytes once: named twice, it is read at the first naming, and the second
// does not wait for a writer that never comes (an alarm ends the test then).
TEST(ReaderCosts, MaterialFifoNamedTwiceIsReadOnce) {
  const fs::path dir = folder("mtl_fifo_again");
  const std::string fifo = (dir / "f.mtl").string();
  REQUIRE(rt_test::make_fifo(fifo));
  const pid_t pid = rt_test::feed_fifo(fifo, "newmtl x\nKd 0 1 0\n");
  ::alarm(30);
  const rt::ObjModel m =
      load_model(dir / "f.obj", "mtllib f.mtl\nmtllib f.mtl\nusemtl x\n" + kFace);
  ::alarm(0);
  rt_test::wait_for(pid);
  REQUIRE(m.materials.size() == 2);
  REQUIRE(m.materials[1].has_value());
  CHECK(m.materials[1]->kd == (rt::Color{0, 1, 0}));
  CHECK(m.warnings.empty());
  fs::remove_all(dir);
}

// The material files of one model hold at most kMaxMtlMaterials blocks together: the block
// past the cap is warned about at its newmtl, and it and every block after it (in this file
// and the next) are left out, their statements unread.
TEST(ReaderCosts, MaterialBlocksPastTheCapAreLeftOut) {
  const fs::path dir = folder("mtl_cap");
  std::string many;
  for (std::size_t i = 0; i + 1 < rt::kMaxMtlMaterials; ++i) many += "newmtl m" + std::to_string(i) + "\n";
  write(dir / "a.mtl", many + "newmtl last\nKd 1 0 0\nnewmtl over\nKd 0 1 0\nillum 2\n");
  write(dir / "b.mtl", "newmtl after\nKd 0 0 1\n");
  const rt::ObjModel m = load_model(
      dir / "m.obj", "mtllib a.mtl b.mtl\n" + kFace + "usemtl last\nf 1 2 3\nusemtl over\n"
                     "f 1 2 3\nusemtl after\nf 1 2 3\n");
  REQUIRE(m.materials.size() == 4);
  REQUIRE(m.materials[1].has_value());
  CHECK(m.materials[1]->kd == (rt::Color{1, 0, 0}));
  CHECK(!m.materials[2].has_value());
  CHECK(!m.materials[3].has_value());
  const std::vector<std::string> expected{
      (dir / "a.mtl").string() + ":" + std::to_string(rt::kMaxMtlMaterials + 2) +
      ":1: error: more than 100000 materials, or more than 16 MiB of their names, in the "
      "material files of one mesh, the most rayterm reads: this block and those after it are "
      "left out"};
  CHECK(warnings(m) == expected);
  fs::remove_all(dir);
}

// The names' bytes are capped too, and a block whose name passes them is left out although a
// later one would fit: the room is used up in file order.
TEST(ReaderCosts, MaterialNameBytesAreCapped) {
  rt::MtlRoom room;
  room.name_bytes = 5;
  std::set<std::string> warned;
  rt::LineBlocks blocks("newmtl abc\nnewmtl defg\nnewmtl h\n");
  const rt::MtlLibrary lib = rt::parse_mtl(blocks, "n.mtl", warned, &room);
  REQUIRE(lib.materials.size() == 1);
  CHECK_EQ(lib.materials[0].name, std::string("abc"));
  REQUIRE(lib.warnings.size() == 1);
  CHECK_EQ(lib.warnings[0].where.line, 2);
  CHECK(room.full);
  CHECK_EQ(room.name_bytes, std::size_t{2});
}

// The non-convex faces of one OBJ share a budget of ear tests (ObjCaps::ear_tests, here
// small): the face that spends it is warned about, and the non-convex faces after it are
// fanned about their first corner. Convex faces spend none.
TEST(ReaderCosts, ObjFacesShareTheFileEarTests) {
  const std::string ells = "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\n"
                           "f 1 2 3 4\nf 1 2 3 4 5 6\nf 1 2 3 4 5 6\n";
  const auto whole = rt::parse_obj_model(ells, "e.obj");
  REQUIRE(std::holds_alternative<rt::ObjModel>(whole));
  const rt::ObjModel& clipped = std::get<rt::ObjModel>(whole);
  CHECK(clipped.warnings.empty());
  rt::ObjCaps caps;
  caps.ear_tests = 1;
  const auto small = rt::parse_obj_model(ells, "e.obj", caps);
  REQUIRE(std::holds_alternative<rt::ObjModel>(small));
  const rt::ObjModel& budgeted = std::get<rt::ObjModel>(small);
  const std::vector<std::string> expected{
      "e.obj:8:1: error: non-convex faces need more than 1 ear tests in all, the most rayterm "
      "spends on one file: from this face on they are fanned about one corner, which may cross "
      "their outline"};
  CHECK(warnings(budgeted) == expected);
  const auto& a = clipped.mesh.triangles;
  const auto& b = budgeted.mesh.triangles;
  REQUIRE(a.size() == 10u);
  REQUIRE(b.size() == 10u);
  for (std::size_t t = 0; t < 2; ++t) {  // the convex first face
    TEST_CONTEXT("triangle " << t);
    for (int k = 0; k < 3; ++k) CHECK_EQ(a[t].v[k], b[t].v[k]);
  }
  // The third face: ear clipping's cut with the whole budget, a fan about vertex 1 past it.
  for (std::size_t t = 6; t < 10; ++t) {
    TEST_CONTEXT("triangle " << t);
    for (int k = 0; k < 3; ++k) CHECK_EQ(a[t].v[k], a[t - 4].v[k]);
    CHECK_EQ(b[t].v[0], 0u);
    CHECK_EQ(b[t].v[1], static_cast<std::uint32_t>(t - 5));
    CHECK_EQ(b[t].v[2], static_cast<std::uint32_t>(t - 4));
  }
}

// A PLY from a pipe whose leading element of fixed-size records declares more data than a
// file may hold is refused at that element's count, before any data is read: the pipe here
// would give zeros for ever (the stream's cap is made 1 MiB, so that a reader that held the
// data first would stop soon too, with another message).
TEST(ReaderCosts, PlyPipeDeclaringMoreThanTheCapIsRefusedAtTheHeader) {
  const fs::path dir = folder("ply_pipe_cap");
  const std::string fifo = (dir / "big.ply").string();
  REQUIRE(rt_test::make_fifo(fifo));
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement junk 4000000000\nproperty double a\n"
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  const pid_t pid = rt_test::feed_fifo(fifo, header, std::string(4096, '\0'));
  rt::ReadLimits limits = rt::read_limits(fifo);
  limits.max_bytes = std::size_t{1} << 20;
  limits.chunk_bytes = 4096;  // the header is read a chunk at a time, well under the cap
  auto opened = rt::SourceStream::open(fifo, "mesh file", limits);
  REQUIRE(std::holds_alternative<rt::SourceStream>(opened));
  ::alarm(30);
  const auto got =
      rt::load_mesh_stream(std::get<rt::SourceStream>(opened), rt::FileFormat::Ply, fifo);
  ::alarm(0);
  opened = ParseError{};  // the reading end closed: the feeder stops
  rt_test::wait_for(pid);
  REQUIRE(std::holds_alternative<ParseError>(got));
  CHECK_EQ(std::get<ParseError>(got).to_string(),
           fifo + ":3:14: error: the data of 4000000000 'junk' records would pass 1 MiB, the "
                  "largest file rayterm reads");
  fs::remove_all(dir);
}

// Warnings of one kind from one file are listed up to kMaxWarningsOfAKind; one more line,
// at the first left out, says how many more there are: here usemtl names that nothing defines
// (a model's), and bad numbers in its material file.
TEST(ReaderCosts, WarningsOfAKindAreCapped) {
  const fs::path dir = folder("warning_cap");
  const std::size_t n = rt::kMaxWarningsOfAKind + 7;
  std::string obj = "mtllib w.mtl\n" + kFace, mtl = "newmtl a\n";
  for (std::size_t i = 0; i < n; ++i) {
    obj += "usemtl u" + std::to_string(i) + "\nf 1 2 3\n";
    mtl += "Kd x\n";
  }
  write(dir / "w.obj", obj);
  write(dir / "w.mtl", mtl);
  std::vector<ParseError> got;
  const auto scene = rt::load_scene_or_model((dir / "w.obj").string(), {}, &got);
  REQUIRE(std::holds_alternative<rt::Scene>(scene));
  const std::string obj_name = (dir / "w.obj").string(), mtl_name = (dir / "w.mtl").string();
  std::size_t bad_numbers = 0, undefined = 0;
  std::vector<std::string> summaries;
  for (const ParseError& w : got) {
    if (w.message.starts_with("bad number 'x'")) ++bad_numbers;
    if (w.message.starts_with("usemtl 'u")) ++undefined;
    if (w.message.starts_with("and ")) summaries.push_back(w.to_string());
  }
  CHECK_EQ(bad_numbers, rt::kMaxWarningsOfAKind);
  CHECK_EQ(undefined, rt::kMaxWarningsOfAKind);
  // The first left out: the .mtl's line 102 (its first is line 2), the OBJ's usemtl on line
  // 6 + 2·100.
  const std::vector<std::string> expected{
      mtl_name + ":102:4: error: and 7 more bad numbers (from here on, not listed: at most 100 "
                 "of a kind)",
      obj_name + ":206:1: error: and 7 more usemtl names with no material of that name (from "
                 "here on, not listed: at most 100 of a kind)"};
  CHECK(summaries == expected);
  fs::remove_all(dir);
}

}  // namespace
