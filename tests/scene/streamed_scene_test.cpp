// Tests of the text formats read a block at a time (parser.cpp, nff_loader.cpp, mtl_loader.cpp
// over line_blocks.h and token_lines.h): the same scenes, warnings and errors as the text read
// whole, at chunk sizes 1, 2, 7 and the default; files told apart by their first bytes
// (format_from_stream) whatever their names; a scene from a FIFO; and long comment files.
#include <sys/stat.h>

#include <cstdio>
#include <filesystem>
#include <set>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "fifo_feed.h"
#include "harness/test.h"
#include "model_bytes.h"
#include "scene/line_blocks.h"
#include "scene/mesh_file.h"
#include "scene/model_file.h"
#include "scene/mtl_loader.h"
#include "scene/nff_loader.h"
#include "scene/parser.h"
#include "scene/source_file.h"

namespace {

constexpr std::size_t kChunks[] = {1, 2, 7, rt::kReadChunkBytes};

void write_file(const std::string& path, const std::string& bytes) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  REQUIRE(f != nullptr);
  std::fwrite(bytes.data(), 1, bytes.size(), f);
  std::fclose(f);
}

std::string text_of(const std::string& path) {
  auto read = rt::read_source_file(path);
  REQUIRE(std::holds_alternative<std::string>(read));
  return std::get<std::string>(read);
}

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::string vec(const rt::Vec3& v) { return num(v.x) + " " + num(v.y) + " " + num(v.z); }

// What a test compares of a scene: its tree, materials, lights, camera and primitive bounds.
std::string describe(const rt::Scene& s) {
  std::string out = "camera " + vec(s.camera.eye) + " / " + vec(s.camera.at) + " / " +
                    vec(s.camera.up) + " fov " + num(s.camera.fov_degrees) + "\n";
  out += "background " + vec(s.background) + "\n";
  for (const rt::Material& m : s.materials) out += "material " + m.name + " " + vec(m.color) + "\n";
  for (const rt::Light& l : s.lights) {
    out += "light " + std::to_string(static_cast<int>(l.kind)) + " " + num(l.intensity) + " " +
           vec(l.position) + " " + vec(l.direction) + "\n";
  }
  for (const rt::SceneNode& n : s.nodes) {
    out += "node " + n.name + " parent " + std::to_string(n.parent) + " kind " +
           (n.shape ? std::string(n.shape->kind_name()) : "group") + " material " +
           std::to_string(n.material) + " faces " + std::to_string(n.face_materials.size()) +
           " children " + std::to_string(n.children.size()) + "\n";
  }
  for (const rt::Primitive& p : s.primitives()) {
    out += "box " + vec(p.world_bounds.lo) + " / " + vec(p.world_bounds.hi) + "\n";
  }
  return out;
}

// A parse's outcome as text: the scene and its warnings, or the error.
template <class Result>
std::string outcome(const Result& r, const std::vector<rt::ParseError>& warnings) {
  if (const auto* e = std::get_if<rt::ParseError>(&r)) return "error " + e->to_string();
  std::string out;
  for (const rt::ParseError& w : warnings) out += "warning " + w.to_string() + "\n";
  return out;
}

std::string scene_whole(const std::string& path) {
  std::vector<rt::ParseError> warnings;
  const auto r = rt::parse_scene(text_of(path), path, &warnings);
  const auto* s = std::get_if<rt::Scene>(&r);
  return outcome(r, warnings) + (s ? describe(*s) : "");
}

rt::ReadLimits chunked(std::size_t chunk) {
  rt::ReadLimits limits;
  limits.chunk_bytes = chunk;
  return limits;
}

std::string scene_streamed(const std::string& path, std::size_t chunk) {
  auto opened = rt::SourceStream::open(path, "file", chunked(chunk));
  REQUIRE(std::holds_alternative<rt::SourceStream>(opened));
  rt::LineBlocks blocks(std::get<rt::SourceStream>(opened));
  std::vector<rt::ParseError> warnings;
  const auto r = rt::parse_scene(blocks, path, &warnings);
  const auto* s = std::get_if<rt::Scene>(&r);
  return outcome(r, warnings) + (s ? describe(*s) : "");
}

std::string nff_outcome(const std::variant<rt::NffScene, rt::ParseError>& r) {
  if (const auto* e = std::get_if<rt::ParseError>(&r)) return "error " + e->to_string();
  const rt::NffScene& n = std::get<rt::NffScene>(r);
  return outcome(r, n.warnings) + describe(n.scene) + "primitives " + std::to_string(n.primitives) +
         " view " + std::to_string(n.view_line);
}

