// The keyword table and its handlers: each handler checks what involves several keys of its
// statement, then adds to the scene through the SceneBuilder.
#include "scene/keywords.h"

#include <algorithm>
#include <bit>
#include <array>
#include <cassert>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "geometry/cone.h"
#include "geometry/cylinder.h"
#include "geometry/ellipsoid.h"
#include "geometry/mesh.h"
#include "geometry/plane.h"
#include "geometry/quadric.h"
#include "geometry/sphere.h"
#include "geometry/triangle.h"
#include "scene/distinct_count.h"
#include "scene/fnv1a.h"
#include "scene/limits.h"
#include "scene/line_blocks.h"
#include "scene/mesh_file.h"
#include "scene/nff_loader.h"
#include "scene/scene_builder.h"
#include "scene/source_file.h"
#include "scene/quote.h"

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
// An axial shape's keys: name, base, then the far end of its axis.
constexpr std::size_t kAxisEndKey = 2;
static_assert(kCylinderKeys[kAxisEndKey].name == "top" && kConeKeys[kAxisEndKey].name == "apex");

constexpr KeySpec kMeshKeys[] = {
    word_key("name"),
    word_key("file", 1),
    word_key("material"),
    word_key("smooth"),
};
constexpr KeySpec kGroupKeys[] = {word_key("name")};

// ---------------------------------------------------------------------------------------
// Handlers.

