// Tests of a PLY mesh that stands in (ply_loader.cpp, stand_in_pass): its storing pass keeps
// the positions alone, in the stand-in's HeldPositions (past a threshold in a temporary file),
// never its normals and colours, and folds every triangle from the first. The scene it gives,
// accepted or refused, is a full load's at every budget, whatever the format, the order of
// the elements, the chunks it is read in, or whether the pass gives up.
#include <fcntl.h>
#include <unistd.h>

#include <bit>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "fifo_feed.h"
#include "stand_in_load.h"
#include "geometry/mesh.h"
#include "harness/test.h"
#include "scene/held_positions.h"
#include "scene/parser.h"
#include "scene/ply_loader.h"
#include "scene/source_file.h"

namespace {

namespace fs = std::filesystem;

fs::path folder() {
  const fs::path dir = fs::temp_directory_path() / "rayterm_ply_stand_in";
  fs::create_directories(dir);
  return dir;
}

enum class Order { VerticesFirst, FacesFirst };
enum class Format { Ascii, Little, Big };

// A PLY of `n` vertices on a 10-wide grid, each with a normal and a colour (vertex 100 and
// on at the places of vertex 0 and on, with 0.0 for -0.0, so that welding leaves 100 of
// 120), faces of 3 to 6 corners over them (each polygon a fan, one degenerate triangle among them),
// an element before, between and after them that is skipped, and a second vertex element (not
// read): in `format`, its faces before or after its vertices. `last` is the index the last face
// names (n - 1 in range, n out of it).
std::string grid_ply(int n, Format format, Order order, int last) {
  const bool ascii = format == Format::Ascii;
  std::string bytes;
  const auto raw = [&](const void* p, std::size_t size) {
    const char* c = static_cast<const char*>(p);
    const bool swap = (format == Format::Big) == (std::endian::native == std::endian::little);
    for (std::size_t i = 0; i < size; ++i) bytes += c[swap ? size - 1 - i : i];
  };
  const auto f32 = [&](float v) {
    if (ascii) {
      std::ostringstream s;
      s.precision(9);
      s << v << ' ';
      bytes += s.str();
    } else {
      raw(&v, sizeof v);
    }
  };
  const auto u8 = [&](int v) {
    if (ascii) {
      bytes += std::to_string(v) + ' ';
    } else {
      bytes += static_cast<char>(v);
    }
  };
  const auto i32 = [&](std::int32_t v) {
    if (ascii) {
      bytes += std::to_string(v) + ' ';
    } else {
      raw(&v, sizeof v);
    }
  };
  const auto end_record = [&] {
    if (ascii) bytes.back() = '\n';
  };
  std::vector<std::vector<int>> faces;
  for (int k = 0; k + 11 < n; k += 3) {
    const int size = 3 + k % 4;
    std::vector<int> face = {k, k + 1, k + 11, k + 10};
    if (size == 3) face.pop_back();
    if (size >= 5) face.insert(face.begin() + 2, k + 2);
    if (size == 6) face.insert(face.begin() + 3, k + 12);
    faces.push_back(face);
  }
  faces.push_back({0, 1, 2});  // (0,0) (1,0) (2,0): zero area
  faces.push_back({3, 13, last});
  std::string header = "ply\nformat ";
  header += ascii                      ? "ascii"
            : format == Format::Little ? "binary_little_endian"
                                       : "binary_big_endian";
  header += " 1.0\ncomment a grid\nelement extra 2\nproperty uchar a\n";
  const std::string vertex_header =
      "element vertex " + std::to_string(n) +
      "\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\n"
      "property float ny\nproperty float nz\nproperty uchar red\nproperty uchar green\n"
      "property uchar blue\n";
  const std::string face_header =
      "element face " + std::to_string(faces.size()) + "\nproperty list uchar int vertex_indices\n";
  const std::string between = "element between 1\nproperty list uchar float values\n";
  header += order == Order::VerticesFirst ? vertex_header + between + face_header
                                          : face_header + between + vertex_header;
  header += "element vertex 2\nproperty float x\nproperty float y\nproperty float z\n";
  bytes = header + "end_header\n";
  for (int k = 0; k < 2; ++k) {
    u8(k);
    end_record();
  }
  const auto write_vertices = [&] {
    for (int k = 0; k < n; ++k) {
      const int at = k < 100 ? k : k - 100;
      f32(static_cast<float>(at % 10));
      f32(static_cast<float>(at / 10) * 0.5f);
      f32(at % 3 == 0 ? (k == at ? -0.0f : 0.0f) : static_cast<float>(at % 7) * 0.25f);
      f32(0);
      f32(0);
      f32(1);
      u8(k % 256);
      u8(7);
      u8(200);
      end_record();
    }
  };
  const auto write_faces = [&] {
    for (const std::vector<int>& face : faces) {
      u8(static_cast<int>(face.size()));
      for (const int v : face) i32(v);
      end_record();
    }
  };
  const auto write_between = [&] {
    u8(2);
    f32(1.5f);
    f32(-2);
    end_record();
  };
  if (order == Order::VerticesFirst) {
    write_vertices();
    write_between();
    write_faces();
  } else {
    write_faces();
    write_between();
    write_vertices();
  }
  for (int k = 0; k < 2; ++k) {
    f32(9e9f);
    f32(9e9f);
    f32(9e9f);
    end_record();
  }
  return bytes;
}

using stand_in_test::load;

// The PLY files the scenes name, each format in both orders, good and refused at its last
// face; their names.
std::vector<std::string> write_plys(const fs::path& dir, int n) {
  std::ofstream(dir / "first.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  std::vector<std::string> names;
  const struct {
    const char* name;
    Format format;
    Order order;
  } kinds[] = {
      {"a", Format::Ascii, Order::VerticesFirst},  {"af", Format::Ascii, Order::FacesFirst},
      {"l", Format::Little, Order::VerticesFirst}, {"lf", Format::Little, Order::FacesFirst},
      {"b", Format::Big, Order::VerticesFirst},    {"bf", Format::Big, Order::FacesFirst}};
  for (const auto& k : kinds) {
    std::ofstream(dir / (std::string(k.name) + ".ply"), std::ios::binary)
        << grid_ply(n, k.format, k.order, n - 1);
    std::ofstream(dir / (std::string(k.name) + "_bad.ply"), std::ios::binary)
        << grid_ply(n, k.format, k.order, n);
    names.push_back(k.name);
  }
  return names;
}

// The scenes of one PLY `name`: kept or standing in, flat or smooth (its distinct positions
// counted), accepted, and refused after it, by its bounds and inside it.
std::vector<std::string> scenes_of(const std::string& name) {
  const std::string head = "material other color 1 0 0\nmesh file first.obj\n";
  const std::string ply = "mesh file " + name + ".ply";
  return {
      head + ply + "\n" + ply + " smooth off translate 0 0 5\n",
      head + ply + "\nbogus\n",
      head + ply + " smooth on\n" + ply + " smooth on translate 0 0 5\n",
      head + ply + " smooth on\nbogus\n",
      head + ply + " scale 4e29\n",
      head + "mesh file " + name + "_bad.ply\n",
      ply + "\nsphere center 0 0 0 radius 1 material nowhere\n",
  };
}

}  // namespace

// A PLY standing in, its positions past a tiny threshold in the temporary file (and a smooth
// one's distinct count in runs of 7 in its own), gives a full load's scene, warnings and first
// error at every budget, in every format and order, read in chunks of 4 MiB (the file in
// memory at once) and of 61 bytes (records across chunk borders, read value by value there);
// under budget 0 every good one filed positions, and every good smooth one runs.
TEST(PlyStandIn, SameSceneAtEveryBudgetThroughTheFile) {
  const fs::path dir = folder();
  for (const std::string& name : write_plys(dir, 120)) {
    for (const std::string& scene : scenes_of(name)) {
      TEST_CONTEXT(scene);
      const std::string full = load(dir, scene, UINT64_MAX);
      for (const std::size_t chunk : {rt::kReadChunkBytes, std::size_t{61}}) {
        for (const std::uint64_t budget :
             {std::uint64_t{0}, std::uint64_t{3000}, std::uint64_t{9000}, rt::kStoreBudgetBytes}) {
          TEST_CONTEXT("chunk " << chunk << " budget " << budget);
          std::size_t filed = 0;
          std::size_t runs = 0;
          const rt::ReadTuning tuning(chunk, rt::kHoldMemoryBytes, std::nullopt,
                                      rt::PositionSpill{5, 3, 2, &filed, 7, &runs});
          CHECK_EQ(load(dir, scene, budget), full);
          if (budget == 0 && scene.find("_bad") == std::string::npos) {
            CHECK(filed > 0);
            CHECK_EQ(runs > 0, scene.find("smooth on") != std::string::npos);
          }
        }
      }
    }
  }
  CHECK(load(dir, scenes_of("l")[0], 0).find("mesh 93 120 ") != std::string::npos);
  CHECK(load(dir, scenes_of("l")[2], 0).find("mesh 93 100 ") != std::string::npos);
  fs::remove_all(dir);
}

// The same from a pipe: its bytes kept as they are read (a storing pass teed), standing in
// with its positions in the temporary file (smooth, its distinct count's runs in their own),
// in chunks of 61 bytes and 64 bytes of memory.
TEST(PlyStandIn, PipeSameSceneAtEveryBudget) {
  const fs::path dir = folder();
  for (const std::string& name : write_plys(dir, 120)) {
    for (const std::string shading : {"", " smooth on"}) {
      TEST_CONTEXT(name << shading);
      std::ifstream in(dir / (name + ".ply"), std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(in)),
                              std::istreambuf_iterator<char>());
      const std::string scene = "mesh file first.obj\nmesh file " + name + ".ply" + shading + "\n";
      const std::string full = load(dir, scene, UINT64_MAX);
      for (const std::uint64_t budget : {std::uint64_t{0}, std::uint64_t{9000}}) {
        TEST_CONTEXT("budget " << budget);
        const fs::path fifo = dir / ("q_" + name + ".ply");
        REQUIRE(rt_test::make_fifo(fifo.string()));
        const pid_t pid = rt_test::feed_fifo(fifo.string(), bytes);
        std::size_t filed = 0;
        std::size_t runs = 0;
        std::string piped;
        {
          const rt::ReadTuning tuning(61, 64, std::nullopt,
                                      rt::PositionSpill{5, 3, 2, &filed, 7, &runs});
          ::alarm(30);  // a second open of the FIFO would wait for ever
          piped = load(dir, "mesh file first.obj\nmesh file q_" + name + ".ply" + shading + "\n",
                       budget);
          ::alarm(0);
        }
        const int unblock = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
        if (unblock >= 0) ::close(unblock);
        rt_test::wait_for(pid);
        fs::remove(fifo);
        CHECK_EQ(piped, full);
        if (budget == 0) {
          CHECK(filed > 0);
          CHECK_EQ(runs > 0, !shading.empty());
        }
      }
    }
  }
  fs::remove_all(dir);
}

