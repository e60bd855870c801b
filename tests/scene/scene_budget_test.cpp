// Tests of a scene's meshes under the store budget (parser.h, MeshReading): past the budget a
// mesh stands in by its counts and bounds while the scene is parsed, and is read again and
// stored once the scene is accepted. Whatever the budget, a refused scene gives the message a
// full load gives, and an accepted one the same scene with the same warnings.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <functional>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>
#include <variant>
#include <vector>

#include "fifo_feed.h"
#include "geometry/mesh.h"
#include "harness/test.h"
#include "scene/line_blocks.h"
#include "scene/parser.h"
#include "scene/source_file.h"

namespace {

namespace fs = std::filesystem;

constexpr std::uint64_t kAlways = 0;          // every mesh stands in (the first: if lines follow)
constexpr std::uint64_t kSmall = 3000;        // meshes kept while they fit, then stood in
constexpr std::uint64_t kNever = UINT64_MAX;  // every mesh is kept

const std::uint64_t kBudgets[] = {kAlways, kSmall, rt::kStoreBudgetBytes, kNever};

// The mesh files the scenes name, in the test run's own temporary folder (the harness points
// TMPDIR at one per run): an OBJ with a material file and a degenerate triangle, a binary
// STL, a PLY, an NFF and an OBJ refused at its last line.
fs::path mesh_folder() {
  const fs::path dir = fs::temp_directory_path() / "rayterm_scene_budget";
  fs::create_directories(dir);
  std::ofstream(dir / "m.mtl") << "newmtl red\nKd 1 0 0\nnewmtl blue\nKd 0 0 1\n";
  std::string obj = "mtllib m.mtl\n";
  for (int k = 0; k < 20; ++k)
    obj += "v " + std::to_string(k) + " 0 0\nv 0 1 " + std::to_string(k) + "\n";
  obj += "usemtl red\n";
  for (int k = 1; k + 2 <= 20; ++k)
    obj +=
        "f " + std::to_string(k) + " " + std::to_string(k + 1) + " " + std::to_string(k + 2) + "\n";
  obj += "usemtl blue\nf 1 2 3 4\nusemtl nowhere\nf 1 1 2\n";
  std::ofstream(dir / "a.obj") << obj;
  std::ofstream(dir / "b.ply")
      << "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
         "property float z\nelement face 2\nproperty list uchar int vertex_indices\n"
         "end_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n4 0 1 2 3\n";
  std::ofstream(dir / "c.stl")
      << "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 3 0 0\nvertex 0 3 0\n"
         "endloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex 3 0 0\nvertex 3 3 0\n"
         "vertex 0 3 0\nendloop\nendfacet\nendsolid s\n";
  std::ofstream(dir / "d.nff") << "f 1 0 0 1 0 0 0 1\ns 0 0 0 1\np 3\n0 0 0\n1 0 0\n0 1 0\n";
  std::ofstream(dir / "bad.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n";
  return dir;
}

std::string text(const rt::Aabb& box) {
  std::ostringstream out;
  out.precision(17);
  out << box.lo.x << ' ' << box.lo.y << ' ' << box.lo.z << " .. " << box.hi.x << ' ' << box.hi.y
      << ' ' << box.hi.z;
  return out.str();
}

// Everything a scene holds that its meshes decide, as text.
std::string dump(const rt::Scene& scene) {
  std::ostringstream out;
  for (const rt::Material& m : scene.materials) {
    out << "material " << m.name << ' ' << m.color.x << ' ' << m.color.y << ' ' << m.color.z
        << '\n';
  }
  for (const rt::SceneNode& node : scene.nodes) {
    out << "node " << node.name << " parent " << node.parent << " material " << node.material;
    if (node.shape) {
      out << ' ' << node.shape->kind_name() << ' ' << node.shape->triangle_count() << ' '
          << node.shape->vertex_count() << ' ' << text(node.shape->bounds());
      if (const auto* mesh = dynamic_cast<const rt::Mesh*>(node.shape.get())) {
        out << " degenerate " << mesh->degenerate_count() << " bvh " << mesh->bvh().nodes().size();
      }
    }
    out << " faces";
    for (int m : node.face_materials) out << ' ' << m;
    out << '\n';
  }
  return out.str();
}

// The scene `text`, as the file s.scene in `dir`, read under `budget`: "error …" or its dump
// and warnings. `stores`, when given, counts the storing passes begun (ReadLimits::on_store).
// `held`, when given, gets for each mesh that stood in the triangles it held at once
// (MeshReading::on_stand_in).
std::string load(const fs::path& dir, const std::string& scene_text, std::uint64_t budget,
                 int* stores = nullptr, std::vector<std::size_t>* held = nullptr) {
  rt::MeshReading reading;
  reading.store_budget_bytes = budget;
  if (stores) reading.on_store = [stores] { ++*stores; };
  if (held) reading.on_stand_in = [held](std::size_t n) { held->push_back(n); };
  std::vector<rt::ParseError> warnings;
  const auto parsed =
      rt::parse_scene(scene_text, (dir / "s.scene").string(), &warnings, {}, reading);
  if (const auto* e = std::get_if<rt::ParseError>(&parsed)) return "error " + e->to_string();
  std::string out = dump(std::get<rt::Scene>(parsed));
  for (const rt::ParseError& w : warnings) out += "warning " + w.to_string() + "\n";
  return out;
}

// Every budget of kBudgets loads `scene_text` as `expected` (a full load's dump or error).
void check_every_budget(const fs::path& dir, const std::string& scene_text,
                        const std::string& expected) {
  for (const std::uint64_t budget : kBudgets) {
    TEST_CONTEXT("budget " << budget);
    CHECK_EQ(load(dir, scene_text, budget), expected);
  }
}

// A scene the full load refuses: every budget refuses it with the full load's error.
void check_refused_every_budget(const fs::path& dir, const std::string& scene_text) {
  const std::string expected = load(dir, scene_text, kNever);
  CHECK(expected.starts_with("error "));
  check_every_budget(dir, scene_text, expected);
}

// `mesh file c.stl` then `mesh file FILE` (FILE in `dir`, both standing in under budget 0),
// `change` rewriting FILE at the third storing pass, as the STL is read again: refused as
// changed while the scene was read, at the second line's file.
void check_changed_while_read(const fs::path& dir, const fs::path& file,
                              const std::function<void()>& change) {
  int stores = 0;
  rt::MeshReading reading;
  reading.store_budget_bytes = kAlways;
  reading.on_store = [&] {
    if (++stores == 3) change();
  };
  const std::string scene_path = (dir / "s.scene").string();
  const std::string scene = "mesh file c.stl\nmesh file " + file.filename().string() + "\n";
  const auto parsed = rt::parse_scene(scene, scene_path, nullptr, {}, reading);
  REQUIRE(std::holds_alternative<rt::ParseError>(parsed));
  CHECK_EQ(std::get<rt::ParseError>(parsed).to_string(),
           scene_path + ":2:11: error: mesh file '" + file.string() +
               "' changed while the scene was read");
}

const std::string kMeshes[] = {
    "mesh file a.obj name a material shiny translate 1 2 3",
    "mesh file b.ply smooth on scale 2",
    "mesh file c.stl smooth on",
};

// Errors a line may give after the meshes have been read: its own, and those that depend on
// what the meshes gave (a material of a material file, the bounds of a mesh moved far).
const std::string kErrorLines[] = {
    "bogus",
    "sphere center 0 0 0 radius 1 material nowhere",
    "material red color 1 1 1",
    "mesh file c.stl scale 4e29",
    "mesh file bad.obj",
    "mesh file missing.obj",
};

}  // namespace

// An accepted scene is the same scene, with the same warnings once each, whatever the budget:
// stood-in meshes come back as the meshes a full load keeps.
TEST(SceneBudget, AcceptedScenesLoadTheSame) {
  const fs::path dir = mesh_folder();
  std::string scene = "material shiny color 0 1 0\n";
  for (const std::string& line : kMeshes) scene += line + "\n";
  scene +=
      "group name g translate 0 1 0\nmesh file a.obj\nmesh file d.nff name n\nend\n"
      "sphere center 0 0 0 radius 1 material red\n";
  const std::string full = load(dir, scene, kNever);
  CHECK(!full.starts_with("error "));
  CHECK(full.find("material red 1 0 0") != std::string::npos);
  CHECK(full.find("1 degenerate triangle skipped") != std::string::npos);
  check_every_budget(dir, scene, full);
  fs::remove_all(dir);
}

// A scene refused on any line gives the message a full load gives, wherever the line is:
// before, between and after the meshes, and inside a mesh file. After the error no storing
// pass begins: the meshes that stood in are not read again.
TEST(SceneBudget, RefusedScenesGiveTheFullLoadsMessage) {
  const fs::path dir = mesh_folder();
  int cases = 0, errors = 0;
  for (const std::string& bad : kErrorLines) {
    for (std::size_t at = 0; at <= std::size(kMeshes); ++at) {
      std::string scene = "material shiny\n";
      for (std::size_t k = 0; k < std::size(kMeshes); ++k) {
        if (k == at) scene += bad + "\n";
        scene += kMeshes[k] + "\n";
      }
      if (at == std::size(kMeshes)) scene += bad + "\n";
      TEST_CONTEXT(scene);
      int full_stores = 0;
      const std::string full = load(dir, scene, kNever, &full_stores);
      errors += full.starts_with("error ") ? 1 : 0;
      for (const std::uint64_t budget : kBudgets) {
        TEST_CONTEXT("budget " << budget);
        int stores = 0;
        CHECK_EQ(load(dir, scene, budget, &stores), full);
        // No storing pass after the error (the mesh file refused by its own validating pass
        // under a small budget begins none at all).
        if (full.starts_with("error ")) CHECK(stores <= full_stores);
      }
      ++cases;
    }
  }
  CHECK_EQ(cases, 24);
  CHECK_EQ(errors, 23);  // `material red` before the OBJ whose material file defines red passes
  fs::remove_all(dir);
}

// A group left open refuses the scene at its end: the meshes in it are not stored again.
TEST(SceneBudget, OpenGroupStoresNothingMore) {
  const fs::path dir = mesh_folder();
  const std::string scene = "group name g\nmesh file a.obj\nmesh file c.stl\n";
  int full_stores = 0, stores = 0;
  const std::string full = load(dir, scene, kNever, &full_stores);
  CHECK(full.find("missing 'end' for group 'g'") != std::string::npos);
  CHECK_EQ(load(dir, scene, kAlways, &stores), full);
  CHECK_EQ(stores, full_stores);  // each mesh stored once, while the scene was parsed
  fs::remove_all(dir);
}

// Stood-in meshes are read again once: one storing pass more for each, none for the kept.
// Small meshes under the default budget are all kept; under budget 0 every one stands in, the
// first too, as lines follow it.
TEST(SceneBudget, StoodInMeshesStoredOnceMore) {
  const fs::path dir = mesh_folder();
  const std::string scene = "mesh file a.obj\nmesh file b.ply\nmesh file c.stl\n";
  int kept = 0, stood_in = 0, first_kept = 0, by_default = 0;
  load(dir, scene, kNever, &kept);
  load(dir, scene, rt::kStoreBudgetBytes, &by_default);
  load(dir, scene, kAlways, &stood_in);
  load(dir, scene, kSmall, &first_kept);
  CHECK_EQ(kept, 3);
  CHECK_EQ(by_default, 3);  // the common case: every mesh fits, no second reading
  CHECK_EQ(stood_in, 6);  // all three stood in
  CHECK(first_kept > 3 && first_kept < 6);  // some kept, some stood in
  fs::remove_all(dir);
}

// A scene of one mesh reads it as a plain load does, whatever the budget: the first mesh is
// kept when no line follows it, so it is stored once, and the scene is the same.
TEST(SceneBudget, OneMeshStoredOnce) {
  const fs::path dir = mesh_folder();
  for (const std::string& line : kMeshes) {
    TEST_CONTEXT(line);
    int full_stores = 0, stores = 0;
    const std::string full = load(dir, line + "\n", kNever, &full_stores);
    CHECK_EQ(load(dir, line + "\n", kAlways, &stores), full);
    CHECK_EQ(full_stores, 1);
    CHECK_EQ(stores, 1);
  }
  fs::remove_all(dir);
}

namespace {

// The files the scene `text` reads under `budget`, in order, by their names in `dir`, as the
// progress is asked for each (a mesh read again is "FILE, again").
std::vector<std::string> files_read(const fs::path& dir, const std::string& scene_text,
                                    std::uint64_t budget) {
  rt::MeshReading reading;
  reading.store_budget_bytes = budget;
  std::vector<std::string> files;
  const rt::ProgressFor progress = [&files](const std::string& path) {
    files.push_back(fs::path(path).filename().string());
    return rt::ReadProgress{};
  };
  (void)rt::parse_scene(scene_text, (dir / "s.scene").string(), nullptr, progress, reading);
  return files;
}

// The scene `text` as load() gives it, read instead from the file s.scene in `dir` through a
// SourceStream and LineBlocks in chunks of `chunk` bytes (each file the scene reads too), so
// that the peek after a first mesh reads a new block while that mesh is handled.
std::string load_streamed(const fs::path& dir, const std::string& scene_text,
                          std::uint64_t budget, std::size_t chunk, int* stores,
                          std::vector<std::size_t>* held) {
  const fs::path path = dir / "s.scene";
  std::ofstream(path, std::ios::binary) << scene_text;
  const rt::ReadTuning tuning(chunk, 16);
  auto opened = rt::SourceStream::open(path.string());
  if (const auto* e = std::get_if<rt::ParseError>(&opened)) return "error " + e->to_string();
  rt::LineBlocks blocks(std::get<rt::SourceStream>(opened));
  rt::MeshReading reading;
  reading.store_budget_bytes = budget;
  reading.on_store = [stores] { ++*stores; };
  reading.on_stand_in = [held](std::size_t n) { held->push_back(n); };
  std::vector<rt::ParseError> warnings;
  const auto parsed = rt::parse_scene(blocks, path.string(), &warnings, {}, reading);
  fs::remove(path);
  if (const auto* e = std::get_if<rt::ParseError>(&parsed)) return "error " + e->to_string();
  std::string out = dump(std::get<rt::Scene>(parsed));
  for (const rt::ParseError& w : warnings) out += "warning " + w.to_string() + "\n";
  return out;
}

// load_streamed in chunks of 1 to 7 bytes must give `want`, with `stores` storing passes and
// `held` for the stand-ins, as the text read whole does.
void check_streamed(const fs::path& dir, const std::string& scene_text, std::uint64_t budget,
                    const std::string& want, int stores, const std::vector<std::size_t>& held) {
  for (std::size_t chunk = 1; chunk <= 7; ++chunk) {
    TEST_CONTEXT("chunks of " << chunk);
    int got_stores = 0;
    std::vector<std::size_t> got_held;
    CHECK_EQ(load_streamed(dir, scene_text, budget, chunk, &got_stores, &got_held), want);
    CHECK_EQ(got_stores, stores);
    CHECK_EQ(got_held, held);
  }
}

}  // namespace

// A first mesh past the budget stands in when the scene goes on after it, so that a line that
// fails later finds no mesh held: the full load's message, nothing read again. Followed by a
// line that passes, it is read again (as `FILE, again`) and the scene is the full load's.
TEST(SceneBudget, FirstMeshStandsInWhenMoreFollows) {
  const fs::path dir = mesh_folder();
  int refused = 0;
  for (const std::string& line : kMeshes) {
    TEST_CONTEXT(line);
    for (const std::string& bad : kErrorLines) {
      TEST_CONTEXT(bad);
      const std::string scene = "material shiny\n" + line + "\n" + bad + "\n";
      int full_stores = 0, stores = 0;
      const std::string full = load(dir, scene, kNever, &full_stores);
      std::vector<std::size_t> held;
      CHECK_EQ(load(dir, scene, kAlways, &stores, &held), full);
      CHECK_EQ(held.size(), std::size_t{1});
      // `material red` passes after a mesh without the OBJ's material file.
      if (full.starts_with("error ")) CHECK(stores <= full_stores);
      check_streamed(dir, scene, kAlways, full, stores, held);
      refused += full.starts_with("error ") ? 1 : 0;
    }
    const std::string scene = "material shiny\n" + line + "\nsphere center 0 0 0 radius 1\n";
    int stores = 0;
    std::vector<std::size_t> held;
    const std::string full = load(dir, scene, kNever);
    CHECK(!full.starts_with("error "));
    CHECK_EQ(load(dir, scene, kAlways, &stores, &held), full);
    CHECK_EQ(held.size(), std::size_t{1});
    CHECK_EQ(stores, 2);
    check_streamed(dir, scene, kAlways, full, stores, held);
    const std::string name = line.substr(line.find(' ', 5) + 1, 5);
    const std::vector<std::string> files = files_read(dir, scene, kAlways);
    REQUIRE(!files.empty());
    CHECK_EQ(files.front(), name);
    CHECK_EQ(files.back(), name + ", again");
  }
  CHECK_EQ(refused, 16);
  // An NFF file's polygons, the first mesh, stand in the same way.
  const std::string nff = "mesh file d.nff\nsphere center 0 0 0 radius 1\n";
  CHECK_EQ(load(dir, nff, kAlways), load(dir, nff, kNever));
  const std::vector<std::string> files = files_read(dir, nff, kAlways);
  CHECK_EQ(files, (std::vector<std::string>{"d.nff", "d.nff, again"}));
  CHECK_EQ(load(dir, "mesh file d.nff\nbogus\n", kAlways),
           load(dir, "mesh file d.nff\nbogus\n", kNever));
  fs::remove_all(dir);
}

// What follows the first mesh is told by the next line that has a statement: after blank and
// comment lines alone it is kept and read once; a group it is in, left open, refuses the scene
// at its end, so it stands in and is not read again.
TEST(SceneBudget, FirstMeshKeptWhenNothingFollows) {
  const fs::path dir = mesh_folder();
  for (const std::string& line : kMeshes) {
    TEST_CONTEXT(line);
    const std::string alone = "material shiny\n" + line + "\n\n# the end\n   \n";
    int full_stores = 0, stores = 0;
    std::vector<std::size_t> held;
    const std::string full = load(dir, alone, kNever, &full_stores);
    CHECK_EQ(load(dir, alone, kAlways, &stores, &held), full);
    CHECK_EQ(held.size(), std::size_t{0});
    CHECK_EQ(stores, 1);
    check_streamed(dir, alone, kAlways, full, stores, held);
    const std::vector<std::string> files = files_read(dir, alone, kAlways);
    CHECK(files.empty() || files.back().find(", again") == std::string::npos);
    const std::string open = "material shiny\ngroup name g\n" + line + "\n";
    const std::string unclosed = load(dir, open, kNever);
    CHECK(unclosed.find("missing 'end' for group 'g'") != std::string::npos);
    held.clear();
    stores = 0;
    CHECK_EQ(load(dir, open, kAlways, &stores, &held), unclosed);
    CHECK_EQ(held.size(), std::size_t{1});
    CHECK_EQ(stores, 1);
    check_streamed(dir, open, kAlways, unclosed, stores, held);
    // Refused by its own line: a mesh kept past the budget is checked by the counts and bounds
    // it would stand in by before it is built, with the full load's message.
    std::vector<std::string> own_lines = {line + " material nowhere", line + " name a/b"};
    if (line.find(" scale ") == std::string::npos) own_lines.push_back(line + " scale 4e29");
    for (const std::string& own : own_lines) {
      TEST_CONTEXT(own);
      check_refused_every_budget(dir, "material shiny\n" + own + "\n");
    }
  }
  fs::remove_all(dir);
}

// A scene read as a stream whose line after the first mesh is refused by the reading (longer
// than the line cap) stands the mesh in: the reading's error is known to follow.
TEST(SceneBudget, FirstMeshStandsInBeforeAReadingError) {
  const fs::path dir = mesh_folder();
  const fs::path path = dir / "s.scene";
  std::ofstream(path) << "mesh file a.obj\nsphere center 0 0 0 radius 1" << std::string(200, ' ')
                      << "\n";
  rt::ReadLimits limits;
  limits.max_line_bytes = 100;
  auto opened = rt::SourceStream::open(path.string(), "file", limits);
  REQUIRE(std::holds_alternative<rt::SourceStream>(opened));
  rt::LineBlocks blocks(std::get<rt::SourceStream>(opened));
  rt::MeshReading reading;
  reading.store_budget_bytes = kAlways;
  std::vector<std::size_t> held;
  reading.on_stand_in = [&held](std::size_t n) { held.push_back(n); };
  const auto parsed = rt::parse_scene(blocks, path.string(), nullptr, {}, reading);
  REQUIRE(std::holds_alternative<rt::ParseError>(parsed));
  CHECK_EQ(std::get<rt::ParseError>(parsed).to_string(),
           path.string() +
               ":2:1: error: cannot read file: line 2 is longer than 100 bytes, "
               "the longest line rayterm reads");
  CHECK_EQ(held.size(), std::size_t{1});
  fs::remove_all(dir);
}

// A mesh file that changes between the two readings is refused at its line's `file` value,
// not stored as something the scene's checks never saw.
TEST(SceneBudget, FileChangedBeforeItIsStored) {
  const fs::path dir = mesh_folder();
  const fs::path obj = dir / "a.obj";
  // Both stand in; the OBJ changes as the STL is read again, before its own second reading.
  check_changed_while_read(dir, obj, [&] { std::ofstream(obj, std::ios::app) << "f 1 2 3\n"; });
  fs::remove_all(dir);
}

// A stood-in mesh file of each format whose file is replaced by a FIFO, cut to half its size,
// or touched (the same bytes, a later write time) once it was first read is refused before
// its second reading opens it: a FIFO in its place is never waited on (an alarm ends the test
// if it is), and a file that would still give the same counts and bounds is refused too.
TEST(SceneBudget, StoodInFileReplacedCutOrTouchedIsRefusedUnopened) {
  const fs::path dir = mesh_folder();
  struct Change {
    const char* what;
    std::function<void(const fs::path&)> apply;
  };
  const Change changes[] = {
      {"replaced by a FIFO", [](const fs::path& f) { REQUIRE(rt_test::make_fifo(f.string())); }},
      {"cut to half its size", [](const fs::path& f) { fs::resize_file(f, fs::file_size(f) / 2); }},
      {"touched", [](const fs::path& f) {
         fs::last_write_time(f, fs::last_write_time(f) + std::chrono::seconds(2));
       }},
  };
  for (const char* name : {"a.obj", "b.ply", "c.stl", "d.nff"}) {
    for (const Change& change : changes) {
      TEST_CONTEXT(name << ' ' << change.what);
      const fs::path file = dir / ("x" + fs::path(name).extension().string());
      fs::copy_file(dir / name, file, fs::copy_options::overwrite_existing);
      ::alarm(30);  // a second open of the FIFO would wait for ever
      check_changed_while_read(dir, file, [&] { change.apply(file); });
      ::alarm(0);
      fs::remove(file);
    }
  }
  fs::remove_all(dir);
}

// A stood-in OBJ's material file is read once, by the first reading: the second leaves it
// unread (its materials are the scene's already). A FIFO gives its bytes once, so a second
// open would wait for a writer for ever: an alarm ends the test then.
TEST(SceneBudget, StoodInMaterialFileReadOnce) {
  const fs::path dir = mesh_folder();
  std::ofstream(dir / "f.obj") << "mtllib f.mtl\nusemtl x\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  REQUIRE(rt_test::make_fifo((dir / "f.mtl").string()));
  const pid_t pid = rt_test::feed_fifo((dir / "f.mtl").string(), "newmtl x\nKd 0 1 0\n");
  int stores = 0;
  ::alarm(30);
  const std::string got = load(dir, "mesh file c.stl\nmesh file f.obj\n", kAlways, &stores);
  ::alarm(0);
  rt_test::wait_for(pid);
  CHECK(got.find("material x 0 1 0") != std::string::npos);
  CHECK(!got.starts_with("error "));
  CHECK_EQ(stores, 4);  // the STL and the OBJ stood in and read again
  fs::remove_all(dir);
}

// A mesh from a pipe gives its bytes once: it is kept whatever the budget, and loads as its
// file does.
TEST(SceneBudget, PipeMeshKept) {
  const fs::path dir = mesh_folder();
  const fs::path fifo = dir / "p.obj";
  std::ifstream in(dir / "a.obj");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string expected = load(dir, "mesh file a.obj\n", kNever);
  REQUIRE(rt_test::make_fifo(fifo.string()));
  const pid_t pid = rt_test::feed_fifo(fifo.string(), bytes);
  int stores = 0;
  const std::string piped = load(dir, "mesh file p.obj\n", kAlways, &stores);
  rt_test::wait_for(pid);
  std::string named = piped;  // the pipe's warnings name it
  for (std::size_t at = named.find("p.obj:"); at != std::string::npos; at = named.find("p.obj:"))
    named.replace(at, 5, "a.obj");
  CHECK_EQ(named, expected);
  CHECK_EQ(stores, 1);
  fs::remove_all(dir);
}

namespace {

// Two NFF files for scenes of NFF meshes: one with materials, a sphere, a cone, polygons of
// two materials (a quad, a patch with normals) and a view; one of polygons alone.
void write_nff_files(const fs::path& dir) {
  std::ofstream(dir / "e.nff") << "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 40\n"
                                  "f 1 0 0 1 0 0 0 1\ns 0 0 0 1\np 4\n0 0 0\n2 0 0\n2 2 0\n0 2 0\n"
                                  "f 0 0 1 0.5 0.5 10 0 1\nc 0 0 0 1 0 3 0 0.5\n"
                                  "pp 3\n0 0 1 0 0 1\n1 0 1 0 0 1\n0 1 1 0 0 1\n";
  std::ofstream(dir / "f.nff") << "p 3\n0 0 0\n5 0 0\n0 5 0\np 3\n5 0 0\n5 5 0\n0 5 0\n";
}

const std::string kNffScene =
    "material shiny color 0 1 0\nmesh file c.stl\n"
    "mesh file e.nff name e material shiny translate 1 0 0\n"
    "group name g scale 2\nmesh file f.nff\nend\nmesh file e.nff\n";

}  // namespace

// An NFF file's polygons count against the budget as other meshes do: past it they stand in,
// so an accepted scene is the same at every budget (the NFF's materials, per-face ones and
// parts included) and one refused after them gives the full load's message, reading nothing
// again.
TEST(SceneBudget, NffMeshesStandIn) {
  const fs::path dir = mesh_folder();
  write_nff_files(dir);
  const std::string accepted = kNffScene + "sphere center 0 0 0 radius 1 material e.nff:f2\n";
  int full_stores = 0, stores = 0;
  const std::string full = load(dir, accepted, kNever, &full_stores);
  CHECK(!full.starts_with("error "));
  CHECK(full.find("material e.nff:f2 0 0 1") != std::string::npos);
  // The quad's and the patch's faces, on each line's own copies of the file's materials.
  CHECK(full.find("polygons parent 1 material 2 mesh 3 7 0 0 0 .. 2 2 1 degenerate 0 bvh 1 "
                  "faces 2 2 3\n") != std::string::npos);
  CHECK(full.find("faces 4 4 5\n") != std::string::npos);
  check_every_budget(dir, accepted, full);
  CHECK_EQ(full_stores, 4);
  load(dir, accepted, kAlways, &stores);
  CHECK_EQ(stores, 8);  // each mesh and NFF read, let go and read again
  const std::string errors[] = {
      "bogus",
      "material e.nff:f1 color 1 1 1",
      "mesh file f.nff scale 3e29",  // its polygons' bounds pass 1e30
      "mesh file e.nff scale 4e29",  // its cone's do
      "mesh file missing.nff",
  };
  for (const std::string& bad : errors) {
    TEST_CONTEXT(bad);
    const std::string scene = kNffScene + bad + "\n";
    full_stores = 0;
    const std::string expected = load(dir, scene, kNever, &full_stores);
    CHECK(expected.starts_with("error "));
    for (const std::uint64_t budget : kBudgets) {
      TEST_CONTEXT("budget " << budget);
      stores = 0;
      CHECK_EQ(load(dir, scene, budget, &stores), expected);
      CHECK(stores <= full_stores);
    }
  }
  fs::remove_all(dir);
}

// An NFF file that changes between its two readings (a material's colour, the same length, as
// the second reading begins) is refused at its line's `file` value.
TEST(SceneBudget, NffChangedBeforeItIsStored) {
  const fs::path dir = mesh_folder();
  write_nff_files(dir);
  const fs::path nff = dir / "f.nff";
  std::ofstream(nff) << "f 1 0 0 1 0 0 0 1\np 3\n0 0 0\n5 0 0\n0 5 0\n";
  int stores = 0;
  rt::MeshReading reading;
  reading.store_budget_bytes = kAlways;
  reading.on_store = [&] {
    if (++stores == 3) std::ofstream(nff) << "f 0 1 0 1 0 0 0 1\np 3\n0 0 0\n5 0 0\n0 5 0\n";
  };
  const std::string scene_path = (dir / "s.scene").string();
  const auto parsed =
      rt::parse_scene("mesh file c.stl\nmesh file f.nff\n", scene_path, nullptr, {}, reading);
  REQUIRE(std::holds_alternative<rt::ParseError>(parsed));
  CHECK_EQ(std::get<rt::ParseError>(parsed).to_string(), scene_path + ":2:11: error: mesh file '" +
                                                             nff.string() +
                                                             "' changed while the scene was read");
  CHECK_EQ(stores, 3);  // both stood in, the STL read again, the NFF refused unopened
  fs::remove_all(dir);
}

// An NFF file from a pipe after another mesh has its bytes kept as read: under budget 0 its
// polygons stand in and are read again from them, and the scene is the one its regular file
// gives.
TEST(SceneBudget, PipeNffStandsIn) {
  const fs::path dir = mesh_folder();
  write_nff_files(dir);
  std::ifstream in(dir / "f.nff");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string expected = load(dir, "mesh file c.stl\nmesh file f.nff\n", kNever);
  REQUIRE(rt_test::make_fifo((dir / "p.nff").string()));
  const pid_t pid = rt_test::feed_fifo((dir / "p.nff").string(), bytes);
  int stores = 0;
  const std::string piped = load(dir, "mesh file c.stl\nmesh file p.nff\n", kAlways, &stores);
  rt_test::wait_for(pid);
  CHECK_EQ(piped, expected);
  CHECK_EQ(stores, 4);  // the STL, the pipe, the STL again, the pipe's bytes kept
  fs::remove_all(dir);
}

namespace {

// How load_piped reads a scene.
struct Piping {
  int stores = 0;                      // storing passes begun
  std::vector<std::size_t> held;       // per mesh that stood in (MeshReading::on_stand_in)
  std::vector<std::string> files;      // the files read, by name, as the progress names them
  bool no_temporary_file = false;      // MeshReading::no_temporary_file
  int records = 0;                     // pipe meshes read with their bytes kept (on_record)
  std::uint64_t record_bytes = UINT64_MAX;  // MeshReading::record_bytes
  std::uint64_t pipe_read = 0;         // the most bytes of the pipe its first reading read
};

// The scene `scene_text`, whose lines name the file PIPE, loaded as load() does with PIPE a FIFO
// "q_SOURCE" in `dir` fed the bytes of `source` once; in the result, "q_SOURCE" is written
// "SOURCE", so that it compares with the scene of the regular file. A FIFO that the scene never
// opened (refused before its line) is opened and closed, so that its feeder ends.
std::string load_piped(const fs::path& dir, std::string scene_text, const std::string& source,
                       std::uint64_t budget, Piping& piping) {
  const std::string pipe = "q_" + source;
  for (std::size_t at = scene_text.find("PIPE"); at != std::string::npos;
       at = scene_text.find("PIPE")) {
    scene_text.replace(at, 4, pipe);
  }
  std::ifstream in(dir / source, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const fs::path fifo = dir / pipe;
  if (!rt_test::make_fifo(fifo.string())) return "no fifo";
  const pid_t pid = rt_test::feed_fifo(fifo.string(), bytes);
  rt::MeshReading reading;
  reading.store_budget_bytes = budget;
  reading.on_store = [&piping] { ++piping.stores; };
  reading.on_stand_in = [&piping](std::size_t n) { piping.held.push_back(n); };
  reading.no_temporary_file = piping.no_temporary_file;
  reading.on_record = [&piping] { ++piping.records; };
  reading.record_bytes = piping.record_bytes;
  const rt::ProgressFor progress = [&piping](const std::string& path) {
    const std::string name = fs::path(path).filename().string();
    piping.files.push_back(name);
    if (!name.starts_with("q_") || name.ends_with(", again")) return rt::ReadProgress{};
    return rt::ReadProgress([&piping](std::uint64_t done, std::uint64_t) {
      piping.pipe_read = std::max(piping.pipe_read, done);
    });
  };
  std::vector<rt::ParseError> warnings;
  ::alarm(30);  // a second open of the FIFO would wait for ever
  const auto parsed =
      rt::parse_scene(scene_text, (dir / "s.scene").string(), &warnings, progress, reading);
  ::alarm(0);
  const int unblock = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  if (unblock >= 0) ::close(unblock);
  rt_test::wait_for(pid);
  fs::remove(fifo);
  std::string out;
  if (const auto* e = std::get_if<rt::ParseError>(&parsed)) {
    out = "error " + e->to_string();
  } else {
    out = dump(std::get<rt::Scene>(parsed));
    for (const rt::ParseError& w : warnings) out += "warning " + w.to_string() + "\n";
  }
  for (std::size_t at = out.find(pipe); at != std::string::npos; at = out.find(pipe))
    out.replace(at, pipe.size(), source);
  return out;
}

// Every budget of kBudgets loads `scene_text`, its PIPE fed `source`, as `expected`.
void check_piped_every_budget(const fs::path& dir, const std::string& scene_text,
                              const std::string& source, const std::string& expected) {
  for (const std::uint64_t budget : kBudgets) {
    TEST_CONTEXT("budget " << budget);
    Piping piping;
    CHECK_EQ(load_piped(dir, scene_text, source, budget, piping), expected);
  }
}

// The scene `scene_text` with PIPE the regular file `source`.
std::string load_regular(const fs::path& dir, std::string scene_text, const std::string& source,
                         std::uint64_t budget) {
  for (std::size_t at = scene_text.find("PIPE"); at != std::string::npos;
       at = scene_text.find("PIPE")) {
    scene_text.replace(at, 4, source);
  }
  return load(dir, scene_text, budget);
}

// The mesh files fed through a FIFO: each format, and an OBJ whose name says nothing (as
// /dev/fd/3 does), told by its first bytes.
std::vector<std::string> piped_sources(const fs::path& dir) {
  fs::copy_file(dir / "a.obj", dir / "plain", fs::copy_options::overwrite_existing);
  return {"a.obj", "b.ply", "c.stl", "d.nff", "plain"};
}

}  // namespace

// A mesh from a pipe past the budget stands in as a regular file's does, its bytes kept as they
// are read, and is stored from them once the scene is accepted (read "FILE, again", the pipe
// not opened again): the same scene, warnings and storing passes as its regular file's, at
// every budget, first or second, in chunks of a few bytes with a temporary file too.
TEST(SceneBudget, PipeMeshStandsInAndIsStoredFromItsBytes) {
  const fs::path dir = mesh_folder();
  const std::string scenes[] = {
      "material shiny\nmesh file c.stl\nmesh file PIPE material shiny\n"
      "sphere center 0 0 0 radius 1\n",
      "material shiny\nmesh file PIPE translate 1 2 3\n"
      "sphere center 0 0 0 radius 1 material shiny\n",
      "group name g\nmesh file PIPE smooth on\nend\nmesh file b.ply\n",
  };
  for (const std::string& source : piped_sources(dir)) {
    TEST_CONTEXT(source);
    for (const std::string& scene : scenes) {
      TEST_CONTEXT(scene);
      const std::string full = load_regular(dir, scene, source, kNever);
      CHECK(!full.starts_with("error "));
      check_piped_every_budget(dir, scene, source, full);
      Piping piping;
      CHECK_EQ(load_piped(dir, scene, source, kAlways, piping), full);
      // Every mesh stood in, the pipe's too, and was stored once more.
      std::size_t meshes = 0;
      for (std::size_t at = scene.find("mesh file"); at != std::string::npos;
           at = scene.find("mesh file", at + 1)) {
        ++meshes;
      }
      CHECK_EQ(piping.held.size(), meshes);
      CHECK_EQ(piping.stores, static_cast<int>(2 * meshes));
      const auto again = std::find(piping.files.begin(), piping.files.end(),
                                   "q_" + source + ", again");
      CHECK(again != piping.files.end());
      // Chunks of 3 bytes and 16 bytes of memory: the kept bytes, and every hold, in a file.
      const rt::ReadTuning tuning(3, 16);
      Piping tiny;
      CHECK_EQ(load_piped(dir, scene, source, kAlways, tiny), full);
      CHECK_EQ(tiny.held.size(), meshes);
    }
  }
  fs::remove_all(dir);
}

// A scene refused after a mesh from a pipe gives the full load's message at every budget,
// the pipe's mesh standing in under budget 0 (none of it held when the line fails), and reads
// nothing again.
TEST(SceneBudget, RefusedAfterAPipeMesh) {
  const fs::path dir = mesh_folder();
  for (const std::string& source : piped_sources(dir)) {
    TEST_CONTEXT(source);
    for (const std::string& bad : kErrorLines) {
      TEST_CONTEXT(bad);
      for (const std::string& scene :
           {"material shiny\nmesh file PIPE\n" + bad + "\n",
            "mesh file c.stl\nmesh file PIPE scale 2\n" + bad + "\n"}) {
        TEST_CONTEXT(scene);
        const std::string full = load_regular(dir, scene, source, kNever);
        check_piped_every_budget(dir, scene, source, full);
        Piping piping;
        CHECK_EQ(load_piped(dir, scene, source, kAlways, piping), full);
        if (!full.starts_with("error ")) continue;  // `material red` passes
        // Each mesh stood in, the pipe's too, with none of its triangles held at once.
        const std::size_t meshes = scene.starts_with("mesh file c.stl") ? 2 : 1;
        CHECK_EQ(piping.held.size(), meshes);
        CHECK(std::all_of(piping.held.begin(), piping.held.end(),
                          [](std::size_t held) { return held == 0; }));
        CHECK(std::none_of(piping.files.begin(), piping.files.end(),
                           [](const std::string& f) { return f.ends_with(", again"); }));
      }
    }
  }
  fs::remove_all(dir);
}

// The refusal of a pipe mesh that must stand in with its bytes lost (SourceRecord::refusal),
// at line 2's `file` value of load_piped's scene in `dir`.
std::string refused_pipe_error(const fs::path& dir, const std::string& source,
                               const std::string& reason) {
  return "error " + (dir / "s.scene").string() + ":2:11: error: mesh: cannot read mesh file '" +
         (dir / source).string() + "': cannot keep the pipe in a temporary file: " + reason +
         "; a mesh past the store budget from a pipe needs one (give it as a regular file)";
}

// Where the pipe's bytes cannot be kept (no temporary file: the first chunk past nothing in
// memory), a mesh that must stand in cannot be read again: the line is refused at its `file`
// value, the mesh neither stood in nor held whole. Under a budget it fits, it is kept as
// before; so is a pipe mesh that is the scene's only statement, read once with no bytes kept.
TEST(SceneBudget, PipeMeshThatMustStandInWithoutATemporaryFileIsRefused) {
  const fs::path dir = mesh_folder();
  for (const std::string& source : piped_sources(dir)) {
    TEST_CONTEXT(source);
    for (const std::string& scene :
         {std::string("mesh file c.stl\nmesh file PIPE\nsphere center 0 0 0 radius 1\n"),
          std::string("group name g\nmesh file PIPE\nend\n")}) {
      TEST_CONTEXT(scene);
      const std::string full = load_regular(dir, scene, source, kNever);
      CHECK(!full.starts_with("error "));
      Piping refused;
      refused.no_temporary_file = true;
      CHECK_EQ(load_piped(dir, scene, source, kAlways, refused),
               refused_pipe_error(dir, source, "No space left on device"));
      // Only c.stl stood in (told before the pipe's line), and nothing was read again.
      CHECK_EQ(refused.held.size(), std::size_t{scene.starts_with("mesh file c.stl") ? 1u : 0u});
      CHECK(std::none_of(refused.files.begin(), refused.files.end(),
                         [](const std::string& f) { return f.ends_with(", again"); }));
      Piping kept;
      kept.no_temporary_file = true;
      CHECK_EQ(load_piped(dir, scene, source, kNever, kept), full);
      CHECK(kept.held.empty());
    }
    const std::string alone = "mesh file PIPE\n";
    Piping piping;
    piping.no_temporary_file = true;
    CHECK_EQ(load_piped(dir, alone, source, kAlways, piping),
             load_regular(dir, alone, source, kNever));
    CHECK_EQ(piping.records, 0);
  }
  fs::remove_all(dir);
}

// A pipe's bytes are kept only when its mesh could stand in: a first mesh that the scene could
// not be refused after (no statement follows, no group open) is read once with no temporary
// file, as a regular file's is kept; one followed by a line, in a group, or after another mesh
// has them kept. The scene is the regular file's every time.
TEST(SceneBudget, PipeMeshKeptOnlyWhenItCouldStandIn) {
  const fs::path dir = mesh_folder();
  const struct {
    std::string scene;
    int records;
  } cases[] = {
      {"mesh file PIPE\n", 0},
      {"material shiny\nmesh file PIPE scale 2\n", 0},
      {"mesh file PIPE\nsphere center 0 0 0 radius 1\n", 1},
      {"group name g\nmesh file PIPE\nend\n", 1},
      {"mesh file c.stl\nmesh file PIPE\n", 1},
  };
  for (const std::string& source : piped_sources(dir)) {
    TEST_CONTEXT(source);
    for (const auto& c : cases) {
      TEST_CONTEXT(c.scene);
      const std::string full = load_regular(dir, c.scene, source, kNever);
      CHECK(!full.starts_with("error "));
      for (const std::uint64_t budget : {kNever, kAlways}) {
        TEST_CONTEXT("budget " << budget);
        Piping piping;
        CHECK_EQ(load_piped(dir, c.scene, source, budget, piping), full);
        CHECK_EQ(piping.records, c.records);
      }
    }
  }
  fs::remove_all(dir);
}

namespace {

// An NFF file of every kind of polygon, in `path`: a triangle, a quad, a non-convex hexagon
// (an L), a degenerate one (three corners on a line), a patch with a corner of no normal, and
// 24 small triangles of two alternating materials after them, a sphere among them.
void write_polygons_nff(const fs::path& path) {
  std::ostringstream nff;
  nff << "f 1 0 0 1 0 0 0 1\ns 0 0 0 1\np 3\n0 0 0\n1 0 0\n0 1 0\n"
         "f 0 1 0 1 0 0 0 1\np 4\n0 0 1\n2 0 1\n2 2 1\n0 2 1\n"
         "p 6\n0 0 2\n2 0 2\n2 1 2\n1 1 2\n1 2 2\n0 2 2\n"
         "p 3\n0 0 3\n1 0 3\n2 0 3\n"
         "f 0 0 1 0.5 0.5 10 0 1\npp 4\n0 0 4 0 0 1\n1 0 4 0 0 1\n1 1 4 0 0 0\n0 1 4 0 0 1\n";
  for (int k = 0; k < 24; ++k) {
    nff << (k % 2 ? "f 1 1 0 1 0 0 0 1\n" : "f 0 1 1 1 0 0 0 1\n") << "p 3\n"
        << k << " 5 0\n"
        << k + 1 << " 5 0\n"
        << k << " 6 -" << k << '\n';
  }
  std::ofstream(path) << nff.str();
}

}  // namespace

// An NFF file's polygons standing in are folded as they are read: the scene accepted is the
// one a full load gives, and so is every error after them (the polygons' bounds scaled past
// the range among them), at every budget. Under budget 0 the first polygon finds it passed
// and nothing is held before it; under kSmall the polygons are held part way, then folded.
TEST(SceneBudget, NffPolygonsFoldedAsRead) {
  const fs::path dir = mesh_folder();
  write_polygons_nff(dir / "h.nff");
  const std::string meshes =
      "mesh file c.stl\nmesh file h.nff name h\nmesh file h.nff name i translate 0 0 9\n";
  const std::string accepted = meshes + "sphere center 0 0 0 radius 1 material h.nff:f2\n";
  const std::string full = load(dir, accepted, kNever);
  CHECK(full.find(" mesh 34 92 ") != std::string::npos);  // 1 + 2 + 4 + 1 + 2 + 24 triangles
  CHECK(full.find(" degenerate 1 ") != std::string::npos);
  check_every_budget(dir, accepted, full);
  std::vector<std::size_t> held;
  CHECK_EQ(load(dir, accepted, kAlways, nullptr, &held), full);
  CHECK_EQ(held, (std::vector<std::size_t>{0, 0, 0}));
  held.clear();
  CHECK_EQ(load(dir, accepted, kSmall, nullptr, &held), full);
  REQUIRE(!held.empty());
  CHECK(held.back() > 0 && held.back() < 34);
  const std::string errors[] = {
      "bogus",
      "material h.nff:f1 color 1 1 1",
      "mesh file h.nff scale 3e29",
      "sphere center 0 0 0 radius 1 material h.nff:f99",
  };
  for (const std::string& bad : errors) {
    TEST_CONTEXT(bad);
    check_refused_every_budget(dir, meshes + bad + "\n");
  }
  fs::remove_all(dir);
}

// Once an NFF file's polygons are folded, what was held before the fold is given back, not
// only emptied: after each polygon folded, and after the read, the polygons hold no corner
// and have room for one triangle's at most, though dozens of triangles were held before.
TEST(SceneBudget, NffFoldGivesBackWhatWasHeld) {
  const fs::path dir = mesh_folder();
  std::ostringstream nff;
  for (int k = 0; k < 300; ++k) nff << "p 3\n" << k << " 0 0\n" << k + 1 << " 0 0\n0 1 0\n";
  std::ofstream(dir / "t.nff") << nff.str();
  rt::MeshReading reading;
  reading.store_budget_bytes = kSmall;
  std::vector<std::size_t> held;
  reading.on_stand_in = [&held](std::size_t n) { held.push_back(n); };
  std::size_t calls = 0, corners = 0, room = 0;
  reading.on_fold_left = [&](std::size_t c, std::size_t r) {
    ++calls;
    corners = std::max(corners, c);
    room = std::max(room, r);
  };
  std::vector<rt::ParseError> warnings;
  const auto parsed = rt::parse_scene("mesh file c.stl\nmesh file t.nff\n",
                                      (dir / "s.scene").string(), &warnings, {}, reading);
  REQUIRE(std::holds_alternative<rt::Scene>(parsed));
  REQUIRE(held.size() == 1);
  CHECK(held[0] >= 8 && held[0] < 300);
  CHECK(calls >= 300 - held[0]);
  CHECK_EQ(corners, std::size_t{0});
  CHECK(room <= 3);
  fs::remove_all(dir);
}

// A stood-in NFF file read again with the same materials, counts and bounds but its faces'
// materials in another order is refused: what its faces got is part of what it must give.
TEST(SceneBudget, NffFaceMaterialsChangedBeforeStored) {
  const fs::path dir = mesh_folder();
  const fs::path nff = dir / "j.nff";
  const std::string tri = "p 3\n0 0 0\n1 0 0\n0 1 0\n";
  const std::string red = "f 1 0 0 1 0 0 0 1\n", green = "f 0 1 0 1 0 0 0 1\n";
  std::ofstream(nff) << red + tri + green + tri + tri;
  check_changed_while_read(dir, nff, [&] { std::ofstream(nff) << red + tri + tri + green + tri; });
  fs::remove_all(dir);
}

namespace {

// An NFF file of f+s pairs (each sphere its own material), cones in both forms and a polygon
// between them, and a scene naming it on two mesh lines (one in a group, with a material and a
// transform), then a sphere of one of its materials.
void write_parts_nff(const fs::path& path) {
  std::ofstream(path) << "f 1 0 0 1 0 0 0 1\ns 0 0 0 1\nf 0 1 0 1 0 0 0 1\ns 1 0 0 0.5\n"
                         "c 0 0 0 1 0 2 0 0\nf 0 0 1 1 0 0 0 1\nc\n2 0 0 1\n2 1 0 0.5\n"
                         "p 3\n0 0 0\n1 0 0\n0 1 0\nf 1 1 0 1 0 0 0 1\ns 3 0 0 1\n";
}

const std::string kPartsScene =
    "material m color 1 1 0\nmesh file c.stl\ngroup name top translate 0 0 1\n"
    "mesh file k.nff name g material m scale 2\nend\nmesh file k.nff\n"
    "sphere center 0 0 0 radius 1 material k.nff:f3\n";

// The scene's dump (scene_budget_test's) with each primitive's node, material and world bounds.
std::string dump_with_world(const fs::path& dir, std::uint64_t budget) {
  rt::MeshReading reading;
  reading.store_budget_bytes = budget;
  const auto parsed = rt::parse_scene(kPartsScene, (dir / "s.scene").string(), nullptr, {},
                                      reading);
  if (const auto* e = std::get_if<rt::ParseError>(&parsed)) return "error " + e->to_string();
  const rt::Scene& scene = std::get<rt::Scene>(parsed);
  std::string out = dump(scene);
  for (const rt::Primitive& p : scene.primitives()) {
    out += "primitive " + scene.path_name(p.node) + " material " + std::to_string(p.material) +
           " " + text(p.world_bounds) + "\n";
  }
  return out;
}

}  // namespace

// An NFF file's materials, spheres and cones join the scene as they are read: after the
// reading its own scene holds the polygons' node alone (it held every part before, the
// scene's copy beside it; one without polygons holds none) and its default material.
TEST(SceneBudget, NffPartsAreHeldOnce) {
  const fs::path dir = mesh_folder();
  write_parts_nff(dir / "k.nff");
  std::ofstream(dir / "l.nff") << "s 0 0 0 1\ns 1 0 0 1\nc 0 0 0 1 0 2 0 0\n";
  for (const std::uint64_t budget : kBudgets) {
    TEST_CONTEXT("budget " << budget);
    rt::MeshReading reading;
    reading.store_budget_bytes = budget;
    std::vector<std::size_t> held;
    reading.on_nff_read = [&held](std::size_t nodes, std::size_t materials) {
      held.push_back(nodes);
      held.push_back(materials);
    };
    const auto parsed = rt::parse_scene("mesh file c.stl\nmesh file k.nff\nmesh file l.nff\n",
                                        (dir / "s.scene").string(), nullptr, {}, reading);
    REQUIRE(std::holds_alternative<rt::Scene>(parsed));
    CHECK_EQ(held, (std::vector<std::size_t>{1, 1, 0, 1}));
    CHECK_EQ(std::get<rt::Scene>(parsed).nodes.size(), std::size_t{1 + 1 + 6 + 1 + 3});
  }
  fs::remove_all(dir);
}

// An NFF file of f+s pairs, cones and a polygon on two mesh lines gives the scene it gave when
// its parts were added after the reading (names, order, parents, materials, world bounds), at
// every budget (the polygons standing in or not).
TEST(SceneBudget, NffPartsSceneIsUnchanged) {
  const fs::path dir = mesh_folder();
  write_parts_nff(dir / "k.nff");
  // As the reading before the parts joined as read gave it.
  const std::string expected =
      "material default 0.8 0.8 0.8\n"
      "material m 1 1 0\n"
      "material k.nff:f1 1 0 0\n"
      "material k.nff:f2 0 1 0\n"
      "material k.nff:f3 0 0 1\n"
      "material k.nff:f4 1 1 0\n"
      "material k.nff:f1 1 0 0\n"
      "material k.nff:f2 0 1 0\n"
      "material k.nff:f3 0 0 1\n"
      "material k.nff:f4 1 1 0\n"
      "node mesh1 parent -1 material 0 mesh 2 6 0 0 0 .. 3 3 0 degenerate 0 bvh 1 faces\n"
      "node top parent -1 material 0 faces\n"
      "node g parent 1 material 1 faces\n"
      "node sphere1 parent 2 material 2 sphere 0 0 -1 -1 -1 .. 1 1 1 faces\n"
      "node sphere2 parent 2 material 3 sphere 0 0 0.5 -0.5 -0.5 .. 1.5 0.5 0.5 faces\n"
      "node cone1 parent 2 material 3 cone 0 0 -1 0 -1 .. 1 2 1 faces\n"
      "node cone2 parent 2 material 4 cone 0 0 1 0 -1 .. 3 1 1 faces\n"
      "node sphere3 parent 2 material 5 sphere 0 0 2 -1 -1 .. 4 1 1 faces\n"
      "node polygons parent 2 material 4 mesh 1 3 0 0 0 .. 1 1 0 degenerate 0 bvh 1 faces\n"
      "node mesh2 parent -1 material 0 faces\n"
      "node sphere1 parent 9 material 6 sphere 0 0 -1 -1 -1 .. 1 1 1 faces\n"
      "node sphere2 parent 9 material 7 sphere 0 0 0.5 -0.5 -0.5 .. 1.5 0.5 0.5 faces\n"
      "node cone1 parent 9 material 7 cone 0 0 -1 0 -1 .. 1 2 1 faces\n"
      "node cone2 parent 9 material 8 cone 0 0 1 0 -1 .. 3 1 1 faces\n"
      "node sphere3 parent 9 material 9 sphere 0 0 2 -1 -1 .. 4 1 1 faces\n"
      "node polygons parent 9 material 8 mesh 1 3 0 0 0 .. 1 1 0 degenerate 0 bvh 1 faces\n"
      "node sphere1 parent -1 material 4 sphere 0 0 -1 -1 -1 .. 1 1 1 faces\n"
      "primitive mesh1 material 0 0 0 0 .. 3 3 0\n"
      "primitive top/g/sphere1 material 2 -2 -2 -1 .. 2 2 3\n"
      "primitive top/g/sphere2 material 3 1 -1 0 .. 3 1 2\n"
      "primitive top/g/cone1 material 3 -2 0 -1 .. 2 4 3\n"
      "primitive top/g/cone2 material 4 2 0 -1 .. 6 2 3\n"
      "primitive top/g/sphere3 material 5 4 -2 -1 .. 8 2 3\n"
      "primitive top/g/polygons material 4 0 0 1 .. 2 2 1\n"
      "primitive mesh2/sphere1 material 6 -1 -1 -1 .. 1 1 1\n"
      "primitive mesh2/sphere2 material 7 0.5 -0.5 -0.5 .. 1.5 0.5 0.5\n"
      "primitive mesh2/cone1 material 7 -1 0 -1 .. 1 2 1\n"
      "primitive mesh2/cone2 material 8 1 0 -1 .. 3 1 1\n"
      "primitive mesh2/sphere3 material 9 2 -1 -1 .. 4 1 1\n"
      "primitive mesh2/polygons material 8 0 0 0 .. 1 1 0\n"
      "primitive sphere1 material 4 -1 -1 -1 .. 1 1 1\n";
  for (const std::uint64_t budget : kBudgets) {
    TEST_CONTEXT("budget " << budget);
    CHECK_EQ(dump_with_world(dir, budget), expected);
  }
  fs::remove_all(dir);
}

namespace {

// An ASCII PLY whose faces come before its vertices (with normals), in `path`: a triangle, a
// quad, a degenerate triangle and 20 more, the last naming vertex `last`.
void write_faces_first_ply(const fs::path& path, int last) {
  std::ostringstream ply;
  ply << "ply\nformat ascii 1.0\nelement face 23\nproperty list uchar int vertex_indices\n"
         "element vertex 30\nproperty float x\nproperty float y\nproperty float z\n"
         "property float nx\nproperty float ny\nproperty float nz\nend_header\n"
         "3 0 1 2\n4 0 1 3 2\n3 4 5 6\n";
  for (int k = 0; k < 19; ++k) ply << "3 " << 7 + k << ' ' << 8 + k << ' ' << 9 + k << '\n';
  ply << "3 0 1 " << last << '\n';
  ply << "0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n1 1 0 0 0 1\n0 0 1 0 0 1\n1 0 1 0 0 1\n"
         "2 0 1 0 0 1\n";
  for (int k = 0; k < 23; ++k) ply << k << ' ' << (k % 2) << " 2 0 0 1\n";
  std::ofstream(path) << ply.str();
}

}  // namespace

// A PLY whose faces come before its vertices, standing in, holds its triangles' corners only
// until the vertices are read, then folds them as a PLY of vertices first does: nothing held
// under budget 0, and the scene and errors are a full load's at every budget (an index past
// the vertices among them, found once they are read).
TEST(SceneBudget, PlyFacesFirstFoldedOnceVerticesRead) {
  const fs::path dir = mesh_folder();
  write_faces_first_ply(dir / "k.ply", 29);
  write_faces_first_ply(dir / "l.ply", 30);
  const std::string meshes = "mesh file b.ply\nmesh file k.ply\nmesh file k.ply translate 0 0 5\n";
  const std::string full = load(dir, meshes, kNever);
  CHECK(full.find(" mesh 24 30 ") != std::string::npos);
  check_every_budget(dir, meshes, full);
  std::vector<std::size_t> held;
  CHECK_EQ(load(dir, meshes, kAlways, nullptr, &held), full);
  CHECK_EQ(held, (std::vector<std::size_t>{0, 0, 0}));
  for (const std::string bad : {"bogus", "mesh file k.ply scale 4e29", "mesh file l.ply"}) {
    TEST_CONTEXT(bad);
    check_refused_every_budget(dir, meshes + bad + "\n");
  }
  fs::remove_all(dir);
}

// A binary STL of two triangles, one of them of zero area, in `path`.
void write_binary_stl(const fs::path& path) {
  std::string bytes(80, ' ');
  const auto u32 = [&](std::uint32_t v) {
    for (int k = 0; k < 4; ++k) bytes += static_cast<char>((v >> (8 * k)) & 0xff);
  };
  const auto f32 = [&](float f) {
    std::uint32_t v = 0;
    std::memcpy(&v, &f, sizeof v);
    u32(v);
  };
  u32(2);
  const float corners[2][9] = {{0, 0, 0, 2, 0, 0, 0, 2, -1}, {0, 0, 0, 1, 1, 1, 2, 2, 2}};
  for (const auto& triangle : corners) {
    for (int k = 0; k < 3; ++k) f32(0);  // the facet normal
    for (const float c : triangle) f32(c);
    bytes += std::string(2, '\0');  // the attribute byte count
  }
  std::ofstream(path, std::ios::binary) << bytes;
}

// A mesh that stands in holds none of its triangles once it is past the budget: each is folded
// into its counts, bounds and materials as it comes. A flat OBJ, PLY and binary STL have their
// room counted first, so the first triangle finds the budget passed, and so does an ASCII
// STL's under budget 0: none held, and so a smooth OBJ's, whose room counts its triangles only
// (welding may merge its positions), and a smooth PLY's, asked before its data by its header's
// triangles alone. A smooth STL's guess counts no position, so with nothing kept it passes
// budget 0 only at its second triangle: one held. The scene comes back as a full load gives
// it, at every budget.
TEST(SceneBudget, StandInsHoldAtMostOneTriangle) {
  const fs::path dir = mesh_folder();
  write_binary_stl(dir / "e.stl");
  const std::string seconds[] = {
      "mesh file a.obj material shiny",
      "mesh file a.obj smooth on",
      "mesh file b.ply",
      "mesh file b.ply smooth on",
      "mesh file c.stl",
      "mesh file c.stl smooth on",
      "mesh file e.stl",
      "mesh file e.stl smooth on",
  };
  for (const std::string& second : seconds) {
    TEST_CONTEXT(second);
    const std::string scene = "material shiny\nmesh file b.ply\n" + second + "\n" + second +
                              " translate 0 0 5\nsphere center 0 0 0 radius 1\n";
    const std::string full = load(dir, scene, kNever);
    CHECK(!full.starts_with("error "));
    std::vector<std::size_t> held;
    CHECK_EQ(load(dir, scene, kAlways, nullptr, &held), full);
    // The first PLY stands in too (lines follow it), so nothing is kept.
    const bool one = second.ends_with("smooth on") && second.find(".stl") != std::string::npos;
    const std::size_t n = one ? 1 : 0;
    CHECK_EQ(held, (std::vector<std::size_t>{0, n, n}));
    check_every_budget(dir, scene, full);
  }
  // Refused after them, with the plain load's message (their bounds scaled past the range).
  const std::string refused = "mesh file b.ply\nmesh file e.stl\nmesh file c.stl scale 4e29\n";
  const std::string full = load(dir, refused, kNever);
  CHECK(full.starts_with("error "));
  std::vector<std::size_t> held;
  CHECK_EQ(load(dir, refused, kAlways, nullptr, &held), full);
  CHECK_EQ(held, (std::vector<std::size_t>{0, 0}));
  fs::remove_all(dir);
}

// A binary STL of a `w` by `h` grid in z = 0, two triangles a cell, in `path`: each corner
// repeated by every triangle that has it, and written as -0.0 in every other triangle, so
// that `smooth on` welds its 6wh positions to (w + 1)(h + 1).
void write_grid_stl(const fs::path& path, int w, int h) {
  std::string bytes(80, ' ');
  const auto u32 = [&](std::uint32_t v) {
    for (int k = 0; k < 4; ++k) bytes += static_cast<char>((v >> (8 * k)) & 0xff);
  };
  const auto f32 = [&](float f) {
    std::uint32_t v = 0;
    std::memcpy(&v, &f, sizeof v);
    u32(v);
  };
  u32(static_cast<std::uint32_t>(2 * w * h));
  int written = 0;
  const auto triangle = [&](const int(&c)[6]) {
    const float zero = written++ % 2 == 0 ? 0.0f : -0.0f;
    for (int k = 0; k < 3; ++k) f32(0);  // the facet normal
    for (int k = 0; k < 3; ++k) {
      f32(c[2 * k] == 0 ? zero : static_cast<float>(c[2 * k]));
      f32(c[2 * k + 1] == 0 ? zero : static_cast<float>(c[2 * k + 1]));
      f32(zero);
    }
    bytes += std::string(2, '\0');  // the attribute byte count
  };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      triangle({x, y, x + 1, y, x + 1, y + 1});
      triangle({x, y, x + 1, y + 1, x, y + 1});
    }
  }
  std::ofstream(path, std::ios::binary) << bytes;
}