std::string nff_streamed(const std::string& path, std::size_t chunk) {
  auto opened = rt::SourceStream::open(path, "file", chunked(chunk));
  REQUIRE(std::holds_alternative<rt::SourceStream>(opened));
  rt::LineBlocks blocks(std::get<rt::SourceStream>(opened));
  return nff_outcome(rt::parse_nff(blocks, path));
}

// Every scene of the tree, each of its statement kinds with them.
TEST(StreamedText, ScenesMatchWholeTextAtEveryChunkSize) {
  for (const auto& entry : std::filesystem::directory_iterator(RAYTERM_SCENES_DIR)) {
    if (entry.path().extension() != ".scene") continue;
    const std::string path = entry.path().string();
    const std::string whole = scene_whole(path);
    CHECK(whole.find("error") != 0);
    for (const std::size_t chunk : kChunks) CHECK_EQ(scene_streamed(path, chunk), whole);
  }
}

// Errors and warnings on lines past the first chunk borders, and a group left open (its
// keyword's line and column are reported after the line's text is gone).
TEST(StreamedText, SceneErrorsKeepTheirLocations) {
  const std::string dir = std::filesystem::temp_directory_path().string();
  const std::vector<std::string> texts = {
      "# c\n\nsphere center 0 0 0 radius 1\n  sphere center 0 0 0 radius x\n",
      "material name red color 1 0 0\n\n\nsphere center 0 0 0 radius 1 material blue\n",
      "  group name g\n sphere center 0 0 0 radius 1\n",
      "sphere center 0 0 0 radius 1\r\ncamera eye 0 0 5\r\ncamera eye 0 0 6\r\n",
      "sphere name a center 0 0 0 radius 1\nsphere name a center 1 0 0 radius 1\n",
      "wibble 1 2 3\n",
  };
  for (std::size_t i = 0; i < texts.size(); ++i) {
    const std::string path = dir + "/stext_error_" + std::to_string(i) + ".scene";
    write_file(path, texts[i]);
    const std::string whole = scene_whole(path);
    CHECK(whole.find("error " + path + ":") == 0);
    for (const std::size_t chunk : kChunks) CHECK_EQ(scene_streamed(path, chunk), whole);
    std::remove(path.c_str());
  }
}

// A parse of `path` read in chunks of `chunk` under a line cap of 64 bytes and of 4 lines.
template <class Parse>
std::string capped(const std::string& path, std::size_t chunk, Parse parse) {
  rt::ReadLimits limits = chunked(chunk);
  limits.max_line_bytes = 64;
  limits.max_lines = 4;
  auto opened = rt::SourceStream::open(path, "file", limits);
  REQUIRE(std::holds_alternative<rt::SourceStream>(opened));
  rt::LineBlocks blocks(std::get<rt::SourceStream>(opened));
  const auto r = parse(blocks, path);
  if (const auto* e = std::get_if<rt::ParseError>(&r)) return e->to_string();
  return "parsed";
}

// A parse error and a line cap passed later (or the other way round) are reported in reading
// order, whether one chunk brings both lines or each comes in a chunk of its own.
TEST(StreamedText, FirstErrorInReadingOrderAtEveryChunkSize) {
  const std::string dir = std::filesystem::temp_directory_path().string();
  const std::string long_line = "# " + std::string(80, 'x') + "\n";
  const std::string unknown = ": error: unknown keyword 'wibble'";
  const std::string too_long = ":3:1: error: cannot read file: line 3 is longer than 64 bytes";
  const std::string too_many = ":5:1: error: cannot read file: more than 4 lines";
  struct Case {
    std::string text, expected;  // the error after the file's name
  };
  const Case scenes[] = {
      {"sphere center 0 0 0 radius 1\nwibble\n" + long_line, ":2:1" + unknown},
      {"sphere center 0 0 0 radius 1\n\n" + long_line + "wibble\n", too_long},
      {"sphere center 0 0 0 radius 1\n\n\nwibble\n\n\n", ":4:1" + unknown},
      {"sphere center 0 0 0 radius 1\n\n\n\nwibble\n", too_many},
  };
  const Case nffs[] = {
      {"s 0 0 0 1\ns 0 0 0 y\n" + long_line, ":2:9: error: 'y' is not a number"},
      {"s 0 0 0 1\n\n" + long_line + "s 0 0 0 y\n", too_long},
      {"s 0 0 0 1\n\n\n\ns 0 0 0 y\n", too_many},
  };
  const auto scene = [](rt::LineBlocks& b, const std::string& f) {
    return rt::parse_scene(b, f, nullptr);
  };
  const auto nff = [](rt::LineBlocks& b, const std::string& f) { return rt::parse_nff(b, f); };
  // Each case at each chunk size, through one reader.
  const auto check_all = [&](const auto& cases, const std::string& ext, const auto& parse) {
    const std::string path = dir + "/stext_order" + ext;
    for (const Case& c : cases) {
      write_file(path, c.text);
      for (const std::size_t chunk : {std::size_t{1}, std::size_t{7}, rt::kReadChunkBytes}) {
        TEST_CONTEXT(c.text << " in chunks of " << chunk);
        CHECK_EQ(capped(path, chunk, parse).substr(0, path.size() + c.expected.size()),
                 path + c.expected);
      }
    }
    std::remove(path.c_str());
  };
  check_all(scenes, ".scene", scene);
  check_all(nffs, ".nff", nff);
}

