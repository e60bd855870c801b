// Tests of the store budget (source_file.h, kStoreBudgetBytes): a mesh file that would store
// more than the budget is read once by the same parser storing nothing, then stored. Forcing
// that pass on every file (budget 0) gives the same bytes as never making it (the same error,
// or the same mesh), and a file it refuses has begun no storing pass at all.
#include "store_budget.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "fifo_feed.h"
#include "harness/test.h"
#include "scene/obj_loader.h"
#include "scene/parser.h"
#include "scene/ply_loader.h"
#include "scene/source_file.h"

namespace {

using store_budget::kAlways;
using store_budget::kNever;
using store_budget::load_bytes;

std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void put_float(std::string& b, float f) {
  char bytes[4];
  std::memcpy(bytes, &f, 4);
  b.append(bytes, 4);
}

// A binary STL (little endian) of `n` triangles, each (0 0 0) (1 0 0) (0 1 0) shifted by its
// index; `bad`, when true, makes the last one's first x a NaN.
std::string binary_stl(int n, bool bad) {
  std::string b(80, 'h');
  const auto count = static_cast<std::uint32_t>(n);
  b.append(reinterpret_cast<const char*>(&count), 4);
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < 3; ++i) put_float(b, 0.0f);
    const float z = static_cast<float>(k);
    const float corners[3][3] = {{0, 0, z}, {1, 0, z}, {0, 1, z}};
    for (const auto& c : corners) {
      for (float v : c) put_float(b, v);
    }
    b.append(2, '\0');
  }
  if (bad) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    std::memcpy(&b[b.size() - 38], &nan, 4);
  }
  return b;
}

std::string obj_grid(int n, const std::string& last) {
  std::string text;
  for (int k = 0; k < n; ++k)
    text += "v " + std::to_string(k) + " 0 0\nv 0 1 " + std::to_string(k) + "\n";
  for (int k = 1; k + 2 <= 2 * n; ++k) {
    text +=
        "f " + std::to_string(k) + " " + std::to_string(k + 1) + " " + std::to_string(k + 2) + "\n";
  }
  return text + last;
}

const std::string kPlyAscii =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
    "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0 0\n1 1 0\n0 1 0\n";

struct Case {
  const char* what;
  const char* name;  // its extension says the format
  std::string bytes;
};

// Files refused at their end, after a valid part, in every format the budget covers.
std::vector<Case> refused_at_the_end() {
  return {
      {"OBJ, a bad last line", "a.obj", obj_grid(50, "v 1 2 x\n")},
      {"OBJ, a bad last face index", "a.obj", obj_grid(50, "f 1 2 999\n")},
      {"PLY ASCII, ends short", "a.ply", kPlyAscii + "3 0 1 2\n"},
      {"PLY ASCII, last index out of range", "a.ply", kPlyAscii + "3 0 1 2\n3 0 2 4\n"},
      {"PLY, faces first, an index out of range", "a.ply",
       "ply\nformat ascii 1.0\nelement face 2\nproperty list uchar int vertex_indices\n"
       "element vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
       "3 0 1 2\n4 0 1 5 3\n0 0 0\n1 0 0\n0 1 0\n"},
      {"binary STL, a NaN in the last triangle", "a.stl", binary_stl(40, true)},
      {"ASCII STL, a bad last facet", "a.stl",
       "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
       "endloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
       "vertex 0 1 y\n"},
      {"NFF, a bad line after polygons", "a.nff", "p 3\n0 0 0\n1 0 0\n0 1 0\np 3\n0 0 0\n1 0 0\n"},
      {"NFF, a bad line after lights and materials", "a.nff",
       "l 0 0 0\nl 1 1 1 0.5 0.5 0.5\nf 1 0 0 1 0 0 0 1\ns 0 0 0 1\nf 0 1 0 1 0 0 0 1\nx 1 2\n"},
      {"OBJ, a concave face over the cap", "a.obj",
       [] {
         // A comb: every other corner dips in, so the outline is not convex.
         std::string text;
         std::string face = "f";
         for (int k = 0; k < 5000; ++k) {
           text += "v " + std::to_string(k) + " " + (k % 2 ? "1" : "2") + " 0\n";
           face += " " + std::to_string(k + 1);
         }
         return text + "v 5000 0 0\nv 0 0 0\n" + face + " 5001 5002\n";
       }()},
  };
}

std::vector<Case> accepted() {
  return {
      {"OBJ grid", "a.obj", obj_grid(50, "")},
      {"PLY ASCII", "a.ply", kPlyAscii + "3 0 1 2\n4 0 1 2 3\n"},
      {"PLY, faces first", "a.ply",
       "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\n"
       "element vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
       "3 0 1 2\n0 0 0\n1 0 0\n0 1 0\n"},
      {"binary STL", "a.stl", binary_stl(40, false)},
      {"NFF", "a.nff", "s 0 0 0 1\np 3\n0 0 0\n1 0 0\n0 1 0\n"},
      {"NFF with lights and materials", "a.nff",
       "l 0 0 0\nf 1 0 0 1 0 0 0 1\ns 0 0 0 1\nf 0 1 0 1 0 0 0 1\np 3\n0 0 0\n1 0 0\n0 1 0\n"},
  };
}

}  // namespace

