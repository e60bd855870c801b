// The scene under construction, one statement at a time: names, materials, lights, groups and
// each node's transform, composed from the line's transform keys and range-checked here alone.
// The keyword handlers (keywords.cpp) call it; it knows no keyword's own keys.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "geometry/aabb.h"
#include "geometry/mesh.h"
#include "geometry/shape.h"
#include "math/vec3.h"
#include "scene/scene.h"
#include "scene/source_file.h"
#include "scene/source_location.h"
#include "scene/statement.h"

namespace rt {

// The transform keys every object and group line takes, in any number, applied in the order
// written: translate, scale, rotate and the `about` point that may follow a rotate.
std::span<const KeySpec> transform_keys();

// How a scene reads the mesh files its lines name (tests change it; rayterm uses the
// defaults): each file under this store budget and storing hook (ReadLimits), and the meshes
// the scene keeps while it is parsed within the same budget (SceneBuilder::must_stand_in).
struct MeshReading {
  std::uint64_t store_budget_bytes = kStoreBudgetBytes;
  std::function<void()> on_store = nullptr;
  // Tests: told, for each mesh that stands in, how many of its triangles were held at once
  // while it was read (0: each was folded into the stand-in as it came).
  std::function<void(std::size_t held)> on_stand_in = nullptr;
  // Tests: told, for an NFF file whose polygons are being folded, after each polygon folded
  // and once more after the read, the corners its polygons still hold and have room for.
  std::function<void(std::size_t corners, std::size_t room)> on_fold_left = nullptr;
  // Tests: told, for an NFF file on a mesh line once it is read, how many nodes and materials
  // the file's own scene holds beside the scene's (its materials, spheres and cones join the
  // scene as they are read, so the polygons' node at most, and the default material).
  std::function<void(std::size_t nodes, std::size_t materials)> on_nff_read = nullptr;
  // Tests: as if the system could make no temporary file (ReadLimits::no_temporary_file), so
  // that a mesh from a pipe cannot have its bytes kept (SourceRecord) and is kept whole.
  bool no_temporary_file = false;
  // Tests: as if the disk filled once a pipe's kept bytes would pass this many
  // (ReadLimits::record_bytes).
  std::uint64_t record_bytes = UINT64_MAX;
  // Tests: told when a mesh from a pipe or a device is read with its bytes kept (SourceRecord).
  std::function<void()> on_record = nullptr;
};

// A mesh line whose mesh was read, checked and let go while the scene was parsed, because
// keeping it would have passed the store budget: its node holds a stand-in with the mesh's
// counts and bounds, so that every later check ran as with the mesh. Once the whole scene is
// accepted, the file is read again and stored (store_stood_in_meshes, keywords.h).
struct StoodInMesh {
  int node = 0;
  std::string path;           // as opened
  // A pipe's or a device's bytes as read the first time, read again in its place (a regular
  // file has none: it is opened again).
  std::shared_ptr<SourceRecord> record;
  // A regular file's identity as its first reading began: read again only while it is the
  // same (a file replaced, cut or touched since is refused before it is opened, so that a
  // FIFO put in its place is never waited on).
  std::optional<FileIdentity> identity;
  std::string what;           // "mesh file '…'", for messages
  SourceLocation file_value;  // the line's `file` value, where reading errors go
  MeshShading shading = MeshShading::Auto;
  // What the mesh gave, to find a file changed since: its counts (after welding), bounds,
  // left-out triangles and material names.
  std::size_t triangles = 0;
  std::size_t vertices = 0;
  std::size_t degenerate = 0;
  Aabb bounds;
  std::vector<std::string> material_names;
  // Per material name: the scene material its faces got (-1: no face had it).
  std::vector<int> face_material_by_name;
  // An NFF file's polygons (the part `node` of the group its `mesh` line made), whose mesh
  // stood in; its other parts were kept. Read again, the file must give the same fingerprint
  // (nff_fingerprint, keywords.cpp: its materials, nodes and each face's material). Like a
  // stood-in mesh's counts and bounds, it does not see every change: a file changed only inside
  // its polygons, keeping their counts and bounds, is taken as read the second time.
  struct Nff {
    int group = 0;            // the group node: its material stands for the file's default
    int material_offset = 0;  // the file's material i > 0 is the scene's offset + i
    std::uint64_t fingerprint = 0;
  };
  std::optional<Nff> nff;
};

class SceneBuilder {
 public:
  explicit SceneBuilder(std::string file) : file_(std::move(file)) {}

  Scene scene;
  // Warnings (not errors): e.g. degenerate triangles skipped inside a mesh.
  std::vector<ParseError> warnings;
  // Told of the reading of each mesh file (may be empty).
  ProgressFor progress;
  MeshReading reading;
  // The meshes let go while parsing, in the order of their lines.
  std::vector<StoodInMesh> stood_in;

  // Whether another statement follows the one being handled, asked of the text (parse_scene
  // peeks at its next line; a reading error there counts as one). Unset, the first mesh is
  // always kept.
  std::function<bool()> statement_follows;
  // Whether the text is read from a pipe or a device, so that peeking at its next line may
  // wait for its writer (statement_follows).
  bool text_may_wait = false;

