// The OBJ reader: physical lines joined into statements, statements into MeshData, and
// polygons into triangles by ear clipping.
#include "scene/obj_loader.h"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <unordered_map>
#include <vector>

#include "geometry/bvh.h"
#include "geometry/polygon.h"
#include "scene/limits.h"
#include "scene/obj_lines.h"
#include "scene/source_file.h"
#include "scene/warning_tally.h"
#include "scene/quote.h"

namespace rt {

namespace {

using Token = ObjWord;

// The statements the OBJ spec defines that a viewer of polygon meshes does not use.
constexpr std::array<std::string_view, 30> kIgnored = {
    "s",      "l",          "p",         "vp",    "cstype",   "deg",      "bmat",
    "step",   "curv",   "curv2",      "surf",      "parm",  "trim",     "hole",     "scrv",
    "sp",     "end",    "con",        "mg",        "bevel", "c_interp", "d_interp", "lod",
    "usemap", "maplib", "shadow_obj", "trace_obj", "ctech", "stech",    "call"};

// One corner of a face: the position index and the normal index (kNoNormal if none),
// 0-based.
struct Corner {
  std::uint32_t v = 0;
  std::uint32_t n = kNoNormal;
};

// ---- Ear clipping ----------------------------------------------------------------------
//
// Newell's normal of a polygon p_0 … p_{n-1} (j = i+1 mod n),
//     N_x = sum (y_i - y_j)(z_i + z_j),   N_y = sum (z_i - z_j)(x_i + x_j),
//     N_z = sum (x_i - x_j)(y_i + y_j),
// is twice the vector area; it is robust for non-planar and concave polygons. Dropping
// the axis k where |N| is largest projects the polygon to the plane where it is largest,
// with coordinates (u, v) = (p[k+1], p[k+2]) (indices mod 3); in that plane the polygon
// turns counter-clockwise when N_k > 0. An "ear" is a corner b with neighbours a, c that
// turns the same way as the polygon, orient(a, b, c)·sign(N_k) > 0, and whose triangle
// holds no other corner; cutting it leaves a polygon with one corner fewer. Every simple
// polygon has an ear (the two-ears theorem), so n corners give n-2 triangles.
//
// Why not geometry/polygon.h's triangulate_polygon, which NFF uses: the two cut the same
// polygon into different triangles, and each format's frames were made with its own. Here a
// convex face is fanned about its last corner (the triangles this clipper cut before the
// fan; a quad's diagonal decides how the torus's smooth normals blend), there about its
// first (the SPD goldens' gears and teapot); here a polygon without an ear loses a convex
// corner so that it still gives n-2 triangles, there the rest is fanned; and here a concave
// face over kMaxConcaveFaceCorners is an error at its statement. One clipper for both would
// change the frames of one of the formats.

struct Point2 {
  double u, v;
};

// Twice the signed area of a b c: positive when they turn counter-clockwise.
double orient(const Point2& a, const Point2& b, const Point2& c) {
  return (b.u - a.u) * (c.v - a.v) - (b.v - a.v) * (c.u - a.u);
}

// Whether the projected polygon is strictly convex: every corner turns the polygon's way,
// sign·orient(p_{i-1}, p_i, p_{i+1}) > 0, and the turns add up to one full turn, not two or
// more (a star polygon turns the same way at every corner too). Linear in the corners.
bool is_strictly_convex(const std::vector<Point2>& p, double sign) {
  const std::size_t n = p.size();
  double turning = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Point2& a = p[(i + n - 1) % n];
    const Point2& b = p[i];
    const Point2& c = p[(i + 1) % n];
    const double turn = sign * orient(a, b, c);
    if (!(turn > 0.0)) return false;
    // The exterior angle at b, between the edges a->b and b->c, in (0, pi).
    const double along = (b.u - a.u) * (c.u - b.u) + (b.v - a.v) * (c.v - b.v);
    turning += std::atan2(turn, along);
  }
  return turning < 3.0 * std::numbers::pi;  // 2 pi for one turn; 4 pi or more otherwise
}

// A strictly convex polygon: the triangles ear clipping would cut (the corner at the start of
// the ring is always an ear), made in linear time: a fan about the last corner, then the
// last three corners.
std::vector<std::array<int, 3>> convex_fan(int n) {
  std::vector<std::array<int, 3>> out;
  out.reserve(n - 2);
  for (int i = 0; i + 3 < n; ++i) out.push_back({n - 1, i, i + 1});
  out.push_back({n - 3, n - 2, n - 1});
  return out;
}

// Triangles as triples of indices into `corners`, wound as the polygon is; nullopt for a
// polygon that needs ear clipping (not convex) and has more than `max_clipped` corners.
// `position(v)` is the position of vertex v (a validating pass keeps only some).
// The ear tests spent are taken from `tests_left` (the file's); once it is spent, a face that
// is not convex is fanned as past its own budget.
template <typename PositionOf>
std::optional<std::vector<std::array<int, 3>>> triangulate(const PositionOf& position,
                                                           const std::vector<Corner>& corners,
                                                           std::size_t max_clipped,
                                                           std::size_t& tests_left) {
  const int n = static_cast<int>(corners.size());
  std::vector<std::array<int, 3>> out;
  out.reserve(n - 2);
  if (n == 3) {
    out.push_back({0, 1, 2});
    return out;
  }
  Vec3 normal;
  for (int i = 0; i < n; ++i) {
    const Point3& p = position(corners[i].v);
    const Point3& q = position(corners[(i + 1) % n].v);
    normal.x += (p.y - q.y) * (p.z + q.z);
    normal.y += (p.z - q.z) * (p.x + q.x);
    normal.z += (p.x - q.x) * (p.y + q.y);
  }
  const Vec3 a = abs(normal);
  const int k = (a.x > a.y) ? (a.x > a.z ? 0 : 2) : (a.y > a.z ? 1 : 2);
  if (!(a[k] > 0.0) || !std::isfinite(a[k])) {
    // No plane to project to (every corner on one line): a fan, whose zero-area triangles
    // the Mesh will skip and count.
    for (int i = 1; i + 1 < n; ++i) out.push_back({0, i, i + 1});
    return out;
  }
  const double sign = normal[k] > 0.0 ? 1.0 : -1.0;
  std::vector<Point2> p2(n);
  for (int i = 0; i < n; ++i) {
    const Point3& p = position(corners[i].v);
    p2[i] = {p[(k + 1) % 3], p[(k + 2) % 3]};
  }
  if (is_strictly_convex(p2, sign)) return convex_fan(n);
  if (corners.size() > max_clipped) return std::nullopt;

  std::vector<int> ring(n);  // the corners still in the polygon, in order
  for (int i = 0; i < n; ++i) ring[i] = i;
  const auto is_ear = [&](int at) {
    const int m = static_cast<int>(ring.size());
    const int ia = ring[(at + m - 1) % m], ib = ring[at], ic = ring[(at + 1) % m];
    const Point2 &pa = p2[ia], &pb = p2[ib], &pc = p2[ic];
    if (!(sign * orient(pa, pb, pc) > 0.0)) return false;  // reflex or flat
    for (int j = 0; j < m; ++j) {
      const Point2& q = p2[ring[j]];
      const bool same_as_corner = (q.u == pa.u && q.v == pa.v) || (q.u == pb.u && q.v == pb.v) ||
                                  (q.u == pc.u && q.v == pc.v);
      if (same_as_corner) continue;
      // Inside or on the boundary of abc: cutting the ear would cross the polygon.
      if (sign * orient(pa, pb, q) >= 0.0 && sign * orient(pb, pc, q) >= 0.0 &&
          sign * orient(pc, pa, q) >= 0.0) {
        return false;
      }
    }
    return true;
  };
  const auto cut = [&](int at) {
    const int m = static_cast<int>(ring.size());
    out.push_back({ring[(at + m - 1) % m], ring[at], ring[(at + 1) % m]});
    ring.erase(ring.begin() + at);
  };

  // Searching from the start for each ear costs up to m² point tests per cut, n³ in all for
  // a degenerate outline; past kEarTestBudget (geometry/polygon.h) the rest is fanned.
  std::size_t tests = 0;
  const std::size_t budget = std::min(kEarTestBudget, tests_left);
  while (ring.size() > 3 && tests < budget) {
    const int m = static_cast<int>(ring.size());
    int ear = -1;
    for (int i = 0; i < m && ear < 0; ++i) {
      tests += ring.size();
      if (is_ear(i)) ear = i;
    }
    if (ear < 0) {
      // A self-intersecting or degenerate polygon has no ear: cut any convex corner, or
      // failing that the first, so the count stays n-2 and the loader never stalls.
      ear = 0;
      for (int i = 0; i < m; ++i) {
        const Point2 &pa = p2[ring[(i + m - 1) % m]], &pb = p2[ring[i]],
                     &pc = p2[ring[(i + 1) % m]];
        if (sign * orient(pa, pb, pc) > 0.0) {
          ear = i;
          break;
        }
      }
    }
    cut(ear);
  }
  tests_left -= std::min(tests, tests_left);
  for (std::size_t i = 1; i + 1 < ring.size(); ++i) out.push_back({ring[0], ring[i], ring[i + 1]});
  return out;
}

// ---- Statements -------------------------------------------------------------------------

// The parser stores what it reads, or (a validating pass, `store` false) only counts it, so
// that a file refused at its end is refused before anything is stored, with the same message
// at the same place: the checks read the counts, never the vectors.
class ObjParser {
 public:
  ObjParser(const std::string& file_name, const ObjCaps& caps, bool store = true,
            const TriangleSink* sink = nullptr)
      : file_(file_name), caps_(caps), store_(store), sink_(sink) {}