// A pipe's held positions leave out of their room what the pipe keeps of its bytes in memory
// (rt::pipe_memory_bytes: 64 + 64 bytes here), so that the two together take no more than a
// regular file's positions: under budgets whose room holds part of the positions, the pipe
// files those 128 bytes of positions (5 of 24 bytes) more than the file, flat or smooth (its
// room halved for both).
TEST(PlyStandIn, PipePositionsLeaveOutItsBytesInMemory) {
  const fs::path dir = folder();
  write_plys(dir, 120);
  std::ifstream in(dir / "l.ply", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const std::string shading : {"", " smooth on"}) {
    for (const std::uint64_t budget : {std::uint64_t{1500}, std::uint64_t{2500}}) {
      TEST_CONTEXT("budget " << budget << shading);
      std::size_t file_filed = 0;
      std::size_t pipe_filed = 0;
      const std::string full =
          load(dir, "mesh file first.obj\nmesh file l.ply" + shading + "\n", UINT64_MAX);
      {
        const rt::ReadTuning tuning(61, 64, std::nullopt, rt::PositionSpill{5, 3, 2, &file_filed});
        CHECK_EQ(load(dir, "mesh file first.obj\nmesh file l.ply" + shading + "\n", budget), full);
      }
      const fs::path fifo = dir / "q_l.ply";
      REQUIRE(rt_test::make_fifo(fifo.string()));
      const pid_t pid = rt_test::feed_fifo(fifo.string(), bytes);
      std::string piped;
      {
        const rt::ReadTuning tuning(61, 64, std::nullopt, rt::PositionSpill{5, 3, 2, &pipe_filed});
        ::alarm(30);  // a second open of the FIFO would wait for ever
        piped = load(dir, "mesh file first.obj\nmesh file q_l.ply" + shading + "\n", budget);
        ::alarm(0);
      }
      const int unblock = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
      if (unblock >= 0) ::close(unblock);
      rt_test::wait_for(pid);
      fs::remove(fifo);
      CHECK_EQ(piped, full);
      CHECK(file_filed > 0);
      const std::size_t more = shading.empty() ? 128 / 24 : 64 / 24;
      CHECK(pipe_filed >= file_filed + more);
      CHECK(pipe_filed <= file_filed + more + 1);
    }
  }
  fs::remove_all(dir);
}

