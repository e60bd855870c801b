// Statements into a Scene: the bookkeeping every keyword shares.
#include "scene/scene_builder.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <system_error>

#include "scene/limits.h"
#include "scene/quote.h"

namespace rt {

namespace {

constexpr KeySpec kTransformKeys[] = {
    {"translate", Values::Numbers, 3, -1, Rule::Any, 0, kUnlimited, {}},
    {"scale", Values::Numbers, 1, 3, Rule::NonZero, 0, kUnlimited, {}},
    {"rotate", Values::Numbers, 4, -1, Rule::RotateAxis, 0, kUnlimited, {}},
    {"about", Values::Numbers, 3, -1, Rule::Any, 0, kUnlimited, "rotate"},
};

// The largest magnitude among the entries of an affine matrix (its last row is 0 0 0 1);
// NaN if one is NaN.
double largest_entry(const Mat4& a) {
  double largest = 0.0;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 4; ++j) {
      const double e = std::fabs(a.m[i][j]);
      if (std::isnan(e)) return e;
      largest = std::max(largest, e);
    }
  }
  return largest;
}

// A number in the shortest form that reads back the same, for messages.
std::string shortest(double v) {
  std::array<char, 32> text{};
  const std::to_chars_result r = std::to_chars(text.data(), text.data() + text.size(), v);
  return std::string(text.data(), r.ptr);
}

// The transform keys of a line, composed in the order written: each step applies after the
// ones before it, parent_from_local = step_n · … · step_1.
Transform transform_of(const Statement& s) {
  Transform parent_from_local;
  for (std::size_t i = 0; i < s.entries.size(); ++i) {
    const Entry& e = s.entries[i];
    const std::vector<double>& n = e.numbers;
    Transform step;
    if (e.spec->name == "translate") {
      step = Transform::translate({n[0], n[1], n[2]});
    } else if (e.spec->name == "scale") {
      step = Transform::scale(n.size() == 1 ? Vec3{n[0], n[0], n[0]} : Vec3{n[0], n[1], n[2]});
    } else if (e.spec->name == "rotate") {
      // Degrees at the edge, radians inside.
      const Vec3 axis = rescaled({n[0], n[1], n[2]});
      const Quaternion q = Quaternion::from_axis_angle(axis, n[3] * std::numbers::pi / 180.0);
      Point3 about;
      if (i + 1 < s.entries.size() && s.entries[i + 1].spec->name == "about") {
        const std::vector<double>& p = s.entries[i + 1].numbers;
        about = {p[0], p[1], p[2]};
      }
      step = Transform::rotate_about(q, about);
    } else {
      continue;
    }
    parent_from_local = step * parent_from_local;
  }
  return parent_from_local;
}

// Each number of a line is within ±1e30 and each scale factor at least 1e-30, but the steps
// of a line and of its groups multiply. The transform a node ends with must keep to the same
// bounds, and so must its inverse (it scales the object-space rays), or the intersections
// over- or underflow.
std::optional<ParseError> check_composed(const Statement& s, const Transform& world) {
  if (const double e = largest_entry(world.matrix()); !(e <= kMaxSceneNumber)) {
    return s.error(s.keyword, "with its groups' transforms, its transform reaches " + shortest(e) +
                                  ", beyond ±1e30 (keep the composed scales and moves within it)");
  }
  if (const double e = largest_entry(world.inverse_matrix()); !(e <= kMaxSceneNumber)) {
    return s.error(s.keyword, "with its groups' transforms, its transform scales by about " +
                                  shortest(1.0 / e) +
                                  ", below 1e-30 (keep the composed scales above it)");
  }
  return std::nullopt;
}

// A bounded shape's world box must also keep within ±1e30, the range the top-level BVH
// stores its boxes in as floats (a sphere of radius 1e30 moved by 1e30 is not).
std::optional<ParseError> check_bounds(const Statement& s, const Shape& shape,
                                       const Transform& world) {
  const Aabb object = shape.bounds();
  if (!object.is_finite()) return std::nullopt;  // unbounded shapes are never in the tree
  const Aabb box = world.is_identity() ? object : object.transformed(world.matrix());
  const double reach = std::max(largest_magnitude(box.lo), largest_magnitude(box.hi));
  if (box.is_finite() && reach <= kMaxSceneNumber) return std::nullopt;
  return s.error(s.keyword, "with its transforms, its bounds reach " + shortest(reach) +
                                ", beyond ±1e30 (keep the object and its moves within it)");
}

}  // namespace

std::span<const KeySpec> transform_keys() { return kTransformKeys; }

std::optional<int> SceneBuilder::first_line_of(std::string_view keyword) const {
  const auto it = single_lines_.find(std::string(keyword));
  if (it == single_lines_.end()) return std::nullopt;
  return it->second;
}

void SceneBuilder::record_line_of(std::string_view keyword, int line) {
  single_lines_.emplace(std::string(keyword), line);
}