const std::string kNff =
    "# every statement\n"
    "v\nfrom 0 -10 2\nat 0 0 0\nup 0 0 1\nangle 40\nhither 0.5\nresolution 64 48\n"
    "b 0.1 0.2 0.3\nl 1 2 3\nl 4 5 6 0.5 0.5 0.5\n"
    "f 1 0 0 0.8 0.2 10 0 1\n"
    "s 0 0 0 1\n"
    "c\n0 0 0 1\n0 0 2 0.5\n"
    "c 1 1 1 0.5 1 1 3 0.25\n"
    "f 0 1 0 0.8 0.2 10 0.5 1.5\n"
    "p 3\n0 0 0\n1 0 0\n0 1 0\n"
    "pp 4\n0 0 1 0 0 1\n1 0 1 0 0 1\n1 1 1 0 0 1\n0 1 1 0 0 1\n";

TEST(StreamedText, NffMatchesWholeTextAtEveryChunkSize) {
  std::vector<std::string> paths;
  for (const auto& entry : std::filesystem::directory_iterator(RAYTERM_SCENES_DIR "/spd")) {
    if (entry.path().extension() == ".nff") paths.push_back(entry.path().string());
  }
  const std::string mine = std::filesystem::temp_directory_path().string() + "/stext_all.nff";
  write_file(mine, kNff);
  paths.push_back(mine);
  for (const std::string& path : paths) {
    const std::string whole = nff_outcome(rt::parse_nff(text_of(path), path));
    CHECK(whole.find("error") != 0);
    for (const std::size_t chunk : kChunks) {
      // One byte a read is slow on the larger SPD files: the small ones try it.
      if (chunk < 7 && text_of(path).size() > 8000) continue;
      CHECK_EQ(nff_streamed(path, chunk), whole);
    }
  }
  std::remove(mine.c_str());
}

// The polygon errors that count the lines after them, and errors past chunk borders.
TEST(StreamedText, NffErrorsKeepTheirLocations) {
  const std::string dir = std::filesystem::temp_directory_path().string();
  const std::vector<std::string> texts = {
      "s 0 0 0 1\np 4\n0 0 0\n1 0 0\n",               // only 2 lines follow
      "p 4\n0 0 0\nx 0 0\n1 1 0\n0 1 0\n",            // found 1
      "p 3\n0 0 0\nq\n",                              // fewer lines, one not a vertex
      "p 3\n0 0 0\n1 0\n0 1 0\n",                     // a short vertex line
      "pp 3\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0\n",  // a short patch vertex
      "c\n0 0 0 1\n",                                 // the file ends in a cone
      "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\n",          // no angle
      "s 0 0 0 1\n\n# x\ns 0 0 0 y\n",
  };
  for (std::size_t i = 0; i < texts.size(); ++i) {
    const std::string path = dir + "/stext_error_" + std::to_string(i) + ".nff";
    write_file(path, texts[i]);
    const std::string whole = nff_outcome(rt::parse_nff(texts[i], path));
    CHECK(whole.find("error " + path + ":") == 0);
    for (const std::size_t chunk : kChunks) CHECK_EQ(nff_streamed(path, chunk), whole);
    std::remove(path.c_str());
  }
}

std::string mtl_outcome(const rt::MtlLibrary& lib) {
  std::string out;
  for (const rt::MtlMaterial& m : lib.materials) {
    out += "newmtl " + m.name + (m.kd ? " kd " + vec(*m.kd) : "") +
           (m.ka ? " ka " + vec(*m.ka) : "") + (m.ks ? " ks " + vec(*m.ks) : "") +
           (m.ns ? " ns " + num(*m.ns) : "") + "\n";
  }
  for (const rt::ParseError& w : lib.warnings) out += "warning " + w.to_string() + "\n";
  return out;
}

