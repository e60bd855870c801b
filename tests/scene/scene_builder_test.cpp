// Tests of src/scene/scene_builder.cpp alone: nodes added from hand-read statements, with no
// keyword handler, so the names, groups and the composed-transform check are tested apart.
#include "scene/scene_builder.h"

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "harness/test.h"
#include "scene/limits.h"
#include "scene/parser.h"

namespace {

// A made-up node keyword: `node [name N] [material M] [transforms]`.
constexpr rt::KeySpec kNodeKeys[] = {rt::word_key("name"), rt::word_key("material")};

// The lines of a text, each read as a `node` statement; `text` must outlive them.
std::vector<rt::Statement> statements(std::string_view text) {
  const rt::StatementForm form{kNodeKeys, rt::transform_keys(), false};
  std::vector<rt::Statement> out;
  for (const rt::TokenLine& line : rt::tokenize(text)) {
    rt::Statement s;
    s.file = "b.scene";
    s.line = line.number;
    s.keyword = line.tokens[0];
    s.label = std::string(line.tokens[0].text);
    const auto words = std::span<const rt::Token>(line.tokens).subspan(1);
    if (auto e = rt::read_keys(words, form, s)) {
      test::report_failure(__FILE__, __LINE__, e->to_string());
      throw test::RequireFailed{};
    }
    out.push_back(std::move(s));
  }
  return out;
}

// Adds every statement as a node (a `group` line also opens a group, `end` closes one) and
// returns the first error, or "" when there is none.
std::string build(std::string_view text) {
  rt::SceneBuilder b("b.scene");
  for (const rt::Statement& s : statements(text)) {
    if (s.keyword.text == "end") {
      b.close_group();
      continue;
    }
    if (auto e = b.add_node(s, nullptr)) return e->to_string();
    if (s.keyword.text == "group") b.open_group(s);
  }
  const auto done = b.finish();
  if (const auto* e = std::get_if<rt::ParseError>(&done)) return e->to_string();
  return "";
}

TEST(SceneBuilder, ComposedTransformTooSmall) {
  // Each factor alone is allowed; the product of the group's and the part's is not.
  CHECK_EQ(build("group scale 1e-20\n  part scale 1e-20\nend\n"),
           std::string("b.scene:2:3: error: part: with its groups' transforms, its transform "
                       "scales by about 1e-40, below 1e-30 (keep the composed scales above it)"));
  CHECK_EQ(build("part scale 1e-15 scale 1e-15\n"), std::string(""));
}

TEST(SceneBuilder, ComposedTransformTooLarge) {
  CHECK_EQ(build("group scale 1e20\n  group scale 1e20\n  end\nend\n"),
           std::string("b.scene:2:3: error: group: with its groups' transforms, its transform "
                       "reaches 1e+40, beyond ±1e30 (keep the composed scales and moves within "
                       "it)"));
  // A move is scaled by the groups around it.
  CHECK(build("group scale 1e10\n  part translate 1e21 0 0\nend\n").find("reaches 1e+31") !=
        std::string::npos);
}

TEST(SceneBuilder, TransformsComposeInTheOrderWritten) {
  rt::SceneBuilder b("b.scene");
  const auto s = statements("group translate 1 0 0\n  part scale 2 translate 0 0 -10\nend\n");
  REQUIRE(!b.add_node(s[0], nullptr));
  b.open_group(s[0]);
  REQUIRE(!b.add_node(s[1], nullptr));
  // Scale, then move, then the group's move: (1,1,1) -> (2,2,2) -> (2,2,-8) -> (3,2,-8).
  const rt::Point3 p = b.scene.world_from_node(1).apply_point({1, 1, 1});
  CHECK_EQ(p.x, 3.0);
  CHECK_EQ(p.y, 2.0);
  CHECK_EQ(p.z, -8.0);
}

TEST(SceneBuilder, NamesAreUniqueAmongSiblings) {
  CHECK_EQ(build("a name x\nb name x\n"),
           std::string("b.scene:2:8: error: b: repeated name 'x' (first on line 1)"));
  CHECK_EQ(build("group name g\n  a name x\nend\na name x\n"), std::string(""));
  CHECK_EQ(build("a name p/q\n"), std::string("b.scene:1:8: error: a: name 'p/q' must not "
                                              "contain '/'"));
  CHECK_EQ(build("a material m\n"),
           std::string("b.scene:1:12: error: a: undefined material 'm' (define it first with "
                       "'material m …')"));
}

TEST(SceneBuilder, UnnamedNodesGetKindAndCounterSkippingUsedNames) {
  rt::SceneBuilder b("b.scene");
  for (const rt::Statement& s : statements("ball name ball2\nball\nball\n")) {
    REQUIRE(!b.add_node(s, nullptr));
  }
  auto done = b.finish();
  REQUIRE(std::holds_alternative<rt::Scene>(done));
  const rt::Scene& scene = std::get<rt::Scene>(done);
  CHECK_EQ(scene.nodes[1].name, std::string("ball1"));
  CHECK_EQ(scene.nodes[2].name, std::string("ball3"));
}

TEST(SceneBuilder, AnOpenGroupAtTheEnd) {
  CHECK_EQ(build("group name g\n  a\n"),
           std::string("b.scene:1:1: error: group: missing 'end' for group 'g'"));
}

}  // namespace