// Every input that a fuzz target ever failed on, and every seed, gives the same bytes whether
// it is validated first or not, at the usual chunk size and at a small one.
TEST(StoreBudget, FuzzInputsGiveTheSameBytesEitherWay) {
  namespace fs = std::filesystem;
  const std::pair<const char*, const char*> formats[] = {{"obj", "rayterm_budget.obj"},
                                                         {"ply", "rayterm_budget.ply"},
                                                         {"stl", "rayterm_budget.stl"},
                                                         {"nff", "rayterm_budget.nff"}};
  int files = 0;
  for (const auto& [folder, name] : formats) {
    for (const char* kind : {"regressions", "corpus"}) {
      const fs::path dir = fs::path(RAYTERM_FUZZ_DIR) / kind / folder;
      if (!fs::is_directory(dir)) continue;
      for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
        if (!e.is_regular_file() || e.path().filename() == "README") continue;
        TEST_CONTEXT(e.path().string());
        const std::string bytes = read_bytes(e.path());
        for (const std::size_t chunk : {rt::kReadChunkBytes, std::size_t{7}}) {
          TEST_CONTEXT("chunks of " << chunk);
          CHECK_EQ(load_bytes(name, bytes, kAlways, chunk), load_bytes(name, bytes, kNever, chunk));
        }
        ++files;
      }
    }
  }
  CHECK(files >= 20);
}

// A file refused at its end is refused by the validating pass: no storing pass begins. Without
// it, the one storing pass meets the same error.
TEST(StoreBudget, RefusedAtTheEndStoresNothing) {
  for (const Case& c : refused_at_the_end()) {
    TEST_CONTEXT(c.what);
    for (const std::size_t chunk : {rt::kReadChunkBytes, std::size_t{5}}) {
      TEST_CONTEXT("chunks of " << chunk);
      int validated_stores = 0, direct_stores = 0;
      const std::string validated = load_bytes(c.name, c.bytes, kAlways, chunk, &validated_stores);
      const std::string direct = load_bytes(c.name, c.bytes, kNever, chunk, &direct_stores);
      CHECK(validated.starts_with("error "));
      CHECK_EQ(validated, direct);
      CHECK_EQ(validated_stores, 0);
      CHECK_EQ(direct_stores, 1);
    }
  }
}

// A valid file is stored once after its validating pass, and gives the mesh it gives unvalidated.
TEST(StoreBudget, AcceptedFilesLoadTheSame) {
  for (const Case& c : accepted()) {
    TEST_CONTEXT(c.what);
    int stores = 0;
    const std::string validated =
        load_bytes(c.name, c.bytes, kAlways, rt::kReadChunkBytes, &stores);
    CHECK(!validated.starts_with("error "));
    CHECK_EQ(validated, load_bytes(c.name, c.bytes, kNever));
    CHECK_EQ(stores, 1);
  }
}

// A PLY whose counts fit the budget but whose faces have more corners than three makes more
// triangles than it said: its storing pass gives up at the budget, and the file is validated,
// then stored again from its start, giving the same mesh (or refused, storing nothing more).
TEST(StoreBudget, PlyStoringPassGivesUpPastTheBudget) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 6\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n2 1 0\n1 2 0\n0 2 0\n-1 1 0\n";
  // Room for the 6 vertices (24 bytes each: positions only) and two triangles, one for each
  // face the header counts (one or two below): the hexagon makes four.
  const std::uint64_t budget = 6 * 24 + 2 * 32;
  int stores = 0;
  const std::string hexagon = head + "6 0 1 2 3 4 5\n";
  const std::string loaded = load_bytes("a.ply", hexagon, budget, rt::kReadChunkBytes, &stores);
  CHECK_EQ(loaded, load_bytes("a.ply", hexagon, kNever));
  CHECK(loaded.find("f 0/") != std::string::npos);
  CHECK_EQ(stores, 2);  // the pass that gave up, then the one after the validating pass
  stores = 0;
  std::string bad = hexagon;
  bad.replace(bad.find("element face 1"), 14, "element face 2");
  bad += "3 0 1 9\n";
  const std::string refused = load_bytes("a.ply", bad, budget, rt::kReadChunkBytes, &stores);
  CHECK_EQ(refused, load_bytes("a.ply", bad, kNever));
  CHECK(refused.find("vertex index 9 is out of range (6 vertices)") != std::string::npos);
  CHECK_EQ(stores, 1);
}

// A file that changes between its validating pass and its storing pass is read as it is then:
// the storing pass reports what it finds (here a line added at the end), at its place.
TEST(StoreBudget, FileChangedBetweenThePasses) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "rayterm_changed.obj").string();
  std::ofstream(path, std::ios::binary) << obj_grid(3, "");
  rt::ReadLimits limits;
  limits.store_budget_bytes = kAlways;
  limits.on_store = [&path] { std::ofstream(path, std::ios::app) << "f 1 2 99\n"; };
  auto opened = rt::SourceStream::open(path, "file", limits);
  REQUIRE(std::holds_alternative<rt::SourceStream>(opened));
  auto model = rt::load_obj(std::get<rt::SourceStream>(opened), path);
  REQUIRE(std::holds_alternative<rt::ParseError>(model));
  CHECK_EQ(std::get<rt::ParseError>(model).to_string(),
           path + ":11:7: error: vertex index 99 is out of range (6 defined so far)");
  std::filesystem::remove(path);
}