// A smooth stand-in counts the positions welding leaves (-0.0 and 0.0 alike, repeats once),
// as the full load does: a 300-triangle grid, and one of 8192 whose positions are welded in
// blocks while it is read.
TEST(SceneBudget, SmoothStandInsCountWeldedVertices) {
  const fs::path dir = mesh_folder();
  write_grid_stl(dir / "g.stl", 15, 10);
  write_grid_stl(dir / "h.stl", 64, 64);
  for (const std::string name : {"g.stl", "h.stl"}) {
    TEST_CONTEXT(name);
    const std::string line = "mesh file " + name + " smooth on";
    const std::string scene = "mesh file b.ply\n" + line + "\n" + line + " translate 0 0 5\n";
    const std::string full = load(dir, scene, kNever);
    CHECK(full.find(name == "g.stl" ? "mesh 300 176 " : "mesh 8192 4225 ") != std::string::npos);
    std::vector<std::size_t> held;
    CHECK_EQ(load(dir, scene, kAlways, nullptr, &held), full);
    CHECK_EQ(held, (std::vector<std::size_t>{0, 1, 1}));  // as in StandInsHoldAtMostOneTriangle
    check_every_budget(dir, scene, full);
  }
  fs::remove_all(dir);
}

// A smooth mesh stands in only where the plain load, which asks once it has welded the whole
// mesh, would let it: the fold's early guess counts none of its positions. The 300-triangle
// grid welded predicts less than its 900 positions read: kept from budget 46050, where the
// fold once stood it in (kept from 72100) and read it a second time.
TEST(SceneBudget, SmoothStandInsAsThePlainLoad) {
  const fs::path dir = mesh_folder();
  write_grid_stl(dir / "g.stl", 15, 10);
  const std::string scene = "mesh file b.ply\nmesh file g.stl smooth on\n";
  const std::string full = load(dir, scene, kNever);
  for (const std::uint64_t budget : {46000, 46050, 60000, 72050}) {
    TEST_CONTEXT("budget " << budget);
    int stores = 0;
    CHECK_EQ(load(dir, scene, budget, &stores), full);
    CHECK_EQ(stores, budget < 46050 ? 3 : 2);  // b.ply, g.stl (and g.stl again when it stood in)
  }
  fs::remove_all(dir);
}

