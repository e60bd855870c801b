// Scene: the model every loader produces and the renderer reads.
//
// Objects form a tree of nodes: a group node has children, a leaf node has a shape. Each
// node has its own transform `parent_from_local` (the translate/scale/rotate of its line);
// a point of a leaf's shape reaches the world through every enclosing group:
//     world_from_object = parent_from_local(root group) · … · parent_from_local(leaf).
// update() flattens the tree into primitives with their world transforms and bounds; call
// it after changing any node's transform.
//
// Two levels of acceleration. Each mesh carries its own BVH over its triangles (the bottom
// level, built once with the mesh, in the mesh's object frame). The scene keeps a top-level
// BVH over the world bounds of its bounded primitives; a moved object changes only its box,
// so update() refits the top level when the set of leaves is unchanged and rebuilds it
// otherwise. Unbounded primitives (planes, open quadrics), and any whose world box is
// non-finite or huge (see kHugeBound), are kept in a separate list tested on every ray, so
// they never swell the tree's boxes.
#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "geometry/bvh.h"
#include "geometry/shape.h"
#include "math/transform.h"
#include "scene/light.h"
#include "scene/material.h"

namespace rt {

struct CameraSpec {
  enum class Projection { FieldOfView, Window };
  Point3 eye{0, 0, 5};
  Point3 at{0, 0, 0};
  Vec3 up{0, 1, 0};
  Projection projection = Projection::FieldOfView;
  double fov_degrees = 45.0;   // vertical field of view (FieldOfView)
  double window_width = 2.0;   // Wj (Window)
  double window_height = 2.0;  // Hj (Window)
  double distance = 1.0;       // d, from the eye to the window
};

struct SceneNode {
  std::string name;
  int parent = -1;                    // the enclosing group's index, -1 at top level
  std::vector<int> children;          // a group's parts, in file order
  Transform parent_from_local;        // this node's own transform
  std::shared_ptr<const Shape> shape; // null for a group
  int material = 0;                   // index into Scene::materials (leaves)
  // Meshes: a material per face (index into Scene::materials, from `usemtl`); empty when
  // every face uses `material`.
  std::vector<int> face_materials;
  bool is_group() const { return !shape; }
};

// One leaf of the tree, ready for intersection.
struct Primitive {
  int node = -1;
  const Shape* shape = nullptr;
  int kind = -1;  // the index of shape->kind_name() in shape_kinds() (scene/keywords.h)
  Transform world_from_object;
  bool identity = true;  // world_from_object is the identity: no ray transform needed
  // The index of the first primitive of a run with bit-identical transforms (parts of one
  // group): a ray's object-frame copy made for it serves the whole run.
  int frame = -1;
  Aabb world_bounds;     // infinite for unbounded shapes
  bool has_box = false;  // world_bounds.is_finite(), known once here instead of per ray
  int material = 0;
  const std::vector<int>* face_materials = nullptr;  // the node's, when not empty
};

// The ray in the primitive's object frame. The direction is not renormalised, so t is the
// same in both frames.
Ray object_ray(const Primitive& p, const Ray& world_ray);

struct SceneHit {
  Hit hit;            // in world space; normal and shading normal unit length
  int primitive = -1; // index into Scene::primitives()
  int node = -1;      // the leaf node that was hit
  int material = 0;   // index into Scene::materials: the primitive's, or its face's
  std::optional<Color> color;  // the surface's own colour (Shape::color_at), if it has one
};

// The last blocker a shadow query found, tried first by the next one: neighbouring shadow
// rays toward one light are mostly blocked by the same object. It changes only which
// primitive is tested first, never the answer. It lives in TraceCounters; the renderer
// clears it at the start of each row, so the work counted does not depend on which thread
// took the row either.
struct ShadowCache {
  int primitive = -1;
};

// Room for a counter per kind of shape. The kinds are the keyword table's shape rows; where
// the table is defined, a static_assert checks that they fit.
inline constexpr std::size_t kMaxShapeKinds = 16;

// Counters of the work one or many queries did (render --stats). Exact and deterministic:
// each thread keeps its own and the sums are taken at the end.
struct TraceCounters {
  // Exact shape tests, by Primitive::kind: tests[k] counts the kind shape_kinds()[k].
  std::array<std::uint64_t, kMaxShapeKinds> tests{};
  std::uint64_t mesh_triangles = 0;   // triangle tests inside meshes ("mesh/triangle")
  std::uint64_t nodes_visited = 0;    // BVH node boxes tested, top level and meshes
  std::uint64_t box_rejections = 0;   // primitives rejected by their box before an exact test
  // Not a counter: the shadow queries' memory of their last blocker, kept here because the
  // counters are what each thread already carries from query to query. Never summed.
  ShadowCache shadow_cache;

