// Tests of the STL and PLY readers (stl_loader, ply_loader) and of telling formats apart
// (mesh_file): hand-written files of each form, binary ones built here in both byte orders,
// the "solid" header trap, polygons, optional parts left out, and a table of malformed
// files with their exact messages and locations.
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <variant>
#include <vector>

#include "fifo_feed.h"
#include "harness/test.h"
#include "model_bytes.h"
#include "scene/mesh_file.h"
#include "scene/ply_loader.h"
#include "scene/source_file.h"
#include "scene/stl_loader.h"
#include "store_budget.h"

namespace {

using model_bytes::put;
using rt::FileFormat;
using rt::MeshData;
using rt::ParseError;

const std::vector<model_bytes::Tri> kTwo = {
    {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}},
    {{{1, 0, 0}, {1, 1, 0}, {0, 1, 0}}},
};

MeshData ok(const std::variant<MeshData, ParseError>& result) {
  if (const auto* e = std::get_if<ParseError>(&result)) {
    test::report_failure(__FILE__, __LINE__, "unexpected error: " + e->to_string());
    throw test::RequireFailed{};
  }
  return std::get<MeshData>(result);
}

std::string error_of(const std::variant<MeshData, ParseError>& result) {
  if (const auto* e = std::get_if<ParseError>(&result)) return e->to_string();
  return "(no error)";
}

}  // namespace

// ---- STL --------------------------------------------------------------------------------

TEST(Stl, AsciiNameWithSpacesIsThePart) {
  const MeshData m = ok(rt::parse_stl(model_bytes::ascii_stl("my part 2", kTwo), "a.stl"));
  CHECK_EQ(m.triangles.size(), std::size_t{2});
  CHECK_EQ(m.positions.size(), std::size_t{6});
  REQUIRE(m.part_names.size() == 2);
  CHECK_EQ(m.part_names[1], std::string("my part 2"));
  CHECK_EQ(m.triangles[1].part, 1u);
  CHECK_EQ(m.positions[4].y, 1.0);
}

TEST(Stl, AsciiSeveralSolidsAnyCaseNoLastEndsolid) {
  const std::string text =
      "SOLID a\nFACET NORMAL 0 0 1 OUTER LOOP VERTEX 0 0 0 VERTEX 1 0 0 VERTEX 0 1 0\n"
      "ENDLOOP ENDFACET\nENDSOLID a\r\nsolid b\nfacet normal 0 0 1\nouter loop\n"
      "vertex 0 0 1\nvertex 1 0 1\nvertex 0 1 1\nendloop\nendfacet\n";
  const MeshData m = ok(rt::parse_stl(text, "a.stl"));
  REQUIRE(m.triangles.size() == 2);
  CHECK_EQ(m.part_names.size(), std::size_t{3});
  CHECK_EQ(m.triangles[1].part, 2u);
}

TEST(Stl, BinaryWhoseHeaderBeginsWithSolid) {
  const std::string bytes = model_bytes::binary_stl("solid trap: exported by a CAD tool", kTwo);
  CHECK(rt::is_binary_stl(bytes));
  const MeshData m = ok(rt::parse_stl(bytes, "b.stl"));
  REQUIRE(m.triangles.size() == 2);
  CHECK_EQ(m.positions[5].y, 1.0);
  CHECK_EQ(m.part_names.size(), std::size_t{1});
  CHECK(rt::format_from_content(bytes) == FileFormat::Stl);
}

TEST(Stl, BinaryEmpty) {
  const MeshData m = ok(rt::parse_stl(model_bytes::binary_stl("", {}), "b.stl"));
  CHECK(m.triangles.empty());
}

// ---- PLY --------------------------------------------------------------------------------

namespace {

// A unit square as a quad and a pentagon fan, with the vertex properties in a shuffled
// order and types, colours, an extra element and an extra face property.
std::string ply_header(const std::string& format, bool faces_first) {
  const std::string vertex =
      "element vertex 5\nproperty uchar red\nproperty double z\nproperty float32 x\n"
      "property int16 y\nproperty float nx\nproperty float ny\nproperty float nz\n";
  const std::string face =
      "element face 2\nproperty int flags\n"
      "property list uint8 int32 vertex_indices\n";
  const std::string extra = "element edge 1\nproperty list ushort uint junk\nproperty float w\n";
  return "ply\nformat " + format + " 1.0\ncomment by hand\n" +
         (faces_first ? face + extra + vertex : vertex + extra + face) + "end_header\n";
}

constexpr double kXyz[5][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 2, 0}};

std::string ply_ascii(bool faces_first) {
  std::string vertex, face = "7 4 0 1 2 3\n8 3 0 2 4\n", extra = "2 1 2 0.5\n";
  for (const auto& p : kXyz) {
    vertex += "255 " + std::to_string(p[2]) + " " + std::to_string(p[0]) + " " +
              std::to_string(static_cast<int>(p[1])) + " 0 0 1\n";
  }
  return ply_header("ascii", faces_first) +
         (faces_first ? face + extra + vertex : vertex + extra + face);
}