// The grid of write_grid_stl as ASCII STL, its zeros "-0" in every other triangle.
void write_grid_ascii_stl(const fs::path& path, int w, int h) {
  std::ostringstream stl;
  stl << "solid grid\n";
  int written = 0;
  const auto triangle = [&](const int(&c)[6]) {
    const std::string zero = written++ % 2 == 0 ? "0" : "-0";
    const auto coordinate = [&](int v) { return v == 0 ? zero : std::to_string(v); };
    stl << "facet normal 0 0 1\nouter loop\n";
    for (int k = 0; k < 3; ++k) {
      stl << "vertex " << coordinate(c[2 * k]) << ' ' << coordinate(c[2 * k + 1]) << ' ' << zero
          << '\n';
    }
    stl << "endloop\nendfacet\n";
  };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      triangle({x, y, x + 1, y, x + 1, y + 1});
      triangle({x, y, x + 1, y + 1, x, y + 1});
    }
  }
  stl << "endsolid grid\n";
  std::ofstream(path) << stl.str();
}

// A smooth STL's guess counts its triangles alone, while it holds three corners of each: it is
// asked at each eighth between powers of two (256, 288, ..., 512, 576), so that it holds at most
// 9/8 of the triangles whose guess passes the budget, not twice as many. Under a budget just
// below the guess of an ask's triangles, it stands in there; at that guess, at the next ask
// (past 576 there is none in its 600 triangles: held whole, the plain load stands it in). An
// ASCII one's triangles, about to grow from 256 and 512 to twice that room, are asked also
// with the room they would keep (37972 and 75860 bytes): under those, it stands in there. The
// scene is the full load's at each budget.
TEST(SceneBudget, SmoothStlAskedAtEighths) {
  const fs::path dir = mesh_folder();
  write_grid_stl(dir / "g.stl", 20, 15);
  write_grid_ascii_stl(dir / "a.stl", 20, 15);
  const std::uint64_t per = rt::Mesh::predicted_bytes_at_least(1);
  constexpr std::uint64_t grown_256 = 37972, grown_512 = 75860;
  CHECK_EQ(rt::Mesh::predicted_bytes_at_least(257) + 255 * sizeof(rt::MeshTriangle), grown_256);
  CHECK_EQ(rt::Mesh::predicted_bytes_at_least(513) + 511 * sizeof(rt::MeshTriangle), grown_512);
  struct Case {
    std::uint64_t budget;
    std::size_t binary;  // triangles held
    std::size_t ascii;
  };
  const Case cases[] = {
      {per * 256 - 1, 256, 256}, {per * 256, 288, 256},     {per * 288 - 1, 288, 256},
      {per * 288, 320, 256},     {per * 320 - 1, 320, 256}, {per * 320, 352, 256},
      {grown_256 - 1, 352, 256}, {grown_256, 352, 352},     {per * 352 - 1, 352, 352},
      {per * 352, 384, 384},     {per * 384 - 1, 384, 384}, {per * 384, 416, 416},
      {per * 416, 448, 448},     {per * 448, 480, 480},     {per * 480 - 1, 480, 480},
      {per * 480, 512, 512},     {per * 512 - 1, 512, 512}, {per * 512, 576, 512},
      {per * 576 - 1, 576, 512}, {per * 576, 600, 512},
  };
  for (const std::string name : {"g.stl", "a.stl"}) {
    const std::string scene =
        "mesh file " + name + " smooth on\nsphere center 0 0 0 radius 1\n";
    const std::string full = load(dir, scene, kNever);
    CHECK(full.find("mesh 600 336 ") != std::string::npos);
    for (const Case& c : cases) {
      TEST_CONTEXT(name << " budget " << c.budget);
      std::vector<std::size_t> held;
      CHECK_EQ(load(dir, scene, c.budget, nullptr, &held), full);
      CHECK_EQ(held, (std::vector<std::size_t>{name == "g.stl" ? c.binary : c.ascii}));
    }
  }
  fs::remove_all(dir);
}