  // The statements of `blocks`, counted first: `counted` refuses a text over a cap, or gives
  // each vector its room, bounded by the text's `bytes`.
  std::optional<ParseError> run(LineBlocks& blocks, const ObjCounter& counted, std::uint64_t bytes);
  ObjModel take() { return std::move(model_); }
  // A storing pass of a mesh that stands in (ReadLimits::stands_in): it keeps only the
  // positions that faces name (ObjCounter::face_vertices), the k-th of them at k, and no
  // normals or colours; its triangles index the kept positions. They are kept in `held` when
  // given (the stand-in's HeldPositions, SourceStream::held_positions), else in the mesh.
  // Every position read, kept or not, is added to `distinct` when given (a smooth mesh).
  void keep_face_positions(HeldPositions* held, DistinctCount* distinct) {
    compact_ = true;
    held_ = held;
    distinct_ = distinct;
  }
  // The positions read and not kept.
  std::size_t positions_left_out() const {
    return positions_ - (held_ ? held_->size() : model_.mesh.positions.size());
  }

 private:
  ParseError error_at(const Token& at, std::string message) const {
    return {{file_, at.line, at.column}, std::move(message)};
  }
  ParseError error_at(int line, int column, std::string message) const {
    return {{file_, line, column}, std::move(message)};
  }
  // A warning of `kind` that may come on any line: listed up to kMaxWarningsOfAKind.
  void warn(const Token& at, const char* kind, std::string message) {
    if (tallies_[kind].list({file_, at.line, at.column})) {
      model_.warnings.push_back(error_at(at, std::move(message)));
    }
  }
  void warn_once(const Token& at, const std::string& kind, std::string message) {
    if (warned_.insert(kind).second) model_.warnings.push_back(error_at(at, std::move(message)));
  }