std::string ply_binary(bool big, bool faces_first) {
  std::string vertex, face, extra;
  for (const auto& p : kXyz) {
    put(vertex, std::uint8_t{255}, big);
    put(vertex, p[2], big);
    put(vertex, static_cast<float>(p[0]), big);
    put(vertex, static_cast<std::int16_t>(p[1]), big);
    for (float n : {0.0f, 0.0f, 1.0f}) put(vertex, n, big);
  }
  put(face, std::int32_t{7}, big);
  put(face, std::uint8_t{4}, big);
  for (std::int32_t i : {0, 1, 2, 3}) put(face, i, big);
  put(face, std::int32_t{8}, big);
  put(face, std::uint8_t{3}, big);
  for (std::int32_t i : {0, 2, 4}) put(face, i, big);
  put(extra, std::uint16_t{2}, big);
  put(extra, std::uint32_t{1}, big);
  put(extra, std::uint32_t{2}, big);
  put(extra, 0.5f, big);
  const std::string format = big ? "binary_big_endian" : "binary_little_endian";
  return ply_header(format, faces_first) +
         (faces_first ? face + extra + vertex : vertex + extra + face);
}

void check_square_and_fan(const MeshData& m) {
  REQUIRE(m.positions.size() == 5);
  for (int i = 0; i < 5; ++i) {
    TEST_CONTEXT("vertex " << i);
    CHECK_EQ(m.positions[i].x, kXyz[i][0]);
    CHECK_EQ(m.positions[i].y, kXyz[i][1]);
  }
  REQUIRE(m.triangles.size() == 3);  // the quad as 2, the triangle as 1
  CHECK(m.triangles[0].v == (std::array<std::uint32_t, 3>{0, 1, 2}));
  CHECK(m.triangles[1].v == (std::array<std::uint32_t, 3>{0, 2, 3}));
  CHECK(m.triangles[2].v == (std::array<std::uint32_t, 3>{0, 2, 4}));
  REQUIRE(m.normals.size() == 5);
  CHECK_EQ(m.normals[3].z, 1.0);
  CHECK(m.triangles[2].n == m.triangles[2].v);
}

}  // namespace

TEST(Ply, EveryFormatAndOrder) {
  for (const bool faces_first : {false, true}) {
    TEST_CONTEXT("faces first: " << faces_first);
    check_square_and_fan(ok(rt::parse_ply(ply_ascii(faces_first), "a.ply")));
    check_square_and_fan(ok(rt::parse_ply(ply_binary(false, faces_first), "le.ply")));
    check_square_and_fan(ok(rt::parse_ply(ply_binary(true, faces_first), "be.ply")));
  }
}

// Repeats in a header follow the convention of rply and tinyply, which look elements and
// properties up by name: the first `vertex` and `face` elements are the mesh, a later one of
// either name is read past unused, and of two properties of one name the first is used. Both
// repeats here would be refused if read: 9e9 is beyond the coordinate cap, index 7 out of range.
TEST(Ply, RepeatedElementsAndPropertiesTheFirstCounts) {
  const std::string header =
      "element vertex 3\nproperty float x\nproperty float y\nproperty float x\n"
      "property float z\nelement vertex 1\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  // Each vertex: x, y, then a second x (9e9), then z.
  const float records[3][4] = {{0, 0, 9e9f, 0}, {1, 0, 9e9f, 0}, {0, 1, 9e9f, 0}};
  const std::string ascii = "ply\nformat ascii 1.0\n" + header +
                            "0 0 9e9 0\n1 0 9e9 0\n0 1 9e9 0\n9e9 9e9 9e9\n3 0 1 2\n3 0 1 7\n";
  std::string binary = "ply\nformat binary_little_endian 1.0\n" + header;
  for (const auto& v : records) {
    for (const float c : v) put(binary, c, false);
  }
  for (int k = 0; k < 3; ++k) put(binary, 9e9f, false);
  for (const std::int32_t last : {2, 7}) {
    put(binary, std::uint8_t{3}, false);
    for (const std::int32_t i : {0, 1, last}) put(binary, i, false);
  }
  for (const std::string& text : {ascii, binary}) {
    const MeshData m = ok(rt::parse_ply(text, "r.ply"));
    REQUIRE(m.positions.size() == 3);
    CHECK_EQ(m.positions[1].x, 1.0);
    CHECK_EQ(m.positions[2].y, 1.0);
    CHECK_EQ(m.triangles.size(), std::size_t{1});
    CHECK(m.triangles[0].v == (std::array<std::uint32_t, 3>{0, 1, 2}));
    // Read as a file, validated first or not, the same.
    CHECK_EQ(store_budget::load_bytes("r.ply", text, store_budget::kAlways),
             store_budget::load_bytes("r.ply", text, store_budget::kNever));
  }
}

TEST(Ply, NoNormalsAndCrlfHeader) {
  const std::string text =
      "ply\r\nformat ascii 1.0\r\nelement vertex 3\r\nproperty float x\r\nproperty float y\r\n"
      "property float z\r\nelement face 1\r\nproperty list uchar uint vertex_index\r\n"
      "end_header\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n3 0 1 2\r\n";
  const MeshData m = ok(rt::parse_ply(text, "a.ply"));
  CHECK_EQ(m.triangles.size(), std::size_t{1});
  CHECK(m.normals.empty());
  CHECK_EQ(m.triangles[0].n[0], rt::kNoNormal);
  CHECK(rt::format_from_content(text) == FileFormat::Ply);
}