// Through a FIFO, a file validated first (an OBJ or a binary STL held whole, then read as a
// file of that size; an ASCII STL, NFF or PLY teed, validated as it is read) gives the same
// bytes as one read once.
TEST(StoreBudget, PipesGiveTheSameBytesEitherWay) {
  std::vector<Case> cases = refused_at_the_end();
  for (const Case& c : accepted()) cases.push_back(c);
  for (const Case& c : cases) {
    TEST_CONTEXT(c.what);
    const std::string path =
        (std::filesystem::temp_directory_path() / (std::string("rayterm_budget_fifo_") + c.name))
            .string();
    std::string results[2];
    for (int i = 0; i < 2; ++i) {
      REQUIRE(rt_test::make_fifo(path));
      const pid_t pid = rt_test::feed_fifo(path, c.bytes);
      results[i] = store_budget::load(path, i == 0 ? kAlways : kNever, 5);
      rt_test::wait_for(pid);
      std::filesystem::remove(path);
    }
    CHECK_EQ(results[0], results[1]);
  }
}

// An ASCII STL whose count bytes give a size under the file cap is held through a pipe as far
// as that size; one shorter is then validated and read again from where the hold began (after
// the header), not from its first byte: it loads as the same file does read once.
TEST(StoreBudget, HeldAsciiStlPipeLoads) {
  std::string text = "solid " + std::string(74, 'n') + "AAA\x01\n";
  for (int k = 0; k < 3; ++k) {
    text += "facet normal 0 0 1\nouter loop\nvertex 0 0 " + std::to_string(k) +
            "\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n";
  }
  text += "endsolid\n";
  const std::string path =
      (std::filesystem::temp_directory_path() / "rayterm_budget_held.stl").string();
  REQUIRE(rt_test::make_fifo(path));
  const pid_t pid = rt_test::feed_fifo(path, text);
  const std::string held = store_budget::load(path, kAlways, 5);
  rt_test::wait_for(pid);
  std::filesystem::remove(path);
  CHECK(!held.starts_with("error "));
  CHECK_EQ(held, load_bytes("a.stl", text, kNever));
}

// The validating pass of an OBJ leaves its material files unread (they give materials and
// warnings, never an error): a FIFO named by `mtllib` gives its bytes once, to the storing
// pass. Read twice, the second open would wait for a writer for ever: an alarm ends the test.
TEST(StoreBudget, MaterialFileReadOnce) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "rayterm_budget_mtl";
  std::filesystem::create_directories(dir);
  const std::string obj = (dir / "a.obj").string(), mtl = (dir / "m.mtl").string();
  std::ofstream(obj, std::ios::binary) << "mtllib m.mtl\nusemtl x\n" + obj_grid(3, "");
  REQUIRE(rt_test::make_fifo(mtl));
  const pid_t pid = rt_test::feed_fifo(mtl, "newmtl x\nKd 1 0 0\n");
  rt::ReadLimits limits = rt::read_limits(obj);
  limits.store_budget_bytes = kAlways;
  auto opened = rt::SourceStream::open(obj, "file", limits);
  REQUIRE(std::holds_alternative<rt::SourceStream>(opened));
  ::alarm(30);
  auto model = rt::load_obj(std::get<rt::SourceStream>(opened), obj);
  ::alarm(0);
  rt_test::wait_for(pid);
  std::filesystem::remove_all(dir);
  REQUIRE(std::holds_alternative<rt::ObjModel>(model));
  const rt::ObjModel& m = std::get<rt::ObjModel>(model);
  REQUIRE(m.materials.size() == 2);
  REQUIRE(m.materials[1].has_value());
  CHECK(m.materials[1]->kd.has_value() && m.materials[1]->kd->x == 1.0);
  CHECK(m.warnings.empty());
}

// The line cap leaves out a UTF-8 mark before a PLY's first line (its lines are counted once
// it is known to be text), on the pass after a rewind as on the first: a first line as long as
// the header cap lets it be (the header, after the mark, ends at 1 MiB), after a mark, loads
// validated first as read once.
TEST(StoreBudget, MarkLeftOutOfTheLineCapAfterARewind) {
  const std::string rest =
      "\nformat ascii 1.0\nelement vertex 30000\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  // More vertices than a chunk holds, so that the file is streamed, not read whole.
  std::string bytes = "\xEF\xBB\xBFply " +
                      std::string(rt::kMaxLineBytes - 4 - rest.size(), 'x') + rest +
                      "1 0 0\n0 1 0\n";
  for (int k = 2; k < 30000; ++k) bytes += "0 0 0\n";
  bytes += "3 0 1 2\n";
  const std::size_t chunk = std::size_t{1} << 16;
  const std::string direct = load_bytes("a.ply", bytes, kNever, chunk);
  CHECK(!direct.starts_with("error "));
  CHECK_EQ(load_bytes("a.ply", bytes, kAlways, chunk), direct);
}

// A PLY through a pipe is never held whole: validated as it is read (teed), its text after the
// data is not read (here endless), and its lines are capped as they come (a pipe of zeros
// after the header), both long before the file cap.
TEST(StoreBudget, PlyPipesReadOnce) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "rayterm_budget_once.ply").string();
  const std::string valid = kPlyAscii + "3 0 1 2\n4 0 1 2 3\n";
  const std::uint64_t cap = std::uint64_t{8} << 20;
  REQUIRE(rt_test::make_fifo(path));
  pid_t pid = rt_test::feed_fifo(path, valid, "junk after the data\n");
  const std::string trailed = store_budget::load(path, kAlways, 5, nullptr, cap);
  rt_test::wait_for(pid);
  CHECK_EQ(trailed, load_bytes("a.ply", valid, kNever));
  REQUIRE(rt_test::make_fifo(path));
  pid = rt_test::feed_fifo(path, kPlyAscii.substr(0, kPlyAscii.find("0 0 0")),
                           std::string(4096, '\0'));
  const std::string zeros = store_budget::load(path, kAlways, rt::kReadChunkBytes, nullptr, cap);
  rt_test::wait_for(pid);
  std::filesystem::remove(path);
  CHECK(zeros.find(":10:1: error: cannot read file: line 10 is longer than 1 MiB") !=
        std::string::npos);
}