  std::optional<ParseError> statement(const ObjStatement& words);
  std::optional<ParseError> number(const Token& word, double& out) const;
  std::optional<ParseError> vertex(const ObjStatement& words);
  void vertex_color(const Color& c);
  std::optional<ParseError> face(const ObjStatement& words);
  // A face cut into triangles (nullopt: not convex), unless its corners' positions are not
  // known (`known` false).
  struct FaceCut {
    bool known = true;
    std::optional<std::vector<std::array<int, 3>>> triangles;
  };
  FaceCut cut_face(const std::vector<Corner>& corners);
  void mark(const std::vector<std::uint64_t>& marked);
  std::uint32_t rank(std::uint32_t v) const;
  bool is_marked(std::size_t v) const {
    return v / 64 < marked_.size() && ((marked_[v / 64] >> (v % 64)) & 1) != 0;
  }
  std::optional<ParseError> corner(const Token& word, Corner& out) const;
  std::optional<ParseError> index(std::string_view text, const Token& word, int column,
                                  std::size_t defined, const char* what, std::uint32_t& out) const;
  std::optional<ParseError> use_material(const ObjStatement& words);
  void material_library(const ObjStatement& words);
  void read_library(const std::filesystem::path& path, const Token& at);
  std::optional<ParseError> name_index(std::vector<std::string>& names,
                                       std::unordered_map<std::string, std::uint32_t>& lookup,
                                       const std::string& name, const Token& at,
                                       std::uint32_t& out);