namespace {

// What a reader told that its mesh stands in does with `path`, under `budget`: the mesh it
// returns, the corners of the triangles it sinks (read from the held positions), and how it
// was asked.
struct StandInRead {
  std::variant<rt::MeshData, rt::ParseError> mesh = rt::MeshData{};
  std::vector<rt::Point3> corners;
  std::vector<std::uint64_t> asked;  // the bytes stands_in was asked with, in order
  std::vector<bool> held_at_store;   // whether positions were held as each storing pass began
  std::size_t held = 0;              // positions held at the end
  std::size_t filed = 0;
};

StandInRead read_standing_in(const std::string& path, std::uint64_t budget, bool stand_in,
                             std::size_t chunk) {
  StandInRead r;
  rt::HeldPositions held;
  rt::ReadLimits limits;
  limits.chunk_bytes = chunk;
  limits.max_line_bytes = rt::kMaxLineBytes;
  limits.lines_later = true;
  limits.store_budget_bytes = budget;
  limits.held_positions = &held;
  limits.position_spill = rt::PositionSpill{5, 3, 2, &r.filed};
  limits.on_store = [&] {
    r.held_at_store.push_back(held.size() > 0);
    r.corners.clear();
  };
  limits.triangle_sink = [&](rt::MeshData& mesh, const rt::MeshTriangle& t) {
    for (int k = 0; k < 3; ++k) {
      r.corners.push_back(held.active() ? held[t.v[k]] : mesh.positions[t.v[k]]);
    }
  };
  limits.stands_in = [&r, stand_in](std::uint64_t bytes) {
    r.asked.push_back(bytes);
    return stand_in;
  };
  auto opened = rt::SourceStream::open(path, "mesh file", limits);
  if (auto* e = std::get_if<rt::ParseError>(&opened)) {
    r.mesh = *e;
    return r;
  }
  r.mesh = rt::load_ply(std::get<rt::SourceStream>(opened), path);
  r.held = held.size();
  return r;
}

}  // namespace