// A vertex stores a normal and a colour only when it has them: a quad PLY of positions whose
// quads fit the budget is stored at once, its storing pass not given up (with room counted for
// a normal and a colour too, 72 bytes a vertex, it gave up and was read three times).
TEST(StoreBudget, PlyVertexRoomByItsProperties) {
  const std::string quad = kPlyAscii + "4 0 1 2 3\n4 0 1 2 3\n";
  const std::uint64_t budget = 4 * 72 + 2 * 32;  // two triangles, not four, after 72 bytes
  int stores = 0;
  const std::string loaded = load_bytes("a.ply", quad, budget, rt::kReadChunkBytes, &stores);
  CHECK_EQ(loaded, load_bytes("a.ply", quad, kNever));
  CHECK_EQ(stores, 1);
}

// The shortest facet of ASCII STL is 86 bytes (one newline between words): a file of such
// facets whose size lets it store more than the budget is validated first, and refused at its
// end without a storing pass.
TEST(StoreBudget, ShortestAsciiFacetsValidated) {
  std::string text = "solid s\n";
  for (int k = 0; k < 20; ++k) {
    text += "facet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
            "endloop\nendfacet\n";
  }
  text += "facet normal 0 0 y\n";
  // What the file could store at 93 bytes a facet: 104 bytes a triangle (three positions and
  // the triangle).
  const std::uint64_t budget = text.size() / 93 * 104;
  int stores = 0;
  const std::string refused = load_bytes("a.stl", text, budget, rt::kReadChunkBytes, &stores);
  CHECK(refused.find("bad number 'y'") != std::string::npos);
  CHECK_EQ(stores, 0);
}

// An NFF on a scene's `mesh file` line is read as `rayterm FILE` reads it: one that could store
// more than the budget (by its size) is validated first, so its reading starts again from its
// first byte, as the progress it reports shows.
TEST(StoreBudget, SceneNffMeshValidated) {
  const std::string pad(90, '0');
  std::string nff;
  while (nff.size() * 10 <= rt::kStoreBudgetBytes) {
    nff += "p 3\n0." + pad + " 0 0\n1." + pad + " 0 0\n0 1." + pad + " 0\n";
  }
  const std::string path =
      (std::filesystem::temp_directory_path() / "rayterm_budget_scene.nff").string();
  std::ofstream(path, std::ios::binary) << nff;
  bool restarted = false;
  std::uint64_t last = 0;
  const rt::ProgressFor progress = [&](const std::string&) {
    return [&](std::uint64_t done, std::uint64_t) {
      restarted = restarted || done < last;
      last = done;
    };
  };
  std::vector<rt::ParseError> warnings;
  const auto scene = rt::parse_scene("mesh file " + path + "\n", "s.scene", &warnings, progress);
  std::filesystem::remove(path);
  CHECK(std::holds_alternative<rt::Scene>(scene));
  CHECK(restarted);
}

// A pipe that must be validated is validated as it is read (SourceStream::tee): one refused by
// that pass has begun no storing pass and gives the regular file's message; one accepted gives
// the file's mesh, stored once. At the usual chunk size and at a tiny one.
TEST(StoreBudget, PipesValidatedAsTheyAreRead) {
  std::vector<Case> cases = refused_at_the_end();
  const std::size_t refused = cases.size();
  for (const Case& c : accepted()) cases.push_back(c);
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Case& c = cases[k];
    TEST_CONTEXT(c.what);
    const std::string path = (std::filesystem::temp_directory_path() / c.name).string();
    for (const std::size_t chunk : {rt::kReadChunkBytes, std::size_t{5}}) {
      TEST_CONTEXT("chunks of " << chunk);
      REQUIRE(rt_test::make_fifo(path));
      const pid_t pid = rt_test::feed_fifo(path, c.bytes);
      int stores = 0;
      const std::string piped = store_budget::load(path, kAlways, chunk, &stores);
      rt_test::wait_for(pid);
      std::filesystem::remove(path);
      CHECK_EQ(piped, load_bytes(c.name, c.bytes, kAlways, chunk));
      CHECK_EQ(piped.starts_with("error "), k < refused);
      CHECK_EQ(stores, k < refused ? 0 : 1);
    }
  }
}

// A pipe whose writer never closes it, and whose first data line is bad, is refused at that
// line, not read on (a PLY counting more vertices than the budget stores, an NFF): the call
// returns at all. The alarm only guards against a hang. ASCII STL is not in it: after an error
// it reads on to the end, unparsed, since a NUL byte further on would make it a binary file of
// the wrong size (stream_ascii), so an endless one reads up to the file cap. The writer here
// writes without end: one that wrote the bad line and then went quiet without closing would be
// waited for until the chunk fills or it closes (a read asks for a whole chunk, as fread does).
TEST(StoreBudget, EndlessPipeRefusedAtItsFirstBadLine) {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 32000000\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const struct {
    const char* name;
    std::string bytes, filler, message;
  } cases[] = {
      {"endless.ply", ply + "0 0 0\n1 2 x\n", "0 0 0\n", ":11:5: error: bad number 'x'"},
      {"endless.nff", "s 0 0 0 1\nbogus 1\n", "s 0 0 0 1\n", ":2:1: error: "},
  };
  for (const auto& c : cases) {
    TEST_CONTEXT(c.name);
    const std::string path = (std::filesystem::temp_directory_path() / c.name).string();
    REQUIRE(rt_test::make_fifo(path));
    const pid_t pid = rt_test::feed_fifo(path, c.bytes, c.filler);
    int stores = 0;
    ::alarm(60);
    const std::string piped =
        store_budget::load(path, rt::kStoreBudgetBytes, rt::kReadChunkBytes, &stores);
    ::alarm(0);
    rt_test::wait_for(pid);
    std::filesystem::remove(path);
    CHECK(piped.starts_with("error " + path + c.message));
    CHECK_EQ(stores, 0);
  }
}