  std::string file_;
  ObjCaps caps_;
  bool store_ = true;
  // A validating pass keeps the positions of the vertices that faces of more corners than
  // kMaxConcaveFaceCorners name (ObjCounter::big_face_vertices), since whether such a face is
  // convex decides its error: in order, the k-th marked vertex at k.
  std::vector<std::uint64_t> marked_;
  std::vector<std::size_t> marked_before_;  // per word of marked_, the bits set before it
  std::vector<Point3> marked_positions_;
  bool compact_ = false;  // keep_face_positions: a storing pass keeps the marked positions only
  HeldPositions* held_ = nullptr;  // where they are kept, when not in the mesh
  DistinctCount* distinct_ = nullptr;  // where every position read is counted, when set
  const TriangleSink* sink_ = nullptr;  // where the triangles go, when not into the mesh
  std::size_t positions_ = 0, normals_ = 0, triangles_ = 0;  // read so far, stored or not
  std::size_t ear_tests_left_ = caps_.ear_tests;  // of the file's (ObjCaps::ear_tests)
  ObjModel model_;
  std::size_t texcoords_ = 0;
  std::uint32_t part_ = 0;
  std::uint32_t material_ = 0;
  std::size_t name_bytes_ = 0;  // of the part and material names, against kMaxNameBytes
  std::unordered_map<std::string, std::uint32_t> part_lookup_{{"", 0}};
  std::unordered_map<std::string, std::uint32_t> material_lookup_{{"", 0}};
  std::unordered_map<std::string, MtlMaterial> library_;  // by name; the first block wins
  // The material files read so far, by normal path, with the reason one could not be read:
  // a file named again is read once (its blocks are in library_ already, and the first block
  // of a name wins), so repeated `mtllib` lines cost no more than their text.
  std::unordered_map<std::string, std::optional<std::string>> libraries_read_;
  MtlRoom mtl_room_;  // what the material files may still hold, all of them together
  std::set<std::string> warned_;  // the kinds of statement warned about, OBJ's and .mtl's
  std::map<std::string, WarningTally> tallies_;  // the OBJ's warnings of a kind, counted
};

std::optional<ParseError> ObjParser::run(LineBlocks& blocks, const ObjCounter& counted,
                                         std::uint64_t bytes) {
  if (const auto& at = counted.over_cap) {
    return error_at(at->line, at->column, counted.over_cap_message);
  }
  // A vertex or normal statement takes at least 8 bytes ("v 1 2 3" and its newline), so the
  // room is bounded by the text even if the file changed between counting and reading.
  const std::uint64_t most = bytes / 8 + 1;
  const auto room = [most](std::size_t n) {
    return static_cast<std::size_t>(std::min<std::uint64_t>(n, most));
  };
  if (!store_) mark(counted.big_face_vertices);
  if (compact_) {
    mark(counted.face_vertices);
    const std::size_t named = marked_before_.empty() ? 0 : marked_before_.back() +
                              static_cast<std::size_t>(std::popcount(marked_.back()));
    if (held_) {
      held_->reserve(named);
    } else {
      model_.mesh.positions.reserve(named);
    }
    model_.mesh.triangles.reserve(counted.triangles);
  } else if (store_) {
    model_.mesh.positions.reserve(room(counted.positions));
    model_.mesh.normals.reserve(room(counted.normals));
    model_.mesh.triangles.reserve(counted.triangles);  // at most the cap
  }
  if (auto err = for_each_obj_statement(
          blocks, [this](const ObjStatement& words) { return statement(words); })) {
    return err;
  }
  for (const auto& [kind, tally] : tallies_) tally.finish(model_.warnings, kind);
  // Each material name with the .mtl block that defines it, if one does.
  model_.materials.resize(model_.mesh.material_names.size());
  for (std::size_t i = 1; i < model_.materials.size(); ++i) {
    const auto it = library_.find(model_.mesh.material_names[i]);
    if (it != library_.end()) model_.materials[i] = it->second;
  }
  return std::nullopt;
}

std::optional<ParseError> ObjParser::statement(const ObjStatement& words) {
  const std::string_view keyword = words[0].text;
  if (keyword == "v") return vertex(words);
  if (keyword == "vn") {
    if (words.size() != 4) {
      return error_at(
          words[0], "a normal needs 3 numbers (vn x y z), got " + std::to_string(words.size() - 1));
    }
    if (normals_ >= caps_.vertices) {
      return error_at(words[0],
                      too_many_vertices_message("normals", "in one mesh", caps_.vertices));
    }
    Vec3 n;
    for (int i = 0; i < 3; ++i) {
      if (auto err = number(words[i + 1], n[i])) return err;
    }
    if (store_ && !compact_) model_.mesh.normals.push_back(n);
    ++normals_;
    return std::nullopt;
  }
  if (keyword == "vt") {
    if (words.size() < 2 || words.size() > 4) {
      return error_at(words[0], "a texture coordinate needs 1 to 3 numbers (vt u [v [w]]), got " +
                                    std::to_string(words.size() - 1));
    }
    for (std::size_t i = 1; i < words.size(); ++i) {
      double ignored = 0;
      if (auto err = number(words[i], ignored)) return err;
    }
    ++texcoords_;
    return std::nullopt;
  }
  if (keyword == "f") return face(words);
  if (keyword == "o" || keyword == "g") {
    std::string name;
    for (std::size_t i = 1; i < words.size(); ++i) {
      if (i > 1) name += ' ';
      name += words[i].text;
    }
    return name_index(model_.mesh.part_names, part_lookup_, name, words[0], part_);
  }
  if (keyword == "usemtl") return use_material(words);
  // A material library gives materials and warnings, never an error: the validating pass
  // leaves it unread, so that it is opened once (a FIFO gives its bytes once).
  if (keyword == "mtllib") {
    if (store_ && caps_.material_files) material_library(words);
    return std::nullopt;
  }
  for (std::string_view ignored : kIgnored) {
    if (keyword == ignored) {
      warn_once(words[0], std::string(keyword),
                quoted_word(keyword) +
                    " ignored: rayterm draws the faces (f) of a model (said once per kind)");
      return std::nullopt;
    }
  }
  return error_at(words[0], "unknown statement " + quoted_word(keyword));
}

std::optional<ParseError> ObjParser::number(const Token& word, double& out) const {
  std::string_view s = word.text;
  // from_chars takes no leading '+', which some exporters write.
  if (s.size() > 1 && s[0] == '+' && s[1] != '-' && s[1] != '+') s.remove_prefix(1);
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  if (ec == std::errc::result_out_of_range) {
    return error_at(word, "number " + quoted_word(word.text) + " is not finite");
  }
  if (ec != std::errc{} || end != s.data() + s.size()) {
    return error_at(word, "bad number " + quoted_word(word.text));
  }
  if (!std::isfinite(out)) {
    return error_at(word, "number " + quoted_word(word.text) + " is not finite");
  }
  return std::nullopt;
}

std::optional<ParseError> ObjParser::vertex(const ObjStatement& words) {
  if (words.size() < 4) {
    return error_at(words[0],
                    "a vertex needs 3 numbers (v x y z), got " + std::to_string(words.size() - 1));
  }
  if (positions_ >= caps_.vertices) {
    return error_at(words[0], too_many_vertices_message("vertices", "in one mesh", caps_.vertices));
  }
  Point3 p;
  for (int i = 0; i < 3; ++i) {
    if (auto err = number(words[i + 1], p[i])) return err;
    // The mesh's BVH stores its boxes as floats and takes nothing beyond this bound.
    if (std::fabs(p[i]) > Bvh::kMaxCoordinate) {
      return error_at(words[i + 1], "coordinate " + quoted_word(words[i + 1].text) +
                                        " is beyond ±1e30, the largest a mesh may use");
    }
  }
  // A w (x y z w), or a colour (x y z r g b, or after a w); the w is checked, not used.
  std::array<double, 4> extra{};
  for (std::size_t i = 4; i < words.size(); ++i) {
    if (auto err = number(words[i], extra[std::min<std::size_t>(i - 4, 3)])) return err;
  }
  const std::size_t n = words.size() - 1;
  if (compact_) {
    if (distinct_) distinct_->add(p);
    if (is_marked(positions_)) {
      if (held_) {
        held_->push_back(p);
      } else {
        model_.mesh.positions.push_back(p);
      }
    }
  } else if (store_ && (n == 6 || n == 7)) {
    const std::size_t r = n - 6;  // where r is in `extra`: after the w, if there is one
    vertex_color({std::max(0.0, extra[r]), std::max(0.0, extra[r + 1]),
                  std::max(0.0, extra[r + 2])});
  } else if (store_ && !model_.mesh.colors.empty()) {
    vertex_color({1.0, 1.0, 1.0});
  }
  if (store_ && !compact_) {
    model_.mesh.positions.push_back(p);
  } else if (!store_ && is_marked(positions_)) {
    marked_positions_.push_back(p);
  }
  ++positions_;
  return std::nullopt;
}

// The colour of the vertex about to be added. Vertices before the first coloured one are
// white (they multiply nothing away), so the colours stay one per position.
void ObjParser::vertex_color(const Color& c) {
  model_.mesh.colors.resize(model_.mesh.positions.size(), Color{1.0, 1.0, 1.0});
  model_.mesh.colors.push_back(c);
}

// Resolves one index of a corner: 1-based, or negative counting back from the last of the
// `defined` elements so far. `column` is where the index starts.
std::optional<ParseError> ObjParser::index(std::string_view text, const Token& word, int column,
                                           std::size_t defined, const char* what,
                                           std::uint32_t& out) const {
  long long value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc{} || end != text.data() + text.size()) {
    return error_at(word.line, column,
                    std::string("bad ") + what + " index " + quoted_word(text) + " in " +
                        quoted_word(word.text));
  }
  if (value == 0) {
    return error_at(word.line, column, "face index 0 is not valid (indices start at 1)");
  }
  const long long count = static_cast<long long>(defined);
  const long long resolved = value > 0 ? value - 1 : count + value;
  if (resolved < 0 || resolved >= count) {
    return error_at(word.line, column,
                    std::string(what) + " index " + std::to_string(value) + " is out of range (" +
                        std::to_string(defined) + " defined so far)");
  }
  out = static_cast<std::uint32_t>(resolved);
  return std::nullopt;
}