// A reader told that its PLY stands in keeps every position in the HeldPositions it is given
// (the ones past the threshold in its file), none in the mesh, and no normal or colour; it
// sinks the triangles a reader that keeps them all sinks, corner by corner. It was asked with
// no more than what the mesh a plain load stores is predicted to take.
TEST(PlyStandIn, PositionsHeldOutsideTheMesh) {
  const fs::path dir = folder();
  write_plys(dir, 120);
  for (const std::string name : {"a", "af", "l", "lf", "b", "bf"}) {
    for (const std::size_t chunk : {rt::kReadChunkBytes, std::size_t{61}}) {
      TEST_CONTEXT(name << " chunk " << chunk);
      const std::string path = (dir / (name + ".ply")).string();
      const StandInRead plain = read_standing_in(path, rt::kStoreBudgetBytes, false, chunk);
      const StandInRead standing = read_standing_in(path, rt::kStoreBudgetBytes, true, chunk);
      REQUIRE(std::holds_alternative<rt::MeshData>(plain.mesh));
      REQUIRE(std::holds_alternative<rt::MeshData>(standing.mesh));
      const rt::MeshData& kept = std::get<rt::MeshData>(plain.mesh);
      const rt::MeshData& stood = std::get<rt::MeshData>(standing.mesh);
      CHECK_EQ(kept.positions.size(), std::size_t{120});
      CHECK_EQ(kept.normals.size(), std::size_t{120});
      CHECK_EQ(kept.colors.size(), std::size_t{120});
      CHECK_EQ(plain.held, std::size_t{0});
      CHECK_EQ(plain.filed, std::size_t{0});
      CHECK(stood.positions.empty());
      CHECK(stood.normals.empty());
      CHECK(stood.colors.empty());
      CHECK(stood.triangles.empty());
      CHECK_EQ(standing.held, std::size_t{120});
      CHECK(standing.filed > 0);
      CHECK_EQ(standing.corners.size(), std::size_t{3 * 93});
      REQUIRE(standing.corners.size() == plain.corners.size());
      for (std::size_t i = 0; i < plain.corners.size(); ++i) {
        CHECK(std::memcmp(&standing.corners[i], &plain.corners[i], sizeof(rt::Point3)) == 0);
      }
      REQUIRE(standing.asked.size() == 1);
      rt::MeshData whole = kept;
      whole.triangles.resize(93);
      CHECK(standing.asked[0] <= rt::Mesh::predicted_bytes(whole, rt::MeshShading::Auto));
      CHECK(standing.asked[0] >= std::uint64_t{120} * 3 * sizeof(rt::Vec3));
    }
  }
  fs::remove_all(dir);
}