namespace {

// `depth` groups inside one another around one sphere, each moving it 1e-3 along x.
std::string nested_groups(std::size_t depth) {
  std::string text;
  for (std::size_t i = 0; i < depth; ++i) text += "group translate 1e-3 0 0\n";
  text += "sphere center 0 0 0 radius 1\n";
  for (std::size_t i = 0; i < depth; ++i) text += "end\n";
  return text;
}

}  // namespace

// Nesting costs linear time: each part composes its group's transform once, and update()
// flattens the tree in one pass (10^5 levels took minutes when each node walked to the root).
// The deepest nesting rayterm reads composes every level.
TEST(SceneBuilder, DeepNestingIsLinear) {
  const auto result = rt::parse_scene(nested_groups(rt::kMaxNestingDepth), "deep.scene");
  REQUIRE(std::holds_alternative<rt::Scene>(result));
  const rt::Scene& scene = std::get<rt::Scene>(result);
  REQUIRE(scene.primitives().size() == 1u);
  const rt::Point3 centre = scene.primitives()[0].world_from_object.apply_point({});
  CHECK_NEAR(centre.x, static_cast<double>(rt::kMaxNestingDepth) * 1e-3, 1e-9);
}

// One level more is refused at the group that passes the cap.
TEST(SceneBuilder, NestingPastTheCapIsRefused) {
  const auto result = rt::parse_scene(nested_groups(rt::kMaxNestingDepth + 1), "deep.scene");
  REQUIRE(std::holds_alternative<rt::ParseError>(result));
  CHECK_EQ(std::get<rt::ParseError>(result).to_string(),
           std::string("deep.scene:1001:1: error: group: more than 1000 groups inside one "
                       "another, the most rayterm reads"));
}

// An NFF file's shapes count against the scene's object cap like its own: the same file on
// two mesh lines is refused at the line that passes, not loaded at twice the cap.
TEST(SceneBuilder, NffPartsCountAgainstTheObjectCap) {
  const std::string nff =
      (std::filesystem::temp_directory_path() / "rayterm_many.nff").string();
  {
    std::ofstream out(nff, std::ios::binary);
    for (std::size_t i = 0; i < rt::kMaxObjects / 2 + 10; ++i) out << "s 0 0 0 1\n";
  }
  const std::string text = "mesh file " + nff + "\nmesh file " + nff + "\n";
  const auto r = rt::parse_scene(text, "t.scene");
  std::filesystem::remove(nff);
  REQUIRE(std::holds_alternative<rt::ParseError>(r));
  CHECK_EQ(std::get<rt::ParseError>(r).to_string(),
           std::string("t.scene:2:1: error: mesh: more than 250000 objects and groups, the most a "
                       "scene holds"));
}

// Materials are found by name through an index, not a scan (80,000 `material` lines took
// 23 s): at a size, each lookup still finds its own material, a repeat names its first
// line, and an NFF file's materials (added beside add_material) are found too.
TEST(SceneBuilder, ManyMaterialsAreEachFoundByName) {
  constexpr int kCount = 20'000;
  std::string text;
  for (int i = 0; i < kCount; ++i) text += "material m" + std::to_string(i) + "\n";
  text += "sphere center 0 0 0 radius 1 material m0\n";
  text += "sphere center 0 0 0 radius 1 material m" + std::to_string(kCount - 1) + "\n";
  const auto ok = rt::parse_scene(text, "t.scene");
  REQUIRE(std::holds_alternative<rt::Scene>(ok));
  const rt::Scene& scene = std::get<rt::Scene>(ok);
  REQUIRE(scene.nodes.size() == 2u);
  CHECK_EQ(scene.nodes[0].material, 1);
  CHECK_EQ(scene.nodes[1].material, kCount);
  CHECK_EQ(scene.materials[static_cast<std::size_t>(kCount)].name,
           "m" + std::to_string(kCount - 1));
  const auto repeated = rt::parse_scene(text + "material m7\n", "t.scene");
  REQUIRE(std::holds_alternative<rt::ParseError>(repeated));
  CHECK_EQ(std::get<rt::ParseError>(repeated).to_string(),
           "t.scene:" + std::to_string(kCount + 3) +
               ":10: error: material: repeated material name 'm7' (first on line 8)");
}