TEST(Ply, EveryTypeName) {
  const char* names[] = {"char",  "uchar",  "short",   "ushort", "int",   "uint",
                         "float", "double", "int8",    "uint8",  "int16", "uint16",
                         "int32", "uint32", "float32", "float64"};
  for (const char* type : names) {
    TEST_CONTEXT("type " << type);
    // A list's length is a whole number: the float types count with uchar.
    const std::string count =
        std::string(type).starts_with("float") || std::string(type) == "double" ? "uchar" : type;
    const std::string text = std::string("ply\nformat ascii 1.0\nelement vertex 3\n") +
                             "property " + type + " x\nproperty " + type + " y\nproperty " + type +
                             " z\nelement face 1\nproperty list " + count + " " + type +
                             " vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    CHECK_EQ(ok(rt::parse_ply(text, "t.ply")).triangles.size(), std::size_t{1});
  }
}

namespace {

// A triangle with a vertex colour per corner, channels named `names` and typed `type`, in
// `format`: the corners' colours are (1, 0.2, 0), (0, 1, 0.6) and (0.4, 0, 1), written as
// uchar 255, 51, 0, ... or as the float fractions. An alpha and a float `quality` around the
// channels are skipped.
std::string colored_ply(const std::string& format, const std::string& type,
                        const std::string (&names)[3]) {
  constexpr int kBytes[3][3] = {{255, 51, 0}, {0, 255, 153}, {102, 0, 255}};
  const bool is_float = type == "float" || type == "double";
  std::string out = "ply\nformat " + format + " 1.0\nelement vertex 3\nproperty float x\n" +
                    "property float y\nproperty float z\nproperty float quality\n";
  for (const std::string& n : names) out += "property " + type + " " + n + "\n";
  out +=
      "property uchar alpha\nelement face 1\nproperty list uchar int vertex_indices\n"
      "end_header\n";
  const bool big = format == "binary_big_endian";
  for (int v = 0; v < 3; ++v) {
    const float xyz[3] = {v == 1 ? 3.0f : 0.0f, v == 2 ? 3.0f : 0.0f, 0.0f};
    if (format == "ascii") {
      for (float c : xyz) out += std::to_string(c) + " ";
      out += "0.5 ";
      for (int c : kBytes[v])
        out += (is_float ? std::to_string(c / 255.0) : std::to_string(c)) + " ";
      out += "128\n";
      continue;
    }
    for (float c : xyz) put(out, c, big);
    put(out, 0.5f, big);
    for (int c : kBytes[v]) {
      if (type == "float") put(out, static_cast<float>(c / 255.0), big);
      if (type == "double") put(out, c / 255.0, big);
      if (type == "uchar") put(out, static_cast<std::uint8_t>(c), big);
    }
    put(out, std::uint8_t{128}, big);
  }
  if (format == "ascii") return out + "3 0 1 2\n";
  put(out, std::uint8_t{3}, big);
  for (std::int32_t i : {0, 1, 2}) put(out, i, big);
  return out;
}

}  // namespace

TEST(Ply, VertexColoursInEveryFormatAndType) {
  const rt::Color expected[3] = {{1, 0.2, 0}, {0, 1, 0.6}, {0.4, 0, 1}};
  const std::string names[][3] = {
      {"red", "green", "blue"}, {"r", "g", "b"}, {"diffuse_red", "diffuse_green", "diffuse_blue"}};
  for (const char* format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    for (const char* type : {"uchar", "float", "double"}) {
      for (const auto& n : names) {
        TEST_CONTEXT(format << ", " << type << ", " << n[0]);
        const MeshData m = ok(rt::parse_ply(colored_ply(format, type, n), "c.ply"));
        REQUIRE(m.colors.size() == 3);
        for (int v = 0; v < 3; ++v) {
          for (int c = 0; c < 3; ++c) CHECK_NEAR(m.colors[v][c], expected[v][c], 1e-7);
        }
      }
    }
  }
}

// Only some of the channels, or channels of different namings, are no colour at all.
TEST(Ply, IncompleteColourIsNoColour) {
  const std::string partial[][3] = {{"red", "green", "alpha2"}, {"red", "g", "b"}};
  for (const auto& n : partial) {
    TEST_CONTEXT(n[0] << " " << n[1] << " " << n[2]);
    const MeshData m = ok(rt::parse_ply(colored_ply("ascii", "uchar", n), "c.ply"));
    CHECK(m.colors.empty());
    CHECK_EQ(m.triangles.size(), std::size_t{1});
  }
  // The square and fan of EveryFormatAndOrder has a `red` alone.
  CHECK(ok(rt::parse_ply(ply_ascii(false), "a.ply")).colors.empty());
}

