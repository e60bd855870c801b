// The NFF reader: the lines of the file (tokenizer.h) read one statement at a time; a
// statement is its keyword's line and, for `v`, `c`, `p` and `pp`, the lines that follow it.
//
// How NFF maps to the scene. `v`'s from/at/up are the camera's eye/at/up and its angle the
// (vertical) field of view: NFF's views are square, and its angle spans the image edge to
// edge, as our field of view spans the window. Each light gets the intensity 1/sqrt(number
// of lights), the Standard Procedural Databases' suggestion that keeps the sum bounded, plus
// an ambient light of 0.1 as the .scene format's default has. `f r g b Kd Ks Shine T ior`
// is the material of what follows: colour, k_d, k_s and the Phong exponent (T and ior,
// transmission and refraction, are not rendered: a warning at the first use). Polygons are
// triangulated in file order into one mesh, `pp`'s vertex normals becoming its shading
// normals; spheres and cones are leaves of their own.
#include "scene/nff_loader.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <cstdint>
#include <cmath>
#include <memory>
#include <optional>
#include <set>
#include <span>
#include <utility>

#include "geometry/mesh.h"
#include "geometry/polygon.h"
#include "geometry/sphere.h"
#include "geometry/truncated_cone.h"
#include "scene/limits.h"
#include "scene/scene_builder.h"
#include "scene/source_file.h"
#include "scene/statement.h"
#include "scene/token_lines.h"
#include "scene/tokenizer.h"
#include "scene/quote.h"

namespace rt {

namespace {

using Result = std::optional<ParseError>;

// The largest magnitude a number may have, as in the .scene format.
constexpr double kMaxMagnitude = 1e30;

class NffReader {
 public:
  // `store` false: a validating pass (kStoreBudgetBytes), which reads every statement as the
  // storing one does but keeps no polygon, so that its errors are the same.
  // `build_polygons` false: the polygons' mesh is handed back unbuilt (NffScene::polygons),
  // `sink` (when not null) told of each polygon stored; `parts` (when not null) given each
  // material, sphere and cone stored, in place of NffScene::scene.
  NffReader(LineBlocks& blocks, const std::string& file, bool store = true,
            bool build_polygons = true, const PolygonSink* sink = nullptr,
            const PartSink* parts = nullptr)
      : lines_(blocks),
        file_(file),
        store_(store),
        build_polygons_(build_polygons),
        sink_(sink),
        parts_(parts) {}

  std::variant<NffScene, ParseError> read();

 private:
  ParseError error(const TokenLine& line, const Token& at, std::string message) const {
    return {{file_, line.number, at.column}, std::move(message)};
  }
  void warn_once(const std::string& kind, const TokenLine& line, const Token& at,
                 std::string message);
  Result numbers(const TokenLine& line, std::size_t first, std::span<double> out,
                 const std::string& form) const;
  Result number(const TokenLine& line, const Token& t, double& out) const;
  const TokenLine* take_line() { return lines_.take(); }
  // An error of the reading, found while reading a statement, comes first: the file is read
  // whole before anything else is reported.
  ParseError first(ParseError e) const { return lines_.error() ? *lines_.error() : e; }

  Result statement(const TokenLine& line);
  Result view(const TokenLine& line);
  Result view_line(const TokenLine& line, CameraSpec& camera);
  Result light(const TokenLine& line);
  Result material(const TokenLine& line);
  Result sphere(const TokenLine& line);
  Result cone(const TokenLine& line);
  Result cone_end(const TokenLine& keyword, std::array<double, 4>& end);
  Result polygon(const TokenLine& line, bool patch);
  // How the vertex lines of a polygon were read: all of them, or where they stopped.
  struct VertexLines {
    enum Stop { All, End, NotVertex, Error } stop = All;
    std::size_t taken = 0;                  // lines taken, the one that stopped them included
    const TokenLine* not_vertex = nullptr;  // NotVertex: that line
    ParseError error;                       // Error: what is wrong in a vertex line
  };
  VertexLines vertices(bool patch, double count, bool keep, std::vector<Point3>& corners,
                       std::vector<Vec3>& normals);
  void add_polygon(const TokenLine& line, std::size_t count, const std::vector<Point3>& corners,
                   const std::vector<Vec3>* normals);
  void note_face(int material);
  void hash_run();
  void hash_leaf(const SceneNode& leaf);
  static void hash_words(std::uint64_t& hash, std::span<const std::uint64_t> words);
  Result add_leaf(const TokenLine& line, std::string kind, int& counter,
                  std::shared_ptr<const Shape> shape);
  void finish();