TEST(SceneBuilder, AnNffFilesMaterialsAreFoundByName) {
  const std::string nff =
      (std::filesystem::temp_directory_path() / "rayterm_mats.nff").string();
  {
    std::ofstream out(nff, std::ios::binary);
    out << "f 1 0 0 1 0 1 0 0\ns 0 0 0 1\nf 0 1 0 1 0 1 0 0\ns 0 0 0 1\n";
  }
  const std::string text = "material a\nmesh file " + nff + "\nmaterial b\n" +
                           "sphere center 0 0 0 radius 1 material rayterm_mats.nff:f2\n";
  const auto r = rt::parse_scene(text, "t.scene");
  std::filesystem::remove(nff);
  REQUIRE(std::holds_alternative<rt::Scene>(r));
  const rt::Scene& scene = std::get<rt::Scene>(r);
  const rt::SceneNode& last = scene.nodes.back();
  REQUIRE(last.material >= 0);
  CHECK_EQ(scene.materials[static_cast<std::size_t>(last.material)].name,
           std::string("rayterm_mats.nff:f2"));
}

// Lights have a cap of their own (they are not nodes): 3M `light ambient` lines took 360 MB
// before being refused. At the cap the scene is read; one more is refused at its line.
TEST(SceneBuilder, LightsPastTheCapAreRefused) {
  std::string text;
  for (std::size_t i = 0; i < rt::kMaxLights; ++i) text += "light ambient\n";
  text += "sphere center 0 0 0 radius 1\n";
  const auto at_cap = rt::parse_scene(text, "t.scene");
  REQUIRE(std::holds_alternative<rt::Scene>(at_cap));
  CHECK_EQ(std::get<rt::Scene>(at_cap).lights.size(), rt::kMaxLights);
  const auto past = rt::parse_scene(text + "light point position 0 1 0\n", "t.scene");
  REQUIRE(std::holds_alternative<rt::ParseError>(past));
  CHECK_EQ(std::get<rt::ParseError>(past).to_string(),
           "t.scene:" + std::to_string(rt::kMaxLights + 2) +
               ":1: error: light point: more than 100000 lights, the most a scene holds");
}

// The names a scene gives count against the names' caps (300 names of 1 MiB took 609 MB
// before a later line was refused): objects', groups' and materials' together, the error at
// the name that passes.
TEST(SceneBuilder, NamesPastTheByteCapAreRefused) {
  constexpr std::size_t kBytes = 1'040'000;  // 64 of them fit in 64 MiB, 65 do not
  std::string text;
  for (int i = 0; i < 32; ++i) {
    text += "sphere name " + std::string(kBytes - 3, 'n') + std::to_string(100 + i) +
            " center 0 0 0 radius 1\n";
  }
  for (int i = 0; i < 31; ++i) {
    text += "group name " + std::string(kBytes - 3, 'g') + std::to_string(100 + i) + "\nend\n";
  }
  text += "material " + std::string(kBytes, 'm') + "\n";
  const auto at_cap = rt::parse_scene(text, "t.scene");
  REQUIRE(std::holds_alternative<rt::Scene>(at_cap));
  const auto past = rt::parse_scene(text + "material " + std::string(kBytes, 'z') + "\n",
                                    "t.scene");
  REQUIRE(std::holds_alternative<rt::ParseError>(past));
  CHECK_EQ(std::get<rt::ParseError>(past).to_string(),
           std::string("t.scene:96:10: error: material: more than 1000000 object, group and "
                       "material names, or more than 64 MiB of them, in one scene: the most "
                       "rayterm reads"));
  const auto object = rt::parse_scene(
      text + "sphere center 0 0 0 radius 1 name " + std::string(kBytes, 'o') + "\n", "t.scene");
  REQUIRE(std::holds_alternative<rt::ParseError>(object));
  CHECK(std::get<rt::ParseError>(object).to_string().starts_with(
      "t.scene:96:35: error: sphere: more than 1000000 object, group and material names"));
}

// A mesh line counts as kMeshLineWeight objects (its node and mesh take about twice a node's
// memory: 249,999 tiny-mesh lines took 358 MB). With the cap all but one object full, a sphere
// still fits and a mesh line does not.
TEST(SceneBuilder, AMeshLineCountsAsTwoObjects) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  const std::string nff = (dir / "rayterm_fill.nff").string();
  const std::string obj = (dir / "rayterm_tiny.obj").string();
  {
    std::ofstream out(nff, std::ios::binary);
    // The mesh line's group counts 2, its spheres 1 each: the cap less one in all.
    for (std::size_t i = 0; i < rt::kMaxObjects - 1 - rt::kMeshLineWeight; ++i) {
      out << "s 0 0 0 1\n";
    }
    std::ofstream(obj, std::ios::binary) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  }
  const std::string text = "mesh file " + nff + "\n";
  const auto sphere = rt::parse_scene(text + "sphere center 0 0 0 radius 1\n", "t.scene");
  const auto mesh = rt::parse_scene(text + "mesh file " + obj + "\n", "t.scene");
  std::filesystem::remove(nff);
  std::filesystem::remove(obj);
  CHECK(std::holds_alternative<rt::Scene>(sphere));
  REQUIRE(std::holds_alternative<rt::ParseError>(mesh));
  CHECK_EQ(std::get<rt::ParseError>(mesh).to_string(),
           std::string("t.scene:2:1: error: mesh: more than 250000 objects and groups (a mesh "
                       "line counts as 2), the most a scene holds"));
}
