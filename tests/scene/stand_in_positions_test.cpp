// Tests of a mesh that stands in keeping only the positions its faces name (ReadLimits::
// stands_in, obj_loader.cpp): the scene it gives, accepted or refused, is the one a full load
// gives, and the positions no face names are never held; those it keeps past a threshold wait
// in a temporary file (HeldPositions), read back the same to the bit.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <system_error>
#include <variant>
#include <vector>

#include "geometry/mesh.h"
#include "harness/test.h"
#include "scene/held_positions.h"
#include "scene/obj_loader.h"
#include "scene/parser.h"
#include "scene/source_file.h"
#include "stand_in_load.h"

namespace {

namespace fs = std::filesystem;

fs::path folder() {
  const fs::path dir = fs::temp_directory_path() / "rayterm_stand_in_positions";
  fs::create_directories(dir);
  return dir;
}

// An OBJ of `n` positions on a line, of which the faces name a few: by positive and negative
// indices, through a `\`-continued line, one face degenerate (its corners on one line), and a
// second material. Positions no face names lie far out, so that a bound made of them shows.
std::string sparse_obj(int n) {
  std::string obj;
  for (int k = 0; k < n; ++k) obj += "v " + std::to_string(k) + " " + std::to_string(k % 7) + " 0\n";
  obj += "v 1e6 1e6 1e6\n";  // named by no face
  obj += "vn 0 0 1\n";
  obj += "f 1//1 5//1 9//1\n";
  obj += "f -2 -5 \\\n -9\n";  // the 2nd, 5th and 9th from the last defined
  obj += "usemtl other\nf 3 4 10 \\\n 11\n";
  obj += "f 1 2 3\n";  // (0,0,0) (1,1,0) (2,2,0): zero area
  for (int k = 0; k < n; ++k) obj += "v 5e5 " + std::to_string(k) + " 7\n";  // after the faces
  return obj;
}

using stand_in_test::load;

}  // namespace