// 16-bit channels count of 65535; negative and non-finite floats count as 0.
TEST(Ply, ColourRanges) {
  const std::string text =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nproperty ushort red\nproperty float green\nproperty int blue\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0 65535 -0.5 510\n1 0 0 0 1e999 51\n0 1 0 13107 2 0\n3 0 1 2\n";
  const MeshData m = ok(rt::parse_ply(text, "c.ply"));
  REQUIRE(m.colors.size() == 3);
  CHECK(m.colors[0] == (rt::Color{1, 0, 2}));
  CHECK(m.colors[1] == (rt::Color{0, 0, 0.2}));
  CHECK(m.colors[2] == (rt::Color{0.2, 2, 0}));
}

// ---- Malformed files ---------------------------------------------------------------------

namespace {

struct Malformed {
  const char* what;
  std::string bytes;
  FileFormat format;
  std::string error;
};

const std::string kPlyHead =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
    "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";

std::string truncated_binary_ply() {
  std::string b =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\n"
      "property float y\nproperty float z\nelement face 0\n"
      "property list uchar int vertex_indices\nend_header\n";
  put(b, 1.0f);
  put(b, 2.0f);
  return b;  // z is missing
}

std::vector<Malformed> malformed_table() {
  const std::string two = model_bytes::binary_stl("x", kTwo);
  std::string nan_stl = two;
  nan_stl[84 + 12 + 4] = '\xff';  // the first corner's y: a NaN
  nan_stl[84 + 12 + 5] = '\xff';
  nan_stl[84 + 12 + 6] = '\xff';
  nan_stl[84 + 12 + 7] = '\x7f';
  return {
      {"STL: short binary header", "abc", FileFormat::Stl,
       "f:1:1: error: at byte 3: the file ends inside the 84-byte header of a binary STL (it "
       "has 3 bytes and does not begin with 'solid')"},
      {"STL: binary count against size", two.substr(0, two.size() - 1), FileFormat::Stl,
       "f:1:1: error: at byte 80: the header counts 2 triangles, which take 184 bytes, but the "
       "file has 183"},
      {"STL: binary NaN", nan_stl, FileFormat::Stl,
       "f:1:1: error: at byte 100: triangle 1: a coordinate is not finite or beyond ±1e30"},
      {"STL: ASCII bad number", "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 x 0\n",
       FileFormat::Stl, "f:4:10: error: bad number 'x'"},
      {"STL: ASCII two vertices",
       "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n",
       FileFormat::Stl, "f:6:1: error: expected 'vertex', got 'endloop'"},
      {"STL: ASCII ends in a facet", "solid s\nfacet normal 0 0 1\nouter", FileFormat::Stl,
       "f:3:6: error: the file ends where 'loop' should be"},
      {"STL: ASCII stray word", "solid s\nfacets\n", FileFormat::Stl,
       "f:2:1: error: expected 'facet' or 'endsolid', got 'facets'"},
      {"PLY: no magic", "plyx\n", FileFormat::Ply,
       "f:1:1: error: not a PLY file (the first line must be 'ply')"},
      {"PLY: unknown format", "ply\nformat utf8 1.0\n", FileFormat::Ply,
       "f:2:8: error: unknown format 'utf8' (expected ascii, binary_little_endian or "
       "binary_big_endian)"},
      {"PLY: unknown type", "ply\nformat ascii 1.0\nelement vertex 1\nproperty real x\n",
       FileFormat::Ply,
       "f:4:10: error: unknown property type 'real' (expected char, uchar, short, ushort, int, "
       "uint, float, double or int8 … float64)"},
      {"PLY: property first", "ply\nformat ascii 1.0\nproperty float x\n", FileFormat::Ply,
       "f:3:1: error: 'property' before any 'element'"},
      {"PLY: no end_header", "ply\nformat ascii 1.0\nelement vertex 0\n", FileFormat::Ply,
       "f:4:1: error: the file ends inside the header (no 'end_header')"},
      {"PLY: bad count", "ply\nformat ascii 1.0\nelement vertex -1\n", FileFormat::Ply,
       "f:3:16: error: bad element count '-1'"},
      {"PLY: no z",
       "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\n"
       "property float y\nend_header\n",
       FileFormat::Ply, "f:3:1: error: the vertex element has no property 'z'"},
      {"PLY: point cloud",
       kPlyHead.substr(0, kPlyHead.find("element face")) + "end_header\n0 0 0\n1 0 0\n0 1 0\n",
       FileFormat::Ply,
       "f:3:1: error: no 'face' element: rayterm draws surfaces, not point clouds"},
      {"PLY: index out of range", kPlyHead + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", FileFormat::Ply,
       "f:13:7: error: vertex index 3 is out of range (3 vertices)"},
      {"PLY: two corners", kPlyHead + "0 0 0\n1 0 0\n0 1 0\n2 0 1\n", FileFormat::Ply,
       "f:13:5: error: a face needs at least 3 vertices, got 2"},
      {"PLY: bad number", kPlyHead + "0 0 0\n1 zero 0\n", FileFormat::Ply,
       "f:11:3: error: bad number 'zero'"},
      {"PLY: ASCII ends early", kPlyHead + "0 0 0\n1 0 0\n", FileFormat::Ply,
       "f:12:1: error: the file ends inside the data"},
      {"PLY: binary ends early", truncated_binary_ply(), FileFormat::Ply,
       "f:1:1: error: at byte 177: the file ends inside the data"},
      {"PLY: infinite coordinate", kPlyHead + "0 0 0\n1 1e999 0\n0 1 0\n3 0 1 2\n", FileFormat::Ply,
       "f:11:3: error: vertex 1: a coordinate is not finite or beyond ±1e30"},
  };
}

}  // namespace