  TokenLines lines_;  // the statement being read: its lines last until the next one
  std::string file_;
  NffScene out_;
  std::optional<int> view_line_;  // the line of the `v`, once read
  int material_ = 0;              // the current `f`'s material, 0 (default) before any
  bool store_ = true;
  bool build_polygons_ = true;
  const PolygonSink* sink_ = nullptr;
  const PartSink* parts_ = nullptr;
  MeshData polygons_;          // every polygon's triangles (those the sink left)
  std::size_t triangles_ = 0;  // their count, stored or not, taken by the sink or not
  std::size_t ear_tests_left_ = kMaxFileEarTests;  // of the file's, for its concave polygons
  std::vector<int> face_materials_;
  // What the faces' materials are, whether or not the sink took them: the first, whether any
  // other differs, and the open run of one material (NffScene::face_materials_hash).
  std::optional<int> first_face_material_;
  bool faces_differ_ = false;
  int run_material_ = 0;
  std::size_t run_length_ = 0;
  std::uint64_t face_hash_ = kFnv1aBasis;
  std::vector<Light> lights_;
  std::size_t lights_read_ = 0;  // `l` lines so far, stored or not (kMaxLights)
  std::set<std::string> warned_;
  int spheres_ = 0, cones_ = 0;
};

void NffReader::warn_once(const std::string& kind, const TokenLine& line, const Token& at,
                          std::string message) {
  if (warned_.insert(kind).second) out_.warnings.push_back(error(line, at, std::move(message)));
}

Result NffReader::number(const TokenLine& line, const Token& t, double& out) const {
  const ParsedNumber n = parse_number(t.text);
  if (n.status == NumberStatus::NotANumber)
    return error(line, t, quoted_word(t.text) + " is not a number");
  if (n.status == NumberStatus::NotFinite)
    return error(line, t, quoted_word(t.text) + " is not a finite number");
  if (std::fabs(n.value) > kMaxMagnitude)
    return error(line, t,
                 quoted_word(t.text) + " is beyond ±1e30, the largest number a scene may use");
  out = n.value;
  return std::nullopt;
}

// Exactly out.size() numbers from token `first` to the end of the line; `form` names what
// the line holds in the message, "'s' takes 4 numbers (x y z radius)".
Result NffReader::numbers(const TokenLine& line, std::size_t first, std::span<double> out,
                          const std::string& form) const {
  const std::size_t got = line.tokens.size() - first;
  if (got != out.size()) {
    const Token& at = got > out.size() ? line.tokens[first + out.size()] : line.tokens[0];
    return error(line, at, form + ", got " + std::to_string(got));
  }
  for (std::size_t k = 0; k < out.size(); ++k) {
    if (Result e = number(line, line.tokens[first + k], out[k])) return e;
  }
  return std::nullopt;
}

std::variant<NffScene, ParseError> NffReader::read() {
  while (const TokenLine* line = take_line()) {
    if (Result e = statement(*line)) return first(*e);
    lines_.release();
  }
  if (lines_.error()) return *lines_.error();
  if (store_) finish();
  return std::move(out_);
}

Result NffReader::statement(const TokenLine& line) {
  const std::string_view k = line.tokens[0].text;
  if (k == "v") return view(line);
  if (k == "l") {
    if (out_.light_line == 0) out_.light_line = line.number;
    return light(line);
  }
  if (k == "f") return material(line);
  if (k == "s") return sphere(line);
  if (k == "c") return cone(line);
  if (k == "p" || k == "pp") return polygon(line, k == "pp");
  if (k == "b") {
    if (out_.background_line == 0) out_.background_line = line.number;
    std::array<double, 3> c{};
    if (Result e = numbers(line, 1, c, "'b' takes 3 numbers (r g b)")) return e;
    out_.scene.background = {c[0], c[1], c[2]};
    return std::nullopt;
  }
  if (k == "from" || k == "at" || k == "up" || k == "angle" || k == "hither" || k == "resolution")
    return error(line, line.tokens[0], quoted_word(k) + " is part of a view: it must follow 'v'");
  return error(line, line.tokens[0],
               "unknown NFF statement " + quoted_word(k) + " (expected v, b, l, f, c, s, p or pp)");
}

// `v`, then its lines from/at/up/angle (required) and hither/resolution (optional), each once.
Result NffReader::view(const TokenLine& line) {
  if (line.tokens.size() > 1)
    return error(line, line.tokens[1],
                 "'v' takes no values on its line, got " + std::to_string(line.tokens.size() - 1));
  if (view_line_)
    return error(line, line.tokens[0],
                 "a second view 'v' (the first is on line " + std::to_string(*view_line_) + ")");
  view_line_ = line.number;
  out_.view_line = line.number;
  CameraSpec camera;
  std::set<std::string_view> seen;
  static constexpr std::string_view kKeys[] = {"from", "at", "up", "angle", "hither", "resolution"};
  while (const TokenLine* next = lines_.peek()) {
    const TokenLine& l = *next;
    const std::string_view key = l.tokens[0].text;
    if (std::find(std::begin(kKeys), std::end(kKeys), key) == std::end(kKeys)) break;
    if (!seen.insert(key).second)
      return error(l, l.tokens[0], "repeated " + quoted_word(key) + " in the view");
    lines_.take();
    if (Result e = view_line(l, camera)) return e;
  }
  for (const std::string_view key : {"from", "at", "up", "angle"}) {
    if (!seen.contains(key))
      return error(line, line.tokens[0], "the view 'v' lacks its " + quoted_word(key) + " line");
  }
  const Vec3 look = camera.at - camera.eye;
  if (look == Vec3{0, 0, 0})
    return error(line, line.tokens[0], "the view's 'from' and 'at' are the same point");
  if (!is_direction(look))
    return error(line, line.tokens[0], "the view's line of sight (at - from) " + too_short());
  if (length_squared(cross(rescaled(look), rescaled(camera.up))) == 0.0)
    return error(line, line.tokens[0], "the view's 'up' is parallel to its line of sight");
  out_.scene.camera = camera;
  return std::nullopt;
}

Result NffReader::view_line(const TokenLine& l, CameraSpec& camera) {
  const std::string_view key = l.tokens[0].text;
  if (key == "from" || key == "at" || key == "up") {
    std::array<double, 3> p{};
    if (Result e = numbers(l, 1, p, quoted_word(key) + " takes 3 numbers (x y z)")) return e;
    const Vec3 v{p[0], p[1], p[2]};
    if (key == "up" && v == Vec3{0, 0, 0})
      return error(l, l.tokens[0], "'up' must not be the zero vector");
    if (key == "up" && !is_direction(v)) return error(l, l.tokens[0], "'up' " + too_short());
    (key == "from" ? camera.eye : key == "at" ? camera.at : camera.up) = v;
    return std::nullopt;
  }
  if (key == "resolution") {
    std::array<double, 2> r{};
    if (Result e = numbers(l, 1, r, "'resolution' takes 2 numbers (width height)")) return e;
    for (std::size_t k = 0; k < 2; ++k) {
      if (!(r[k] >= 1 && r[k] <= 65536 && r[k] == std::floor(r[k])))
        return error(l, l.tokens[1 + k], "'resolution' takes whole numbers from 1 to 65536");
    }
    out_.resolution_x = static_cast<int>(r[0]);
    out_.resolution_y = static_cast<int>(r[1]);
    return std::nullopt;
  }
  std::array<double, 1> x{};
  if (Result e = numbers(l, 1, x, quoted_word(key) + " takes 1 number")) return e;
  if (key == "hither") {
    out_.hither = x[0];
  } else if (!(x[0] > 0 && x[0] < 180)) {
    return error(l, l.tokens[1], "'angle' must be between 0 and 180 degrees (exclusive)");
  } else {
    camera.fov_degrees = x[0];
  }
  return std::nullopt;
}

// `l x y z [r g b]`: a point light, white unless coloured.
Result NffReader::light(const TokenLine& line) {
  std::array<double, 6> n{0, 0, 0, 1, 1, 1};
  const std::size_t count = line.tokens.size() == 7 ? 6 : 3;
  if (Result e =
          numbers(line, 1, std::span(n).first(count), "'l' takes 3 or 6 numbers (x y z [r g b])"))
    return e;
  Light light;
  light.kind = LightKind::Point;
  light.position = {n[0], n[1], n[2]};
  light.color = {n[3], n[4], n[5]};
  // Counted in both passes, so that the validating one refuses at the same line.
  if (++lights_read_ > kMaxLights) return error(line, line.tokens[0], too_many_lights_message());
  // The validating pass stores nothing: a light gives no error after the cap.
  if (store_) lights_.push_back(light);
  return std::nullopt;
}

// `f r g b Kd Ks Shine T ior`: the material of what follows.
Result NffReader::material(const TokenLine& line) {
  std::array<double, 8> n{};
  if (Result e = numbers(line, 1, n, "'f' takes 8 numbers (r g b Kd Ks Shine T ior)")) return e;
  if (n[6] != 0.0) {
    warn_once("transmission", line, line.tokens[7],
              "transmission (T) and the index of refraction are not rendered");
  }
  // The validating pass stores nothing: what follows takes the default material there.
  if (!store_) return std::nullopt;
  Material m;
  m.name = "f" + std::to_string(out_.materials);
  m.color = {n[0], n[1], n[2]};
  m.diffuse = n[3];
  m.specular = n[4];
  m.shininess = n[5];
  material_ = static_cast<int>(out_.materials++);
  const std::uint64_t words[] = {
      std::bit_cast<std::uint64_t>(m.color.x), std::bit_cast<std::uint64_t>(m.color.y),
      std::bit_cast<std::uint64_t>(m.color.z), std::bit_cast<std::uint64_t>(m.ambient),
      std::bit_cast<std::uint64_t>(m.diffuse), std::bit_cast<std::uint64_t>(m.specular),
      std::bit_cast<std::uint64_t>(m.shininess)};
  hash_words(out_.materials_hash, words);
  if (parts_) {
    parts_->material(std::move(m));
  } else {
    out_.scene.materials.push_back(std::move(m));
  }
  return std::nullopt;
}

// A leaf of its own for a sphere or cone, within the scene's cap on objects: in the scene, or
// given to the part sink. Counted in both passes; the validating one keeps none.
Result NffReader::add_leaf(const TokenLine& line, std::string kind, int& counter,
                           std::shared_ptr<const Shape> shape) {
  if (out_.leaves >= kMaxObjects) {
    return error(line, line.tokens[0], "more than " + std::to_string(kMaxObjects) +
                                           " objects, the most a scene holds");
  }
  ++out_.leaves;
  ++out_.primitives;
  ++counter;
  if (!store_) return std::nullopt;
  SceneNode node;
  node.name = std::move(kind) + std::to_string(counter);
  node.shape = std::move(shape);
  node.material = material_;
  hash_leaf(node);
  if (parts_) {
    parts_->leaf(std::move(node));
  } else {
    out_.scene.nodes.push_back(std::move(node));
  }
  return std::nullopt;
}

// Words into an FNV-1a hash, in order.
void NffReader::hash_words(std::uint64_t& hash, std::span<const std::uint64_t> words) {
  for (const std::uint64_t word : words) fnv1a_add(hash, word);
}

// A leaf into NffScene::leaves_hash: its material, then the corners of its bounds.
void NffReader::hash_leaf(const SceneNode& leaf) {
  const Aabb box = leaf.shape->bounds();
  const std::uint64_t words[] = {
      static_cast<std::uint64_t>(leaf.material),    std::bit_cast<std::uint64_t>(box.lo.x),
      std::bit_cast<std::uint64_t>(box.lo.y),       std::bit_cast<std::uint64_t>(box.lo.z),
      std::bit_cast<std::uint64_t>(box.hi.x),       std::bit_cast<std::uint64_t>(box.hi.y),
      std::bit_cast<std::uint64_t>(box.hi.z)};
  hash_words(out_.leaves_hash, words);
}

// `s x y z radius`.
Result NffReader::sphere(const TokenLine& line) {
  std::array<double, 4> n{};
  if (Result e = numbers(line, 1, n, "'s' takes 4 numbers (x y z radius)")) return e;
  if (!(n[3] > 0)) return error(line, line.tokens[4], "the radius of 's' must be positive");
  // Squared, a smaller radius underflows: the floor the scene's radii keep to.
  if (n[3] < kMinDirectionComponent)
    return error(line, line.tokens[4], "the radius of 's' is below 1e-30, the smallest allowed");
  return add_leaf(line, "sphere", spheres_,
                  std::make_shared<Sphere>(Point3{n[0], n[1], n[2]}, n[3]));
}

// One end of a `c`: the line after the keyword's, `x y z radius`.
Result NffReader::cone_end(const TokenLine& keyword, std::array<double, 4>& end) {
  const TokenLine* l = take_line();
  if (!l)
    return error(keyword, keyword.tokens[0], "'c' needs two lines (x y z radius), the file ends");
  return numbers(*l, 0, end, "an end of 'c' takes 4 numbers (x y z radius)");
}

// `c`, then `base.x base.y base.z base_radius` and `apex.x apex.y apex.z apex_radius` on two
// lines or all eight on its own: open.
// Both radii negative means "only the inside is seen" in NFF; we draw both sides anyway.
Result NffReader::cone(const TokenLine& line) {
  std::array<double, 4> base{}, apex{};
  if (line.tokens.size() > 1) {
    // The SPD generators write both ends on the keyword's line.
    std::array<double, 8> n{};
    if (Result e = numbers(line, 1, n, "'c' takes 8 numbers (two ends: x y z radius)")) return e;
    std::copy_n(n.begin(), 4, base.begin());
    std::copy_n(n.begin() + 4, 4, apex.begin());
  } else {
    if (Result e = cone_end(line, base)) return e;
    if (Result e = cone_end(line, apex)) return e;
  }
  if ((base[3] < 0 && apex[3] > 0) || (base[3] > 0 && apex[3] < 0))
    return error(line, line.tokens[0], "the radii of 'c' must not have opposite signs");
  if (base[3] < 0 || apex[3] < 0)
    warn_once("inside", line, line.tokens[0],
              "negative radii (only the inside seen) are drawn from both sides");
  const double r0 = std::fabs(base[3]), r1 = std::fabs(apex[3]);
  if (!(r0 > 0 || r1 > 0))
    return error(line, line.tokens[0], "'c' needs a radius above 0 at one end at least");
  if ((r0 > 0 && r0 < kMinDirectionComponent) || (r1 > 0 && r1 < kMinDirectionComponent))
    return error(line, line.tokens[0],
                 "a radius of 'c' is below 1e-30, the smallest allowed (other than 0)");
  const Point3 c0{base[0], base[1], base[2]}, c1{apex[0], apex[1], apex[2]};
  if (c0 == c1) return error(line, line.tokens[0], "the two ends of 'c' are the same point");
  // The axis c1 - c0 is normalised: the same rule as every direction a scene gives.
  if (!is_direction(c1 - c0))
    return error(line, line.tokens[0], "the axis of 'c' (apex - base) " + too_short());
  return add_leaf(line, "cone", cones_, std::make_shared<TruncatedCone>(c0, r0, c1, r1));
}

// `p N` then N lines `x y z`; `pp N` then N lines `x y z nx ny nz`.
Result NffReader::polygon(const TokenLine& line, bool patch) {
  const std::string name = quoted_word(line.tokens[0].text);
  double count = 0;
  if (line.tokens.size() != 2)
    return error(
        line, line.tokens[line.tokens.size() > 2 ? 2 : 0],
        name + " takes 1 number (the vertex count), got " + std::to_string(line.tokens.size() - 1));
  if (Result e = number(line, line.tokens[1], count)) return e;
  if (!(count >= 3 && count == std::floor(count)))
    return error(line, line.tokens[1], name + " needs a whole number of vertices, 3 or more");
  // A polygon whose triangles (count - 2) would pass the cap is refused, but its lines are
  // read first, keeping no corner, so that what is wrong in them is still said first; compared
  // as doubles, as count may be beyond size_t.
  const bool over_cap = count - 2 > static_cast<double>(kMaxTriangles - triangles_);
  std::vector<Point3> corners;
  std::vector<Vec3> normals;
  const VertexLines read = vertices(patch, count, store_ && !over_cap, corners, normals);
  if (read.stop != VertexLines::All) {
    // Fewer lines than announced in the rest of the file is said first, whatever is wrong in
    // those lines. Compared as doubles: a count beyond size_t (1e30) must not be converted;
    // no file has more than kMaxLines lines to skip.
    const double rest = count - static_cast<double>(read.taken);
    const std::size_t left =
        read.taken + lines_.skip(rest < kMaxLines ? static_cast<std::size_t>(rest)
                                                  : static_cast<std::size_t>(kMaxLines));
    if (count > static_cast<double>(left))
      return error(line, line.tokens[1],
                   name + " announces " + std::string(line.tokens[1].text) +
                       " vertices, but only " + std::to_string(left) +
                       (left == 1 ? " line follows" : " lines follow"));
    if (read.stop == VertexLines::Error) return read.error;
    const TokenLine& l = *read.not_vertex;
    return error(l, l.tokens[0],
                 name + " on line " + std::to_string(line.number) + " announces " +
                     std::to_string(static_cast<std::size_t>(count)) + " vertices, found " +
                     std::to_string(read.taken - 1));
  }
  if (over_cap) return error(line, line.tokens[0], too_many_triangles_message("in one scene"));
  // All count lines were read, so count is a whole number below the cap.
  add_polygon(line, static_cast<std::size_t>(count), corners, patch ? &normals : nullptr);
  ++out_.primitives;
  return std::nullopt;
}

// The `count` vertex lines of a `p` or `pp`, until one is not a vertex or is wrong.
NffReader::VertexLines NffReader::vertices(bool patch, double count, bool keep,
                                           std::vector<Point3>& corners,
                                           std::vector<Vec3>& normals) {
  const std::string form = patch ? "a vertex of 'pp' takes 6 numbers (x y z nx ny nz)"
                                 : "a vertex of 'p' takes 3 numbers (x y z)";
  VertexLines read;
  while (static_cast<double>(read.taken) < count) {
    const TokenLine* l = take_line();
    if (!l) {
      read.stop = VertexLines::End;
      return read;
    }
    ++read.taken;
    if (parse_number(l->tokens[0].text).status == NumberStatus::NotANumber) {
      read.stop = VertexLines::NotVertex;
      read.not_vertex = l;
      return read;
    }
    std::array<double, 6> v{};
    if (Result e = numbers(*l, 0, std::span(v).first(patch ? 6 : 3), form)) {
      read.stop = VertexLines::Error;
      read.error = std::move(*e);
      return read;
    }
    // The line is done with once read: a polygon of millions of corners holds none of its
    // lines (the keyword's line, which its messages name, stays).
    lines_.drop_last();
    // Only a storing pass keeps the corners (not of a polygon refused), only a patch normals.
    if (!keep) continue;
    corners.push_back({v[0], v[1], v[2]});
    if (patch) normals.push_back({v[3], v[4], v[5]});
  }
  return read;
}

// The corners join the mesh as triangles of the current material; `normals` (a patch's, or
// null) become their shading normals where all three corners have one.
void NffReader::add_polygon(const TokenLine& line, std::size_t count,
                            const std::vector<Point3>& corners, const std::vector<Vec3>* normals) {
  if (!store_) {
    triangles_ += count - 2;  // what triangulate_polygon makes of 3 or more
    return;
  }
  const auto first = static_cast<std::uint32_t>(polygons_.positions.size());
  polygons_.positions.insert(polygons_.positions.end(), corners.begin(), corners.end());
  if (normals) polygons_.normals.insert(polygons_.normals.end(), normals->begin(), normals->end());
  // The polygon that spends the file's ear tests is the first fanned past them.
  const bool tests_left = ear_tests_left_ > 0;
  const auto triangles = triangulate_polygon(corners, ear_tests_left_);
  if (tests_left && ear_tests_left_ == 0) {
    warn_once("ear tests", line, line.tokens[0], too_many_ear_tests_message());
  }
  for (const auto& tri : triangles) {
    MeshTriangle t;
    const bool shaded = normals && std::all_of(tri.begin(), tri.end(), [&](std::uint32_t c) {
                          return (*normals)[c] != Vec3{0, 0, 0};
                        });
    for (int c = 0; c < 3; ++c) {
      t.v[c] = first + tri[c];
      if (shaded)
        t.n[c] = static_cast<std::uint32_t>(polygons_.normals.size() - corners.size()) + tri[c];
    }
    polygons_.triangles.push_back(t);
    face_materials_.push_back(material_);
    note_face(material_);
    ++triangles_;
  }
  if (sink_) (*sink_)(polygons_, face_materials_);
}

// One more face of `material`, for the polygons' node material, per-face materials and hash.
void NffReader::note_face(int material) {
  if (!first_face_material_) first_face_material_ = material;
  faces_differ_ = faces_differ_ || material != *first_face_material_;
  if (run_length_ > 0 && material == run_material_) {
    ++run_length_;
    return;
  }
  hash_run();
  run_material_ = material;
  run_length_ = 1;
}

// The open run of faces into the hash (FNV-1a, a word's bytes low first): material, length.
void NffReader::hash_run() {
  if (run_length_ == 0) return;
  fnv1a_add(face_hash_, static_cast<std::uint64_t>(run_material_));
  fnv1a_add(face_hash_, static_cast<std::uint64_t>(run_length_));
  run_length_ = 0;
}

// The mesh of polygons, the lights, and the primitives.
void NffReader::finish() {
  Scene& scene = out_.scene;
  if (first_face_material_) {
    SceneNode node;
    node.name = "polygons";
    node.material = *first_face_material_;
    if (faces_differ_) node.face_materials = std::move(face_materials_);
    hash_run();
    out_.face_materials_hash = face_hash_;
    out_.polygons_node = static_cast<int>(scene.nodes.size());
    if (build_polygons_) {
      node.shape = std::make_shared<Mesh>(std::move(polygons_));
    } else {
      out_.polygons = std::move(polygons_);
    }
    scene.nodes.push_back(std::move(node));
  }
  Light ambient;
  ambient.kind = LightKind::Ambient;
  ambient.intensity = 0.1;
  scene.lights.push_back(ambient);
  if (lights_.empty()) {
    // No light in the file: the .scene format's default sun.
    Light sun;
    sun.kind = LightKind::Directional;
    sun.direction = normalize(Vec3{-1, -1, -1});
    lights_.push_back(sun);
  }
  const double intensity = 1.0 / std::sqrt(static_cast<double>(lights_.size()));
  for (Light& l : lights_) {
    l.intensity = intensity;
    scene.lights.push_back(l);
  }
  scene.update();
}

}  // namespace

std::variant<NffScene, ParseError> parse_nff(std::string_view text, const std::string& file_name) {
  LineBlocks blocks(text);
  return parse_nff(blocks, file_name);
}

std::variant<NffScene, ParseError> parse_nff(LineBlocks& blocks, const std::string& file_name) {
  return NffReader(blocks, file_name).read();
}

std::variant<NffScene, ParseError> load_nff(SourceStream& in, int first_line,
                                            const std::string& file_name, bool build_polygons,
                                            const PolygonSink* sink, const PartSink* parts) {
  // A sink takes the mesh data that is handed back unbuilt only.
  assert(!sink || !build_polygons);
  // A vertex line of a polygon ("0 0 0" and its newline, 6 bytes) stores at most 60 bytes:
  // a position, a triangle and its material.
  constexpr std::uint64_t kStoredPerByte = 10;
  const std::uint64_t most = in.size().value_or(0);
  // A pipe or a device has no size to tell: every one is validated as it is read (tee keeps
  // the bytes read, the pass stops at its first error), then stored from the bytes kept. The
  // same parser makes the messages the same by construction; the cost is a second parse.
  const bool teed = !in.size();
  if (teed ||
      in.must_validate(most > UINT64_MAX / kStoredPerByte ? UINT64_MAX : most * kStoredPerByte)) {
    if (!in.tee()) return *in.error();
    LineBlocks blocks(in, LineBlocks::Joins::None, first_line);
    auto checked = NffReader(blocks, file_name, false).read();
    if (std::holds_alternative<ParseError>(checked)) {
      in.end_tee();
      return checked;
    }
    // Read again from the first byte (the blank lines a format sniff dropped come back), or a
    // teed pipe from where its tee began.
    if (!in.rewind()) {
      if (in.error()) return *in.error();
      return ParseError{{file_name, 1, 1}, "cannot read " + in.what() + " twice"};
    }
    if (!teed) first_line = 1;
  }
  in.storing();
  LineBlocks blocks(in, LineBlocks::Joins::None, first_line);
  return NffReader(blocks, file_name, true, build_polygons, sink, parts).read();
}

std::variant<NffScene, ParseError> load_nff(const std::string& path, const ReadProgress& progress) {
  auto opened = SourceStream::open(path, "file", {}, progress);
  if (auto* e = std::get_if<ParseError>(&opened)) return std::move(*e);
  return load_nff(std::get<SourceStream>(opened), 1, path);
}

}  // namespace rt