std::optional<int> SceneBuilder::material_index(const std::string& name) const {
  const MaterialEntry* m = material_entry(name);
  if (!m) return std::nullopt;
  return m->index;
}

std::optional<int> SceneBuilder::material_line(const std::string& name) const {
  const MaterialEntry* m = material_entry(name);
  if (!m || m->line == 0) return std::nullopt;
  return m->line;
}

const SceneBuilder::MaterialEntry* SceneBuilder::material_entry(const std::string& name) const {
  // Index the materials added since the last lookup (an NFF file's are pushed directly, with
  // no line); a name keeps its first index, as a scan from the start would find. A scan per
  // lookup was quadratic: 80,000 `material` lines took 23 s.
  for (; materials_indexed_ < scene.materials.size(); ++materials_indexed_) {
    materials_.emplace(scene.materials[materials_indexed_].name,
                       MaterialEntry{static_cast<int>(materials_indexed_), 0});
  }
  const auto it = materials_.find(name);
  return it == materials_.end() ? nullptr : &it->second;
}

void SceneBuilder::add_material(const Material& m, int line) {
  material_entry(m.name);  // the materials before it indexed, so that it gets its line
  scene.materials.push_back(m);
  materials_.emplace(m.name, MaterialEntry{static_cast<int>(materials_indexed_++), line});
}

std::optional<ParseError> SceneBuilder::count_name(const Statement& s, const Token& name) {
  // Without a cap, 300 names of 1 MiB took 609 MB before a later line was refused.
  if (passes_name_caps(names_given_, name_bytes_, name.text.size())) {
    return s.error(name, too_many_scene_names_message());
  }
  ++names_given_;
  name_bytes_ += name.text.size();
  return std::nullopt;
}

std::optional<ParseError> SceneBuilder::add_light(const Statement& s, const Light& light) {
  if (scene.lights.size() >= kMaxLights) return s.error(s.keyword, too_many_lights_message());
  scene.lights.push_back(light);
  any_light_line_ = true;
  return std::nullopt;
}

std::optional<ParseError> SceneBuilder::count_against_caps(const Statement& s, const Shape* shape,
                                                           std::size_t weight) {
  // The caps (scene/limits.h), checked before the node is made.
  const std::size_t objects = scene.nodes.size() + mesh_line_extra_;
  if (weight > kMaxObjects - std::min(objects, kMaxObjects)) {
    const std::string counts = weight > 1 ? " (a mesh line counts as " + std::to_string(weight) +
                                                ")"
                                          : "";
    return s.error(s.keyword, "more than " + std::to_string(kMaxObjects) +
                                  " objects and groups" + counts + ", the most a scene holds");
  }
  mesh_line_extra_ += weight - 1;
  if (!shape) return std::nullopt;
  triangles_ += shape->triangle_count();
  if (triangles_ > kMaxTriangles) {
    return s.error(s.keyword, too_many_triangles_message("in one scene"));
  }
  vertices_ += shape->vertex_count();
  if (vertices_ > kMaxSceneVertices) {
    return s.error(s.keyword,
                   too_many_vertices_message("vertices", "in one scene", kMaxSceneVertices));
  }
  return std::nullopt;
}

std::optional<ParseError> SceneBuilder::add_node(const Statement& s,
                                                 std::shared_ptr<const Shape> shape,
                                                 std::size_t weight) {
  if (!shape && open_groups_.size() >= kMaxNestingDepth) {
    return s.error(s.keyword, "more than " + std::to_string(kMaxNestingDepth) +
                                  " groups inside one another, the most rayterm reads");
  }
  if (std::optional<ParseError> e = count_against_caps(s, shape.get(), weight)) return e;
  SceneNode node;
  node.parent = open_groups_.empty() ? -1 : open_groups_.back().node;
  node.parent_from_local = transform_of(s);
  node.shape = std::move(shape);
  if (const Entry* m = s.find("material")) {
    const std::string name(m->values[0].text);
    const std::optional<int> index = material_index(name);
    if (!index) {
      // The hint repeats the name only where it reads as typed (short and printable).
      const std::string hint = quoted_word(name) == "'" + name + "'"
                                   ? "(define it first with 'material " + name + " …')"
                                   : "(define it first with a 'material' line)";
      return s.error(m->values[0], "undefined material " + quoted_word(name) + " " + hint);
    }
    node.material = *index;
  }
  if (const Entry* n = s.find("name")) {
    if (std::optional<ParseError> e = count_name(s, n->values[0])) return e;
    node.name = std::string(n->values[0].text);
    // '/' joins a part to its groups in paths ("snowman/nose"), so it cannot be in a name.
    if (node.name.find('/') != std::string::npos)
      return s.error(n->values[0], "name " + quoted_word(node.name) + " must not contain '/'");
    const auto [it, fresh] = names_.emplace(std::pair{node.parent, node.name}, s.line);
    if (!fresh) {
      return s.error(n->values[0], "repeated name " + quoted_word(node.name) + " (first on line " +
                                       std::to_string(it->second) + ")");
    }
  }
  const Transform world = open_groups_.empty()
                              ? node.parent_from_local
                              : open_groups_.back().world_from_group * node.parent_from_local;
  if (std::optional<ParseError> e = check_composed(s, world)) return e;
  if (node.shape) {
    if (std::optional<ParseError> e = check_bounds(s, *node.shape, world)) return e;
  }
  last_world_ = world;
  const int index = static_cast<int>(scene.nodes.size());
  if (node.parent >= 0) scene.nodes[node.parent].children.push_back(index);
  kinds_.emplace_back(s.keyword.text);
  scene.nodes.push_back(std::move(node));
  return std::nullopt;
}