// The MTL file at `path` read a block of lines at a time, at every chunk size: the same
// materials and warnings (`whole`, `warned_whole`) as the text parsed in memory.
void check_mtl_streamed(const std::string& path, const std::string& whole,
                        const std::set<std::string>& warned_whole) {
  for (const std::size_t chunk : kChunks) {
    TEST_CONTEXT("chunks of " << chunk);
    auto opened = rt::SourceStream::open(path, "file", chunked(chunk));
    REQUIRE(std::holds_alternative<rt::SourceStream>(opened));
    rt::LineBlocks blocks(std::get<rt::SourceStream>(opened), rt::LineBlocks::Joins::Backslash);
    std::set<std::string> warned;
    CHECK_EQ(mtl_outcome(rt::parse_mtl(blocks, path, warned)), whole);
    CHECK(!blocks.error());
    CHECK(warned == warned_whole);
  }
}

TEST(StreamedText, MtlMatchesWholeTextAtEveryChunkSize) {
  const std::string text =
      "# every statement\nnewmtl red\nKd 1 0 0\nKa 0.1 0.1 0.1\nKs 0.5 0.5 0.5\nNs 20\n"
      "illum 2\nmap_Kd red.png\n\nnewmtl my \\\n  blue\nKd 0 0 \\\n 1\nKd x 0 0\nnewmtl\n"
      "Ns 5\n";
  const std::string path = std::filesystem::temp_directory_path().string() + "/stext.mtl";
  write_file(path, text);
  std::set<std::string> warned_whole;
  const std::string whole = mtl_outcome(rt::parse_mtl(text, path, warned_whole));
  CHECK(whole.find("newmtl my blue kd 0 0 1") != std::string::npos);
  check_mtl_streamed(path, whole, warned_whole);
  std::remove(path.c_str());
}

// MTL joins lines by OBJ's rule: a `\` before a comment joins, a comment ending in `\` does
// not; a block border after either line leaves the materials as in memory.
TEST(StreamedText, MtlJoinsByTheObjRule) {
  const std::string text =
      "newmtl red \\ # the name goes on\n shiny\nKd 1 \\ # more\n 0 0\n# a note \\\nKs 1 1 1\n";
  const std::string path = std::filesystem::temp_directory_path().string() + "/sjoin.mtl";
  write_file(path, text);
  std::set<std::string> warned_whole;
  const std::string whole = mtl_outcome(rt::parse_mtl(text, path, warned_whole));
  CHECK_EQ(whole, std::string("newmtl red shiny kd 1 0 0 ks 1 1 1\n"));
  check_mtl_streamed(path, whole, warned_whole);
  std::remove(path.c_str());
}

// A scene, an OBJ, STL and PLY under names that say nothing: told apart by their bytes, and
// opened as their named copies are.
TEST(StreamedText, FormatsByContentMatchTheirNamedCopies) {
  using model_bytes::Tri;
  const std::vector<Tri> tris = {Tri{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}}};
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  struct Case {
    std::string ext, bytes;
    rt::FileFormat format;
  };
  const std::vector<Case> cases = {
      {".scene", "# a scene\nsphere center 0 0 0 radius 1\n", rt::FileFormat::Scene},
      {".obj", "# a model\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", rt::FileFormat::Obj},
      {".stl", model_bytes::binary_stl("binary", tris), rt::FileFormat::Stl},
      {".stl", model_bytes::ascii_stl("a", tris), rt::FileFormat::Stl},
      {".ply", ply, rt::FileFormat::Ply},
  };
  const std::string dir = std::filesystem::temp_directory_path().string();
  for (const Case& c : cases) {
    const std::string named = dir + "/stext_named" + c.ext, bare = dir + "/stext_bare.data";
    write_file(named, c.bytes);
    write_file(bare, c.bytes);
    auto opened = rt::SourceStream::open(bare, "file", rt::read_limits(bare));
    REQUIRE(std::holds_alternative<rt::SourceStream>(opened));
    const auto sniffed = rt::format_from_stream(std::get<rt::SourceStream>(opened));
    REQUIRE(std::holds_alternative<rt::SniffedFormat>(sniffed));
    CHECK(std::get<rt::SniffedFormat>(sniffed).format == c.format);
    std::vector<rt::ParseError> w1, w2;
    const auto a = rt::load_scene_or_model(named, {}, &w1);
    const auto b = rt::load_scene_or_model(bare, {}, &w2);
    REQUIRE(std::holds_alternative<rt::Scene>(a));
    REQUIRE(std::holds_alternative<rt::Scene>(b));
    std::string da = describe(std::get<rt::Scene>(a)), db = describe(std::get<rt::Scene>(b));
    // A model's node is named after its file.
    if (c.format != rt::FileFormat::Scene) {
      CHECK(da.find("node stext_named ") != std::string::npos);
      da.replace(da.find("node stext_named "), 17, "node stext_bare ");
    }
    CHECK_EQ(db, da);
    std::remove(named.c_str());
    std::remove(bare.c_str());
  }
}