// A smooth STL that begins to fold part way gives its distinct count (DistinctCount) the
// corners it held welded first, each once: under a budget just below the guess of 256
// triangles, the 15 by 10 grid folds with 257 read, whose 771 corners are 154 positions, and
// its last 43 triangles add 129 corners: 283 in all, under the 618 that the count's room
// (half the budget) holds before it writes a run to its file. Given the 771 corners, it
// would write one.
TEST(SceneBudget, SmoothStlWeldsHeldCornersBeforeCounting) {
  const fs::path dir = mesh_folder();
  write_grid_stl(dir / "g.stl", 15, 10);
  write_grid_ascii_stl(dir / "a.stl", 15, 10);
  const std::uint64_t budget = rt::Mesh::predicted_bytes_at_least(256) - 1;
  for (const std::string name : {"g.stl", "a.stl"}) {
    TEST_CONTEXT(name);
    const std::string scene =
        "mesh file " + name + " smooth on\nsphere center 0 0 0 radius 1\n";
    const std::string full = load(dir, scene, kNever);
    CHECK(full.find("mesh 300 176 ") != std::string::npos);
    std::size_t filed = 0;
    std::size_t runs = 0;
    const rt::ReadTuning tuning(rt::kReadChunkBytes, rt::kHoldMemoryBytes, std::nullopt,
                                rt::PositionSpill{5, 3, 2, &filed, 1, &runs});
    std::vector<std::size_t> held;
    CHECK_EQ(load(dir, scene, budget, nullptr, &held), full);
    CHECK_EQ(held, (std::vector<std::size_t>{256}));
    CHECK_EQ(runs, std::size_t{0});
  }
  fs::remove_all(dir);
}