// A bare-named pipe that may be a binary STL by its count is held whole by the sniffing, its
// first bytes handed back: a validating pass rewinds to its first byte, not past its header
// (found by the source fuzzer under a budget of 0: "… but the file has more", and "the file
// changed while it was read" for text, where its regular file gives the mesh).
TEST(StoreBudget, BarePipeHeldBySniffingValidatedFromItsFirstByte) {
  std::string text = "solid x";
  text.resize(80, ' ');
  text += std::string("   \x01", 4);  // a count of 18,882,592: it may be binary
  text +=
      "\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
      "endloop\nendfacet\nendsolid x\n";
  const Case cases[] = {
      {"binary STL", "bare_binary", binary_stl(40, false)},
      {"ASCII STL", "bare_text", text},
      {"ASCII STL after a UTF-8 mark", "bare_marked",
       "\xEF\xBB\xBF" + text.substr(0, 77) + text.substr(80)},
  };
  for (const Case& c : cases) {
    TEST_CONTEXT(c.what);
    const std::string file = load_bytes(c.name, c.bytes, kNever);
    CHECK(!file.starts_with("error "));
    const std::string path = (std::filesystem::temp_directory_path() / c.name).string();
    REQUIRE(rt_test::make_fifo(path));
    const pid_t pid = rt_test::feed_fifo(path, c.bytes);
    const std::string piped = store_budget::load(path, kAlways);
    rt_test::wait_for(pid);
    std::filesystem::remove(path);
    CHECK_EQ(piped, file);
  }
}

namespace {

// A PLY of the hexagon's six vertices and `faces` (each a list of indices), ASCII or binary
// (little endian), its face element first when `faces_first`.
std::string hexagon_ply(const std::vector<std::vector<int>>& faces, bool binary,
                        bool faces_first = false) {
  const float xy[6][2] = {{0, 0}, {1, 0}, {2, 1}, {1, 2}, {0, 2}, {-1, 1}};
  const std::string vertex_element =
      "element vertex 6\nproperty float x\nproperty float y\nproperty float z\n";
  const std::string face_element = "element face " + std::to_string(faces.size()) +
                                   "\nproperty list uchar int vertex_indices\n";
  std::string vertex_data, face_data;
  for (const auto& p : xy) {
    if (!binary) {
      vertex_data += std::to_string(p[0]) + " " + std::to_string(p[1]) + " 0\n";
      continue;
    }
    for (const float v : {p[0], p[1], 0.0f}) put_float(vertex_data, v);
  }
  for (const std::vector<int>& f : faces) {
    if (binary) {
      face_data += static_cast<char>(f.size());
      for (const int i : f) face_data.append(reinterpret_cast<const char*>(&i), 4);
      continue;
    }
    face_data += std::to_string(f.size());
    for (const int i : f) face_data += " " + std::to_string(i);
    face_data += "\n";
  }
  const std::string format = binary ? "binary_little_endian" : "ascii";
  std::string text = "ply\nformat " + format + " 1.0\n";
  text += faces_first ? face_element + vertex_element : vertex_element + face_element;
  text += "end_header\n";
  return text + (faces_first ? face_data + vertex_data : vertex_data + face_data);
}

std::string exact(double x) {
  std::ostringstream out;
  out.precision(17);
  out << x;
  return out.str();
}

// An OBJ whose first statements are `n` corners of a circle of radius 1000, each followed by
// a decoy vertex at the origin (so a face's corners are not the vertices of a run), a face
// `f` of the circle's corners (`negative`: counted back from the last vertex, -2n for the
// first), then `after`. Read with the wrong positions, the face would not be convex.
std::string circle_obj(int n, bool negative, const std::string& after) {
  std::string text;
  std::string face = "f";
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * std::numbers::pi * k / n;
    text += "v " + exact(1000.0 * std::cos(a)) + " " + exact(1000.0 * std::sin(a)) + " 0\n";
    text += "v 0 0 0\n";
    face += " " + std::to_string(negative ? -(2 * n - 2 * k) : 2 * k + 1);
  }
  return text + face + "\n" + after;
}

// A comb of `n` + 2 corners (every other one dips in: not convex), its vertices after `n`
// decoys that a face never names.
std::string comb_obj(int n, const std::string& face_tail, const std::string& after) {
  std::string text;
  for (int k = 0; k < n; ++k) text += "v " + std::to_string(k) + " 7 7\n";
  std::string face = "f";
  for (int k = 0; k < n; ++k) {
    text += "v " + std::to_string(k) + " " + (k % 2 ? "1" : "2") + " 0\n";
    face += " " + std::to_string(n + k + 1);
  }
  text += "v " + std::to_string(n) + " 0 0\nv 0 0 0\n";
  return text + face + " " + std::to_string(2 * n + 1) + " -1" + face_tail + "\n" + after;
}

}  // namespace