// A storing pass that gives up (its polygons make more triangles than the budget lets it
// store unvalidated) lets its held positions go before the file is validated; the storing
// pass after the validation asks again and holds them all from the first.
TEST(PlyStandIn, PassThatGivesUpLetsItsPositionsGo) {
  const fs::path dir = folder();
  write_plys(dir, 120);
  // 120 vertices of 72 bytes and room for 40 triangles: the faces' count fits, their
  // triangles do not.
  const std::uint64_t budget = 120 * 72 + 40 * sizeof(rt::MeshTriangle);
  for (const std::string name : {"a", "lf", "b"}) {
    for (const std::size_t chunk : {rt::kReadChunkBytes, std::size_t{61}}) {
      TEST_CONTEXT(name << " chunk " << chunk);
      const std::string path = (dir / (name + ".ply")).string();
      const StandInRead standing = read_standing_in(path, budget, true, chunk);
      REQUIRE(std::holds_alternative<rt::MeshData>(standing.mesh));
      CHECK_EQ(standing.asked.size(), std::size_t{2});
      CHECK_EQ(standing.held_at_store, (std::vector<bool>{false, false}));
      CHECK_EQ(standing.held, std::size_t{120});
      CHECK_EQ(standing.corners.size(), std::size_t{3 * 93});
      const StandInRead plain = read_standing_in(path, budget, false, chunk);
      REQUIRE(standing.corners.size() == plain.corners.size());
      for (std::size_t i = 0; i < plain.corners.size(); ++i) {
        CHECK(std::memcmp(&standing.corners[i], &plain.corners[i], sizeof(rt::Point3)) == 0);
      }
    }
  }
  fs::remove_all(dir);
}