// An OBJ of a 15 by 10 grid whose cells come one after another, each its four corners (as
// -0.0 in every other cell) then its two faces, in `path`: its prediction grows as it is read.
void write_cells_obj(const fs::path& path) {
  std::ostringstream obj;
  int cell = 0;
  for (int y = 0; y < 10; ++y) {
    for (int x = 0; x < 15; ++x, ++cell) {
      const char* zero = cell % 2 == 0 ? "0" : "-0";
      for (const auto& [dx, dy] : {std::pair{0, 0}, {1, 0}, {1, 1}, {0, 1}}) {
        obj << "v " << x + dx << ' ' << y + dy << ' ' << zero << '\n';
      }
      const int v = 4 * cell + 1;
      obj << "f " << v << ' ' << v + 1 << ' ' << v + 2 << "\nf " << v << ' ' << v + 2 << ' '
          << v + 3 << '\n';
    }
  }
  std::ofstream(path) << obj.str();
}

// A mesh that passes the budget part way through (12000, the smooth one), after its triangles
// have doubled several times while held, folds those and the rest, flat or smooth (welding its
// repeated corners), and comes back as the full load gives it.
TEST(SceneBudget, StandInSwitchingPartWay) {
  const fs::path dir = mesh_folder();
  write_cells_obj(dir / "w.obj");
  for (const std::string line : {"mesh file w.obj", "mesh file w.obj smooth on"}) {
    TEST_CONTEXT(line);
    const std::string scene = "mesh file b.ply\n" + line + "\n" + line + " translate 0 0 5\n";
    const std::string full = load(dir, scene, kNever);
    CHECK(full.find(line.ends_with("on") ? "mesh 300 176 " : "mesh 300 600 ") != std::string::npos);
    std::vector<std::size_t> held;
    CHECK_EQ(load(dir, scene, 12000, nullptr, &held), full);
    // Its room is counted before the first triangle, which finds the budget passed: flat,
    // every position and triangle; smooth, its 300 triangles alone (welding may merge its
    // positions), which pass it too.
    CHECK_EQ(held, (std::vector<std::size_t>{0, 0}));
  }
  fs::remove_all(dir);
}