// A foreign byte-order mark is refused before the format is looked for, as by a whole read.
TEST(StreamedText, ForeignByteOrderMarkComesFirst) {
  const std::string bare = std::filesystem::temp_directory_path().string() + "/stext_bom.data";
  write_file(bare, std::string("\xFF\xFEs\0", 4));
  const auto r = rt::load_scene_or_model(bare, {}, nullptr);
  REQUIRE(std::holds_alternative<rt::ParseError>(r));
  CHECK_EQ(std::get<rt::ParseError>(r).to_string(),
           bare + ":1:1: error: the file is in UTF-16 (little-endian) (by its byte-order mark): "
                  "rayterm reads UTF-8 text; convert it, e.g. with iconv -t UTF-8");
  std::remove(bare.c_str());
}

// An NFF file has no first word of its own ("v" is OBJ's too): by content it is read as
// OBJ, and refused there, as before streaming.
TEST(StreamedText, NffByContentIsReadAsObj) {
  const std::string bare = std::filesystem::temp_directory_path().string() + "/stext_nff.data";
  write_file(bare, kNff);
  auto opened = rt::SourceStream::open(bare);
  REQUIRE(std::holds_alternative<rt::SourceStream>(opened));
  const auto sniffed = rt::format_from_stream(std::get<rt::SourceStream>(opened));
  REQUIRE(std::holds_alternative<rt::SniffedFormat>(sniffed));
  CHECK(std::get<rt::SniffedFormat>(sniffed).format == rt::FileFormat::Obj);
  std::remove(bare.c_str());
}

// Past a chunk of leading comments the sniffing drops them, and the scene's line numbers
// still count them; the bytes looked at are read again by the parser.
TEST(StreamedText, LongCommentHeadersKeepLineNumbers) {
  const std::string bare = std::filesystem::temp_directory_path().string() + "/stext_long.data";
  std::string text;
  for (int i = 0; i < 40; ++i) text += "# comment line " + std::to_string(i) + "\n";
  text += "sphere center 0 0 0 radius x\n";
  write_file(bare, text);
  auto opened = rt::SourceStream::open(bare, "file", chunked(64));
  REQUIRE(std::holds_alternative<rt::SourceStream>(opened));
  rt::SourceStream& in = std::get<rt::SourceStream>(opened);
  const auto sniffed = rt::format_from_stream(in);
  REQUIRE(std::holds_alternative<rt::SniffedFormat>(sniffed));
  const rt::SniffedFormat f = std::get<rt::SniffedFormat>(sniffed);
  CHECK(f.format == rt::FileFormat::Scene);
  CHECK(f.first_line > 1);
  rt::LineBlocks blocks(in, rt::LineBlocks::Joins::None, f.first_line);
  const auto r = rt::parse_scene(blocks, bare, nullptr);
  REQUIRE(std::holds_alternative<rt::ParseError>(r));
  CHECK_EQ(std::get<rt::ParseError>(r).to_string(),
           bare + ":41:28: error: sphere: 'x' is not a number");
  std::remove(bare.c_str());
}

// A `ply` line after a chunk of comment lines is no PLY (its magic line is the file's first),
// whether the sniffing dropped the comments or not (found by fuzz_source).
TEST(StreamedText, PlyLineAfterLongCommentsIsNoPly) {
  const std::string bare = std::filesystem::temp_directory_path().string() + "/stext_late_ply";
  std::string text;
  for (int i = 0; i < 40; ++i) text += "# comment line " + std::to_string(i) + "\n";
  write_file(bare, text + "ply\nformat ascii 1.0\nend_header\n");
  for (const std::size_t chunk : {std::size_t{1}, std::size_t{64}, rt::kReadChunkBytes}) {
    TEST_CONTEXT("chunks of " << chunk);
    auto opened = rt::SourceStream::open(bare, "file", chunked(chunk));
    REQUIRE(std::holds_alternative<rt::SourceStream>(opened));
    const auto sniffed = rt::format_from_stream(std::get<rt::SourceStream>(opened));
    REQUIRE(std::holds_alternative<rt::SniffedFormat>(sniffed));
    CHECK(!std::get<rt::SniffedFormat>(sniffed).format);
  }
  std::remove(bare.c_str());
}