TEST(ModelFiles, MalformedFilesAndTheirMessages) {
  for (const Malformed& m : malformed_table()) {
    TEST_CONTEXT(m.what);
    CHECK_EQ(error_of(rt::parse_mesh(m.bytes, m.format, "f")), m.error);
    // Validated before it is stored or not (the store budget), a file gives the same error.
    const char* name = m.format == FileFormat::Stl ? "f.stl" : "f.ply";
    CHECK_EQ(store_budget::load_bytes(name, m.bytes, store_budget::kAlways),
             store_budget::load_bytes(name, m.bytes, store_budget::kNever));
  }
}

// ---- Telling formats apart ----------------------------------------------------------------

TEST(ModelFiles, FormatByNameIgnoresCase) {
  CHECK(rt::format_from_name("a/b.STL") == FileFormat::Stl);
  CHECK(rt::format_from_name("bunny.Ply") == FileFormat::Ply);
  CHECK(rt::format_from_name("x.obj") == FileFormat::Obj);
  CHECK(rt::format_from_name("x.scene") == FileFormat::Scene);
  CHECK(!rt::format_from_name("x.txt"));
  CHECK(!rt::format_from_name("dir.obj/model"));
}

TEST(ModelFiles, FormatByContent) {
  CHECK(rt::format_from_content("# a model\nv 0 0 0\n") == FileFormat::Obj);
  CHECK(rt::format_from_content("mtllib a.mtl\n") == FileFormat::Obj);
  CHECK(rt::format_from_content("camera eye 0 0 5\n") == FileFormat::Scene);
  CHECK(rt::format_from_content("\n# nothing\n") == FileFormat::Scene);
  CHECK(rt::format_from_content("solid x\n") == FileFormat::Stl);
  CHECK(!rt::format_from_content("hello world\n"));
  CHECK_EQ(rt::format_list(), std::string("a .scene, .obj, .stl, .ply or .nff file"));
}

TEST(ModelFiles, WeldSharesEqualCorners) {
  MeshData m = ok(rt::parse_stl(model_bytes::binary_stl("", kTwo), "b.stl"));
  rt::weld_vertices(m);
  CHECK_EQ(m.positions.size(), std::size_t{4});
  CHECK_EQ(m.triangles[0].v[1], m.triangles[1].v[0]);
  CHECK_EQ(m.triangles[0].v[2], m.triangles[1].v[2]);
}

// A binary STL has no lines: one past the text formats' 1 MiB line cap, with no newline byte
// at all, is read whole through the file reader (and a .scene of it would be refused).
TEST(ModelFiles, BinaryStlBeyondTheLineCapReads) {
  std::vector<model_bytes::Tri> many(22000, kTwo[0]);
  const std::string bytes = model_bytes::binary_stl("no newline here", many);
  REQUIRE(bytes.size() > rt::kMaxLineBytes);
  REQUIRE(bytes.find('\n') == std::string::npos);
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  const std::filesystem::path stl = dir / "rayterm_line_cap_test.stl";
  std::ofstream(stl, std::ios::binary) << bytes;
  const auto read = rt::read_source_file(stl.string(), "file", rt::read_limits(stl.string()));
  CHECK(std::holds_alternative<std::string>(read));
  const std::filesystem::path scene = dir / "rayterm_line_cap_test.scene";
  std::filesystem::copy_file(stl, scene, std::filesystem::copy_options::overwrite_existing);
  const auto refused =
      rt::read_source_file(scene.string(), "file", rt::read_limits(scene.string()));
  CHECK(std::holds_alternative<ParseError>(refused));
  std::filesystem::remove(stl);
  std::filesystem::remove(scene);
}

// ---- PLY: records of the common layout ------------------------------------------------------

namespace {

// The layout most writers use: float x y z, faces as one list of uchar count, int indices.
// Five vertices; faces a triangle, a triangle, a quad, a triangle (`bad` corrupts one value).
struct CommonPly {
  bool big = false;
  bool faces_first = false;
  std::string header() const {
    const std::string vertex =
        "element vertex 5\nproperty float x\nproperty float y\nproperty float z\n";
    const std::string face = "element face 4\nproperty list uchar int vertex_indices\n";
    return std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
           " 1.0\n" + (faces_first ? face + vertex : vertex + face) + "end_header\n";
  }
  std::string bytes(float vertex3_y = 1.0f, std::int32_t face1_corner1 = 2) const {
    std::string vertex, face;
    for (const auto& p : kXyz) {
      const bool corrupt = &p == &kXyz[3];
      for (int k = 0; k < 3; ++k) put(vertex, corrupt && k == 1 ? vertex3_y : float(p[k]), big);
    }
    const std::vector<std::vector<std::int32_t>> faces = {
        {0, 1, 2}, {0, face1_corner1, 3}, {0, 1, 2, 3}, {1, 2, 4}};
    for (const auto& f : faces) {
      put(face, static_cast<std::uint8_t>(f.size()), big);
      for (const std::int32_t i : f) put(face, i, big);
    }
    return header() + (faces_first ? face + vertex : vertex + face);
  }
};

}  // namespace