// A PLY whose faces make more triangles than its header lets a storing pass make unvalidated
// gives up, is validated and stored again: a stand-in folding it starts again with that
// storing pass, so it counts each triangle once. Under budget 3000 the header's 60 vertices
// leave room for 48 triangles; its 31 faces make 30 (folded before it gives up) + 58.
TEST(SceneBudget, StandInOfAPlyThatGaveUp) {
  const fs::path dir = mesh_folder();
  std::ostringstream ply;
  ply << "ply\nformat ascii 1.0\nelement vertex 60\nproperty float x\nproperty float y\n"
         "property float z\nelement face 31\nproperty list uchar int vertex_indices\n"
         "end_header\n";
  for (int k = 0; k < 60; ++k) ply << std::cos(k * 0.1) << ' ' << std::sin(k * 0.1) << " 0\n";
  for (int k = 1; k <= 30; ++k) ply << "3 0 " << k << ' ' << k + 1 << '\n';
  ply << "60";
  for (int k = 0; k < 60; ++k) ply << ' ' << k;
  ply << '\n';
  std::ofstream(dir / "g.ply") << ply.str();
  const std::string scene = "mesh file b.ply\nmesh file g.ply\nsphere center 0 0 0 radius 1\n";
  const std::string full = load(dir, scene, kNever);
  CHECK(full.find("mesh 88 60") != std::string::npos);
  std::vector<std::size_t> held;
  int stores = 0;
  CHECK_EQ(load(dir, scene, kSmall, &stores, &held), full);
  // Stored until it passes the budget, then folded (in each storing pass), never held whole.
  REQUIRE(held.size() == 1);
  CHECK(held[0] < 30);
  CHECK_EQ(stores, 4);  // b.ply; g.ply given up, stored after its validation; g.ply again
  check_every_budget(dir, scene, full);
  fs::remove_all(dir);
}