// A UTF-8 byte-order mark is one only as the file's first bytes: after a chunk of blank
// lines it is a word, and the file is nothing rayterm can tell, whether the sniffing dropped
// the blank lines or not (found by fuzz_source: with chunks of 2 bytes the line holding the
// mark was dropped with the blank ones, as if it were a comment). A mark that does start the
// file is still skipped, however many blank lines follow it.
TEST(StreamedText, ByteOrderMarkAfterBlankLinesIsAWord) {
  const std::string bare = std::filesystem::temp_directory_path().string() + "/stext_late_mark";
  const std::string blanks(92, '\n');
  const struct {
    std::string text;
    std::optional<rt::FileFormat> format;
  } cases[] = {
      {blanks + "\xEF\xBB\xBF#c\n", std::nullopt},
      {blanks + "\xEF\xBB\xBFsphere\n", std::nullopt},
      {"\xEF\xBB\xBF" + blanks + "# c\nsphere\n", rt::FileFormat::Scene},
      {"\xEF\xBB\xBF#c\n" + blanks + "v 0 0 0\n", rt::FileFormat::Obj},
  };
  for (const auto& c : cases) {
    write_file(bare, c.text);
    for (const std::size_t chunk : {std::size_t{1}, std::size_t{2}, std::size_t{64},
                                    rt::kReadChunkBytes}) {
      TEST_CONTEXT("chunks of " << chunk << ", " << c.text.size() << " bytes");
      auto opened = rt::SourceStream::open(bare, "file", chunked(chunk));
      REQUIRE(std::holds_alternative<rt::SourceStream>(opened));
      const auto sniffed = rt::format_from_stream(std::get<rt::SourceStream>(opened));
      REQUIRE(std::holds_alternative<rt::SniffedFormat>(sniffed));
      CHECK(std::get<rt::SniffedFormat>(sniffed).format == c.format);
    }
  }
  std::remove(bare.c_str());
}

// A scene from a FIFO (as from `<(generate-scene)`): its format by its bytes, read once.
TEST(StreamedText, SceneFromAFifo) {
  const std::string fifo = std::filesystem::temp_directory_path().string() + "/stext_fifo";
  std::remove(fifo.c_str());
  REQUIRE(mkfifo(fifo.c_str(), 0600) == 0);
  std::string text = "# from a pipe\n";
  for (int i = 0; i < 2000; ++i) text += "sphere center " + std::to_string(i) + " 0 0 radius 1\n";
  std::thread writer([&] { write_file(fifo, text); });
  std::vector<rt::ParseError> warnings;
  const auto r = rt::load_scene_or_model(fifo, {}, &warnings);
  writer.join();
  REQUIRE(std::holds_alternative<rt::Scene>(r));
  CHECK_EQ(std::get<rt::Scene>(r).nodes.size(), std::size_t{2000});
  std::remove(fifo.c_str());
}

// Bytes that begin as a binary STL but are shorter or longer than its count gives: under a
// name that says nothing, a regular file is not an STL by its size, and a FIFO is held as far
// as that size to be told apart the same way (found by fuzz_source).
TEST(StreamedText, BinaryStlOfTheWrongSizeFromAFifoIsToldApartBySize) {
  using model_bytes::Tri;
  const std::vector<Tri> tris = {Tri{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}},
                                 Tri{{{0, 0, 1}, {1, 0, 1}, {0, 1, 1}}}};
  const std::string stl = model_bytes::binary_stl("binary", tris);  // 84 + 2 * 50 bytes
  const std::string dir = std::filesystem::temp_directory_path().string();
  const std::string bare = dir + "/stext_wrong_size", fifo = dir + "/stext_wrong_size_fifo";
  for (const std::string& bytes : {stl.substr(0, 172), stl + "extra"}) {
    TEST_CONTEXT(bytes.size() << " bytes");
    write_file(bare, bytes);
    const auto file = rt::load_scene_or_model(bare, {}, nullptr);
    REQUIRE(std::holds_alternative<rt::ParseError>(file));
    CHECK_EQ(std::get<rt::ParseError>(file).to_string(),
             bare +
                 ":1:1: error: cannot tell what kind of file this is: rayterm opens a .scene, "
                 ".obj, .stl, .ply or .nff file");
    std::remove(fifo.c_str());
    REQUIRE(mkfifo(fifo.c_str(), 0600) == 0);
    std::thread writer([&] { write_file(fifo, bytes); });
    const auto piped = rt::load_scene_or_model(fifo, {}, nullptr);
    writer.join();
    REQUIRE(std::holds_alternative<rt::ParseError>(piped));
    CHECK_EQ(std::get<rt::ParseError>(piped).message, std::get<rt::ParseError>(file).message);
  }
  std::remove(bare.c_str());
  std::remove(fifo.c_str());
}