  TraceCounters& operator+=(const TraceCounters& o) {
    for (std::size_t k = 0; k < tests.size(); ++k) tests[k] += o.tests[k];
    mesh_triangles += o.mesh_triangles;
    nodes_visited += o.nodes_visited;
    box_rejections += o.box_rejections;
    return *this;
  }
};

// A finite box with a coordinate beyond this magnitude stays out of the top-level BVH: it
// would make every box around it nearly infinite, and its float bounds would saturate.
inline constexpr double kHugeBound = 1e12;

// ---- The flat walk: few primitives, many rays from one origin -------------------------
//
// For a scene of few primitives (the snowman has nine) the tree's per-ray set-up and node
// tests cost more than the shapes they choose among. A frame's primary rays all start at the
// eye, though, so what each primitive's test computes from the origin alone can be computed
// once per frame: its box less the origin (the slab test's lo - O and hi - O) and the origin
// in its object frame. The flat query is a loop over the primitives in index order, each
// tested as intersect() tests it (the same box test, to the bit, then the same exact test in
// the same object-frame ray), so its answer is intersect()'s.
inline constexpr std::size_t kFlatWalkMax = 64;  // primitives: a candidate mask has a bit each

struct SharedOrigin {
  struct Part {
    Vec3 lo_minus_o, hi_minus_o;  // the world box less the origin (has_box primitives)
    Point3 object_origin;         // the origin in the primitive's object frame
  };
  Point3 origin;
  std::vector<Part> parts;  // by primitive index
};

// Rays toward one end point E (the shadow rays of a point light all end at it): per
// primitive with a box, the cone from E that holds its box's bounding sphere (centre c,
// radius R, widened). A ray from O whose line through E passes outside that sphere misses
// the box by far more than any rounding, so its box test would reject it: the flat query
// leaves it out. One more cone holds every primitive's box at once, the first test.
struct SharedEnd {
  struct Cone {
    Vec3 c_minus_e;      // C = c - E
    double k = 0.0;      // |C|² - R²: the line from E along D misses when (C·D)² < k |D|²
    bool culls = false;  // E is well outside the sphere, every value finite
  };
  Point3 end;
  double reach2 = 0.0;      // the cones hold for rays with |O - E|² at most this
  Cone all;                 // the union of the boxes
  std::vector<Cone> parts;  // by primitive index
  std::uint64_t cut = 0;    // primitives left out when their cone (or `all`) is missed
  std::uint64_t uncut = 0;  // the others: no box, or no cone
};

class Scene {
 public:
  CameraSpec camera;
  Color background{0, 0, 0};
  std::vector<Material> materials{Material{}};  // index 0 is the default material
  std::vector<Light> lights;
  std::vector<SceneNode> nodes;

  // Recomputes the primitives from the node tree: refits the top-level BVH when the leaves
  // are the same as before (only transforms changed), rebuilds it otherwise.
  void update();
  // As update(), but always rebuilds the top level.
  void rebuild();
  const std::vector<Primitive>& primitives() const { return primitives_; }
  // The top-level tree; its primitive i is primitives()[bounded()[i]].
  const Bvh& top_level() const { return top_; }
  const std::vector<std::uint32_t>& bounded() const { return bounded_; }
  // The primitives kept outside the tree (unbounded or huge), tested on every ray.
  const std::vector<std::uint32_t>& unbounded() const { return unbounded_; }
  // The time the last update() or rebuild() took, plus the meshes' own BVH builds.
  std::chrono::nanoseconds build_time() const { return build_time_; }

  // The nearest hit with t in t_range over every primitive. Ties in t go to the primitive
  // of higher index, as a loop over primitives() that accepts t <= the best would give.
  std::optional<SceneHit> intersect(const Ray& ray, Interval t_range,
                                    TraceCounters* counters = nullptr) const;
  // Whether anything is hit with t in t_range (shadow rays): stops at the first blocker.
  // With counters, their shadow_cache's primitive is tested first and the blocker found is
  // kept there.
  bool occluded(const Ray& ray, Interval t_range, TraceCounters* counters = nullptr) const;
  // Whether the flat walk serves this scene: at most kFlatWalkMax primitives.
  bool flat_walk() const { return primitives_.size() <= kFlatWalkMax; }
  // The per-origin constants of the flat walk (flat_walk() must hold).
  SharedOrigin shared_origin(const Point3& origin) const;
  // intersect() for a ray from `from.origin` by the flat walk, testing only the primitives
  // whose bit is set in `candidates` (bit i for primitives()[i]). The answer is intersect()'s
  // when the ray misses the box of every primitive left out. With counters, each primitive
  // left out or rejected by its box counts as a box rejection, and no tree node is visited.
  std::optional<SceneHit> intersect(const Ray& ray, Interval t_range, const SharedOrigin& from,
                                    std::uint64_t candidates, TraceCounters* counters) const;
  // The per-end-point constants of the flat walk's shadow query (flat_walk() must hold).
  SharedEnd shared_end(const Point3& end) const;
  // occluded() for a ray that ends at `to.end` (O + V = E up to rounding) by the flat walk:
  // the same answer, the shadow cache used and kept as occluded() does. With counters, a
  // primitive left out by its cone counts as a box rejection.
  bool occluded(const Ray& ray, Interval t_range, const SharedEnd& to,
                TraceCounters* counters) const;
  // The same answers by a loop over every primitive, with no tree: the reference for tests.
  std::optional<SceneHit> intersect_brute_force(const Ray& ray, Interval t_range) const;

  // "snowman/nose": the node's name preceded by the names of its groups.
  std::string path_name(int node) const;
  // The name of what a hit found: the node's path, and for a mesh face inside an OBJ `o` or
  // `g` part, that part's name after it ("bunny/ears").
  std::string hit_name(const SceneHit& hit) const;
  // The product of the transforms from the world down to (and including) the node.
  Transform world_from_node(int node) const;
  // The world-space centre of the node's bounds (a group's: of all its leaves), the point
  // it turns about when rotated as a whole. Unbounded leaves use their shape's centre().
  Point3 world_centre(int node) const;
  // Index of the top-level node named `name`, or of the node at path "a/b"; -1 if none.
  int find(const std::string& path) const;

 private:
  void flatten();
  void build_top_level(bool allow_refit);
  std::optional<SceneHit> make_scene_hit(const Ray& ray, int index, const Hit& hit) const;

  std::vector<Primitive> primitives_;
  std::vector<std::uint32_t> bounded_;    // primitives in the tree, by tree index
  std::vector<std::uint32_t> unbounded_;  // primitives outside it
  Bvh top_;
  std::chrono::nanoseconds build_time_{0};
};

}  // namespace rt