// Records are decoded whole while they have the common form; the quad hands the rest of the
// faces to the value-by-value reader, which goes on where the records stopped.
TEST(Ply, CommonLayoutThenAPolygon) {
  for (const bool big : {false, true}) {
    for (const bool faces_first : {false, true}) {
      TEST_CONTEXT("big endian: " << big << ", faces first: " << faces_first);
      const MeshData m = ok(rt::parse_ply(CommonPly{big, faces_first}.bytes(), "c.ply"));
      REQUIRE(m.positions.size() == 5);
      CHECK_EQ(m.positions[4].y, 2.0);
      CHECK_EQ(m.positions[3].y, 1.0);
      using V = std::array<std::uint32_t, 3>;
      const std::vector<V> expected = {{0, 1, 2}, {0, 2, 3}, {0, 1, 2}, {0, 2, 3}, {1, 2, 4}};
      REQUIRE(m.triangles.size() == expected.size());
      for (std::size_t t = 0; t < expected.size(); ++t) CHECK(m.triangles[t].v == expected[t]);
    }
  }
}

// An error inside records of the common layout is reported at the byte of the value, as the
// value-by-value reader reports it: vertex 3's y is at 3·12 + 4 bytes into the vertices; face
// 1's second index after 5·12 bytes of vertices, 13 bytes of face 0, 1 count byte and 4 bytes.
TEST(Ply, CommonLayoutErrorsAtTheirByte) {
  const CommonPly ply;
  const std::size_t data = ply.header().size();
  CHECK_EQ(error_of(rt::parse_ply(ply.bytes(std::numeric_limits<float>::quiet_NaN()), "f")),
           "f:1:1: error: at byte " + std::to_string(data + 40) +
               ": vertex 3: a coordinate is not finite or beyond ±1e30");
  CHECK_EQ(error_of(rt::parse_ply(ply.bytes(1.0f, 9), "f")),
           "f:1:1: error: at byte " + std::to_string(data + 60 + 13 + 1 + 4) +
               ": vertex index 9 is out of range (5 vertices)");
  const CommonPly first{false, true};
  CHECK_EQ(error_of(rt::parse_ply(first.bytes(1.0f, 9), "f")),
           "f:3:1: error: a face names vertex 9, out of range (5 vertices)");
}

// ---- Reading a file header first, a chunk at a time ----------------------------------------