// An OBJ whose bytes 80 to 83 read as a small triangle count (a comment with control bytes)
// may be a binary STL by its first 84 bytes: from a FIFO under a bare name it is held to know
// its size, then read twice by the OBJ reader (a count, then the parse), both passes from its
// first byte, as its regular file is; shorter (5 triangles: 334 bytes) or longer (1: 134) than
// the count gives (found by fuzz_source: the second pass lost the 84 bytes, or had no hold).
TEST(StreamedText, ObjFromAFifoHeldWhileSniffedIsReadFromItsStart) {
  const std::string dir = std::filesystem::temp_directory_path().string();
  const std::string bare = dir + "/stext_count_bytes", fifo = dir + "/stext_count_bytes_fifo";
  for (const char count : {'\x05', '\x01'}) {
    std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\n# ";
    obj.resize(80, '-');
    obj += std::string(1, count) + std::string(3, '\0') + "\nf 1 2 3\n" + std::string(60, '#');
    TEST_CONTEXT(obj.size() << " bytes");
    write_file(bare, obj);
    std::remove(fifo.c_str());
    REQUIRE(mkfifo(fifo.c_str(), 0600) == 0);
    std::thread writer([&] { write_file(fifo, obj); });
    const auto piped = rt::load_scene_or_model(fifo, {}, nullptr);
    writer.join();
    REQUIRE(std::holds_alternative<rt::Scene>(piped));
    const auto file = rt::load_scene_or_model(bare, {}, nullptr);
    REQUIRE(std::holds_alternative<rt::Scene>(file));
    for (const rt::Scene* s : {&std::get<rt::Scene>(file), &std::get<rt::Scene>(piped)}) {
      REQUIRE(!s->nodes.empty() && s->nodes[0].shape);
      CHECK_EQ(s->nodes[0].shape->vertex_count(), std::size_t{3});
      CHECK_EQ(s->nodes[0].shape->triangle_count(), std::size_t{1});
    }
  }
  std::remove(bare.c_str());
  std::remove(fifo.c_str());
}

// A binary STL of more than 1 MiB with no newline in it, under names that say nothing (a file
// `model`, a FIFO as `<(cat x.stl)` gives, a scene's mesh line): told apart by its first 84
// bytes before the text caps apply, it loads as its .stl copy does.
TEST(StreamedText, BinaryStlUnderABareNamePassesTheLineCap) {
  // 21000 copies of one triangle: 84 + 50 * 21000 bytes, none of them a '\n'.
  const model_bytes::Tri tri = {{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}};
  const std::string bytes = model_bytes::binary_stl("binary", std::vector(21000, tri));
  REQUIRE(bytes.size() > rt::kMaxLineBytes);
  REQUIRE(bytes.find('\n') == std::string::npos);
  const std::string dir = std::filesystem::temp_directory_path().string();
  const std::string named = dir + "/stext_big.stl", bare = dir + "/stext_big_model";
  write_file(named, bytes);
  write_file(bare, bytes);
  const auto loaded = [](const std::string& path, const std::string& stem) {
    const auto r = rt::load_scene_or_model(path, {}, nullptr);
    if (const auto* e = std::get_if<rt::ParseError>(&r)) return "error " + e->to_string();
    std::string d = describe(std::get<rt::Scene>(r));
    const std::size_t at = d.find("node " + stem + " ");
    return at == std::string::npos ? d : d.replace(at + 5, stem.size(), "MODEL");
  };
  const std::string expected = loaded(named, "stext_big");
  CHECK(expected.find("node MODEL ") != std::string::npos);
  CHECK_EQ(loaded(bare, "stext_big_model"), expected);
  // Through a FIFO, whose size is not known.
  const std::string fifo = dir + "/stext_big_fifo";
  REQUIRE(rt_test::make_fifo(fifo));
  const pid_t feeder = rt_test::feed_fifo(fifo, bytes);
  const std::string piped = loaded(fifo, "stext_big_fifo");
  rt_test::wait_for(feeder);
  CHECK_EQ(piped, expected);
  // A scene's mesh line sniffs it the same way.
  const std::string scene = dir + "/stext_big_mesh.scene";
  write_file(scene, "mesh file stext_big_model\n");
  const auto r = rt::load_scene_or_model(scene, {}, nullptr);
  CHECK_EQ(std::holds_alternative<rt::ParseError>(r) ? std::get<rt::ParseError>(r).to_string()
                                                     : std::string("loaded"),
           std::string("loaded"));
  for (const std::string& path : {named, bare, fifo, scene}) std::remove(path.c_str());
}