std::optional<ParseError> handle_camera(SceneBuilder& b, const Statement& s, const KeywordRow&) {
  if (const std::optional<int> first = b.first_line_of("camera")) {
    return s.error(s.keyword, "only one camera line is allowed (the first is on line " +
                                  std::to_string(*first) + ")");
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
  if (!is_direction(c.eye - c.at)) {
    return s.error(s.has("at") ? s.where("at") : s.where("eye"),
                   "the view direction (eye - at) " + too_short());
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

std::optional<ParseError> handle_background(SceneBuilder& b, const Statement& s,
                                            const KeywordRow&) {
  if (const std::optional<int> first = b.first_line_of("background")) {
    return s.error(s.keyword, "only one background line is allowed (the first is on line " +
                                  std::to_string(*first) + ")");
  }
  const std::vector<double>& rgb = s.entries[0].numbers;
  b.scene.background = {rgb[0], rgb[1], rgb[2]};
  b.record_line_of("background", s.line);
  return std::nullopt;
}

std::optional<ParseError> handle_material(SceneBuilder& b, const Statement& s, const KeywordRow&) {
  Material m;
  m.name = s.word("name");
  if (b.material_index(m.name)) {
    const std::optional<int> line = b.material_line(m.name);
    return s.error(s.find("name")->values[0],
                   "repeated material name " + quoted_word(m.name) + " (" +
                       (line ? "first on line " + std::to_string(*line) : "a built-in material") +
                       ")");
  }
  m.color = s.vec3("color", m.color);
  m.ambient = s.number("ambient", m.ambient);
  m.diffuse = s.number("diffuse", m.diffuse);
  m.specular = s.number("specular", m.specular);
  m.shininess = s.number("shininess", m.shininess);
  if (std::optional<ParseError> e = b.count_name(s, s.find("name")->values[0])) return e;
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

std::optional<ParseError> handle_ambient_light(SceneBuilder& b, const Statement& s,
                                               const KeywordRow&) {
  return b.add_light(s, light_common(s, LightKind::Ambient));
}

std::optional<ParseError> handle_point_light(SceneBuilder& b, const Statement& s,
                                             const KeywordRow&) {
  Light light = light_common(s, LightKind::Point);
  light.position = s.vec3("position", {});
  return b.add_light(s, light);
}

std::optional<ParseError> handle_directional_light(SceneBuilder& b, const Statement& s,
                                                   const KeywordRow&) {
  Light light = light_common(s, LightKind::Directional);
  light.direction = normalize(rescaled(s.vec3("direction", {})));
  return b.add_light(s, light);
}

std::optional<ParseError> handle_plane(SceneBuilder& b, const Statement& s, const KeywordRow&) {
  const Vec3 normal = normalize(rescaled(s.vec3("normal", {})));
  return b.add_node(s, std::make_shared<Plane>(s.vec3("point", {}), normal));
}

std::optional<ParseError> handle_sphere(SceneBuilder& b, const Statement& s, const KeywordRow&) {
  const auto shape = std::make_shared<Sphere>(s.vec3("center", {}), s.number("radius", 1));
  return b.add_node(s, shape);
}

std::optional<ParseError> handle_ellipsoid(SceneBuilder& b, const Statement& s, const KeywordRow&) {
  const auto shape = std::make_shared<Ellipsoid>(s.vec3("center", {}), s.vec3("radii", {}));
  return b.add_node(s, shape);
}

std::optional<ParseError> handle_quadric(SceneBuilder& b, const Statement& s, const KeywordRow&) {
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

std::optional<ParseError> handle_triangle(SceneBuilder& b, const Statement& s, const KeywordRow&) {
  Point3 p[3];
  const Token* key[3] = {};
  int n = 0;
  for (const Entry& e : s.entries) {
    if (e.spec->name == "v") {
      key[n] = &e.key;
      p[n++] = {e.numbers[0], e.numbers[1], e.numbers[2]};
    }
  }
  // Zero area: |(P2-P1) × (P3-P1)| vanishes relative to the edge lengths (this also
  // catches a repeated vertex).
  // Each edge from P1 must be a direction first, or rescaling it overflows.
  for (int i = 1; i < 3; ++i) {
    const Vec3 edge = p[i] - p[0];
    if (edge != Vec3{} && !is_direction(edge)) {
      return s.error(*key[i], "the edge from the first vertex to this one " + too_short());
    }
  }
  const Vec3 e1 = rescaled(p[1] - p[0]);
  const Vec3 e2 = rescaled(p[2] - p[0]);
  if (length(cross(e1, e2)) <= 1e-12 * length(e1) * length(e2)) {
    return s.error(s.keyword, "the three vertices are collinear (zero area)");
  }
  return b.add_node(s, std::make_shared<Triangle>(p[0], p[1], p[2]));
}

// cylinder and cone: an axis from `base` to the far end the row names (`top`, `apex`), a
// radius, and caps unless `open`.
template <typename AxialShape>
std::optional<ParseError> handle_axial(SceneBuilder& b, const Statement& s, const KeywordRow& row) {
  const std::string_view end = row.keys[kAxisEndKey].name;
  const Point3 base = s.vec3("base", {});
  const Point3 far_end = s.vec3(end, {});
  if (base == far_end) {
    return s.error(s.where(end),
                   "'base' and " + quoted_word(end) + " are the same point (zero-length axis)");
  }
  if (!is_direction(far_end - base)) {
    return s.error(s.where(end), "the axis from 'base' to " + quoted_word(end) + " " + too_short());
  }
  return b.add_node(
      s, std::make_shared<AxialShape>(base, far_end, s.number("radius", 1), !s.has("open")));
}

// usemtl names -> scene materials, per face (scene materials first, then the OBJ's .mtl
// ones built on the node's material); kept only when some face differs from the node's own.
void map_face_materials(SceneBuilder& b, const MeshData& data, const MeshFile& file,
                        SceneNode& node) {
  const Material base = b.scene.materials[node.material];
  std::vector<int> faces =
      face_materials(data, file, b.scene.materials, base, node.material,
                     [&](const std::string& name) { return b.material_index(name); },
                     "in the scene or its material files", b.warnings);
  if (std::any_of(faces.begin(), faces.end(), [&](int m) { return m != node.material; })) {
    node.face_materials = std::move(faces);
  }
}

// FNV-1a over what an NFF file gives a scene besides its polygons' geometry: its materials (by
// NffScene::materials_hash), its spheres' and cones' count, materials (the file's own indices)
// and bounds (by NffScene::leaves_hash: both known whether or not its scene held them), the
// polygons' node material and the material of each polygon's face (by
// NffScene::face_materials_hash, known whether or not the polygons were held). A file read
// again must give the same, or it changed.
std::uint64_t nff_fingerprint(const NffScene& nff) {
  std::uint64_t h = kFnv1aBasis;
  const auto add = [&h](std::uint64_t word) { fnv1a_add(h, word); };
  add(nff.materials);
  add(nff.materials_hash);
  add(nff.leaves);
  add(nff.leaves_hash);
  if (nff.polygons_node >= 0) {
    add(static_cast<std::uint64_t>(nff.scene.nodes[nff.polygons_node].material));
    add(nff.face_materials_hash);
  }
  return h;
}

// What a mesh that stands in gives the scene's checks, without its triangles: the counts
// (after welding, for `smooth on`), the bounds and left-out triangles as Mesh finds them (the
// union of the hittable_box of each triangle, and those that have none), and which material
// names its faces use.
struct StandInCounts {
  std::size_t triangles = 0;
  std::size_t vertices = 0;
  std::size_t degenerate = 0;
  Aabb bounds;
  std::vector<bool> names_used;  // per MeshData::material_names entry
  std::size_t held = 0;          // triangles held at once before they were folded
};

// One triangle into the counts, its corners as welding leaves them when `welded` (-0.0 made
// 0.0; weld_vertices keeps the first of equal positions, all of them the same then).
void fold_corners(StandInCounts& c, const std::array<Point3, 3>& p, std::uint32_t material,
                  bool welded) {
  const auto corner = [&](int k) { return welded ? p[k] + Vec3{0.0, 0.0, 0.0} : p[k]; };
  if (const std::optional<Aabb> box = hittable_box(corner(0), corner(1), corner(2))) {
    c.bounds.expand(*box);
  } else {
    ++c.degenerate;
  }
  ++c.triangles;
  if (material >= c.names_used.size()) c.names_used.resize(std::size_t{material} + 1);
  c.names_used[material] = true;
}

void fold_triangle(StandInCounts& c, const MeshData& mesh, const MeshTriangle& t, bool welded) {
  const std::vector<Point3>& p = mesh.positions;
  fold_corners(c, {p[t.v[0]], p[t.v[1]], p[t.v[2]]}, t.material, welded);
}

// The same, its corners from the positions a stand-in holds outside its mesh.
void fold_triangle(StandInCounts& c, const HeldPositions& p, const MeshTriangle& t,
                   bool welded) {
  fold_corners(c, {p[t.v[0]], p[t.v[1]], p[t.v[2]]}, t.material, welded);
}

// The counts of a mesh held whole (welded already, if it is to be).
StandInCounts counts_of(const MeshData& data) {
  StandInCounts c;
  for (const MeshTriangle& t : data.triangles) fold_triangle(c, data, t, false);
  c.vertices = data.positions.size();
  c.held = data.triangles.size();
  return c;
}

// The triangle sink of a mesh line's reading (ReadLimits::triangle_sink) when the mesh may
// stand in. It stores the triangles until the mesh must stand in (SceneBuilder::must_stand_in,
// asked as the mesh gets its first triangle and each time their count doubles, a welded one's
// at each eighth between too, when every corner is read), then folds those and each that
// follows into StandInCounts, in the order read, and lets them go with the normals and
// colours; an STL's positions, three a triangle, go too (for `smooth on`, into distinct(),
// which counts those welding leaves). A reader that keeps only the positions its faces name
// keeps them in held() (ReadLimits::held_positions), so that those past what the store budget
// has left wait in a temporary file. A storing pass that begins again (a PLY that gave up)
// starts it again (restart, told by ReadLimits::on_store).
class StandInFold {
 public:
  StandInFold(const SceneBuilder& b, std::string path, MeshShading shading,
              SourceRecord* record)
      : b_(b), path_(std::move(path)), shading_(shading), record_(record) {}
  void own_positions(bool stl) {
    stl_ = stl;
    own_positions_ = stl;
  }
  void restart() {
    folding_ = false;
    counts_ = {};
    dropped_ = 0;
    held_ = HeldPositions();
  }
  HeldPositions& held() { return held_; }
  // Where a smooth mesh counts its distinct positions (ReadLimits::distinct_positions).
  DistinctCount& distinct() { return distinct_; }
  // Why the positions kept in a temporary file could not be read back, if they could not.
  const std::optional<std::string>& read_back_error() const {
    return held_.error() ? held_.error() : distinct_.error();
  }
  void take(MeshData& mesh, const MeshTriangle& t);
  // ReadLimits::stands_in: whether a mesh that takes at least `bytes` must stand in, asked
  // before its positions are read; so, it folds from its first triangle. A smooth mesh's
  // reader adds each position it reads to distinct() (named by faces or not); an STL names
  // every one: never asked.
  bool stands_in(std::uint64_t bytes) {
    if (stl_ || !b_.must_stand_in(path_, bytes, record_)) return false;
    folding_ = true;
    return true;
  }
  // ReadLimits::positions_left_out: positions the reader let go, counted with the mesh's.
  void positions_left_out(std::size_t count) { dropped_ += count; }
  // After a reading that folded: the counts, with the triangles still held (whose corners
  // were not all read when they came) folded now. nullopt when nothing was folded.
  std::optional<StandInCounts> finish(MeshData& mesh);

 private:
  bool welded() const { return shading_ == MeshShading::Smooth; }
  // What the mesh read so far will take, never more than the plain load's prediction once
  // the mesh is read whole and welded: a smooth mesh's positions count nothing (welding may
  // merge them), so that the fold never stands in a mesh the plain load keeps.
  std::uint64_t estimate(const MeshData& mesh) const {
    return welded() ? Mesh::predicted_bytes_at_least(mesh.triangles.size())
                    : Mesh::predicted_bytes(mesh, shading_);
  }
  // The same for a welded mesh of n triangles read and one more coming, their room grown to
  // `grown`: the plain load's mesh has at least n + 1 of them and that room, which its
  // prediction counts (mesh_data_bytes), so at least this.
  static std::uint64_t grown_estimate(std::uint64_t n, std::uint64_t grown) {
    assert(grown >= n + 1);
    return Mesh::predicted_bytes_at_least(n + 1) + (grown - n - 1) * sizeof(MeshTriangle);
  }
  bool corners_read(const MeshData& mesh, const MeshTriangle& t) const {
    const std::size_t n = held_.active() ? held_.size() : mesh.positions.size();
    return t.v[0] < n && t.v[1] < n && t.v[2] < n;
  }
  // Once a held position could not be read back, nothing more is folded: the reading stops
  // at its next read (SourceStream::read) and the mesh is refused (read_back_error).
  void fold_one(const MeshData& mesh, const MeshTriangle& t) {
    if (held_.error()) return;
    if (held_.active()) return fold_triangle(counts_, held_, t, welded());
    fold_triangle(counts_, mesh, t, welded());
  }
  void start_folding(MeshData& mesh, const MeshTriangle& t);
  void fold(MeshData& mesh, const MeshTriangle& t);
  // The positions in the mesh let go: counted, or (smooth) added to distinct().
  void let_go_positions(MeshData& mesh) {
    if (welded()) {
      for (const Point3& p : mesh.positions) distinct_.add(p);
    } else {
      dropped_ += mesh.positions.size();
    }
    mesh.positions.clear();
  }

  const SceneBuilder& b_;
  std::string path_;
  MeshShading shading_;
  SourceRecord* record_;  // a pipe's bytes kept, or null
  bool stl_ = false;
  bool own_positions_ = false;
  bool folding_ = false;
  StandInCounts counts_;
  std::size_t dropped_ = 0;  // positions let go with their triangle (flat)
  HeldPositions held_;       // the positions kept, when the reader keeps them here
  DistinctCount distinct_;   // a smooth mesh's positions read or let go, when active
};

void StandInFold::take(MeshData& mesh, const MeshTriangle& t) {
  if (folding_) return fold(mesh, t);
  const std::size_t n = mesh.triangles.size();
  // Asked at 0, 1, 2, 4, ...; a welded mesh also at each eighth between (9·2^k, 10·2^k, ...,
  // n of four significant bits at most), since its guess counts its triangles alone while an
  // STL holds three corners of each: so it holds at most 9/8 of the triangles that pass the
  // budget. Either way, a number of asks per doubling.
  const bool ask = n == 0 || (n >> std::countr_zero(n)) < (welded() ? 16u : 2u);
  if (ask && b_.must_stand_in(path_, estimate(mesh), record_) && corners_read(mesh, t) &&
      std::all_of(mesh.triangles.begin(), mesh.triangles.end(),
                  [&](const MeshTriangle& u) { return corners_read(mesh, u); })) {
    return start_folding(mesh, t);
  }
  // A smooth STL's triangles about to grow (an ASCII one's: a binary one has room for all)
  // take twice the room they fill, and keep it in the plain load: asked then with the guess
  // of n + 1 triangles and the room left over, so that they do not grow past the budget.
  if (welded() && own_positions_ && n > 0 && n == mesh.triangles.capacity()) {
    const std::size_t grown = 2 * n;  // as push_back grows it
    if (b_.must_stand_in(path_, grown_estimate(n, grown), record_)) return start_folding(mesh, t);
    mesh.triangles.reserve(grown);
  }
  mesh.triangles.push_back(t);
}

void StandInFold::start_folding(MeshData& mesh, const MeshTriangle& t) {
  folding_ = true;
  counts_.held = mesh.triangles.size();
  for (const MeshTriangle& u : mesh.triangles) fold_one(mesh, u);
  fold_one(mesh, t);
  std::vector<MeshTriangle>().swap(mesh.triangles);
  std::vector<Vec3>().swap(mesh.normals);
  std::vector<Color>().swap(mesh.colors);
  if (own_positions_) {
    // A smooth STL's corners held so far, welded in place first (sorted, each once), so that
    // distinct() takes each position once: its room would otherwise fill with the repeats (a
    // scan names each about six times) while they are all still held. Its readers refuse
    // coordinates that are not finite, so none has a NaN.
    if (welded()) {
      [[maybe_unused]] const std::size_t nans = weld_in_place(mesh.positions);
      assert(nans == 0);
    }
    let_go_positions(mesh);
    std::vector<Point3>().swap(mesh.positions);
  }
}

void StandInFold::fold(MeshData& mesh, const MeshTriangle& t) {
  if (!corners_read(mesh, t)) {
    mesh.triangles.push_back(t);
    return;
  }
  fold_one(mesh, t);
  if (own_positions_ && mesh.triangles.empty()) let_go_positions(mesh);
}

std::optional<StandInCounts> StandInFold::finish(MeshData& mesh) {
  if (!folding_) return std::nullopt;
  for (const MeshTriangle& t : mesh.triangles) {
    // A file read without error has every index in range (the readers check them).
    assert(corners_read(mesh, t));
    fold_one(mesh, t);
  }
  counts_.held = std::max(counts_.held, mesh.triangles.size());
  std::vector<MeshTriangle>().swap(mesh.triangles);
  if (!welded()) {
    counts_.vertices = dropped_ + mesh.positions.size() + held_.size();
  } else if (own_positions_ || held_.active()) {
    // Every position read went to distinct(): let go by the fold, or added by the reader.
    let_go_positions(mesh);
    assert(held_.size() + dropped_ <= distinct_.added());
    counts_.vertices = distinct_.count();
  } else {
    // A mesh that began to fold part way holds its positions: welded in place to count them.
    counts_.vertices = weld_in_place(mesh.positions) + mesh.positions.size();
  }
  return std::move(counts_);
}

std::optional<ParseError> add_mesh_file(SceneBuilder& b, const Statement& s, MeshShading shading,
                                        MeshFile& mesh_file, const std::string& path,
                                        const std::shared_ptr<SourceRecord>& record,
                                        std::optional<StandInCounts> folded = std::nullopt);

// A pipe's mesh that must stand in with its bytes lost (SourceRecord::refuse), refused at the
// line's `file` value: its stream may have read to its end before the question was asked.
ParseError refused_pipe(const Statement& s, const std::string& path, const SourceRecord& record) {
  return s.error(
      s.find("file")->values[0],
      "cannot read mesh file " + quoted_word(path, kQuotedPathBytes) + ": " + record.refusal());
}

// The polygon sink (PolygonSink) of an NFF file on a mesh line when its polygons may stand
// in. As StandInFold does for the other formats, it leaves the polygons held until they must
// stand in (SceneBuilder::must_stand_in, asked as their triangles reach each power of two),
// then folds those and each polygon that follows into StandInCounts, in file order, and lets
// them go, corners, normals and face materials too: only the polygon just read is held.
class NffStandInFold {
 public:
  NffStandInFold(const SceneBuilder& b, std::string path, SourceRecord* record)
      : b_(b), path_(std::move(path)), record_(record) {}
  void take(MeshData& polygons, std::vector<int>& faces);
  // After the reading: the counts, or nullopt when nothing was folded (all held).
  bool folding() const { return folding_; }
  std::optional<StandInCounts> finish() {
    if (!folding_) return std::nullopt;
    counts_.vertices = dropped_;
    return std::move(counts_);
  }

 private:
  // Whether the polygons held so far must stand in. What they would take is never more than
  // what add_nff_group finds once the file is read whole (capacities only grow, and the faces'
  // materials count only once one differs), so the fold never lets go of polygons that the
  // plain load keeps.
  bool must_stand_in(const MeshData& polygons, const std::vector<int>& faces);

  const SceneBuilder& b_;
  std::string path_;
  SourceRecord* record_;  // a pipe's bytes kept, or null
  bool folding_ = false;
  std::size_t next_ask_ = 1;  // the triangle count the next question waits for
  std::size_t held_ = 0;      // the triangles held after the last polygon
  bool faces_differ_ = false;
  std::size_t faces_seen_ = 0;  // faces looked at for faces_differ_
  StandInCounts counts_;
  std::size_t dropped_ = 0;  // corners let go with their polygon
};

bool NffStandInFold::must_stand_in(const MeshData& polygons, const std::vector<int>& faces) {
  for (; faces_seen_ < faces.size(); ++faces_seen_) {
    faces_differ_ = faces_differ_ || faces[faces_seen_] != faces[0];
  }
  const std::uint64_t face_bytes = faces_differ_ ? faces.capacity() * sizeof(int) : 0;
  return b_.must_stand_in(path_, Mesh::predicted_bytes(polygons, MeshShading::Auto) + face_bytes,
                          record_);
}

void NffStandInFold::take(MeshData& polygons, std::vector<int>& faces) {
  bool release = false;
  if (!folding_) {
    const std::size_t n = polygons.triangles.size();
    const std::size_t before = held_;
    held_ = n;
    if (n < next_ask_) return;
    while (next_ask_ <= n && next_ask_ <= SIZE_MAX / 2) next_ask_ *= 2;
    if (!must_stand_in(polygons, faces)) return;
    folding_ = true;
    release = true;
    // The triangles held before this polygon: 0 when the first polygon passed the budget.
    // This polygon's own triangles were held too while it was folded (one polygon at most
    // beyond the count); they are left out, as only what was held before the fold matters.
    counts_.held = before;
  }
  for (const MeshTriangle& t : polygons.triangles) fold_triangle(counts_, polygons, t, false);
  dropped_ += polygons.positions.size();
  if (release) {
    // What was held until now is given back to the system; later polygons reuse one's room.
    std::vector<Point3>().swap(polygons.positions);
    std::vector<Vec3>().swap(polygons.normals);
    std::vector<MeshTriangle>().swap(polygons.triangles);
    std::vector<int>().swap(faces);
  } else {
    polygons.positions.clear();
    polygons.normals.clear();
    polygons.triangles.clear();
    faces.clear();
  }
}

std::optional<StoodInMesh> nff_stand_in(const SceneBuilder& b, const Statement& s,
                                        const NffScene& nff, const StandInCounts& counts,
                                        SceneNode& polygons, int group, int material_offset,
                                        const std::string& path,
                                        const std::shared_ptr<SourceRecord>& record);

// An NFF file on a mesh line: a group (the line's name, material and transform) of the
// file's spheres, cones and polygon mesh, with the file's materials (its default one is the
// line's). The file's view, lights and background are the scene's business: one warning.
// It is read by load_nff, validated first when it could store more than the budget. Its
// polygon mesh counts against the scene's budget as other meshes do, and stands in past it
// (nff_stand_in), to be read again once the scene is accepted (store_stood_in_nff).
// Its spheres and cones join the group as they are read (PartSink), so that no part is held
// twice (250,000 spheres on a mesh line took 345 MB before a later line refused the scene,
// the file's own scene and the builder's holding every one). Their errors and the group's
// come after the file's, as when the file was read whole before them.
std::optional<ParseError> add_nff_group(SceneBuilder& b, const Statement& s, SourceStream& in,
                                        int first_line, const std::string& path,
                                        const std::shared_ptr<SourceRecord>& record) {
  // Polygons that may stand in are folded as they are read, once they must (NffStandInFold).
  std::optional<NffStandInFold> fold;
  PolygonSink sink;
  if (b.may_stand_in()) {
    NffStandInFold& f = fold.emplace(b, path, record.get());
    sink = [&f, &b](MeshData& polygons, std::vector<int>& faces) {
      f.take(polygons, faces);
      if (f.folding() && b.reading.on_fold_left)
        b.reading.on_fold_left(polygons.positions.size(), polygons.positions.capacity());
    };
  }
  // The group first, its error kept. The file's material i > 0 becomes the scene's material
  // offset + i, named after the file; its default is the group's.
  const std::optional<ParseError> group_error = b.add_node(s, nullptr, kMeshLineWeight);
  const int group = static_cast<int>(b.scene.nodes.size()) - 1;
  const int offset = static_cast<int>(b.scene.materials.size()) - 1;
  const auto to_scene = [&](int m) { return m == 0 ? b.scene.nodes[group].material : m + offset; };
  const std::string stem = std::filesystem::path(path).filename().string();
  std::optional<ParseError> part_error;  // the first part's that did not join
  PartSink parts;
  parts.material = [&](Material&& m) {
    m.name = stem + ":" + m.name;
    b.scene.materials.push_back(std::move(m));
  };
  parts.leaf = [&](SceneNode&& node) {
    if (group_error || part_error) return;
    node.material = to_scene(node.material);
    part_error = b.add_part(s, group, std::move(node));
  };
  auto parsed = load_nff(in, first_line, path, false, fold ? &sink : nullptr, &parts);
  if (auto* e = std::get_if<ParseError>(&parsed)) return std::move(*e);
  if (group_error) return group_error;
  NffScene& nff = std::get<NffScene>(parsed);
  if (b.reading.on_nff_read) {
    b.reading.on_nff_read(nff.scene.nodes.size(), nff.scene.materials.size());
  }
  if (fold && fold->folding() && b.reading.on_fold_left)
    b.reading.on_fold_left(nff.polygons.positions.size(), nff.polygons.positions.capacity());
  b.warnings.insert(b.warnings.end(), nff.warnings.begin(), nff.warnings.end());
  const int line = nff.view_line ? nff.view_line : nff.light_line ? nff.light_line
                                                                 : nff.background_line;
  if (line > 0) {
    b.warnings.push_back({{path, line, 1},
                          "an NFF file on a mesh line brings only its shapes: its view, lights "
                          "and background are ignored"});
  }
  // The polygons' mesh (read unbuilt), built and kept, or standing in without its BVH ever
  // built (by the counts folded as it was read, or else by its data's); what it takes is its
  // data and BVH, and its faces' materials.
  const int polygons = nff.polygons_node;
  std::uint64_t polygon_bytes = 0;
  std::optional<StoodInMesh> stood_in;
  if (polygons >= 0) {
    SceneNode& node = nff.scene.nodes[polygons];
    const std::uint64_t faces = node.face_materials.capacity() * sizeof(int);
    std::optional<StandInCounts> counts = fold ? fold->finish() : std::nullopt;
    if (!counts &&
        b.must_stand_in(path, Mesh::predicted_bytes(nff.polygons, MeshShading::Auto) + faces,
                        record.get())) {
      counts = counts_of(nff.polygons);
    }
    if (counts && record && record->refused()) return refused_pipe(s, path, *record);
    if (part_error) return part_error;
    if (counts) {
      stood_in = nff_stand_in(b, s, nff, *counts, node, group, offset, path, record);
    } else {
      const auto mesh = std::make_shared<const Mesh>(std::move(nff.polygons));
      polygon_bytes = mesh->memory_bytes() + faces;
      node.shape = mesh;
    }
  }
  if (part_error) return part_error;
  // What is left in the file's scene: the polygons' node, the last part.
  for (std::size_t i = 0; i < nff.scene.nodes.size(); ++i) {
    SceneNode& node = nff.scene.nodes[i];
    node.material = to_scene(node.material);
    for (int& m : node.face_materials) m = to_scene(m);
    if (stood_in && static_cast<int>(i) == polygons) {
      stood_in->node = static_cast<int>(b.scene.nodes.size());
    }
    if (std::optional<ParseError> e = b.add_part(s, group, std::move(node))) return e;
  }
  if (stood_in) {
    b.stood_in.push_back(std::move(*stood_in));
  } else if (polygons >= 0) {
    b.keep(polygon_bytes);
  }
  return std::nullopt;
}

// The limits a scene reads the mesh file at `path` with: its format's, under the scene's
// store budget and storing hook.
ReadLimits mesh_limits(const SceneBuilder& b, const std::string& path) {
  ReadLimits limits = read_limits(path);
  limits.store_budget_bytes = b.reading.store_budget_bytes;
  limits.on_store = b.reading.on_store;
  limits.no_temporary_file = b.reading.no_temporary_file;
  limits.record_bytes = b.reading.record_bytes;
  return limits;
}

// An NFF file found on a mesh line, opened and its format told: read by the caller.
struct NffFile {
  SourceStream in;
  int first_line = 1;
};

// The mesh file at `path` under `limits`, or the bytes `record` kept of it when given (a pipe
// read again): by name when it says STL, PLY or OBJ (read a chunk at a time, never held
// whole), else its format told by its first bytes. `what`, `progress`, `material_files` and
// `read_failed` as for load_streamed_mesh_file: a file that cannot be opened or whose format
// cannot be told is a reading error too. `fold`, when given, is limits.triangle_sink's, told
// whether the file is an STL.
std::variant<MeshFile, ParseError, NffFile> load_mesh_at(const std::string& path,
                                                         const std::string& what,
                                                         const ReadLimits& limits,
                                                         const ReadProgress& progress,
                                                         bool material_files, bool& read_failed,
                                                         StandInFold* fold = nullptr,
                                                         SourceRecord* record = nullptr) {
  read_failed = true;
  auto opened = record ? SourceStream::open_record(*record, path, what, limits, progress)
                       : SourceStream::open(path, what, limits, progress);
  if (auto* e = std::get_if<ParseError>(&opened)) return std::move(*e);
  SourceStream& in = std::get<SourceStream>(opened);
  // By name (mesh_format asks no byte then), else by the first bytes, handed back.
  const auto found = mesh_format(in);
  if (auto* e = std::get_if<ParseError>(&found)) return *e;
  const SniffedFormat format = std::get<SniffedFormat>(found);
  if (format.format == FileFormat::Nff) return NffFile{std::move(in), format.first_line};
  if (fold) fold->own_positions(format.format == FileFormat::Stl);
  auto loaded = load_mesh_stream(in, *format.format, path, &read_failed, material_files);
  if (auto* e = std::get_if<ParseError>(&loaded)) return std::move(*e);
  return std::move(std::get<MeshFile>(loaded));
}

// mesh: a mesh file (any format of mesh_file.h), its path relative to the scene file's
// folder. A file that cannot be read is reported at the `file` value; errors inside it come
// back at MESH-FILE:LINE:COL, and so do its warnings. `smooth on` welds equal vertices first
// (STL repeats them). Faces whose `usemtl` names a scene material get it, else the OBJ's
// material files' one; degenerate triangles are skipped by Mesh and counted in one warning.
std::optional<ParseError> handle_mesh(SceneBuilder& b, const Statement& s, const KeywordRow&) {
  const Token& file = s.find("file")->values[0];
  MeshShading shading = MeshShading::Auto;
  if (const Entry* e = s.find("smooth")) {
    const std::string_view v = e->values[0].text;
    if (v != "on" && v != "off") {
      return s.error(e->values[0], "'smooth' takes 'on' or 'off', got " + quoted_word(v));
    }
    shading = v == "on" ? MeshShading::Smooth : MeshShading::Flat;
  }
  std::filesystem::path path(std::string(file.text));
  if (path.is_relative()) path = std::filesystem::path(b.file()).parent_path() / path;
  const std::string what = "mesh file " + quoted_word(path.string(), kQuotedPathBytes);
  const ReadProgress progress = b.progress ? b.progress(path.string()) : ReadProgress{};
  ReadLimits limits = mesh_limits(b, path.string());
  // A mesh that may stand in folds its triangles as they come, once it must (StandInFold).
  // A pipe's or a device's bytes are kept as they are read (SourceRecord), so that it can
  // stand in as a regular file does: it gives them once.
  std::optional<StandInFold> fold;
  std::error_code ignored;
  if (!std::filesystem::is_regular_file(path, ignored) && b.may_keep_pipe()) {
    limits.record = std::make_shared<SourceRecord>();
    if (b.reading.on_record) b.reading.on_record();
  }
  const std::shared_ptr<SourceRecord> record = limits.record;
  // What a regular file that stands in must still be when it is read again (StoodInMesh).
  const std::optional<FileIdentity> identity =
      record ? std::nullopt : regular_file_identity(path.string());
  const std::size_t stood_in = b.stood_in.size();
  const auto identified = [&](std::optional<ParseError> e) {
    if (!e && b.stood_in.size() > stood_in) b.stood_in.back().identity = identity;
    return e;
  };
  if (b.may_stand_in()) {
    StandInFold& f = fold.emplace(b, path.string(), shading, record.get());
    limits.triangle_sink = [&f](MeshData& mesh, const MeshTriangle& t) { f.take(mesh, t); };
    limits.on_store = [&f, told = limits.on_store] {
      f.restart();
      if (told) told();
    };
    limits.stands_in = [&f](std::uint64_t bytes) { return f.stands_in(bytes); };
    limits.positions_left_out = [&f](std::size_t count) { f.positions_left_out(count); };
    limits.held_positions = &f.held();
    // Its positions stay in memory as far as the budget goes: a refused scene's meshes and
    // they stay near it, and a mesh that fits never waits on the file. A smooth mesh's
    // distinct count takes half of that room, its held positions the other half. A pipe's
    // bytes held in memory as it is read come on top: the room leaves them out.
    limits.held_room_bytes = b.store_budget_left();
    if (record) {
      limits.held_room_bytes -= std::min(limits.held_room_bytes, pipe_memory_bytes(limits));
    }
    if (shading == MeshShading::Smooth) {
      limits.distinct_positions = &f.distinct();
      limits.held_room_bytes /= 2;
      limits.distinct_room_bytes = limits.held_room_bytes;
    }
  }
  bool read_failed = false;
  auto loaded = load_mesh_at(path.string(), what, limits, progress, true, read_failed,
                             fold ? &*fold : nullptr);
  if (auto* nff = std::get_if<NffFile>(&loaded)) {
    std::optional<ParseError> e =
        identified(add_nff_group(b, s, nff->in, nff->first_line, path.string(), record));
    return e && nff->in.error() ? s.error(file, e->message) : e;
  }
  // A stand-in's positions in a temporary file the system could not read back: the reading
  // stopped at the first that failed (fold->held().error()), or the count failed at the end.
  const auto read_back_failed = [&] {
    return s.error(file, "cannot read back the positions of " + what +
                             " from a temporary file: " + *fold->read_back_error());
  };
  if (auto* e = std::get_if<ParseError>(&loaded)) {
    if (fold && fold->held().error()) return read_back_failed();
    return read_failed ? s.error(file, e->message) : *e;
  }
  MeshFile& mesh_file = std::get<MeshFile>(loaded);
  std::optional<StandInCounts> folded = fold ? fold->finish(mesh_file.data) : std::nullopt;
  if (fold && fold->read_back_error()) return read_back_failed();
  return identified(
      add_mesh_file(b, s, shading, mesh_file, path.string(), record, std::move(folded)));
}

// The warning for the triangles a Mesh leaves out.
ParseError degenerate_warning(const Statement& s, std::size_t n) {
  return s.error(s.find("file")->values[0], std::to_string(n) + " degenerate triangle" +
                                                (n == 1 ? "" : "s") + " skipped (zero area)");
}

// What stands in the node of a mesh let go while the scene is parsed: the mesh's kind,
// counts and bounds, all that the scene's checks read. It is never drawn: the mesh itself
// replaces it before the scene is finished (store_stood_in_meshes).
class MeshStandIn final : public Shape {
 public:
  MeshStandIn(const Aabb& bounds, std::size_t triangles, std::size_t vertices)
      : bounds_(bounds), triangles_(triangles), vertices_(vertices) {}
  std::string_view kind_name() const override { return "mesh"; }
  std::optional<Hit> intersect(const Ray&, Interval) const override { return std::nullopt; }
  Vec3 normal(const Point3&) const override { return {}; }
  Aabb bounds() const override { return bounds_; }
  std::size_t triangle_count() const override { return triangles_; }
  std::size_t vertex_count() const override { return vertices_; }

 private:
  Aabb bounds_;
  std::size_t triangles_;
  std::size_t vertices_;
};

// The mesh of a mesh line, let go: its node gets a stand-in of its `counts` and the scene
// every material and warning the mesh gives, as add_mesh_file does; what the faces got is kept
// per material name. `mesh_file` needs its material names only (its triangles may be gone).
std::optional<ParseError> add_stand_in(SceneBuilder& b, const Statement& s, MeshShading shading,
                                       const MeshFile& mesh_file, const std::string& path,
                                       const std::shared_ptr<SourceRecord>& record,
                                       const StandInCounts& counts) {
  if (record && record->refused()) return refused_pipe(s, path, *record);
  const MeshData& data = mesh_file.data;
  StoodInMesh kept;
  kept.record = record;
  kept.bounds = counts.bounds;
  kept.degenerate = counts.degenerate;
  kept.triangles = counts.triangles;
  kept.vertices = counts.vertices;
  const auto stand_in =
      std::make_shared<const MeshStandIn>(kept.bounds, kept.triangles, kept.vertices);
  if (std::optional<ParseError> e = b.add_node(s, stand_in, kMeshLineWeight)) return e;
  SceneNode& node = b.scene.nodes.back();
  // What map_face_materials gives the faces of each name, from a mesh of one face a name.
  MeshData names;
  names.material_names = data.material_names;
  names.triangles.resize(names.material_names.size());
  for (std::size_t i = 0; i < names.triangles.size(); ++i) {
    names.triangles[i].material = static_cast<std::uint32_t>(i);
  }
  map_face_materials(b, names, mesh_file, node);
  kept.face_material_by_name.assign(names.triangles.size(), -1);
  for (std::size_t i = 0; i < names.triangles.size() && i < counts.names_used.size(); ++i) {
    if (!counts.names_used[i]) continue;
    kept.face_material_by_name[i] =
        node.face_materials.empty() ? node.material : node.face_materials[i];
  }
  node.face_materials = {};
  if (b.reading.on_stand_in) b.reading.on_stand_in(counts.held);
  if (kept.degenerate) b.warnings.push_back(degenerate_warning(s, kept.degenerate));
  const Token& file = s.find("file")->values[0];
  kept.node = static_cast<int>(b.scene.nodes.size()) - 1;
  kept.path = path;
  kept.what = "mesh file " + quoted_word(path, kQuotedPathBytes);
  kept.file_value = {b.file(), s.line, file.column};
  kept.shading = shading;
  kept.material_names = data.material_names;
  b.stood_in.push_back(std::move(kept));
  return std::nullopt;
}

// The mesh of a `mesh` line, read: its node, face materials and warnings. A mesh that would
// take the meshes kept past the store budget stands in (add_stand_in): by the counts `folded`
// as it was read, or else by its data's.
std::optional<ParseError> add_mesh_file(SceneBuilder& b, const Statement& s, MeshShading shading,
                                        MeshFile& mesh_file, const std::string& path,
                                        const std::shared_ptr<SourceRecord>& record,
                                        std::optional<StandInCounts> folded) {
  b.warnings.insert(b.warnings.end(), mesh_file.warnings.begin(), mesh_file.warnings.end());
  if (folded) return add_stand_in(b, s, shading, mesh_file, path, record, *folded);
  if (shading == MeshShading::Smooth) weld_vertices(mesh_file.data);
  const std::uint64_t predicted = Mesh::predicted_bytes(mesh_file.data, shading);
  if (b.must_stand_in(path, predicted, record.get())) {
    return add_stand_in(b, s, shading, mesh_file, path, record, counts_of(mesh_file.data));
  }
  // A mesh kept past the budget (a first mesh that nothing follows) is checked against its own
  // line before it is built: by the counts and bounds it would stand in by, which are the
  // mesh's own to the bit, so a line its bounds refuse (`scale 4e29`) never builds the BVH.
  const bool checked_first = predicted > b.reading.store_budget_bytes;
  if (checked_first) {
    const StandInCounts counts = counts_of(mesh_file.data);
    const auto stand_in = std::make_shared<const MeshStandIn>(counts.bounds, counts.triangles,
                                                              counts.vertices);
    if (std::optional<ParseError> e = b.add_node(s, stand_in, kMeshLineWeight)) {
      return e;
    }
  }
  const auto mesh = std::make_shared<const Mesh>(std::move(mesh_file.data), shading);
  if (checked_first) {
    b.scene.nodes.back().shape = mesh;
  } else if (std::optional<ParseError> e = b.add_node(s, mesh, kMeshLineWeight)) {
    return e;
  }
  SceneNode& node = b.scene.nodes.back();
  map_face_materials(b, mesh->data(), mesh_file, node);
  b.keep(mesh->memory_bytes() + node.face_materials.capacity() * sizeof(int));
  if (const std::size_t n = mesh->degenerate_count()) {
    b.warnings.push_back(degenerate_warning(s, n));
  }
  return std::nullopt;
}

// The file of a mesh let go, read again to be stored: validated already, so under no store
// budget (no validating pass), and its material files left unread (their materials are the
// scene's already). `read_failed` as for load_streamed_mesh_file. Its progress is labelled
// ", again", so that the bar does not seem to restart the same file.
std::variant<MeshFile, ParseError> read_stood_in(const SceneBuilder& b, const StoodInMesh& m,
                                                 bool& read_failed) {
  const ReadProgress progress = b.progress ? b.progress(m.path + ", again") : ReadProgress{};
  ReadLimits limits = mesh_limits(b, m.path);
  limits.store_budget_bytes = UINT64_MAX;
  if (!m.record && regular_file_identity(m.path) != m.identity) {
    read_failed = false;
    return ParseError{m.file_value, m.what + " changed while the scene was read"};
  }
  auto loaded =
      load_mesh_at(m.path, m.what, limits, progress, false, read_failed, nullptr, m.record.get());
  if (std::holds_alternative<NffFile>(loaded)) {
    read_failed = false;
    return ParseError{m.file_value, m.what + " changed while the scene was read"};
  }
  if (auto* e = std::get_if<ParseError>(&loaded)) return std::move(*e);
  return std::move(std::get<MeshFile>(loaded));
}

// A mesh read again put in its node, with its face materials; an error at the line's `file`
// value when it is not the mesh that stood in (its file changed since).
std::optional<ParseError> install_stood_in(SceneBuilder& b, const StoodInMesh& m, MeshData data) {
  const ParseError changed{m.file_value, m.what + " changed while the scene was read"};
  if (m.shading == MeshShading::Smooth) weld_vertices(data);
  if (data.material_names != m.material_names) return changed;
  // The Mesh first, as a plain load builds it: the per-face vector is not alive through the
  // BVH's build.
  const auto mesh = std::make_shared<const Mesh>(std::move(data), m.shading);
  if (mesh->triangle_count() != m.triangles || mesh->vertex_count() != m.vertices ||
      mesh->degenerate_count() != m.degenerate || !(mesh->bounds().lo == m.bounds.lo) ||
      !(mesh->bounds().hi == m.bounds.hi)) {
    return changed;
  }
  const std::vector<MeshTriangle>& triangles = mesh->data().triangles;
  std::vector<int> faces(triangles.size());
  SceneNode& node = b.scene.nodes[m.node];
  bool any_other = false;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    faces[f] = m.face_material_by_name[triangles[f].material];
    if (faces[f] < 0) return changed;
    any_other = any_other || faces[f] != node.material;
  }
  node.shape = mesh;
  if (any_other) node.face_materials = std::move(faces);
  return std::nullopt;
}

// The polygons of an NFF file on a mesh line, let go: the node gets a stand-in with their
// `counts` (the counts and bounds their Mesh would have, all the scene's checks read), its
// per-face materials dropped; what to find the file changed by is kept. Its other parts are
// kept.
std::optional<StoodInMesh> nff_stand_in(const SceneBuilder& b, const Statement& s,
                                        const NffScene& nff, const StandInCounts& counts,
                                        SceneNode& polygons, int group, int material_offset,
                                        const std::string& path,
                                        const std::shared_ptr<SourceRecord>& record) {
  StoodInMesh kept;
  kept.path = path;
  kept.record = record;
  kept.what = "mesh file " + quoted_word(path, kQuotedPathBytes);
  kept.file_value = {b.file(), s.line, s.find("file")->values[0].column};
  kept.triangles = counts.triangles;
  kept.vertices = counts.vertices;
  kept.bounds = counts.bounds;
  kept.degenerate = counts.degenerate;
  if (b.reading.on_stand_in) b.reading.on_stand_in(counts.held);
  kept.nff = StoodInMesh::Nff{group, material_offset, nff_fingerprint(nff)};
  polygons.shape = std::make_shared<const MeshStandIn>(kept.bounds, kept.triangles, kept.vertices);
  polygons.face_materials = {};
  return kept;
}

// An NFF file whose polygons stood in, read again (under no store budget, as read_stood_in
// reads a mesh): its polygons' mesh and face materials put in their node, or an error at the
// line's `file` value when the file no longer gives what stood in.
std::optional<ParseError> store_stood_in_nff(SceneBuilder& b, const StoodInMesh& m) {
  const ParseError changed{m.file_value, m.what + " changed while the scene was read"};
  const ReadProgress progress = b.progress ? b.progress(m.path + ", again") : ReadProgress{};
  ReadLimits limits = mesh_limits(b, m.path);
  limits.store_budget_bytes = UINT64_MAX;
  if (!m.record && regular_file_identity(m.path) != m.identity) return changed;
  auto opened = m.record ? SourceStream::open_record(*m.record, m.path, m.what, limits, progress)
                         : SourceStream::open(m.path, m.what, limits, progress);
  if (auto* e = std::get_if<ParseError>(&opened)) return ParseError{m.file_value, e->message};
  SourceStream& in = std::get<SourceStream>(opened);
  const auto found = mesh_format(in);
  if (auto* e = std::get_if<ParseError>(&found)) return ParseError{m.file_value, e->message};
  const SniffedFormat format = std::get<SniffedFormat>(found);
  if (format.format != FileFormat::Nff) return changed;
  // The materials, spheres and cones were kept the first time: only their fingerprint is
  // wanted now.
  const PartSink let_go{[](Material&&) {}, [](SceneNode&&) {}};
  auto parsed = load_nff(in, format.first_line, m.path, true, nullptr, &let_go);
  if (auto* e = std::get_if<ParseError>(&parsed)) {
    return in.error() ? ParseError{m.file_value, e->message} : *e;
  }
  NffScene& nff = std::get<NffScene>(parsed);
  const int polygons = nff.polygons_node;
  if (polygons < 0 || nff_fingerprint(nff) != m.nff->fingerprint) return changed;
  SceneNode& part = nff.scene.nodes[polygons];
  const Mesh& mesh = static_cast<const Mesh&>(*part.shape);
  if (mesh.triangle_count() != m.triangles || mesh.vertex_count() != m.vertices ||
      mesh.degenerate_count() != m.degenerate || !(mesh.bounds().lo == m.bounds.lo) ||
      !(mesh.bounds().hi == m.bounds.hi)) {
    return changed;
  }
  // The file's materials as add_nff_group gave them to the scene.
  const int group_material = b.scene.nodes[m.nff->group].material;
  for (int& f : part.face_materials) f = f == 0 ? group_material : f + m.nff->material_offset;
  SceneNode& node = b.scene.nodes[m.node];
  node.shape = std::move(part.shape);
  node.face_materials = std::move(part.face_materials);
  return std::nullopt;
}

}  // namespace

std::optional<ParseError> store_stood_in_meshes(SceneBuilder& b) {
  for (const StoodInMesh& m : b.stood_in) {
    if (m.nff) {
      if (auto e = store_stood_in_nff(b, m)) return e;
      continue;
    }
    bool read_failed = false;
    auto read = read_stood_in(b, m, read_failed);
    if (auto* e = std::get_if<ParseError>(&read)) {
      return read_failed ? ParseError{m.file_value, e->message} : *e;
    }
    if (auto e = install_stood_in(b, m, std::move(std::get<MeshFile>(read).data))) return e;
  }
  b.stood_in.clear();
  return std::nullopt;
}

namespace {

std::optional<ParseError> handle_group(SceneBuilder& b, const Statement& s, const KeywordRow&) {
  if (std::optional<ParseError> e = b.add_node(s, nullptr)) return e;
  b.open_group(s);
  return std::nullopt;
}

std::optional<ParseError> handle_end(SceneBuilder& b, const Statement& s, const KeywordRow&) {
  if (!b.close_group()) return s.error(s.keyword, "'end' without an open 'group'");
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------
// The keyword table.

constexpr KeywordRow kKeywords[] = {
    {"camera", "", false, false, kCameraKeys, handle_camera, "", "the camera (one line at most)",
     ""},
    {"background", "", false, false, kBackgroundKeys, handle_background, "",
     "the colour of rays that hit nothing (one line at most)", ""},
    {"material", "", true, false, kMaterialKeys, handle_material, "", "a named material", ""},
    {"light", "ambient", false, false, kAmbientLightKeys, handle_ambient_light, "",
     "an ambient light", ""},
    {"light", "point", false, false, kPointLightKeys, handle_point_light, "", "a point light", ""},
    {"light", "directional", false, false, kDirectionalLightKeys, handle_directional_light, "",
     "a directional light", ""},
    {"plane", "", false, true, kPlaneKeys, handle_plane, "plane", "an infinite plane",
     "plane point 0 0 0 normal 0 1 0"},
    {"sphere", "", false, true, kSphereKeys, handle_sphere, "sphere", "a sphere",
     "sphere center 0 0 0 radius 1"},
    {"ellipsoid", "", false, true, kEllipsoidKeys, handle_ellipsoid, "ellipsoid",
     "an ellipsoid with axis-aligned radii", "ellipsoid center 0 0 0 radii 1 2 3"},
    {"quadric", "", false, true, kQuadricKeys, handle_quadric, "quadric",
     "a general quadric surface", "quadric coefficients 1 1 1 0 0 0 0 0 0 -1"},
    {"triangle", "", false, true, kTriangleKeys, handle_triangle, "triangle", "a triangle",
     "triangle v 0 0 0 v 1 0 0 v 0 1 0"},
    {"cylinder", "", false, true, kCylinderKeys, handle_axial<Cylinder>, "cylinder",
     "a cylinder, capped unless open", "cylinder base 0 0 0 top 0 1 0 radius 1"},
    {"cone", "", false, true, kConeKeys, handle_axial<Cone>, "cone",
     "a cone, its base capped unless open", "cone base 0 0 0 apex 0 1 0 radius 1"},
    {"mesh", "", false, true, kMeshKeys, handle_mesh, "mesh",
     "a triangle mesh from an OBJ, STL or PLY file, or an NFF file's shapes as a group",
     "mesh file models/cube.obj"},
    {"group", "", false, true, kGroupKeys, handle_group, "",
     "a group: the lines up to its `end` are its parts", ""},
    {"end", "", false, false, {}, handle_end, "", "the end of the innermost open group", ""},
};

// The shape rows' kinds, in table order, and a check that TraceCounters has a counter for each.
constexpr std::size_t count_shape_rows() {
  std::size_t n = 0;
  for (const KeywordRow& row : kKeywords) n += row.shape_kind.empty() ? 0 : 1;
  return n;
}

constexpr std::array<std::string_view, count_shape_rows()> kShapeKinds = [] {
  std::array<std::string_view, count_shape_rows()> kinds{};
  std::size_t i = 0;
  for (const KeywordRow& row : kKeywords) {
    if (!row.shape_kind.empty()) kinds[i++] = row.shape_kind;
  }
  return kinds;
}();

static_assert(kShapeKinds.size() <= kMaxShapeKinds,
              "TraceCounters has too few counters for the shape rows: raise kMaxShapeKinds");

}  // namespace

StatementForm KeywordRow::form() const {
  return {keys, transformable ? transform_keys() : std::span<const KeySpec>(), leading_name};
}

std::span<const KeywordRow> keyword_table() { return kKeywords; }

std::span<const std::string_view> shape_kinds() { return kShapeKinds; }

int shape_kind_index(std::string_view kind_name) {
  for (std::size_t k = 0; k < kShapeKinds.size(); ++k) {
    if (kShapeKinds[k] == kind_name) return static_cast<int>(k);
  }
  return -1;
}

}  // namespace rt