std::optional<ParseError> ObjParser::corner(const Token& word, Corner& out) const {
  // v, v/vt, v//vn or v/vt/vn.
  const std::string_view s = word.text;
  const std::size_t slash1 = s.find('/');
  const std::size_t slash2 = slash1 == std::string_view::npos ? slash1 : s.find('/', slash1 + 1);
  if (slash2 != std::string_view::npos && s.find('/', slash2 + 1) != std::string_view::npos) {
    return error_at(word, "bad face corner " + quoted_word(s) +
                              " (expected v, v/vt, v//vn "
                              "or v/vt/vn)");
  }
  const std::string_view v_text = s.substr(0, slash1);
  if (auto err = index(v_text, word, word.column, positions_, "vertex", out.v)) {
    return err;
  }
  if (slash1 == std::string_view::npos) return std::nullopt;
  const std::size_t vt_begin = slash1 + 1;
  const std::size_t vt_end = slash2 == std::string_view::npos ? s.size() : slash2;
  const std::string_view vt_text = s.substr(vt_begin, vt_end - vt_begin);
  // The texture index may be left out only in the v//vn form.
  if (!vt_text.empty() || slash2 == std::string_view::npos) {
    std::uint32_t ignored = 0;
    if (auto err = index(vt_text, word, word.column + static_cast<int>(vt_begin), texcoords_,
                         "texture coordinate", ignored)) {
      return err;
    }
  }
  if (slash2 == std::string_view::npos) return std::nullopt;
  const std::string_view vn_text = s.substr(slash2 + 1);
  return index(vn_text, word, word.column + static_cast<int>(slash2) + 1, normals_, "normal",
               out.n);
}

