// Error messages of the scene, OBJ and PLY readers about a bad word: the word quoted escaped
// and cut short (scene/quote.h), never raw, whatever bytes it holds.
#include "scene/bad_words.h"

#include <string>
#include <variant>

#include "harness/test.h"
#include "scene/obj_loader.h"
#include "scene/parser.h"
#include "scene/ply_loader.h"

namespace {

template <class T>
std::string error_of(const std::variant<T, rt::ParseError>& result) {
  const auto* e = std::get_if<rt::ParseError>(&result);
  return e ? e->to_string() : "(no error)";
}

}  // namespace

TEST(BadWords, SceneNumber) {
  for (const test::BadWord& b : test::bad_words()) {
    if (b.splits) continue;
    TEST_CONTEXT(b.what);
    CHECK_EQ(error_of(rt::parse_scene("sphere center " + b.word + " 0 0 radius 1\n", "t.scene")),
             "t.scene:1:15: error: sphere: " + b.shown + " is not a number");
  }
}

TEST(BadWords, SceneKeyword) {
  for (const test::BadWord& b : test::bad_words()) {
    if (b.splits) continue;
    TEST_CONTEXT(b.what);
    CHECK_EQ(error_of(rt::parse_scene(b.word + "\n", "t.scene")),
             "t.scene:1:1: error: unknown keyword " + b.shown +
                 " (expected camera, background, material, light, plane, sphere, ellipsoid, "
                 "quadric, triangle, cylinder, cone, mesh, group or end)");
  }
}

TEST(BadWords, ObjNumber) {
  for (const test::BadWord& b : test::bad_words()) {
    if (b.splits) continue;
    TEST_CONTEXT(b.what);
    CHECK_EQ(error_of(rt::parse_obj("v " + b.word + " 0 0\nf 1 1 1\n", "m.obj")),
             "m.obj:1:3: error: bad number " + b.shown);
  }
}

TEST(BadWords, PlyFormat) {
  for (const test::BadWord& b : test::bad_words()) {
    if (b.splits) continue;
    TEST_CONTEXT(b.what);
    CHECK_EQ(error_of(rt::parse_ply("ply\nformat " + b.word + " 1.0\nend_header\n", "p.ply")),
             "p.ply:2:8: error: unknown format " + b.shown +
                 " (expected ascii, binary_little_endian or binary_big_endian)");
  }
}

TEST(BadWords, MeshFileNameInTheLocation) {
  // A mesh file's name comes from the scene: where it is quoted, and where an error inside
  // it is located, it is escaped like a word (whole up to kQuotedPathBytes).
  const std::string scene = "mesh file no\x1b[2Jwhere.obj\n";
  const std::string error = error_of(rt::parse_scene(scene, "t.scene"));
  CHECK_EQ(error.find('\x1b'), std::string::npos);
  CHECK(error.find("'no\\x1b[2Jwhere.obj'") != std::string::npos);
}

TEST(BadWords, WarningFileNameEscaped) {
  const rt::ParseError warning{{"m\x1b]0;x\x07.obj", 3, 1}, "2 degenerate triangles skipped"};
  CHECK_EQ(warning.warning_text(),
           "m\\x1b]0;x\\x07.obj:3:1: warning: 2 degenerate triangles skipped");
  const rt::ParseError error{{"a.obj", 1, 2}, "bad"};
  CHECK_EQ(error.to_string(), "a.obj:1:2: error: bad");
}
