// The .scene parser.
//
// FORMAT. One statement per line: a keyword, then `key value…` pairs in any order. `#`
// starts a comment to the end of the line (also inside a word); blank lines are ignored;
// words are separated by spaces or tabs; CRLF line endings are accepted. Numbers are
// decimal ("1", "-2.5", "+3", ".5", "1e-3"), finite; colours are linear RGB (0..1 nominal,
// never negative); angles are in degrees.
//
//   camera eye X Y Z  at X Y Z  up X Y Z  (fov DEG | window W H)  distance D
//   background R G B
//   material NAME  color R G B  ambient KA  diffuse KD  specular KS  shininess N
//   light ambient  color R G B  intensity I
//   light point  position X Y Z  color R G B  intensity I
//   light directional  direction X Y Z  color R G B  intensity I
//   plane      name N  point X Y Z  normal X Y Z  material M
//   sphere     name N  center X Y Z  radius R  material M
//   ellipsoid  name N  center X Y Z  radii A B C  material M
//   quadric    name N  coefficients A B C D E F G H I J  material M
//   triangle   name N  v X Y Z  v X Y Z  v X Y Z  material M
//   cylinder   name N  base X Y Z  top X Y Z  radius R  material M  [open]
//   cone       name N  base X Y Z  apex X Y Z  radius R  material M  [open]
//   mesh       name N  file F.obj  material M  [smooth on|off]   (F relative to this file)
//   group      name N
//     …objects and groups…
//   end
//
// Syntax decisions:
//  - A material's name is the first word after `material` (the form); the keyed form
//    `material name NAME …` is accepted too, so every named thing can be written with
//    `name`. A material named like one of its keys must use the keyed form.
//  - The word after `light` is the light's kind: ambient, point or directional.
//  - A key takes the numbers that follow it up to the next key of the line, so a wrong
//    count is reported at the key. A name (`name`, `material`) is exactly the next word,
//    whatever it is.
//  - `v` is given exactly three times, in vertex order (the normal follows the right-hand
//    rule). `open` is a flag without values. No other key of the list above may repeat.
//  - Every object and group line also takes transform keys, which may repeat and apply in
//    the order written: `translate X Y Z`, `scale S` or `scale X Y Z` (no zero factor),
//    `rotate AX AY AZ DEG` optionally followed directly by `about X Y Z` (the axis through
//    that point, T_back · Q · T_go; without it, through the origin). So `scale 2 translate
//    0 0 -10` scales, then moves. A group's transform applies after its parts' own.
//  - Rotations are right-handed in a right-handed, y-up world: `rotate 0 1 0 90` turns +x
//    into -z.
//  - Names: material names are unique; object and group names are unique among the parts of
//    the same group (or at top level). A material is defined before it is used.
//
// Defaults:
//  - camera: eye 0 0 5, at 0 0 0, up 0 1 0, fov 45 (vertical, degrees), distance 1. With
//    `window W H` the projection window is W x H at `distance`.
//  - background: 0 0 0 (black).
//  - material: objects without `material` use the built-in material "default" (index 0:
//    color 0.8 0.8 0.8, ambient 0.1, diffuse 0.9, specular 0, shininess 32), which can also
//    be named explicitly; a new material starts from the same values.
//  - light: color 1 1 1, intensity 1. A scene with no `light` line at all gets an ambient
//    light of intensity 0.1 and a directional light travelling along -1 -1 -1 with
//    intensity 1, so a scene with only a sphere renders.
//  - names: an object or group without `name` is called KIND + counter (sphere1, sphere2,
//    group1, …), counting each kind over the file and skipping names its siblings use.
//  - no transform: the identity; `open` absent: capped.
//
// Errors are ParseError{file:line:column, message}; the column points at the offending
// word: the keyword for a missing key, the key for a wrong value count, the value for a bad
// number.
//
// STRUCTURE. tokenize() splits the text; each line's keyword selects a KeywordSpec from
// kKeywords, whose KeySpec table drives one generic pass that reads, counts and checks the
// values (read_statement); the keyword's handler then checks what involves several keys
// and adds to the scene. A new keyword is one key table, one handler and one row.
#include "scene/parser.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <system_error>
#include <utility>

#include "geometry/cone.h"
#include "geometry/cylinder.h"
#include "geometry/ellipsoid.h"
#include "geometry/mesh.h"
#include "geometry/plane.h"
#include "geometry/quadric.h"
#include "geometry/sphere.h"
#include "geometry/triangle.h"
#include "scene/obj_loader.h"
#include "scene/scene_builder.h"
#include "scene/source_file.h"
#include "scene/statement.h"
#include "scene/tokenizer.h"