namespace {

// The file at `path` read by the streaming reader of `format` in chunks of `chunk` bytes,
// errors inside the file named `name`; `read` is told the most bytes read.
std::variant<MeshData, ParseError> streamed(const std::string& path, FileFormat format,
                                            std::size_t chunk, const std::string& name = "f",
                                            std::uint64_t* read = nullptr) {
  rt::ReadLimits limits = rt::read_limits(path);
  limits.chunk_bytes = chunk;
  const rt::ReadProgress progress = [read](std::uint64_t done, std::uint64_t) {
    if (read) *read = std::max(*read, done);
  };
  auto opened = rt::SourceStream::open(path, "file", limits, progress);
  if (auto* e = std::get_if<ParseError>(&opened)) return *e;
  rt::SourceStream& in = std::get<rt::SourceStream>(opened);
  return format == FileFormat::Stl ? rt::load_stl(in, name) : rt::load_ply(in, name);
}

std::string temp_file(const std::string& name, const std::string& bytes) {
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

void check_same_mesh(const MeshData& a, const MeshData& b) {
  REQUIRE(a.positions.size() == b.positions.size());
  REQUIRE(a.triangles.size() == b.triangles.size());
  CHECK(a.normals.size() == b.normals.size());
  CHECK(a.colors.size() == b.colors.size());
  for (std::size_t i = 0; i < a.positions.size(); ++i) CHECK(a.positions[i] == b.positions[i]);
  for (std::size_t i = 0; i < a.triangles.size(); ++i) {
    CHECK(a.triangles[i].v == b.triangles[i].v);
    CHECK(a.triangles[i].n == b.triangles[i].n);
    CHECK(a.triangles[i].part == b.triangles[i].part);
  }
  for (std::size_t i = 0; i < a.colors.size() && i < b.colors.size(); ++i) {
    CHECK(a.colors[i] == b.colors[i]);
  }
  CHECK(a.part_names == b.part_names);
}

}  // namespace

// Every malformed STL and PLY file gives the same message from a file read in chunks of
// any size as from its bytes in memory: the header-first checks and the chunk borders change
// nothing.
TEST(Streamed, MalformedFilesAtEveryChunkSize) {
  for (const Malformed& m : malformed_table()) {
    if (m.format != FileFormat::Stl && m.format != FileFormat::Ply) continue;
    TEST_CONTEXT(m.what);
    const std::string path = temp_file(
        m.format == FileFormat::Stl ? "rayterm_streamed.stl" : "rayterm_streamed.ply", m.bytes);
    for (std::size_t chunk = 1; chunk <= m.bytes.size() + 1; ++chunk) {
      TEST_CONTEXT("chunks of " << chunk);
      CHECK_EQ(error_of(streamed(path, m.format, chunk)), m.error);
    }
    std::filesystem::remove(path);
  }
}

// Valid files of every form read in chunks of any size give the mesh their bytes give.
TEST(Streamed, ValidFilesAtEveryChunkSize) {
  struct Case {
    const char* what;
    std::string bytes;
    FileFormat format;
  };
  const std::string solid_header = model_bytes::binary_stl("solid trap", kTwo);
  const std::string rgb[3] = {"red", "green", "blue"};
  const std::vector<Case> cases = {
      {"binary STL", model_bytes::binary_stl("x", kTwo), FileFormat::Stl},
      {"binary STL, 'solid' header", solid_header, FileFormat::Stl},
      {"ASCII STL", model_bytes::ascii_stl("a b", kTwo), FileFormat::Stl},
      {"ASCII STL after a UTF-8 mark", "\xEF\xBB\xBF" + model_bytes::ascii_stl("m", kTwo),
       FileFormat::Stl},
      {"PLY little endian", CommonPly{false, false}.bytes(), FileFormat::Ply},
      {"PLY big endian, faces first", CommonPly{true, true}.bytes(), FileFormat::Ply},
      {"PLY ASCII", ply_ascii(false), FileFormat::Ply},
      {"PLY after a UTF-8 mark", "\xEF\xBB\xBF" + CommonPly{false, false}.bytes(), FileFormat::Ply},
      {"PLY with colours", colored_ply("binary_big_endian", "double", rgb), FileFormat::Ply},
  };
  for (const Case& c : cases) {
    TEST_CONTEXT(c.what);
    const MeshData expected = ok(rt::parse_mesh(c.bytes, c.format, "f"));
    const std::string path =
        temp_file(c.format == FileFormat::Stl ? "rayterm_valid.stl" : "rayterm_valid.ply", c.bytes);
    for (std::size_t chunk = 1; chunk <= c.bytes.size() + 1; ++chunk) {
      TEST_CONTEXT("chunks of " << chunk);
      check_same_mesh(ok(streamed(path, c.format, chunk)), expected);
    }
    std::filesystem::remove(path);
  }
}

// A header whose counts pass a cap, or (for a regular file) need more bytes than the file
// has, is refused after reading the header alone, before room is made for the body.
TEST(Streamed, HeaderFirstRefusals) {
  std::string stl = model_bytes::binary_stl("x", {});
  stl.replace(80, 4, std::string("\x00\x5a\x62\x02", 4));  // 40,000,000 triangles
  const std::string short_stl = temp_file("rayterm_short.stl", stl);
  std::uint64_t read = 0;
  CHECK_EQ(error_of(streamed(short_stl, FileFormat::Stl, 64, "f", &read)),
           "f:1:1: error: at byte 80: the header counts 40000000 triangles, which take "
           "2000000084 bytes, but the file has 84");
  CHECK(read <= 84);
  // The size its count needs, with no bytes stored (a sparse file): over the cap.
  std::filesystem::resize_file(short_stl, 84 + 50 * std::uintmax_t{40'000'000});
  read = 0;
  CHECK_EQ(error_of(streamed(short_stl, FileFormat::Stl, 64, "f", &read)),
           "f:1:1: error: at byte 80: more than 32000000 triangles in one mesh, the most "
           "rayterm reads");
  CHECK(read <= 84);
  std::filesystem::remove(short_stl);

  const std::string head =
      "ply\nformat binary_little_endian 1.0\nelement vertex 30000000\nproperty float x\n"
      "property float y\nproperty float z\nelement face 33000000\n"
      "property list uchar int vertex_indices\nend_header\n";
  const std::string many_faces = temp_file("rayterm_faces.ply", head + std::string(10, '\0'));
  read = 0;
  CHECK_EQ(error_of(streamed(many_faces, FileFormat::Ply, 64, "f", &read)),
           "f:7:14: error: more than 32000000 triangles in one mesh, the most rayterm reads");
  CHECK(read <= head.size() + 64);
  std::filesystem::remove(many_faces);
  // 30M vertices (under the vertex cap) of 12 bytes in 10 bytes: where the value-by-value
  // reading would stop.
  std::string few = head;
  few.replace(few.find("33000000"), 8, "1");
  const std::string short_ply = temp_file("rayterm_short.ply", few + std::string(10, '\0'));
  read = 0;
  CHECK_EQ(error_of(streamed(short_ply, FileFormat::Ply, 64, "f", &read)),
           "f:1:1: error: at byte " + std::to_string(few.size() + 8) +
               ": the file ends inside the data");
  CHECK(read <= few.size() + 64);
  std::filesystem::remove(short_ply);
}

namespace {

// The file `bytes` (and zeros without end, if `endless`) through a FIFO named `name`.
std::variant<MeshData, ParseError> through_fifo(const std::string& name, FileFormat format,
                                                const std::string& bytes, bool endless,
                                                std::size_t chunk, std::uint64_t* read) {
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  std::filesystem::remove(path);
  if (!rt_test::make_fifo(path)) return ParseError{{path, 1, 1}, "no FIFO"};
  const pid_t pid =
      rt_test::feed_fifo(path, bytes, endless ? std::string(4096, '\0') : std::string());
  auto result = streamed(path, format, chunk, "f", read);
  rt_test::wait_for(pid);
  std::filesystem::remove(path);
  return result;
}

}  // namespace

// A PLY header must end within 1 MiB, however its lines fall: one comment line of 2 MiB is
// refused for the header's length (before, a binary one loaded when it came in one chunk, and
// an ASCII one was refused for its line), in memory, from a file and from a FIFO, in small
// chunks or large; a header of exactly 1 MiB loads, one byte more does not.
TEST(Streamed, PlyHeaderCapWhateverTheLines) {
  const std::string cap_error =
      "f:1:1: error: no 'end_header' in the first 1 MiB, the longest header rayterm reads";
  const std::string rest =
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  for (const bool binary : {true, false}) {
    const std::string head = binary ? "ply\nformat binary_little_endian 1.0\ncomment "
                                    : "ply\nformat ascii 1.0\ncomment ";
    std::string data;
    if (binary) {
      for (const float c : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) put(data, c, false);
      put(data, std::uint8_t{3}, false);
      for (const std::int32_t i : {0, 1, 2}) put(data, i, false);
    } else {
      data = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    }
    // The comment's length that makes the header exactly the cap.
    const std::size_t fits = (std::size_t{1} << 20) - head.size() - 1 - rest.size();
    for (const std::size_t comment : {std::size_t{2} << 20, fits + 1, fits}) {
      TEST_CONTEXT((binary ? "binary" : "ascii") << " comment " << comment);
      const std::string bytes = head + std::string(comment, 'c') + "\n" + rest + data;
      const bool refused = comment > fits;
      const auto check = [&](const std::variant<MeshData, ParseError>& result) {
        if (refused) {
          CHECK_EQ(error_of(result), cap_error);
        } else {
          CHECK_EQ(ok(result).triangles.size(), std::size_t{1});
        }
      };
      check(rt::parse_ply(bytes, "f"));
      for (const std::size_t chunk : {std::size_t{1} << 16, rt::kReadChunkBytes}) {
        TEST_CONTEXT("chunk " << chunk);
        const std::string file = temp_file("rayterm_long_header.ply", bytes);
        check(streamed(file, FileFormat::Ply, chunk));
        std::filesystem::remove(file);
        std::uint64_t read = 0;
        check(through_fifo("rayterm_long_header_fifo.ply", FileFormat::Ply, bytes, false, chunk,
                           &read));
        // Read as bytes arrive: no further than a chunk past the cap.
        if (refused && chunk < rt::kReadChunkBytes) CHECK(read <= (std::size_t{1} << 20) + chunk);
      }
    }
  }
}

// A pipe has no size: it is read no further than the header allows, plus one byte to find
// bytes past the end; a device of zeros named .stl or .ply is refused at once.
TEST(Streamed, PipesAndDevices) {
  const std::string two = model_bytes::binary_stl("x", kTwo);
  for (const std::size_t chunk : {std::size_t{64}, rt::kReadChunkBytes}) {
    TEST_CONTEXT("chunks of " << chunk);
    std::uint64_t read = 0;
    CHECK_EQ(
        ok(through_fifo("rayterm.stl", FileFormat::Stl, two, false, chunk, &read)).triangles.size(),
        std::size_t{2});
    CHECK_EQ(
        error_of(through_fifo("rayterm.stl", FileFormat::Stl, two + "extra", false, chunk, &read)),
        "f:1:1: error: at byte 80: the header counts 2 triangles, which take 184 bytes, "
        "but the file has more");
    CHECK_EQ(error_of(through_fifo("rayterm.stl", FileFormat::Stl, two.substr(0, 183), false, chunk,
                                   &read)),
             "f:1:1: error: at byte 80: the header counts 2 triangles, which take 184 bytes, "
             "but the file has 183");
    read = 0;
    CHECK_EQ(error_of(through_fifo("rayterm.stl", FileFormat::Stl, "", true, chunk, &read)),
             "f:1:1: error: at byte 80: the header counts 0 triangles, which take 84 bytes, "
             "but the file has more");
    CHECK(read <= 85);
    read = 0;
    CHECK_EQ(error_of(through_fifo("rayterm.ply", FileFormat::Ply, "", true, chunk, &read)),
             "f:1:1: error: not a PLY file (the first line must be 'ply')");
    CHECK(read <= chunk);
    const std::string ply = CommonPly{true, false}.bytes();
    read = 0;
    check_same_mesh(ok(through_fifo("rayterm.ply", FileFormat::Ply, ply, true, chunk, &read)),
                    ok(rt::parse_ply(ply, "f")));
    CHECK(read <= ply.size() + chunk);
  }
  const std::string zero = (std::filesystem::temp_directory_path() / "rayterm_zero.stl").string();
  std::filesystem::remove(zero);
  std::filesystem::create_symlink("/dev/zero", zero);
  std::uint64_t read = 0;
  CHECK_EQ(error_of(streamed(zero, FileFormat::Stl, rt::kReadChunkBytes, "f", &read)),
           "f:1:1: error: at byte 80: the header counts 0 triangles, which take 84 bytes, but "
           "the file has more");
  CHECK(read <= 85);
  std::filesystem::remove(zero);
}