// A smooth stand-in counts its distinct positions in sorted runs that wait in a temporary file
// (DistinctCount), here of 1 to 7 positions, and a smooth OBJ keeps only the positions its
// faces name (HeldPositions, here in a file past 5): the scene, accepted or refused after
// them, is the full load's at every budget, also where no temporary file can be made. A
// smooth PLY stands in from the first under budget 0 and counts the positions it holds.
TEST(SceneBudget, SmoothStandInsCountDistinctPositionsInRuns) {
  const fs::path dir = mesh_folder();
  write_binary_stl(dir / "e.stl");
  write_grid_stl(dir / "g.stl", 15, 10);
  write_cells_obj(dir / "w.obj");
  const std::string lines[] = {
      "mesh file w.obj smooth on", "mesh file a.obj smooth on", "mesh file g.stl smooth on",
      "mesh file c.stl smooth on", "mesh file e.stl smooth on", "mesh file b.ply smooth on",
  };
  const auto load_without_file = [&dir](const std::string& scene, std::uint64_t budget) {
    rt::MeshReading reading;
    reading.store_budget_bytes = budget;
    reading.no_temporary_file = true;
    std::vector<rt::ParseError> warnings;
    const auto parsed =
        rt::parse_scene(scene, (dir / "s.scene").string(), &warnings, {}, reading);
    if (const auto* e = std::get_if<rt::ParseError>(&parsed)) return "error " + e->to_string();
    std::string out = dump(std::get<rt::Scene>(parsed));
    for (const rt::ParseError& w : warnings) out += "warning " + w.to_string() + "\n";
    return out;
  };
  for (const std::string& line : lines) {
    for (const std::string last : {"sphere center 0 0 0 radius 1", "bogus"}) {
      TEST_CONTEXT(line << " then " << last);
      const std::string scene =
          "mesh file b.ply\n" + line + "\n" + line + " translate 0 0 5\n" + last + "\n";
      const std::string full = load(dir, scene, kNever);
      CHECK_EQ(full.starts_with("error "), last == "bogus");
      for (std::size_t run = 1; run <= 7; ++run) {
        TEST_CONTEXT("runs of " << run);
        std::size_t filed = 0;
        std::size_t runs = 0;
        const rt::ReadTuning tuning(rt::kReadChunkBytes, rt::kHoldMemoryBytes, std::nullopt,
                                    rt::PositionSpill{5, 3, 2, &filed, run, &runs});
        check_every_budget(dir, scene, full);
        // c.stl's 6 corners are 4 positions, e.stl's 5 (welded before they are counted, as
        // the fold begins with both triangles read), b.ply has 4: a longer run never fills.
        const bool c = line.find("c.stl") != std::string::npos;
        const bool e = line.find("e.stl") != std::string::npos;
        const bool ply = line.find(".ply") != std::string::npos;
        CHECK_EQ(runs > 0, ply || c ? run <= 4 : run <= 5 || !e);
        CHECK_EQ(filed > 0, line.find(".obj") != std::string::npos);
        for (const std::uint64_t budget : kBudgets) {
          TEST_CONTEXT("no temporary file, budget " << budget);
          runs = 0;
          filed = 0;
          CHECK_EQ(load_without_file(scene, budget), full);
          CHECK_EQ(runs, std::size_t{0});
          CHECK_EQ(filed, std::size_t{0});
        }
      }
    }
  }
  fs::remove_all(dir);
}