std::optional<ParseError> SceneBuilder::add_part(const Statement& s, int group, SceneNode node) {
  // A file's parts count against the scene's caps like the scene's own objects: the same
  // file named on many mesh lines must not pass them.
  if (std::optional<ParseError> e = count_against_caps(s, node.shape.get(), 1)) return e;
  node.parent = group;
  const Transform world = scene.world_from_node(group) * node.parent_from_local;
  if (std::optional<ParseError> e = check_composed(s, world)) return e;
  if (node.shape) {
    if (std::optional<ParseError> e = check_bounds(s, *node.shape, world)) return e;
  }
  // Not in names_: a file names all its parts, and no other node joins their group, so no
  // name is ever checked against them (250,000 spheres of an NFF file took 25 MB more).
  const int index = static_cast<int>(scene.nodes.size());
  scene.nodes[group].children.push_back(index);
  kinds_.emplace_back(node.shape ? node.shape->kind_name() : "group");
  scene.nodes.push_back(std::move(node));
  return std::nullopt;
}

void SceneBuilder::open_group(const Statement& s) {
  open_groups_.push_back(
      {static_cast<int>(scene.nodes.size()) - 1, s.line, s.keyword.column, last_world_});
}

bool SceneBuilder::close_group() {
  if (open_groups_.empty()) return false;
  open_groups_.pop_back();
  return true;
}

bool SceneBuilder::may_keep_pipe() const {
  if (!may_stand_in()) return false;
  return !first_mesh() || !open_groups_.empty() || text_may_wait || statement_follows();
}

bool SceneBuilder::must_stand_in(const std::string& path, std::uint64_t bytes,
                                 SourceRecord* record) const {
  if (!may_stand_in()) return false;
  const std::uint64_t budget = reading.store_budget_bytes;
  if (bytes <= budget && kept_bytes_ <= budget - bytes) return false;
  std::error_code ignored;
  const bool regular = !record && std::filesystem::is_regular_file(path, ignored);
  if (!record && !regular) return false;
  // The text is asked last: peeking may wait for the next line of a scene read from a pipe.
  if (first_mesh() && open_groups_.empty() && !statement_follows()) return false;
  if (record && record->lost()) record->refuse();
  return true;
}

std::optional<ParseError> SceneBuilder::unclosed_group() const {
  if (open_groups_.empty()) return std::nullopt;
  const OpenGroup& g = open_groups_.back();
  const std::string& name = scene.nodes[g.node].name;
  const std::string which = name.empty() ? "this group" : "group " + quoted_word(name);
  return error(g.line, Token{{}, g.column}, "group: missing 'end' for " + which);
}

std::variant<Scene, ParseError> SceneBuilder::finish() {
  if (std::optional<ParseError> e = unclosed_group()) return *e;
  name_unnamed_nodes();
  if (!any_light_line_) add_default_lights();
  scene.update();
  return std::move(scene);
}

// KIND + counter, counting each kind over the file and skipping names already used among the
// node's siblings (explicit names are all known by now, so none can clash later).
void SceneBuilder::name_unnamed_nodes() {
  std::map<std::string, int> counters;
  for (int i = 0; i < static_cast<int>(scene.nodes.size()); ++i) {
    SceneNode& node = scene.nodes[i];
    if (!node.name.empty()) continue;
    int& counter = counters[kinds_[i]];
    std::string candidate;
    do {
      candidate = kinds_[i] + std::to_string(++counter);
    } while (names_.contains({node.parent, candidate}));
    names_.emplace(std::pair{node.parent, candidate}, 0);
    node.name = candidate;
  }
}

void SceneBuilder::add_default_lights() {
  Light ambient;
  ambient.kind = LightKind::Ambient;
  ambient.intensity = 0.1;
  Light sun;
  sun.kind = LightKind::Directional;
  sun.direction = normalize(Vec3{-1, -1, -1});
  sun.intensity = 1.0;
  scene.lights = {ambient, sun};
}

}  // namespace rt