// A PLY pipe whose faces make more triangles than its header counts is stored teed: its
// storing pass gives up at the budget, comes back to the start of its data, and the pipe is
// validated from the bytes kept, then stored, as the same file is from its first byte (before,
// a pipe was stored as it came, unvalidated: 1,057 MB for a 94 MB pipe whose last face was
// bad). ASCII and binary, faces first too, at the usual chunk and a tiny one, the bytes kept in
// memory or in the temporary file: the file's mesh or message, and as many storing passes.
TEST(StoreBudget, PlyPipeThatGivesUpIsValidatedFromTheBytesKept) {
  const std::vector<int> hexagon = {0, 1, 2, 3, 4, 5};
  const std::vector<std::vector<int>> accepted = {hexagon, {0, 1, 2}};
  const std::vector<std::vector<int>> refused = {hexagon, {0, 1, 9}};
  const struct {
    const char* what;
    std::string bytes;
    bool refused;
  } cases[] = {
      {"ASCII", hexagon_ply(accepted, false), false},
      {"ASCII, a bad last face", hexagon_ply(refused, false), true},
      {"binary", hexagon_ply(accepted, true), false},
      {"binary, a bad last face", hexagon_ply(refused, true), true},
      {"ASCII, faces first", hexagon_ply(accepted, false, true), false},
      {"binary, faces first, a bad face", hexagon_ply(refused, true, true), true},
  };
  // Room for the 6 vertices (24 bytes each) and the two triangles the header counts.
  const std::uint64_t budget = 6 * 24 + 2 * 32;
  for (const auto& c : cases) {
    TEST_CONTEXT(c.what);
    int file_stores = 0;
    const std::string file = load_bytes("a.ply", c.bytes, budget, 5, &file_stores);
    CHECK_EQ(file, load_bytes("a.ply", c.bytes, kNever));
    CHECK_EQ(file.starts_with("error "), c.refused);
    CHECK_EQ(file_stores, c.refused ? 1 : 2);  // the pass that gave up, then the one after
    const std::string path = (std::filesystem::temp_directory_path() / "a.ply").string();
    for (const std::size_t hold : {std::size_t{0}, rt::kHoldMemoryBytes}) {
      // Chunks shorter than the input: streamed, not read whole (never teed).
      for (const std::size_t chunk : {std::size_t{64}, std::size_t{5}}) {
        TEST_CONTEXT("chunks of " << chunk << ", " << hold << " bytes kept in memory");
        const rt::ReadTuning tuning(chunk, hold);
        REQUIRE(rt_test::make_fifo(path));
        const pid_t pid = rt_test::feed_fifo(path, c.bytes);
        int stores = 0;
        const std::string piped = store_budget::load(path, budget, chunk, &stores);
        rt_test::wait_for(pid);
        std::filesystem::remove(path);
        CHECK_EQ(piped, file);
        CHECK_EQ(stores, file_stores);
      }
    }
  }
}

// A storing pass that may give up makes its room for triangles once, for the budget (or what
// the data can make), never grown: growing holds the old room and the new while the triangles
// move (a file of 4.19M quads peaked at 270 MB as its room for 4.19M faces doubled). Here the
// quads' triangles fit the budget exactly: the file is read once (it was read twice, the room
// for the faces full at half of them). And a pipe's pass makes room for its vertices once,
// for the count the header gives (not grown from a guess).
TEST(StoreBudget, PlyStoringPassNeverGrowsPastTheBudget) {
  const int faces = 1000;
  std::string quads = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n"
                      "property float y\nproperty float z\nelement face " +
                      std::to_string(faces) +
                      "\nproperty list uchar int vertex_indices\nend_header\n"
                      "0 0 0\n1 0 0\n1 1 0\n0 1 0\n";
  for (int k = 0; k < faces; ++k) quads += "4 0 1 2 3\n";
  const std::uint64_t budget = 4 * 24 + 2 * faces * 32;
  for (const std::size_t chunk : {rt::kReadChunkBytes, std::size_t{5}}) {
    TEST_CONTEXT("chunks of " << chunk);
    int stores = 0;
    const std::string loaded = load_bytes("a.ply", quads, budget, chunk, &stores);
    CHECK_EQ(loaded, load_bytes("a.ply", quads, kNever));
    CHECK_EQ(stores, 1);
  }
  const int triangles = 70'000;  // past the 65,536 records a pass guesses for unknown data
  std::string fan = kPlyAscii;
  fan.replace(fan.find("element face 2"), 14, "element face " + std::to_string(triangles));
  for (int k = 0; k < triangles; ++k) fan += k % 2 ? "3 0 1 2\n" : "3 0 2 3\n";
  const std::string path = (std::filesystem::temp_directory_path() / "fan.ply").string();
  REQUIRE(rt_test::make_fifo(path));
  const pid_t pid = rt_test::feed_fifo(path, fan);
  rt::ReadLimits limits = rt::read_limits(path);
  limits.chunk_bytes = 4096;  // streamed, not read whole
  auto opened = rt::SourceStream::open(path, "file", limits);
  REQUIRE(std::holds_alternative<rt::SourceStream>(opened));
  auto mesh = rt::load_ply(std::get<rt::SourceStream>(opened), path);
  rt_test::wait_for(pid);
  std::filesystem::remove(path);
  REQUIRE(std::holds_alternative<rt::MeshData>(mesh));
  CHECK_EQ(std::get<rt::MeshData>(mesh).triangles.size(), std::size_t{triangles});
  // Room made once, for the triangles the budget leaves after the vertices, and given back
  // to what the faces made once they are read (the mesh counts what it holds).
  CHECK_EQ(std::get<rt::MeshData>(mesh).triangles.capacity(), std::size_t{triangles});
  CHECK_EQ(std::get<rt::MeshData>(mesh).positions.capacity(), std::size_t{4});
}