std::optional<ParseError> ObjParser::face(const ObjStatement& words) {
  if (words.size() < 4) {
    return error_at(words[0],
                    "a face needs at least 3 vertices, got " + std::to_string(words.size() - 1));
  }
  std::vector<Corner> corners(words.size() - 1);
  for (std::size_t i = 1; i < words.size(); ++i) {
    if (auto err = corner(words[i], corners[i - 1])) return err;
  }
  // The caps, before any triangle is made: the mesh's size, and the size of a face that
  // needs ear clipping (quadratic in its corners).
  if (triangles_ + (corners.size() - 2) > caps_.triangles) {
    return error_at(words[0], too_many_triangles_message("in one mesh", caps_.triangles));
  }
  triangles_ += corners.size() - 2;
  // A validating pass cuts only the faces whose cut may fail.
  if (!store_ && corners.size() <= kMaxConcaveFaceCorners) return std::nullopt;
  const bool tests_left = ear_tests_left_ > 0;
  const FaceCut cut = cut_face(corners);
  // The face that spends the file's ear tests is the first fanned past them.
  if (tests_left && ear_tests_left_ == 0) {
    warn_once(words[0], "ear tests", too_many_ear_tests_message(caps_.ear_tests));
  }
  if (!cut.known && compact_) {
    // Every vertex a face names was marked when the file was counted: it changed since.
    return error_at(words[0], "the file changed while it was read: a face names a vertex "
                              "that no face named when it was counted");
  }
  if (!cut.known) return std::nullopt;
  const auto& triangles = cut.triangles;
  if (!triangles) {
    return error_at(words[0], "a face of " + std::to_string(corners.size()) +
                                  " corners that is not convex: more than " +
                                  std::to_string(kMaxConcaveFaceCorners) +
                                  ", the most rayterm cuts into triangles");
  }
  if (!store_) return std::nullopt;
  for (const std::array<int, 3>& tri : *triangles) {
    MeshTriangle t;
    for (int k = 0; k < 3; ++k) {
      t.v[k] = compact_ ? rank(corners[tri[k]].v) : corners[tri[k]].v;
      t.n[k] = compact_ ? kNoNormal : corners[tri[k]].n;
    }
    t.part = part_;
    t.material = material_;
    if (sink_) {
      (*sink_)(model_.mesh, t);
    } else {
      model_.mesh.triangles.push_back(t);
    }
  }
  return std::nullopt;
}

// The triangles of a face, as triangulate cuts them; not known when a validating pass did not
// keep the position of a corner's vertex (only when the file changed since it was counted: the
// storing pass then cuts the face).
ObjParser::FaceCut ObjParser::cut_face(const std::vector<Corner>& corners) {
  if (store_ && !compact_) {
    const auto position = [this](std::uint32_t v) -> const Point3& {
      return model_.mesh.positions[v];
    };
    return {true, triangulate(position, corners, kMaxConcaveFaceCorners, ear_tests_left_)};
  }
  for (const Corner& c : corners) {
    if (!is_marked(c.v)) return {false, std::nullopt};
  }
  if (held_) {
    const auto position = [this](std::uint32_t v) { return (*held_)[rank(v)]; };
    return {true, triangulate(position, corners, kMaxConcaveFaceCorners, ear_tests_left_)};
  }
  const std::vector<Point3>& kept = compact_ ? model_.mesh.positions : marked_positions_;
  const auto position = [this, &kept](std::uint32_t v) -> const Point3& { return kept[rank(v)]; };
  return {true, triangulate(position, corners, kMaxConcaveFaceCorners, ear_tests_left_)};
}

// A marked vertex's place among the kept positions: the marked vertices before it.
std::uint32_t ObjParser::rank(std::uint32_t v) const {
  const std::uint64_t below = marked_[v / 64] & ((std::uint64_t{1} << (v % 64)) - 1);
  return static_cast<std::uint32_t>(marked_before_[v / 64] +
                                    static_cast<std::size_t>(std::popcount(below)));
}