// Kept (no budget) or standing in (every mesh after the first), the scene and its warnings
// are the same, and so is the first error of a scene refused after the mesh or inside it.
TEST(StandInPositions, SameSceneAndErrorsAsHeld) {
  const fs::path dir = folder();
  std::ofstream(dir / "first.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  std::ofstream(dir / "sparse.obj") << sparse_obj(300);
  // A face naming a vertex defined only later, and one naming a vertex 0 past the end.
  std::ofstream(dir / "forward.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\nv 1 1 1\n";
  std::ofstream(dir / "negative.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -3\nf -1 -2 -4\n";
  const std::string head = "material other color 1 0 0\nmesh file first.obj\n";
  const std::string scenes[] = {
      head + "mesh file sparse.obj\nmesh file sparse.obj smooth off\n",
      head + "mesh file sparse.obj\nbogus\n",
      head + "mesh file forward.obj\n",
      head + "mesh file negative.obj\n",
  };
  for (const std::string& scene : scenes) {
    const std::string held = load(dir, scene, UINT64_MAX);
    CHECK_EQ(load(dir, scene, 0), held);
  }
  // Every position counts, named or not; the bounds are the faces' only.
  CHECK(load(dir, scenes[0], 0).find("mesh 5 601 ") != std::string::npos);
  CHECK(load(dir, scenes[0], 0).find("1000000") == std::string::npos);
}

// A reader told that its mesh stands in keeps the positions faces name, in order, and says
// how many it let go; the triangles it sinks index the kept ones.
TEST(StandInPositions, UnnamedPositionsAreNotHeld) {
  const fs::path dir = folder();
  const std::string path = (dir / "sparse.obj").string();
  std::ofstream(path) << sparse_obj(1000);
  rt::ReadLimits limits;
  std::vector<rt::Point3> corners;
  limits.triangle_sink = [&corners](rt::MeshData& mesh, const rt::MeshTriangle& t) {
    for (int k = 0; k < 3; ++k) corners.push_back(mesh.positions[t.v[k]]);
  };
  std::uint64_t asked = 0;
  limits.stands_in = [&asked](std::uint64_t bytes) {
    asked = bytes;
    return true;
  };
  std::size_t left_out = 0;
  limits.positions_left_out = [&left_out](std::size_t n) { left_out += n; };
  auto opened = rt::SourceStream::open(path, "mesh file", limits);
  REQUIRE(std::holds_alternative<rt::SourceStream>(opened));
  const auto model = rt::load_obj(std::get<rt::SourceStream>(opened), path);
  REQUIRE(std::holds_alternative<rt::ObjModel>(model));
  const rt::MeshData& mesh = std::get<rt::ObjModel>(model).mesh;
  // Named: 1 2 3 4 5 9 10 11 and, from the end of the first 1001, 992 996 999.
  CHECK_EQ(mesh.positions.size(), std::size_t{11});
  CHECK_EQ(left_out, std::size_t{2001 - 11});
  CHECK(mesh.normals.empty());
  CHECK(asked >= std::uint64_t{2001} * sizeof(rt::Point3));
  // The same triangles, corner by corner, as a reader that holds every position sinks them.
  limits.stands_in = nullptr;
  std::vector<rt::Point3> held;
  limits.triangle_sink = [&held](rt::MeshData& all, const rt::MeshTriangle& t) {
    for (int k = 0; k < 3; ++k) held.push_back(all.positions[t.v[k]]);
  };
  auto again = rt::SourceStream::open(path, "mesh file", limits);
  REQUIRE(std::holds_alternative<rt::SourceStream>(again));
  const auto whole = rt::load_obj(std::get<rt::SourceStream>(again), path);
  REQUIRE(std::holds_alternative<rt::ObjModel>(whole));
  CHECK_EQ(std::get<rt::ObjModel>(whole).mesh.positions.size(), std::size_t{2001});
  const std::vector<rt::Point3>& expected = held;
  CHECK_EQ(expected.size(), std::size_t{15});
  REQUIRE(corners.size() == expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) CHECK(corners[i] == expected[i]);
}

namespace {

// Positions whose bits a round trip through a file could lose if it went by value: -0.0, a
// NaN with a payload, a subnormal, the largest coordinates, and plain ones.
rt::Point3 tricky_position(std::size_t i) {
  double nan_payload = 0.0;
  const std::uint64_t bits = 0x7ff8000000000000u | i;
  std::memcpy(&nan_payload, &bits, sizeof bits);
  switch (i % 5) {
    case 0: return {-0.0, static_cast<double>(i), 0.5};
    case 1: return {nan_payload, -1e30, 4.9e-324};
    case 2: return {1e30, -static_cast<double>(i), -0.0};
    case 3: return {0.1 * static_cast<double>(i), 2.2250738585072014e-308, 7.0};
    default: return {static_cast<double>(i), 1.0 / 3.0, -2.5};
  }
}

bool same_bits(const rt::Point3& a, const rt::Point3& b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// Every held position equals what was pushed, to the bit, read in the order of `order`.
void check_held(const rt::HeldPositions& held, const std::vector<std::size_t>& order) {
  for (const std::size_t i : order) {
    TEST_CONTEXT("position " << i);
    CHECK(same_bits(held[i], tricky_position(i)));
  }
  CHECK(!held.error());
}

}  // namespace

// Past the memory threshold the positions go to the temporary file a page at a time and come
// back the same, read forwards, backwards or in a shuffled order through a cache of two pages
// (each page read again after it was evicted); pushing goes on after reading.
TEST(HeldPositions, SameBitsFromMemoryFileAndTail) {
  std::size_t filed = 0;
  rt::HeldPositions held;
  CHECK(!held.active());
  held.reset(rt::PositionSpill{3, 4, 2, &filed}, true);
  CHECK(held.active());
  for (std::size_t i = 0; i < 102; ++i) held.push_back(tricky_position(i));
  CHECK_EQ(held.size(), std::size_t{102});
  CHECK_EQ(held.in_file(), std::size_t{96});  // 3 in memory, 24 pages of 4, 3 in the tail
  CHECK_EQ(filed, std::size_t{96});
  std::vector<std::size_t> order(held.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  check_held(held, order);
  check_held(held, {order.rbegin(), order.rend()});
  std::mt19937 shuffle(15);
  std::shuffle(order.begin(), order.end(), shuffle);
  check_held(held, order);
  for (std::size_t i = 102; i < 150; ++i) held.push_back(tricky_position(i));
  CHECK_EQ(held.in_file(), std::size_t{144});
  order.resize(150);
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = 149 - i;
  check_held(held, order);
  // Reset, it is empty and held anew.
  held.reset(rt::PositionSpill{0, 1, 1, nullptr}, true);
  CHECK_EQ(held.size(), std::size_t{0});
  held.push_back(tricky_position(4));
  CHECK_EQ(held.in_file(), std::size_t{1});
  CHECK(same_bits(held[0], tricky_position(4)));
}

// Where no temporary file may be made (ReadLimits::no_temporary_file), all stay in memory.
TEST(HeldPositions, NoTemporaryFileHoldsAllInMemory) {
  std::size_t filed = 0;
  rt::HeldPositions held;
  held.reset(rt::PositionSpill{2, 2, 1, &filed}, false);
  for (std::size_t i = 0; i < 40; ++i) held.push_back(tricky_position(i));
  CHECK_EQ(held.in_file(), std::size_t{0});
  CHECK_EQ(filed, std::size_t{0});
  std::vector<std::size_t> order(40);
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = 39 - i;
  check_held(held, order);
}

// An OBJ of 205 positions, all but the 199th named, by faces of 3 to 6 corners, one concave.
std::string dense_obj() {
  std::string dense;
  for (int k = 0; k < 200; ++k) {
    dense += "v " + std::to_string(k % 10) + " " + std::to_string(k / 10) + " " +
             std::to_string(k % 3) + "\n";
  }
  for (int k = 1; k + 2 <= 200; k += 3) {
    dense += "f " + std::to_string(k) + " " + std::to_string(k + 1) + " " +
             std::to_string(k + 2) + "\n";
  }
  dense += "v 0 0 9\nv 4 0 9\nv 4 4 9\nv 2 1 9\nv 0 4 9\nf -5 -4 -3 -2 -1\nf 1 50 100 150 200 7\n";
  return dense;
}

// A mesh standing in whose kept positions pass a (tiny) threshold folds them from the
// temporary file: the scene, its warnings and its first error are the full load's at every
// budget, and the file did hold positions.
TEST(StandInPositions, PositionsPastTheThresholdFoldedFromAFile) {
  const fs::path dir = folder();
  std::ofstream(dir / "first.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  std::ofstream(dir / "sparse.obj") << sparse_obj(300);
  const std::string dense = dense_obj();
  std::ofstream(dir / "dense.obj") << dense;
  std::ofstream(dir / "bad.obj") << dense << "f 1 2 999\n";
  const std::string head = "material other color 1 0 0\nmesh file first.obj\n";
  const std::string scenes[] = {
      head + "mesh file sparse.obj\nmesh file dense.obj smooth off\n",
      head + "mesh file dense.obj\nbogus\n",
      head + "mesh file dense.obj scale 4e29\n",
      head + "mesh file bad.obj\n",
      "mesh file dense.obj\nsphere center 0 0 0 radius 1 material nowhere\n",
  };
  for (const std::string& scene : scenes) {
    TEST_CONTEXT(scene);
    const std::string full = load(dir, scene, UINT64_MAX);
    const std::uint64_t budgets[] = {0, 3000, rt::kStoreBudgetBytes};
    for (const std::uint64_t budget : budgets) {
      TEST_CONTEXT("budget " << budget);
      std::size_t filed = 0;
      const rt::ReadTuning tuning(rt::kReadChunkBytes, rt::kHoldMemoryBytes, std::nullopt,
                                  rt::PositionSpill{5, 3, 2, &filed});
      CHECK_EQ(load(dir, scene, budget), full);
      // bad.obj is refused by its validating pass: nothing is stored, nothing filed.
      if (budget == 0) CHECK_EQ(filed > 0, scene.find("bad.obj") == std::string::npos);
    }
  }
}

// The positions a mesh standing in keeps in memory are as many as the store budget has left
// beside the meshes kept before it (24 bytes each), but never fewer than the least; only the
// rest go to the file, in whole pages. A mesh kept before leaves less room.
TEST(StandInPositions, MemoryFollowsTheBudgetLeft) {
  const fs::path dir = folder();
  std::ofstream(dir / "first.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  std::ofstream(dir / "dense.obj") << dense_obj();
  const auto filed_at = [&dir](const std::string& scene, std::uint64_t budget) {
    std::size_t filed = 0;
    const rt::ReadTuning tuning(rt::kReadChunkBytes, rt::kHoldMemoryBytes, std::nullopt,
                                rt::PositionSpill{5, 3, 2, &filed});
    CHECK_EQ(load(dir, scene, budget), load(dir, scene, UINT64_MAX));
    return filed;
  };
  const std::string alone = "mesh file dense.obj\nbogus\n";
  const struct {
    std::uint64_t budget;
    std::size_t filed;
  } cases[] = {
      {0, 198},                       // 5 of the 204 in memory (the least), 199 after: 66 pages
      {2400, 102},                    // 100 in memory, 104 after: 34 pages and 2 in the tail
      {2400 + 23, 102},               // not a whole position more
      {4800, 3},                      // 200 in memory, 4 after: 1 page and 1 in the tail
      {204 * sizeof(rt::Point3), 0},  // all in memory
  };
  for (const auto& c : cases) {
    TEST_CONTEXT("budget " << c.budget);
    CHECK_EQ(filed_at(alone, c.budget), c.filed);
  }
  const std::string after_first = "mesh file first.obj\nmesh file dense.obj\nbogus\n";
  CHECK(filed_at(after_first, 4800) > filed_at(alone, 4800));
}

// A mesh standing in whose held positions cannot be read back from their temporary file (the
// first page read, or a later one, fails as a lost disk would) is refused at its `file` word
// with the system's reason, and its reading stops at once: the last bytes reported read are
// well short of the file's end (before, it folded zeros to the end and said so there).
TEST(StandInPositions, FailedReadBackStopsTheReading) {
  const fs::path dir = folder();
  std::ofstream(dir / "first.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  // 3000 triangles, each a new position and two taken from far back, so that the fold reads
  // pages of the file all along.
  std::string obj;
  for (int k = 1; k <= 3000; ++k) {
    obj += "v " + std::to_string(k % 17) + " " + std::to_string(k / 17) + " " +
           std::to_string(k % 5) + "\n";
    if (k >= 3) {
      obj += "f " + std::to_string(1 + (k * 7919) % (k - 1)) + " " +
             std::to_string(1 + (k * 104729) % (k - 1)) + " " + std::to_string(k) + "\n";
    }
  }
  std::ofstream(dir / "many.obj") << obj;
  const std::string scene = "mesh file first.obj\nmesh file many.obj\n";
  const std::string reason = std::make_error_code(std::errc::io_error).message();
  for (const std::size_t reads : {0, 1, 40}) {
    TEST_CONTEXT("reads " << reads);
    std::size_t filed = 0;
    const rt::ReadTuning tuning(256, rt::kHoldMemoryBytes, std::nullopt,
                                rt::PositionSpill{5, 3, 2, &filed, 1, nullptr, SIZE_MAX, reads});
    std::uint64_t last_done = 0;
    const rt::ProgressFor progress = [&last_done](const std::string& path) -> rt::ReadProgress {
      if (path.find("many.obj") == std::string::npos) return {};
      return [&last_done](std::uint64_t done, std::uint64_t) { last_done = done; };
    };
    rt::MeshReading reading;
    reading.store_budget_bytes = 0;
    std::vector<rt::ParseError> warnings;
    const auto parsed =
        rt::parse_scene(scene, (dir / "s.scene").string(), &warnings, progress, reading);
    REQUIRE(std::holds_alternative<rt::ParseError>(parsed));
    CHECK_EQ(std::get<rt::ParseError>(parsed).to_string(),
             (dir / "s.scene").string() + ":2:11: error: mesh: cannot read back the positions " +
                 "of mesh file '" + (dir / "many.obj").string() +
                 "' from a temporary file: " + reason);
    CHECK(filed > 0);
    CHECK(last_done > 0);
    CHECK(last_done < obj.size() / 2);
  }
}