// An ASCII STL pipe is stored as it is read, every byte kept (teed), by a pass that gives up
// before it holds more than the budget: one that fits is read once, one past the budget is
// then validated from the bytes kept and stored again, one refused is refused by whichever
// pass meets its error first, with the file's message. Under a budget too small for a facet
// it is validated first, as before (PipesValidatedAsTheyAreRead).
TEST(StoreBudget, AsciiStlPipeStoredAsItIsRead) {
  std::string facets = "solid s\n";
  for (int k = 0; k < 12; ++k) {
    facets += "facet normal 0 0 1\nouter loop\nvertex 0 0 " + std::to_string(k) +
              "\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n";
  }
  const std::string accepted = facets + "endsolid s\n";
  const std::string refused = facets + "facet normal 0 0 y\n";
  const struct {
    const char* what;
    const std::string& bytes;
    std::uint64_t budget;
    int stores;
  } cases[] = {
      {"fits", accepted, kNever - 1, 1},
      {"refused, fits", refused, kNever - 1, 1},
      {"past the budget", accepted, 5 * 104, 2},
      {"refused past the budget", refused, 5 * 104, 1},
  };
  for (const auto& c : cases) {
    TEST_CONTEXT(c.what);
    const std::string file = load_bytes("a.stl", c.bytes, kNever);
    CHECK_EQ(file.starts_with("error "), &c.bytes == &refused);
    const std::string path = (std::filesystem::temp_directory_path() / "a.stl").string();
    for (const std::size_t hold : {std::size_t{0}, rt::kHoldMemoryBytes}) {
      // Chunks shorter than the input: streamed, not read whole (never teed).
      for (const std::size_t chunk : {std::size_t{64}, std::size_t{5}}) {
        TEST_CONTEXT("chunks of " << chunk << ", " << hold << " bytes kept in memory");
        const rt::ReadTuning tuning(chunk, hold);
        REQUIRE(rt_test::make_fifo(path));
        const pid_t pid = rt_test::feed_fifo(path, c.bytes);
        int stores = 0;
        const std::string piped = store_budget::load(path, c.budget, chunk, &stores);
        rt_test::wait_for(pid);
        std::filesystem::remove(path);
        CHECK_EQ(piped, file);
        CHECK_EQ(stores, c.stores);
      }
    }
  }
}

// A storing pass that may give up gives up at a face whose polygon passes its budget before
// it reads the face's corners (they were held whole first: 128 MB for a face of 32M corners).
// Observed by the bytes the first pass read (the progress told each chunk, until the rewind
// starts again from the first byte): the header, the vertices and the face's count, not its
// corners. The message is the one of a load never stored first.
TEST(StoreBudget, PlyStoringPassGivesUpBeforeTheCornersOfABigFace) {
  std::vector<int> corners;
  for (int k = 0; k < 250; ++k) corners.push_back(k % 6);
  corners.back() = 9;
  for (const bool binary : {false, true}) {
    TEST_CONTEXT((binary ? "binary" : "ASCII"));
    // In ASCII, a corner a line: the lines the first pass reads stop where it does.
    std::string bytes = hexagon_ply({corners}, binary);
    const std::size_t before_corners =
        binary ? bytes.size() - 250 * 4 : bytes.find("\n250 ") + std::string_view("\n250 ").size();
    if (!binary) std::replace(bytes.begin() + before_corners, bytes.end(), ' ', '\n');
    const std::size_t chunk = 16;
    const std::string path = (std::filesystem::temp_directory_path() / "big.ply").string();
    std::ofstream(path, std::ios::binary) << bytes;
    rt::ReadLimits limits = rt::read_limits(path);
    limits.store_budget_bytes = 6 * 24 + 32;  // the vertices and one triangle
    limits.chunk_bytes = chunk;
    std::uint64_t first_pass = 0;
    bool rewound = false;
    const rt::ReadProgress progress = [&](std::uint64_t done, std::uint64_t) {
      if (done < first_pass) rewound = true;
      if (!rewound) first_pass = done;
    };
    auto opened = rt::SourceStream::open(path, "file", limits, progress);
    REQUIRE(std::holds_alternative<rt::SourceStream>(opened));
    const std::string loaded =
        store_budget::dump(rt::load_ply(std::get<rt::SourceStream>(opened), path));
    std::filesystem::remove(path);
    CHECK_EQ(loaded, load_bytes("big.ply", bytes, kNever));
    CHECK(loaded.starts_with("error "));
    CHECK(rewound);
    CHECK(first_pass <= before_corners + chunk);
    CHECK(bytes.size() > before_corners + 20 * chunk);
  }
}

namespace {

// `bytes` through a FIFO under `budget` in chunks of 16 bytes, as if the system could make no
// temporary file and kept 80 bytes in memory: a teed pass cannot keep the bytes it reads.
std::string load_pipe_keeping_nothing(const std::string& name, const std::string& bytes,
                                      std::uint64_t budget) {
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  REQUIRE(rt_test::make_fifo(path));
  const pid_t pid = rt_test::feed_fifo(path, bytes);
  rt::ReadLimits limits = rt::read_limits(path);
  limits.store_budget_bytes = budget;
  limits.hold_memory_bytes = 80;  // a binary PLY's vertices, held to check its size
  limits.no_temporary_file = true;
  limits.chunk_bytes = 16;  // streamed, not read whole
  std::string result;
  auto opened = rt::SourceStream::open(path, "file", limits);
  if (auto* e = std::get_if<rt::ParseError>(&opened)) result = "error " + e->to_string();
  if (auto* in = std::get_if<rt::SourceStream>(&opened)) {
    auto found = rt::mesh_format(*in);
    if (auto* e = std::get_if<rt::ParseError>(&found)) result = "error " + e->to_string();
    if (auto* f = std::get_if<rt::SniffedFormat>(&found)) {
      result = store_budget::dump(rt::load_mesh_stream(*in, *f->format, path));
    }
  }
  rt_test::wait_for(pid);
  std::filesystem::remove(path);
  return result;
}

}  // namespace