  // Whether a mesh that will take `bytes` once built must stand in: with the meshes kept so
  // far it would pass the store budget, and its file at `path` can be read again (a regular
  // file, or a pipe or a device whose bytes are kept in `record`; one read with no record is
  // kept whole, as may_keep_pipe said it never stands in). The first mesh (none kept or stood
  // in yet) stands in only when the scene could still be refused after it: a statement
  // follows, or a group is left open. So a scene of one mesh reads it once, and one refused on
  // a later line never held a mesh past the budget. A pipe's mesh that must stand in but whose
  // record is lost (no temporary file, a full disk) cannot be read again: the record is
  // refused (SourceRecord::refuse), its stream stops at its next read and the mesh line is
  // refused, rather than the mesh held whole past the budget; true is returned, so that the
  // reader folds, holding nothing more, until it stops.
  bool must_stand_in(const std::string& path, std::uint64_t bytes,
                     SourceRecord* record = nullptr) const;
  // Whether a mesh may stand in at all: not the first, unless statement_follows can tell.
  bool may_stand_in() const { return !first_mesh() || statement_follows; }
  // Whether a mesh from a pipe or a device, about to be opened, should have its bytes kept
  // (SourceRecord) so that it can stand in: must_stand_in could ever say yes for it. A first
  // mesh asks the text now, so that a scene of one pipe mesh writes no temporary file; but not
  // when the text itself comes from a pipe, whose writer may be waiting for this mesh's pipe
  // to be read before it writes the next line: then the bytes are kept.
  bool may_keep_pipe() const;
  // What the store budget has left beside the meshes kept so far (0 once they pass it).
  std::uint64_t store_budget_left() const {
    const std::uint64_t budget = reading.store_budget_bytes;
    return kept_bytes_ < budget ? budget - kept_bytes_ : 0;
  }
  // Counts a mesh kept, of `bytes`, against the budget.
  void keep(std::uint64_t bytes) {
    kept_bytes_ += bytes;
    ++kept_meshes_;
  }

  // The scene file as the user named it (relative paths inside it start from its folder).
  const std::string& file() const { return file_; }
  // An error at `at` on line `line` of the file, for what is not part of one statement.
  ParseError error(int line, const Token& at, std::string message) const {
    return {{file_, line, at.column}, std::move(message)};
  }

  // The first line of a keyword that may appear once (camera, background), or nullopt.
  std::optional<int> first_line_of(std::string_view keyword) const;
  void record_line_of(std::string_view keyword, int line);

  // Materials by name; "default" is index 0.
  std::optional<int> material_index(const std::string& name) const;
  std::optional<int> material_line(const std::string& name) const;  // nullopt: built in
  void add_material(const Material& m, int line);

  // Counts a name the scene gives (an object's, a group's, a material's: `name` is its word)
  // against the caps on names (scene/limits.h); the error at the name when one passes.
  std::optional<ParseError> count_name(const Statement& s, const Token& name);

  // A light, within the scene's cap on lights (scene/limits.h); the error at `s`'s keyword.
  std::optional<ParseError> add_light(const Statement& s, const Light& light);

  // A new node under the innermost open group, with the statement's name, material and
  // transform keys. The name, when given, must be new among its siblings; the transform,
  // composed with its groups', must stay within ±1e30 and so must its inverse. A null shape
  // is a group. The scene's caps (scene/limits.h: objects, nesting, triangles) hold, the node
  // counting as `weight` objects (a mesh line's: kMeshLineWeight, given by its handler).
  std::optional<ParseError> add_node(const Statement& s, std::shared_ptr<const Shape> shape,
                                     std::size_t weight = 1);

  // A part under the group node `group` (already added), for a file whose own shapes the
  // line brings in (an NFF file on a `mesh` line): `node` as given (name, shape, material,
  // transform), its composed transform, bounds and the scene's caps checked as add_node does,
  // errors at `s`.
  std::optional<ParseError> add_part(const Statement& s, int group, SceneNode node);

  // The node just added becomes the group the following nodes go into, until close_group().
  void open_group(const Statement& s);
  bool close_group();  // false: no group is open

  // The error of a group left open at the end of the text, or nullopt.
  std::optional<ParseError> unclosed_group() const;
  // The end of the text: every group closed, names and lights completed, primitives built.
  std::variant<Scene, ParseError> finish();

 private:
  // Counts one more node (`shape`, or a group when null), as `weight` objects, against the
  // scene's caps on objects, triangles and vertices; the error at `s`'s keyword when one passes.
  std::optional<ParseError> count_against_caps(const Statement& s, const Shape* shape,
                                               std::size_t weight);
  struct OpenGroup {
    int node;
    int line;
    int column;                  // of its keyword (the line's text is gone by the end of the file)
    Transform world_from_group;  // composed once, for each of its parts
  };

  bool first_mesh() const { return kept_meshes_ == 0 && stood_in.empty(); }
  void name_unnamed_nodes();
  void add_default_lights();

  std::string file_;
  std::map<std::string, int> single_lines_;
  // Name -> its first index in scene.materials and its line (0: built in, or an NFF file's),
  // for the first materials_indexed_ of them (material_entry).
  struct MaterialEntry {
    int index;
    int line;
  };
  const MaterialEntry* material_entry(const std::string& name) const;
  mutable std::map<std::string, MaterialEntry> materials_;
  mutable std::size_t materials_indexed_ = 0;
  std::map<std::pair<int, std::string>, int> names_;  // (parent, name) -> line
  std::vector<std::string> kinds_;                    // per node: its keyword
  std::vector<OpenGroup> open_groups_;
  Transform last_world_;  // world_from_node of the node added last
  // What the mesh lines so far count beyond their nodes (kMeshLineWeight - 1 each).
  std::size_t mesh_line_extra_ = 0;
  std::size_t names_given_ = 0;  // the names counted so far (count_name)
  std::size_t name_bytes_ = 0;   // their bytes
  std::size_t triangles_ = 0;  // in all the meshes so far
  std::size_t vertices_ = 0;   // their positions
  std::uint64_t kept_bytes_ = 0;  // what the meshes kept take (MeshReading's budget)
  std::size_t kept_meshes_ = 0;   // how many meshes were kept
  bool any_light_line_ = false;
};

}  // namespace rt