// The counter's marks, with the count of marks before each word of them.
void ObjParser::mark(const std::vector<std::uint64_t>& marked) {
  marked_ = marked;
  marked_before_.resize(marked_.size());
  std::size_t before = 0;
  for (std::size_t i = 0; i < marked_.size(); ++i) {
    marked_before_[i] = before;
    before += static_cast<std::size_t>(std::popcount(marked_[i]));
  }
}

// `usemtl NAME`: the material of the faces that follow, its name the rest of the line;
// `usemtl` alone goes back to the default material.
std::optional<ParseError> ObjParser::use_material(const ObjStatement& words) {
  const std::string name = rest_of_statement(words);
  const std::size_t known = model_.mesh.material_names.size();
  if (auto e = name_index(model_.mesh.material_names, material_lookup_, name, words[0], material_))
    return e;
  if (material_ == known) model_.first_use.push_back({file_, words[0].line, words[0].column});
  return std::nullopt;
}

// `mtllib FILE…`: one or more material files, relative to the OBJ's folder. The whole rest of
// the line is tried first as one name with spaces, then each word as a name.
void ObjParser::material_library(const ObjStatement& words) {
  if (words.size() < 2) {
    warn(words[0], "mtllib lines without a file name", "mtllib without a file name: ignored");
    return;
  }
  const std::filesystem::path folder = std::filesystem::path(file_).parent_path();
  const std::filesystem::path whole = folder / rest_of_statement(words);
  std::error_code ignored;
  if (words.size() == 2 || std::filesystem::is_regular_file(whole, ignored)) {
    read_library(whole, words[1]);
    return;
  }
  for (std::size_t i = 1; i < words.size(); ++i) {
    read_library(folder / std::string(words[i].text), words[i]);
  }
}

// One .mtl file into the library; a file that cannot be read is a warning at `at`, since the
// geometry is whole without it. A file named again adds nothing to the library, so it is not
// read again; one that could not be read gives its warning again at the new name.
void ObjParser::read_library(const std::filesystem::path& path, const Token& at) {
  const std::string name = path.string();
  // The file by its path without `.` and doubled slashes; a path through `..` by its canonical
  // form (a symbolic link before the `..` leads elsewhere than the text says). Both are free
  // of system calls in the usual case.
  std::filesystem::path file = path.lexically_normal();
  if (std::find(file.begin(), file.end(), "..") != file.end()) {
    std::error_code failed;
    std::filesystem::path canonical = std::filesystem::weakly_canonical(path, failed);
    if (!failed) file = std::move(canonical);
  }
  const auto [read, first] = libraries_read_.try_emplace(file.string());
  std::optional<std::string>& unread = read->second;  // stays valid as the map grows
  if (!first) {
    if (unread) warn(at, "material files left out", *unread);
    return;
  }
  const auto left_out = [&](const std::string& why) {
    unread = why + " (its materials are left out)";
    warn(at, "material files left out", *unread);
  };
  auto opened = SourceStream::open(name, "material file " + quoted_word(name, kQuotedPathBytes));
  if (const auto* e = std::get_if<ParseError>(&opened)) return left_out(e->message);
  // Read a block at a time; a file the reading stops in is left out whole, as if unread.
  LineBlocks blocks(std::get<SourceStream>(opened), LineBlocks::Joins::Backslash);
  const std::set<std::string> warned_before = warned_;
  const MtlRoom room_before = mtl_room_;
  MtlLibrary lib = parse_mtl(blocks, name, warned_, &mtl_room_);
  if (const auto& e = blocks.error()) {
    warned_ = warned_before;
    mtl_room_ = room_before;
    return left_out(e->message);
  }
  for (MtlMaterial& m : lib.materials) library_.try_emplace(m.name, std::move(m));
  for (ParseError& w : lib.warnings) model_.warnings.push_back(std::move(w));
}

// The index of `name` in `names`, added when new unless the name caps (limits.h) refuse it
// at `at`, the statement's keyword.
std::optional<ParseError> ObjParser::name_index(
    std::vector<std::string>& names, std::unordered_map<std::string, std::uint32_t>& lookup,
    const std::string& name, const Token& at, std::uint32_t& out) {
  if (const auto found = lookup.find(name); found != lookup.end()) {
    out = found->second;
    return std::nullopt;
  }
  const std::size_t count = model_.mesh.part_names.size() + model_.mesh.material_names.size();
  if (passes_name_caps(count, name_bytes_, name.size())) {
    return error_at(at, too_many_names_message());
  }
  name_bytes_ += name.size();
  out = static_cast<std::uint32_t>(names.size());
  lookup.emplace(name, out);
  names.push_back(name);
  return std::nullopt;
}

}  // namespace

std::variant<ObjModel, ParseError> parse_obj_model(std::string_view text,
                                                   const std::string& file_name,
                                                   const ObjCaps& caps) {
  ObjCounter counter(caps.triangles, caps.vertices);
  counter.add(text);
  counter.finish();
  LineBlocks blocks(text);
  ObjParser parser(file_name, caps);
  if (auto err = parser.run(blocks, counter, text.size())) return *err;
  return parser.take();
}