namespace rt {

namespace {

// ---------------------------------------------------------------------------------------
// Key tables.

constexpr KeySpec kCameraKeys[] = {
    number_key("eye", 3),
    number_key("at", 3),
    number_key("up", 3, Rule::NonZeroVector),
    number_key("fov", 1, Rule::FieldOfView),
    number_key("window", 2, Rule::Positive),
    number_key("distance", 1, Rule::Positive),
};
constexpr KeySpec kBackgroundKeys[] = {number_key("", 3, Rule::NonNegative, 1)};
constexpr KeySpec kMaterialKeys[] = {
    word_key("name", 1),
    number_key("color", 3, Rule::NonNegative),
    number_key("ambient", 1, Rule::NonNegative),
    number_key("diffuse", 1, Rule::NonNegative),
    number_key("specular", 1, Rule::NonNegative),
    number_key("shininess", 1, Rule::NonNegative),
};
constexpr KeySpec kAmbientLightKeys[] = {
    number_key("color", 3, Rule::NonNegative),
    number_key("intensity", 1, Rule::NonNegative),
};
constexpr KeySpec kPointLightKeys[] = {
    number_key("position", 3, Rule::Any, 1),
    number_key("color", 3, Rule::NonNegative),
    number_key("intensity", 1, Rule::NonNegative),
};
constexpr KeySpec kDirectionalLightKeys[] = {
    number_key("direction", 3, Rule::NonZeroVector, 1),
    number_key("color", 3, Rule::NonNegative),
    number_key("intensity", 1, Rule::NonNegative),
};
constexpr KeySpec kPlaneKeys[] = {
    word_key("name"),
    number_key("point", 3, Rule::Any, 1),
    number_key("normal", 3, Rule::NonZeroVector, 1),
    word_key("material"),
};
constexpr KeySpec kSphereKeys[] = {
    word_key("name"),
    number_key("center", 3, Rule::Any, 1),
    number_key("radius", 1, Rule::Positive, 1),
    word_key("material"),
};
constexpr KeySpec kEllipsoidKeys[] = {
    word_key("name"),
    number_key("center", 3, Rule::Any, 1),
    number_key("radii", 3, Rule::Positive, 1),
    word_key("material"),
};
constexpr KeySpec kQuadricKeys[] = {
    word_key("name"),
    number_key("coefficients", 10, Rule::Any, 1),
    word_key("material"),
};
constexpr KeySpec kTriangleKeys[] = {
    word_key("name"),
    {"v", Values::Numbers, 3, -1, Rule::Any, 3, 3, {}},
    word_key("material"),
};
constexpr KeySpec kCylinderKeys[] = {
    word_key("name"),
    number_key("base", 3, Rule::Any, 1),
    number_key("top", 3, Rule::Any, 1),
    number_key("radius", 1, Rule::Positive, 1),
    word_key("material"),
    flag_key("open"),
};
constexpr KeySpec kConeKeys[] = {
    word_key("name"),
    number_key("base", 3, Rule::Any, 1),
    number_key("apex", 3, Rule::Any, 1),
    number_key("radius", 1, Rule::Positive, 1),
    word_key("material"),
    flag_key("open"),
};
constexpr KeySpec kMeshKeys[] = {
    word_key("name"),
    word_key("file", 1),
    word_key("material"),
    word_key("smooth"),
};
constexpr KeySpec kGroupKeys[] = {word_key("name")};

using Handler = std::optional<ParseError> (*)(SceneBuilder&, const Statement&);

struct KeywordSpec {
  std::string_view keyword;
  std::string_view kind;       // the word after the keyword that selects this spec, or ""
  bool leading_name = false;   // the first word is the value of `name` (material)
  bool transformable = false;  // takes the transform keys
  std::span<const KeySpec> keys;
  Handler handler = nullptr;
};

// ---------------------------------------------------------------------------------------
// Handlers: the checks that involve several keys, then the scene update.

std::optional<ParseError> handle_camera(SceneBuilder& b, const Statement& s) {
  if (const std::optional<int> first = b.first_line_of("camera")) {
    return s.error(
        s.keyword,
        "only one camera line is allowed (the first is on line " + std::to_string(*first) + ")");
  }
  CameraSpec c;
  c.eye = s.vec3("eye", c.eye);
  c.at = s.vec3("at", c.at);
  c.up = s.vec3("up", c.up);
  if (s.has("fov") && s.has("window")) {
    const Entry* fov = s.find("fov");
    const Entry* window = s.find("window");
    const Token& later = fov->key.column > window->key.column ? fov->key : window->key;
    return s.error(later, "give either 'fov DEG' or 'window W H', not both");
  }
  if (c.eye == c.at) {
    return s.error(s.has("at") ? s.where("at") : s.where("eye"),
                   "'eye' and 'at' are the same point (no view direction)");
  }
  // up must not be parallel to the view direction eye - at: |v × up| = 0.
  const Vec3 view = normalize(rescaled(c.eye - c.at));
  const Vec3 up = normalize(rescaled(c.up));
  if (length(cross(view, up)) <= 1e-9) {
    return s.error(s.where("up"), "'up' is parallel to the view direction (eye - at)");
  }
  if (const Entry* window = s.find("window")) {
    c.projection = CameraSpec::Projection::Window;
    c.window_width = window->numbers[0];
    c.window_height = window->numbers[1];
  }
  c.fov_degrees = s.number("fov", c.fov_degrees);
  c.distance = s.number("distance", c.distance);
  b.scene.camera = c;
  b.record_line_of("camera", s.line);
  return std::nullopt;
}

std::optional<ParseError> handle_background(SceneBuilder& b, const Statement& s) {
  if (const std::optional<int> first = b.first_line_of("background")) {
    return s.error(s.keyword,
                   "only one background line is allowed (the first is on line " +
                       std::to_string(*first) + ")");
  }
  const std::vector<double>& rgb = s.entries[0].numbers;
  b.scene.background = {rgb[0], rgb[1], rgb[2]};
  b.record_line_of("background", s.line);
  return std::nullopt;
}

std::optional<ParseError> handle_material(SceneBuilder& b, const Statement& s) {
  Material m;
  m.name = s.word("name");
  if (b.material_index(m.name)) {
    const std::optional<int> line = b.material_line(m.name);
    return s.error(s.find("name")->values[0],
                   "repeated material name '" + m.name + "' (" +
                       (line ? "first on line " + std::to_string(*line) : "a built-in material") +
                       ")");
  }
  m.color = s.vec3("color", m.color);
  m.ambient = s.number("ambient", m.ambient);
  m.diffuse = s.number("diffuse", m.diffuse);
  m.specular = s.number("specular", m.specular);
  m.shininess = s.number("shininess", m.shininess);
  b.add_material(m, s.line);
  return std::nullopt;
}

Light light_common(const Statement& s, LightKind kind) {
  Light light;
  light.kind = kind;
  light.color = s.vec3("color", light.color);
  light.intensity = s.number("intensity", light.intensity);
  return light;
}

std::optional<ParseError> handle_ambient_light(SceneBuilder& b, const Statement& s) {
  b.add_light(light_common(s, LightKind::Ambient));
  return std::nullopt;
}

std::optional<ParseError> handle_point_light(SceneBuilder& b, const Statement& s) {
  Light light = light_common(s, LightKind::Point);
  light.position = s.vec3("position", {});
  b.add_light(light);
  return std::nullopt;
}

std::optional<ParseError> handle_directional_light(SceneBuilder& b, const Statement& s) {
  Light light = light_common(s, LightKind::Directional);
  light.direction = normalize(rescaled(s.vec3("direction", {})));
  b.add_light(light);
  return std::nullopt;
}

std::optional<ParseError> handle_plane(SceneBuilder& b, const Statement& s) {
  const Vec3 normal = normalize(rescaled(s.vec3("normal", {})));
  return b.add_node(s, std::make_shared<Plane>(s.vec3("point", {}), normal));
}

std::optional<ParseError> handle_sphere(SceneBuilder& b, const Statement& s) {
  const auto shape = std::make_shared<Sphere>(s.vec3("center", {}), s.number("radius", 1));
  return b.add_node(s, shape);
}

std::optional<ParseError> handle_ellipsoid(SceneBuilder& b, const Statement& s) {
  const auto shape = std::make_shared<Ellipsoid>(s.vec3("center", {}), s.vec3("radii", {}));
  return b.add_node(s, shape);
}

std::optional<ParseError> handle_quadric(SceneBuilder& b, const Statement& s) {
  const Entry& e = *s.find("coefficients");
  std::array<double, 10> k{};
  bool any_quadratic_or_linear = false;
  for (int i = 0; i < 10; ++i) {
    k[i] = e.numbers[i];
    if (i < 9 && k[i] != 0) any_quadratic_or_linear = true;
  }
  if (!any_quadratic_or_linear) {
    return s.error(e.key, "coefficients A to I are all zero (no surface)");
  }
  return b.add_node(s, std::make_shared<Quadric>(k));
}

std::optional<ParseError> handle_triangle(SceneBuilder& b, const Statement& s) {
  Point3 p[3];
  int n = 0;
  for (const Entry& e : s.entries) {
    if (e.spec->name == "v") p[n++] = {e.numbers[0], e.numbers[1], e.numbers[2]};
  }
  // Zero area: |(P2-P1) × (P3-P1)| vanishes relative to the edge lengths (this also
  // catches a repeated vertex).
  const Vec3 e1 = rescaled(p[1] - p[0]);
  const Vec3 e2 = rescaled(p[2] - p[0]);
  if (length(cross(e1, e2)) <= 1e-12 * length(e1) * length(e2)) {
    return s.error(s.keyword, "the three vertices are collinear (zero area)");
  }
  return b.add_node(s, std::make_shared<Triangle>(p[0], p[1], p[2]));
}

std::optional<ParseError> handle_cylinder(SceneBuilder& b, const Statement& s) {
  const Point3 base = s.vec3("base", {});
  const Point3 top = s.vec3("top", {});
  if (base == top)
    return s.error(s.where("top"),
                   "'base' and 'top' are the same point "
                   "(zero-length axis)");
  const auto shape = std::make_shared<Cylinder>(base, top, s.number("radius", 1), !s.has("open"));
  return b.add_node(s, shape);
}

std::optional<ParseError> handle_cone(SceneBuilder& b, const Statement& s) {
  const Point3 base = s.vec3("base", {});
  const Point3 apex = s.vec3("apex", {});
  if (base == apex)
    return s.error(s.where("apex"),
                   "'base' and 'apex' are the same point "
                   "(zero-length axis)");
  const auto shape = std::make_shared<Cone>(base, apex, s.number("radius", 1), !s.has("open"));
  return b.add_node(s, shape);
}

// mesh: an OBJ file, its path relative to the scene file's folder. A file that cannot be
// opened is reported at the `file` value; errors inside it come back at OBJ-FILE:LINE:COL.
// Faces whose `usemtl` names a scene material get it (SceneNode::face_materials); the others
// use the line's `material`. Degenerate triangles are skipped by Mesh and counted in one
// warning.
std::optional<ParseError> handle_mesh(SceneBuilder& b, const Statement& s) {
  const Token& file = s.find("file")->values[0];
  MeshShading shading = MeshShading::Auto;
  if (const Entry* e = s.find("smooth")) {
    const std::string_view v = e->values[0].text;
    if (v != "on" && v != "off") {
      return s.error(e->values[0], "'smooth' takes 'on' or 'off', got '" + std::string(v) + "'");
    }
    shading = v == "on" ? MeshShading::Smooth : MeshShading::Flat;
  }
  std::filesystem::path path(std::string(file.text));
  if (path.is_relative()) path = std::filesystem::path(b.file()).parent_path() / path;
  // A file that cannot be read is reported at the `file` value; errors inside it at
  // OBJ-FILE:LINE:COL.
  const auto text = read_source_file(path.string(), "mesh file '" + path.string() + "'");
  if (auto* e = std::get_if<ParseError>(&text)) return s.error(file, e->message);
  auto loaded = parse_obj(std::get<std::string>(text), path.string());
  if (auto* e = std::get_if<ParseError>(&loaded)) return *e;
  const auto mesh = std::make_shared<const Mesh>(std::get<MeshData>(std::move(loaded)), shading);
  if (std::optional<ParseError> e = b.add_node(s, mesh)) return e;

  // usemtl names -> scene materials, per face; kept only when some face differs.
  SceneNode& node = b.scene.nodes.back();
  const MeshData& data = mesh->data();
  std::vector<int> by_name(data.material_names.size(), node.material);
  for (std::size_t i = 1; i < by_name.size(); ++i) {
    if (const auto index = b.material_index(data.material_names[i])) by_name[i] = *index;
  }
  bool any_differs = false;
  std::vector<int> faces(data.triangles.size());
  for (std::size_t f = 0; f < faces.size(); ++f) {
    faces[f] = by_name[data.triangles[f].material];
    any_differs = any_differs || faces[f] != node.material;
  }
  if (any_differs) node.face_materials = std::move(faces);
  if (const std::size_t n = mesh->degenerate_count()) {
    b.warnings.push_back(s.error(file, std::to_string(n) + " degenerate triangle" +
                                              (n == 1 ? "" : "s") + " skipped (zero area)"));
  }
  return std::nullopt;
}

std::optional<ParseError> handle_group(SceneBuilder& b, const Statement& s) {
  if (std::optional<ParseError> e = b.add_node(s, nullptr)) return e;
  b.open_group(s);
  return std::nullopt;
}

std::optional<ParseError> handle_end(SceneBuilder& b, const Statement& s) {
  if (!b.close_group()) return s.error(s.keyword, "'end' without an open 'group'");
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------
// The keyword table. Rows with the same keyword are told apart by their kind word.

const KeywordSpec kKeywords[] = {
    {"camera", "", false, false, kCameraKeys, handle_camera},
    {"background", "", false, false, kBackgroundKeys, handle_background},
    {"material", "", true, false, kMaterialKeys, handle_material},
    {"light", "ambient", false, false, kAmbientLightKeys, handle_ambient_light},
    {"light", "point", false, false, kPointLightKeys, handle_point_light},
    {"light", "directional", false, false, kDirectionalLightKeys, handle_directional_light},
    {"plane", "", false, true, kPlaneKeys, handle_plane},
    {"sphere", "", false, true, kSphereKeys, handle_sphere},
    {"ellipsoid", "", false, true, kEllipsoidKeys, handle_ellipsoid},
    {"quadric", "", false, true, kQuadricKeys, handle_quadric},
    {"triangle", "", false, true, kTriangleKeys, handle_triangle},
    {"cylinder", "", false, true, kCylinderKeys, handle_cylinder},
    {"cone", "", false, true, kConeKeys, handle_cone},
    {"mesh", "", false, true, kMeshKeys, handle_mesh},
    {"group", "", false, true, kGroupKeys, handle_group},
    {"end", "", false, false, {}, handle_end},
};

// One line: find its keyword (and kind), read it, hand it to the handler.
std::optional<ParseError> parse_line(SceneBuilder& b, const TokenLine& line) {
  const Token& keyword = line.tokens[0];
  std::vector<const KeywordSpec*> rows;
  for (const KeywordSpec& k : kKeywords) {
    if (k.keyword == keyword.text) rows.push_back(&k);
  }
  if (rows.empty()) {
    std::vector<std::string_view> known;
    for (const KeywordSpec& k : kKeywords) {
      if (known.empty() || known.back() != k.keyword) known.push_back(k.keyword);
    }
    return b.error(
        line.number, keyword,
        "unknown keyword '" + std::string(keyword.text) + "' (expected " + or_list(known) + ")");
  }
  Statement s;
  s.file = b.file();
  s.line = line.number;
  s.keyword = keyword;
  s.label = std::string(keyword.text);
  const KeywordSpec* spec = rows[0];
  std::size_t first = 1;
  if (!spec->kind.empty()) {
    // light KIND: the second word picks the row.
    std::vector<std::string_view> kinds;
    for (const KeywordSpec* r : rows) kinds.push_back(r->kind);
    if (line.tokens.size() < 2) {
      return s.error(keyword, "missing kind (expected " + or_list(kinds) + ")");
    }
    const Token& kind = line.tokens[1];
    spec = nullptr;
    for (const KeywordSpec* r : rows) {
      if (r->kind == kind.text) spec = r;
    }
    if (!spec) {
      return s.error(
          kind,
          "unknown kind '" + std::string(kind.text) + "' (expected " + or_list(kinds) + ")");
    }
    s.label += " " + std::string(spec->kind);
    first = 2;
  }
  const StatementForm form{spec->keys, spec->transformable ? transform_keys()
                                                           : std::span<const KeySpec>(),
                           spec->leading_name};
  const std::span<const Token> words = std::span<const Token>(line.tokens).subspan(first);
  if (std::optional<ParseError> e = read_keys(words, form, s)) return e;
  return spec->handler(b, s);
}

}  // namespace

std::variant<Scene, ParseError> parse_scene(std::string_view text, const std::string& file_name) {
  return parse_scene(text, file_name, nullptr);
}

std::variant<Scene, ParseError> parse_scene(std::string_view text, const std::string& file_name,
                                            std::vector<ParseError>* warnings) {
  SceneBuilder b(file_name);
  for (const TokenLine& line : tokenize(text)) {
    if (std::optional<ParseError> e = parse_line(b, line)) return *e;
  }
  if (warnings) *warnings = b.warnings;
  return b.finish();
}

std::variant<Scene, ParseError> load_scene_file(const std::string& path) {
  return load_scene_file(path, nullptr);
}

std::variant<Scene, ParseError> load_scene_file(const std::string& path,
                                                std::vector<ParseError>* warnings) {
  std::variant<std::string, ParseError> text = read_source_file(path);
  if (auto* e = std::get_if<ParseError>(&text)) return std::move(*e);
  return parse_scene(std::get<std::string>(text), path, warnings);
}

}  // namespace rt