// An empty binary STL (a header counting no triangle) through a FIFO loads, as the file does:
// the sniffing looks one byte past the header to know that nothing follows.
TEST(StreamedText, EmptyBinaryStlThroughAFifo) {
  const std::string bytes = model_bytes::binary_stl("empty", {});
  REQUIRE(bytes.size() == 84);
  const std::string dir = std::filesystem::temp_directory_path().string();
  const std::string fifo = dir + "/stext_empty_fifo", bare = dir + "/stext_empty_model";
  write_file(bare, bytes);
  const auto outcome = [](const std::string& path) {
    const auto r = rt::load_scene_or_model(path, {}, nullptr);
    const auto* e = std::get_if<rt::ParseError>(&r);
    return e ? "error " + e->message : std::string("loaded");
  };
  CHECK_EQ(outcome(bare), std::string("loaded"));
  REQUIRE(rt_test::make_fifo(fifo));
  const pid_t feeder = rt_test::feed_fifo(fifo, bytes);
  CHECK_EQ(outcome(fifo), std::string("loaded"));
  rt_test::wait_for(feeder);
  // One byte more is no empty STL (and no text either).
  const pid_t feeder2 = rt_test::feed_fifo(fifo, bytes + "x");
  CHECK(outcome(fifo) != std::string("loaded"));
  rt_test::wait_for(feeder2);
  for (const std::string& path : {fifo, bare}) std::remove(path.c_str());
}

// A PLY named on a scene's mesh line keeps its own location for a parse error that comes
// before a line cap in the same chunk (the lines before the cap are parsed first); the cap
// alone is reported at the mesh line.
TEST(StreamedText, PlyParseErrorBeforeACapKeepsItsLocation) {
  const std::string dir = std::filesystem::temp_directory_path().string();
  const std::string ply = dir + "/stext_cap.ply", scene = dir + "/stext_cap.scene";
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 800002\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string long_line = std::string(rt::kMaxLineBytes + 10, '0') + "\n";
  write_file(scene, "mesh name m file stext_cap.ply\n");
  // 800,000 vertex lines (4.8 MB) put the bad number and the long line in one later chunk.
  std::string vertices;
  for (int i = 0; i < 800000; ++i) vertices += "0 0 0\n";
  write_file(ply, header + vertices + "1 0 x\n" + long_line + "3 0 1 2\n");
  const auto error_of = [&] {
    const auto r = rt::load_scene_or_model(scene, {}, nullptr);
    const auto* e = std::get_if<rt::ParseError>(&r);
    return e ? e->to_string() : std::string("loaded");
  };
  CHECK_EQ(error_of(), ply + ":800010:5: error: bad number 'x'");
  write_file(ply, header + vertices + "0 0 0\n" + long_line + "3 0 1 2\n");
  const std::string capped = error_of();
  CHECK(capped.starts_with(scene + ":1:"));
  CHECK(capped.find("longer than 1 MiB") != std::string::npos);
  for (const std::string& path : {ply, scene}) std::remove(path.c_str());
}

// A file of comments only is an empty scene at any length; one over a cap is refused with
// the reading's message, at the line where it stopped.
TEST(StreamedText, LongCommentFiles) {
  const std::string path = std::filesystem::temp_directory_path().string() + "/stext_c.scene";
  std::string text;
  for (int i = 0; i < 1000; ++i)
    text += "# a comment of some length, line " + std::to_string(i) + "\n";
  write_file(path, text);
  for (const std::size_t chunk : {std::size_t{7}, std::size_t{100}, rt::kReadChunkBytes}) {
    CHECK_EQ(scene_streamed(path, chunk), scene_whole(path));
    rt::ReadLimits small = chunked(chunk);
    small.max_bytes = 4096;
    auto opened = rt::SourceStream::open(path, "file", small);
    CHECK_EQ(std::get<rt::ParseError>(opened).to_string(),
             path +
                 ":1:1: error: cannot read file: larger than 4096 bytes, the largest file "
                 "rayterm reads");
  }
  write_file(path, text + std::string(2000, '#') + "\n");
  rt::ReadLimits narrow = chunked(100);
  narrow.max_line_bytes = 1000;
  auto opened = rt::SourceStream::open(path, "file", narrow);
  REQUIRE(std::holds_alternative<rt::SourceStream>(opened));
  rt::LineBlocks blocks(std::get<rt::SourceStream>(opened));
  const auto r = rt::parse_scene(blocks, path, nullptr);
  REQUIRE(std::holds_alternative<rt::ParseError>(r));
  CHECK_EQ(std::get<rt::ParseError>(r).to_string(),
           path +
               ":1001:1: error: cannot read file: line 1001 is longer than 1000 bytes, the "
               "longest line rayterm reads");
  std::remove(path.c_str());
}

}  // namespace