namespace {

// The counting pass over a stream, a chunk at a time, stopping at the first cap passed; an
// error is the reading's.
std::optional<ParseError> count_obj(SourceStream& in, ObjCounter& counter) {
  std::string piece;
  do {
    piece.clear();
    in.read(piece, in.chunk_bytes());
    if (in.error()) return *in.error();
    counter.add(piece);
  } while (!piece.empty() && !counter.over_cap);
  counter.finish();
  return std::nullopt;
}

// What the mesh of a counted file takes once stored: its positions (with a colour each, at
// most), normals and triangles.
std::uint64_t stored_bytes(const ObjCounter& counted) {
  return std::uint64_t{counted.positions} * (sizeof(Point3) + sizeof(Color)) +
         std::uint64_t{counted.normals} * sizeof(Vec3) +
         std::uint64_t{counted.triangles} * sizeof(MeshTriangle);
}

// What the mesh of a counted file takes at least once stored as a Mesh (Mesh::predicted_bytes
// with no colours and no names), for a stand-in to be known before its positions are read.
std::uint64_t least_stored_bytes(const ObjCounter& counted) {
  return std::uint64_t{counted.positions} * sizeof(Point3) +
         std::uint64_t{counted.normals} * sizeof(Vec3) +
         Mesh::predicted_bytes_at_least(counted.triangles);
}

}  // namespace

std::variant<ObjModel, ParseError> load_obj(SourceStream& in, const std::string& path,
                                            const ObjCaps& caps, bool* read_failed) {
  bool failed = false;
  if (!read_failed) read_failed = &failed;
  *read_failed = true;
  // Counted first, then read again from its start (also when its first bytes were read
  // already, to tell its format): a pipe or a device is held to be read twice.
  const auto cannot_reread = [&in] {
    return in.error() ? *in.error()
                      : ParseError{{in.path(), 1, 1}, "cannot read " + in.what() + " twice"};
  };
  if (!in.hold() || (in.bytes_read() > 0 && !in.rewind())) return cannot_reread();
  ObjCounter counter(caps.triangles, caps.vertices);
  counter.mark_every_face = in.may_stand_in();
  if (auto err = count_obj(in, counter)) return *err;
  if (!counter.over_cap && !in.rewind()) return cannot_reread();
  // A file that would store more than the budget is parsed once storing nothing (the same
  // parser, so the same first error), and stored only when that pass finds none.
  if (!counter.over_cap && in.must_validate(stored_bytes(counter))) {
    ObjParser check(path, caps, false);
    LineBlocks blocks(in, LineBlocks::Joins::Backslash);
    auto err = check.run(blocks, counter, in.size().value_or(0));
    if (blocks.error()) return *blocks.error();
    if (err) {
      *read_failed = false;
      return *err;
    }
    if (!in.rewind()) return cannot_reread();
  }
  in.storing();
  ObjParser parser(path, caps, true, in.triangle_sink());
  // A mesh that stands in, known from its counts, never holds the positions no face names.
  // A welded one (its distinct positions counted) is asked with the positions it reads, as a
  // flat one: welding may merge them, so it may stand in where the plain load would keep it
  // (read again once the scene is accepted: a cost, not another scene), but one of many
  // positions and few faces never holds them all to weld them.
  DistinctCount* distinct = in.distinct_positions();
  const bool stands_in = !counter.over_cap && in.may_stand_in() && in.triangle_sink() &&
                         in.stands_in(least_stored_bytes(counter));
  if (stands_in) parser.keep_face_positions(in.held_positions(), distinct);
  LineBlocks blocks(in, LineBlocks::Joins::Backslash);
  auto err = parser.run(blocks, counter, in.size().value_or(0));
  if (blocks.error()) return *blocks.error();
  *read_failed = false;
  if (err) return *err;
  if (stands_in) in.positions_left_out(parser.positions_left_out());
  return parser.take();
}

std::variant<MeshData, ParseError> parse_obj(std::string_view text, const std::string& file_name) {
  auto model = parse_obj_model(text, file_name);
  if (auto* e = std::get_if<ParseError>(&model)) return std::move(*e);
  return std::move(std::get<ObjModel>(model).mesh);
}

std::variant<MeshData, ParseError> load_obj(const std::string& path) {
  auto opened = SourceStream::open(path, "mesh file " + quoted_word(path, kQuotedPathBytes));
  if (auto* e = std::get_if<ParseError>(&opened)) return std::move(*e);
  auto model = load_obj(std::get<SourceStream>(opened), path);
  if (auto* e = std::get_if<ParseError>(&model)) return std::move(*e);
  return std::move(std::get<ObjModel>(model).mesh);
}

}  // namespace rt