// A smooth stand-in whose distinct count cannot be read back from its temporary file (the
// first read, or one in the middle of the merge, fails) refuses the scene on the mesh's file
// word with the system's reason: never a scene with a wrong vertex count.
TEST(SceneBudget, SmoothStandInRefusedWhenItsCountIsNotReadBack) {
  const fs::path dir = mesh_folder();
  write_grid_stl(dir / "g.stl", 15, 10);
  write_cells_obj(dir / "w.obj");
  const std::string reason = std::make_error_code(std::errc::io_error).message();
  for (const std::string name : {"g.stl", "w.obj", "b.ply"}) {
    for (const std::size_t reads : {0, 1, 3}) {
      TEST_CONTEXT(name << " reads " << reads);
      const std::string scene = "mesh file b.ply\nmesh file " + name + " smooth on\n";
      const std::string full = load(dir, scene, kNever);
      CHECK(!full.starts_with("error "));
      std::size_t runs = 0;
      const rt::ReadTuning tuning(rt::kReadChunkBytes, rt::kHoldMemoryBytes, std::nullopt,
                                  rt::PositionSpill{5, 3, 2, nullptr, 1, &runs, reads});
      CHECK_EQ(load(dir, scene, kAlways),
               "error " + (dir / "s.scene").string() + ":2:11: error: mesh: cannot read back the " +
                   "positions of mesh file '" + (dir / name).string() +
                   "' from a temporary file: " + reason);
      CHECK(runs > reads);
      // Kept whole, its count is never read back.
      CHECK_EQ(load(dir, scene, kNever), full);
    }
  }
  fs::remove_all(dir);
}

// A smooth OBJ of many positions and one face stands in as a flat one would, by the positions
// it reads: it never holds them all to weld them (once, the plain load held 10M such positions
// of a refused scene, 1.28 GB). The scene is the full load's at every budget.
TEST(SceneBudget, SmoothObjOfManyPositionsStandsIn) {
  const fs::path dir = mesh_folder();
  std::string obj;
  for (int k = 0; k < 300; ++k) {
    obj += "v " + std::to_string(k) + " 0 " + std::to_string(k % 7) + "\n";
  }
  obj += "f 1 2 3\n";
  std::ofstream(dir / "many.obj") << obj;
  for (const std::string last : {"sphere center 0 0 0 radius 1", "bogus"}) {
    TEST_CONTEXT(last);
    const std::string scene = "mesh file b.ply\nmesh file many.obj smooth on\n" + last + "\n";
    const std::string full = load(dir, scene, kNever);
    std::vector<std::size_t> held;
    CHECK_EQ(load(dir, scene, kSmall, nullptr, &held), full);
    CHECK_EQ(held, (std::vector<std::size_t>{0}));
    check_every_budget(dir, scene, full);
  }
  fs::remove_all(dir);
}

// A pipe's kept bytes lost after its mesh stood in, as if the disk filled part way
// (MeshReading::record_bytes). An ASCII STL from a pipe is not held whole first (its count
// bytes are text); read in small chunks after a first mesh that takes most of the budget, it
// stands in at one of its first triangles, while its storing pass still reads the live pipe,
// before its last bytes come. The scene is refused at the pipe line's `file` value with the reason,
// and the pipe's mesh is not read again. Kept to its last byte, it is the regular file's scene.
TEST(SceneBudget, PipeMeshRecordLostAfterItStoodIn) {
  const fs::path dir = mesh_folder();
  const auto write_strip = [&dir](const std::string& name, int facets) {
    std::ostringstream stl;
    stl << "solid strip\n";
    for (int k = 0; k < facets; ++k) {
      stl << "facet normal 0 0 1\nouter loop\nvertex " << k << " 0 0\nvertex " << k + 1
          << " 0 0\nvertex " << k << " 1 0\nendloop\nendfacet\n";
    }
    stl << "endsolid strip\n";
    std::ofstream(dir / name, std::ios::binary) << stl.str();
  };
  write_strip("e.stl", 2000);
  {
    // A binary STL of 25 triangles, kept: most of a budget of 5,000 bytes, with its tree.
    std::string f(80, ' ');
    const std::uint32_t count = 25;
    f.append(reinterpret_cast<const char*>(&count), 4);
    for (std::uint32_t k = 0; k < count; ++k) {
      const float x = static_cast<float>(k);
      const float facet[12] = {0, 0, 1, x, 0, 0, x + 1, 0, 0, x, 1, 0};
      f.append(reinterpret_cast<const char*>(facet), sizeof facet);
      f.append(2, '\0');
    }
    std::ofstream(dir / "f.stl", std::ios::binary) << f;
  }
  const std::uint64_t size = fs::file_size(dir / "e.stl");
  const std::string scene = "mesh file f.stl\nmesh file PIPE\nsphere center 0 0 0 radius 1\n";
  const std::string full = load_regular(dir, scene, "e.stl", kNever);
  CHECK(!full.starts_with("error "));
  constexpr std::uint64_t kBudget = 5000;
  const rt::ReadTuning tuning(64, 1024);
  for (const std::uint64_t kept : {size / 2, size - 1}) {
    TEST_CONTEXT("kept " << kept);
    Piping piping;
    piping.record_bytes = kept;
    CHECK_EQ(load_piped(dir, scene, "e.stl", kBudget, piping),
             "error " + (dir / "s.scene").string() + ":2:11: error: cannot read mesh file '" +
                 (dir / "e.stl").string() +
                 "': cannot keep the pipe in a temporary file: No space left on device");
    // The pipe's mesh alone stood in, and its bytes were asked for once the scene was
    // accepted: the lost record refused the scene then.
    CHECK_EQ(piping.held.size(), std::size_t{1});
    CHECK(std::find(piping.files.begin(), piping.files.end(), "q_e.stl, again") !=
          piping.files.end());
  }
  Piping whole;
  whole.record_bytes = size;
  CHECK_EQ(load_piped(dir, scene, "e.stl", kBudget, whole), full);
  CHECK_EQ(whole.held.size(), std::size_t{1});
  fs::remove_all(dir);
}

// A pipe's kept bytes lost before its mesh is asked to stand in (MeshReading::record_bytes
// past a few bytes: the disk full at once): the mesh must stand in but cannot be read again,
// so its reading stops at once, well before the pipe's end, and the line is refused at its
// `file` value. Under a budget it fits, it is kept whole as the regular file's scene.
TEST(SceneBudget, PipeMeshRecordLostBeforeItStoodInIsRefusedAtOnce) {
  const fs::path dir = mesh_folder();
  {
    std::ostringstream stl;
    stl << "solid strip\n";
    for (int k = 0; k < 2000; ++k) {
      stl << "facet normal 0 0 1\nouter loop\nvertex " << k << " 0 0\nvertex " << k + 1
          << " 0 0\nvertex " << k << " 1 0\nendloop\nendfacet\n";
    }
    stl << "endsolid strip\n";
    std::ofstream(dir / "e.stl", std::ios::binary) << stl.str();
  }
  {
    // A binary STL of 25 triangles, kept: most of a budget of 5,000 bytes, with its tree.
    std::string f(80, ' ');
    const std::uint32_t count = 25;
    f.append(reinterpret_cast<const char*>(&count), 4);
    for (std::uint32_t k = 0; k < count; ++k) {
      const float x = static_cast<float>(k);
      const float facet[12] = {0, 0, 1, x, 0, 0, x + 1, 0, 0, x, 1, 0};
      f.append(reinterpret_cast<const char*>(facet), sizeof facet);
      f.append(2, '\0');
    }
    std::ofstream(dir / "f.stl", std::ios::binary) << f;
  }
  const std::uint64_t size = fs::file_size(dir / "e.stl");
  const std::string scene = "mesh file f.stl\nmesh file PIPE\nsphere center 0 0 0 radius 1\n";
  const std::string full = load_regular(dir, scene, "e.stl", kNever);
  CHECK(!full.starts_with("error "));
  const rt::ReadTuning tuning(64, 1024);
  Piping piping;
  piping.record_bytes = 10;
  CHECK_EQ(load_piped(dir, scene, "e.stl", 5000, piping),
           refused_pipe_error(dir, "e.stl", "No space left on device"));
  CHECK(piping.pipe_read > 0);
  CHECK(piping.pipe_read < size / 4);
  CHECK(piping.held.empty());  // f.stl kept, the pipe's mesh refused
  CHECK(std::none_of(piping.files.begin(), piping.files.end(),
                     [](const std::string& f) { return f.ends_with(", again"); }));
  Piping kept;
  kept.record_bytes = 10;
  CHECK_EQ(load_piped(dir, scene, "e.stl", kNever, kept), full);
  CHECK_EQ(kept.pipe_read, size);
  fs::remove_all(dir);
}