// A storing pass over a teed pipe whose bytes cannot be kept reads on without them: a pipe
// that fits loads as the file does (it was refused: "cannot hold the pipe in a temporary
// file"), and only one that gives up, which must come back, is refused with that reason.
TEST(StoreBudget, TeedStoringPassReadsOnWhenNothingCanBeKept) {
  const std::string cannot_hold = "cannot hold the pipe in a temporary file";
  const std::vector<std::vector<int>> triangles = {{0, 1, 2}, {0, 2, 3}};
  const std::vector<std::vector<int>> hexagon = {{0, 1, 2, 3, 4, 5}, {0, 1, 2}};
  const std::uint64_t ply_budget = 6 * 24 + 2 * 32;
  for (const bool binary : {false, true}) {
    TEST_CONTEXT((binary ? "binary" : "ASCII"));
    const std::string fits = hexagon_ply(triangles, binary);
    CHECK_EQ(load_pipe_keeping_nothing("a.ply", fits, ply_budget),
             load_bytes("a.ply", fits, kNever));
    const std::string gives_up =
        load_pipe_keeping_nothing("a.ply", hexagon_ply(hexagon, binary), ply_budget);
    CHECK(gives_up.find(cannot_hold) != std::string::npos);
  }
  std::string stl = "solid s\n";
  for (int k = 0; k < 12; ++k) {
    stl += "facet normal 0 0 1\nouter loop\nvertex 0 0 " + std::to_string(k) +
           "\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n";
  }
  stl += "endsolid s\n";
  CHECK_EQ(load_pipe_keeping_nothing("a.stl", stl, kNever - 1), load_bytes("a.stl", stl, kNever));
  CHECK(load_pipe_keeping_nothing("a.stl", stl, 5 * 104).find(cannot_hold) != std::string::npos);
}

// A face of more than kMaxConcaveFaceCorners corners is cut only when convex, which its
// corners' positions decide: the validating pass keeps those alone (the counting pass marks
// them, negative indices resolved), and gives the plain load's message or mesh at every
// budget and chunk size.
TEST(StoreBudget, BigFacesValidatedWithTheirPositionsOnly) {
  const Case cases[] = {
      {"convex, then a bad line", "a.obj", circle_obj(5000, false, "v 1 2 x\n")},
      {"convex, negative indices, then a bad index", "a.obj",
       circle_obj(4200, true, "v 1 1 1\nf 1 2 -20000\n")},
      {"convex, accepted", "a.obj", circle_obj(4100, false, "v 1 1 1\nf 1 2 -1\n")},
      {"convex, negative indices, accepted", "a.obj", circle_obj(4097, true, "")},
      {"not convex, after decoys", "a.obj", comb_obj(5000, "", "v 1 2 3\n")},
      {"not convex, a bad line after it", "a.obj", comb_obj(4500, "", "v 1 2 x\n")},
      {"a corner defined after the face", "a.obj", comb_obj(4500, " 9003", "v 1 2 3\n")},
      {"two faces sharing vertices, the second not convex", "a.obj",
       circle_obj(4100, false, comb_obj(4500, "", ""))},
  };
  const std::uint64_t budgets[] = {kAlways, 3000, rt::kStoreBudgetBytes};
  for (const Case& c : cases) {
    TEST_CONTEXT(c.what);
    const std::string direct = load_bytes(c.name, c.bytes, kNever);
    for (const std::size_t chunk : {rt::kReadChunkBytes, std::size_t{7}}) {
      TEST_CONTEXT("chunks of " << chunk);
      for (const std::uint64_t budget : budgets) {
        TEST_CONTEXT("budget " << budget);
        int stores = 0;
        CHECK_EQ(load_bytes(c.name, c.bytes, budget, chunk, &stores), direct);
        // Validated under the two small budgets: a refused file begins no storing pass.
        const bool validated = budget != rt::kStoreBudgetBytes;
        CHECK_EQ(stores, validated && direct.starts_with("error ") ? 0 : 1);
      }
    }
  }
  // What the plain load gives, so that the cases test what they say.
  CHECK(load_bytes("a.obj", circle_obj(5000, false, "v 1 2 x\n"), kNever)
            .ends_with(":10002:7: error: bad number 'x'"));
  CHECK(!load_bytes("a.obj", circle_obj(4097, true, ""), kNever).starts_with("error "));
  CHECK(load_bytes("a.obj", comb_obj(5000, "", ""), kNever)
            .ends_with(":10003:1: error: a face of 5002 corners that is not convex: more than "
                       "4096, the most rayterm cuts into triangles"));
  CHECK(load_bytes("a.obj", comb_obj(4500, " 9003", ""), kNever)
            .ends_with("vertex index 9003 is out of range (9002 defined so far)"));
  CHECK(load_bytes("a.obj", circle_obj(4100, false, comb_obj(4500, "", "")), kNever)
            .find("a face of 4502 corners that is not convex") != std::string::npos);
}
