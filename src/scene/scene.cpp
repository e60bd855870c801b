// The scene tree flattened into primitives, the top-level BVH over them, and its queries.
#include "scene/scene.h"

#include <bit>
#include <cassert>
#include <cmath>
#include <cstring>
#include <new>
#include <type_traits>

#include "scene/keywords.h"

namespace rt {

Ray object_ray(const Primitive& p, const Ray& world_ray) {
  if (p.identity) return world_ray;
  const Mat4& object_from_world = p.world_from_object.inverse_matrix();
  return {object_from_world.apply_point(world_ray.origin),
          object_from_world.apply_vector(world_ray.direction)};
}

Transform Scene::world_from_node(int node) const {
  Transform world_from_local;
  for (int n = node; n >= 0; n = nodes[n].parent) {
    world_from_local = nodes[n].parent_from_local * world_from_local;
  }
  return world_from_local;
}

namespace {

using Clock = std::chrono::steady_clock;

// Whether a primitive's world box may go into the tree: finite and not huge.
bool fits_tree(const Aabb& box) {
  if (!box.is_finite()) return false;
  for (int a = 0; a < 3; ++a) {
    if (std::fabs(box.lo[a]) > kHugeBound || std::fabs(box.hi[a]) > kHugeBound) return false;
  }
  return true;
}

// Adds the work of a shape's own acceleration structure (a mesh's BVH) to the counters.
void add_own_work(TraceCounters& counters, const BvhStats& own) {
  counters.nodes_visited += own.nodes_visited;
  counters.mesh_triangles += own.primitives_tested;
}

// The exact test of one primitive, counted by kind, with the shape's own work. One named
// result and one return, so the Hit is built in the caller's result, not copied there.
std::optional<Hit> counted_intersect(const Primitive& p, const Ray& object, Interval range,
                                     TraceCounters& counters) {
  ++counters.tests[static_cast<std::size_t>(p.kind)];
  BvhStats own;
  std::optional<Hit> hit = p.shape->intersect_counted(object, range, &own);
  add_own_work(counters, own);
  return hit;
}

std::optional<Hit> exact_intersect(const Primitive& p, const Ray& object, Interval range,
                                   TraceCounters* counters) {
  if (!counters) return p.shape->intersect(object, range);
  return counted_intersect(p, object, range, *counters);
}

bool exact_occluded(const Primitive& p, const Ray& object, Interval range,
                    TraceCounters* counters) {
  if (!counters) return p.shape->occluded(object, range);
  ++counters->tests[static_cast<std::size_t>(p.kind)];
  BvhStats own;
  const bool hit = p.shape->occluded_counted(object, range, &own);
  add_own_work(*counters, own);
  return hit;
}

// Whether two transforms are the same bit for bit, so that rays mapped by either are too
// (operator== would take -0 for 0, and a ray's zero component could change its sign).
bool same_bits(const Transform& a, const Transform& b) {
  return std::memcmp(&a.inverse_matrix(), &b.inverse_matrix(), sizeof(Mat4)) == 0;
}

// What a ray's walk over the primitives computes once: 1/V for the box tests, at the first
// box tested (a shadow ray whose candidates are all unbounded needs none), and the ray in the
// object frame of the last run of primitives that needed one (Primitive::frame).
class RayWalk {
 public:
  explicit RayWalk(const Ray& ray) : ray_(ray) {}

  // Whether p's box rules it out for t in range (a primitive without a box never is).
  bool box_misses(const Primitive& p, const Interval& range) {
    if (!p.has_box) return false;
    if (!has_inv_dir_) {
      inv_dir_ = {1.0 / ray_.direction.x, 1.0 / ray_.direction.y, 1.0 / ray_.direction.z};
      has_inv_dir_ = true;
    }
    return !p.world_bounds.hit(ray_, inv_dir_, range);
  }
  // The ray in p's object frame, the same bits as object_ray(p, ray) gives.
  const Ray& object(const Primitive& p) {
    if (p.identity) return ray_;
    assert(p.frame >= 0 && "flatten() gives every primitive its frame");
    if (p.frame != frame_) {
      frame_ = p.frame;
      new (&object_.ray) Ray(object_ray(p, ray_));
    }
    return object_.ray;
  }

 private:
  // A ray built only when a primitive needs it (most walks need none): zeroing one on every
  // walk costs more than the walk's own set-up. Ray is trivially destructible.
  static_assert(std::is_trivially_destructible_v<Ray>);
  union Slot {
    Slot() {}
    Ray ray;
  };

  const Ray& ray_;
  bool has_inv_dir_ = false;
  Vec3 inv_dir_;
  int frame_ = -1;  // whose frame object_ is in; it holds a ray once frame_ >= 0
  Slot object_;
};

// The cone from E that holds the sphere (centre, radius + margin). It culls only when E lies
// well outside (|C| > 2R: the cone is narrower than 60 degrees) and every value is finite.
SharedEnd::Cone cone_from(const Point3& end, const Point3& centre, double radius, double margin) {
  SharedEnd::Cone cone;
  cone.c_minus_e = centre - end;
  const double big_r = radius + margin;
  const double c2 = length_squared(cone.c_minus_e);
  cone.k = c2 - big_r * big_r;
  cone.culls = std::isfinite(c2) && std::isfinite(big_r) && c2 > 4.0 * big_r * big_r;
  return cone;
}

// Whether the ray from E along D (|D|² = d2) stays outside the cone's sphere. With C·D <= 0
// it moves away from the centre: |C - sD|² >= |C|² > R² for s >= 0. Otherwise its closest
// approach, at s = C·D / |D|², is at distance² |C|² - (C·D)²/|D|², more than R² when
// (C·D)² < k |D|². This for a cone known to cull (the parts in SharedEnd::cut, whose loop
// needs no test of the flag); cone_misses() for any.
bool misses_culling(const SharedEnd::Cone& cone, const Vec3& d, double d2) {
  const double cd = dot(cone.c_minus_e, d);
  return cd <= 0.0 || cd * cd < cone.k * d2;
}
bool cone_misses(const SharedEnd::Cone& cone, const Vec3& d, double d2) {
  return cone.culls && misses_culling(cone, d, d2);
}

// The mask of the first n primitives (n <= 64), for the flat walks.
std::uint64_t all_primitives(std::size_t n) {
  assert(n <= 64);
  return n >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << n) - 1;
}

}  // namespace

void Scene::flatten() {
  primitives_.clear();
  // Each node's world transform from its group's, once per group: a group comes before its
  // parts in `nodes`, so one pass in order finds every group's ready, and the cost stays
  // linear however deep the nesting (world_from_node per leaf would walk to the root).
  std::vector<int> group_slot(nodes.size(), -1);
  std::vector<Transform> group_world;
  for (int i = 0; i < static_cast<int>(nodes.size()); ++i) {
    const SceneNode& n = nodes[i];
    assert(n.parent < i && "a group precedes its parts");
    const Transform world = n.parent < 0
                                ? n.parent_from_local
                                : group_world[group_slot[n.parent]] * n.parent_from_local;
    if (n.is_group()) {
      group_slot[i] = static_cast<int>(group_world.size());
      group_world.push_back(world);
      continue;
    }
    Primitive p;
    p.node = i;
    p.shape = n.shape.get();
    // The kind's counter is found once here, not on every counted ray.
    p.kind = shape_kind_index(n.shape->kind_name());
    assert(p.kind >= 0 && "every kind of shape has a row in the keyword table");
    p.world_from_object = world;
    p.identity = p.world_from_object.is_identity();
    p.world_bounds = p.identity ? n.shape->bounds()
                                : n.shape->bounds().transformed(p.world_from_object.matrix());
    p.has_box = p.world_bounds.is_finite();
    // A run of parts of one group shares the frame of its first part.
    const bool same_frame = !primitives_.empty() && !p.identity &&
                            same_bits(primitives_.back().world_from_object, p.world_from_object);
    p.frame = same_frame ? primitives_.back().frame : static_cast<int>(primitives_.size());
    p.material = n.material;
    if (!n.face_materials.empty()) p.face_materials = &n.face_materials;
    primitives_.push_back(p);
  }
}

void Scene::build_top_level(bool allow_refit) {
  const auto start = Clock::now();
  // Which primitives go into the tree. If they are the ones the tree was built over (same
  // indices, same order), only their boxes moved and a refit keeps the tree correct.
  std::vector<std::uint32_t> bounded, unbounded;
  for (std::uint32_t i = 0; i < primitives_.size(); ++i) {
    (fits_tree(primitives_[i].world_bounds) ? bounded : unbounded).push_back(i);
  }
  std::vector<Aabb> boxes;
  boxes.reserve(bounded.size());
  for (std::uint32_t i : bounded) boxes.push_back(primitives_[i].world_bounds);
  const bool same_leaves = bounded == bounded_ && top_.primitive_count() == bounded.size();
  if (allow_refit && same_leaves) {
    top_.refit(boxes);
  } else {
    top_ = Bvh(boxes);
  }
  bounded_ = std::move(bounded);
  unbounded_ = std::move(unbounded);
  // The shapes' own structures (meshes' BVHs) were built with them; count that work too.
  std::chrono::nanoseconds shapes{0};
  for (const Primitive& p : primitives_) shapes += p.shape->build_time();
  build_time_ = std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - start) + shapes;
}

void Scene::update() {
  flatten();
  build_top_level(true);
}

void Scene::rebuild() {
  flatten();
  build_top_level(false);
}

std::optional<SceneHit> Scene::make_scene_hit(const Ray& ray, int index, const Hit& hit) const {
  const Primitive& p = primitives_[static_cast<size_t>(index)];
  // Built in the queries' result, which a SceneHit returned and converted would be copied to.
  std::optional<SceneHit> out(std::in_place);
  SceneHit& sh = *out;
  sh.hit = hit;
  sh.primitive = index;
  sh.node = p.node;
  sh.material = p.material;
  // The surface's own colour from the hit in the shape's frame, before it moves to the world.
  sh.color = p.shape->color_at(hit.face, hit.point);
  // The node's own list, not p.face_materials, so a copied Scene never reads its original.
  const std::vector<int>& faces = nodes[static_cast<size_t>(p.node)].face_materials;
  if (hit.face < faces.size()) sh.material = faces[hit.face];
  if (!p.identity) {
    sh.hit.point = ray.at(hit.t);
    sh.hit.normal = normalize(p.world_from_object.apply_normal(hit.normal));
    // The analytic shapes shade with their geometric normal: the same bits, moved once.
    sh.hit.shading_normal = std::memcmp(&hit.shading_normal, &hit.normal, sizeof(Vec3)) == 0
                                ? sh.hit.normal
                                : normalize(p.world_from_object.apply_normal(hit.shading_normal));
  }
  return out;
}

std::optional<SceneHit> Scene::intersect(const Ray& ray, Interval t_range,
                                         TraceCounters* counters) const {
  int best = -1;
  Hit best_hit;
  RayWalk walk(ray);
  // One primitive: the box test first (a box that the ray misses costs no exact test),
  // then the exact test in the object frame. t_range.max is the best t so far; a hit at
  // that same t replaces the best only from a higher index, which is what a loop over all
  // primitives in order would keep, so the answer does not depend on the visiting order.
  const auto test = [&](std::uint32_t index, Interval& range) {
    const Primitive& p = primitives_[index];
    if (walk.box_misses(p, range)) {
      if (counters) ++counters->box_rejections;
      return false;
    }
    const std::optional<Hit> hit = exact_intersect(p, walk.object(p), range, counters);
    if (!hit) return false;
    if (best >= 0 && hit->t == range.max && static_cast<int>(index) < best) return false;
    range.max = hit->t;
    best = static_cast<int>(index);
    best_hit = *hit;
    return true;
  };
  for (std::uint32_t index : unbounded_) test(index, t_range);
  BvhStats top_stats;
  top_.intersect(
      ray, t_range,
      [&](std::uint32_t slot, const Ray&, Interval& range) { return test(bounded_[slot], range); },
      counters ? &top_stats : nullptr);
  if (counters) counters->nodes_visited += top_stats.nodes_visited;
  if (best < 0) return std::nullopt;
  return make_scene_hit(ray, best, best_hit);
}

bool Scene::occluded(const Ray& ray, Interval t_range, TraceCounters* counters) const {
  RayWalk walk(ray);
  const auto test = [&](std::uint32_t index, const Interval& range) {
    const Primitive& p = primitives_[index];
    if (walk.box_misses(p, range)) {
      if (counters) ++counters->box_rejections;
      return false;
    }
    return exact_occluded(p, walk.object(p), range, counters);
  };
  // The last blocker first: the answer is whether any primitive blocks, whatever the order.
  ShadowCache* cache = counters ? &counters->shadow_cache : nullptr;
  const int last = cache ? cache->primitive : -1;
  if (last >= 0 && static_cast<std::size_t>(last) < primitives_.size() &&
      test(static_cast<std::uint32_t>(last), t_range)) {
    return true;
  }
  const auto blocks = [&](std::uint32_t index, const Interval& range) {
    if (static_cast<int>(index) == last || !test(index, range)) return false;
    if (cache) cache->primitive = static_cast<int>(index);
    return true;
  };
  // The tree first: bounded blockers are the common case.
  BvhStats top_stats;
  const bool blocked = top_.occluded(
      ray, t_range,
      [&](std::uint32_t slot, const Ray&, Interval& range) {
        return blocks(bounded_[slot], range);
      },
      counters ? &top_stats : nullptr);
  if (counters) counters->nodes_visited += top_stats.nodes_visited;
  if (blocked) return true;
  for (std::uint32_t index : unbounded_) {
    if (blocks(index, t_range)) return true;
  }
  return false;
}

SharedOrigin Scene::shared_origin(const Point3& origin) const {
  assert(flat_walk());
  SharedOrigin from{origin, {}};
  from.parts.reserve(primitives_.size());
  for (const Primitive& p : primitives_) {
    // The same differences and the same product as Aabb::hit and object_ray compute per ray.
    SharedOrigin::Part part{p.world_bounds.lo - origin, p.world_bounds.hi - origin, origin};
    if (!p.identity) part.object_origin = p.world_from_object.inverse_matrix().apply_point(origin);
    from.parts.push_back(part);
  }
  return from;
}

std::optional<SceneHit> Scene::intersect(const Ray& ray, Interval t_range, const SharedOrigin& from,
                                         std::uint64_t candidates, TraceCounters* counters) const {
  assert(flat_walk() && from.parts.size() == primitives_.size());
  assert(std::memcmp(&ray.origin, &from.origin, sizeof(Point3)) == 0);
  const Vec3 inv_dir{1.0 / ray.direction.x, 1.0 / ray.direction.y, 1.0 / ray.direction.z};
  const std::size_t count = primitives_.size();
  int best = -1;
  // The best hit so far, built by the first hit (most rays have one at most, and a default
  // Hit costs its zeros on every ray): it holds a Hit exactly when best >= 0.
  static_assert(std::is_trivially_destructible_v<Hit> && std::is_trivially_copyable_v<Hit>);
  union Slot {
    Slot() {}
    Hit hit;
  } best_hit;
  // The object-frame ray of the last run of primitives that needed one (Primitive::frame).
  int frame = -1;
  Ray object;
  // The primitives left out count as box rejections, all at once.
  std::size_t tested = 0;
  for (candidates &= all_primitives(count); candidates != 0; candidates &= candidates - 1) {
    ++tested;
    const auto i = static_cast<std::size_t>(std::countr_zero(candidates));
    const Primitive& p = primitives_[i];
    const SharedOrigin::Part& part = from.parts[i];
    // Its box missed: the same slab test as intersect()'s.
    if (p.has_box && !Aabb::slabs_hit(part.lo_minus_o, part.hi_minus_o, inv_dir, t_range)) {
      if (counters) ++counters->box_rejections;
      continue;
    }
    if (!p.identity && p.frame != frame) {
      frame = p.frame;
      object = {part.object_origin,
                p.world_from_object.inverse_matrix().apply_vector(ray.direction)};
    }
    const std::optional<Hit> hit = exact_intersect(p, p.identity ? ray : object, t_range, counters);
    if (!hit) continue;
    // In index order a hit at the best t so far replaces it: ties go to the higher index.
    t_range.max = hit->t;
    best = static_cast<int>(i);
    new (&best_hit.hit) Hit(*hit);  // Hit is trivially destructible: no end to its life
  }
  if (counters) counters->box_rejections += count - tested;
  if (best < 0) return std::nullopt;
  return make_scene_hit(ray, best, best_hit.hit);
}

SharedEnd Scene::shared_end(const Point3& end) const {
  assert(flat_walk());
  SharedEnd to;
  to.end = end;
  to.parts.resize(primitives_.size());
  to.uncut = all_primitives(primitives_.size());
  Aabb all;
  for (const Primitive& p : primitives_) {
    if (p.has_box) all.expand(p.world_bounds);
  }
  if (!all.is_finite()) return to;  // nothing to cull
  // The rays culled reach at most 10^4 times the scene's distance from E; the spheres are
  // widened by 10^-9 of every magnitude in play, far beyond the rounding (about 10^-16 of
  // them) of the slab test and of the cone test.
  const double radius = 0.5 * length(all.extent());
  const double reach = 1e4 * (length(all.centre() - end) + radius);
  to.reach2 = reach * reach;
  const double margin = 1e-9 * (reach + largest_magnitude(end) + largest_magnitude(all.lo) +
                                largest_magnitude(all.hi));
  if (!std::isfinite(to.reach2) || !std::isfinite(margin)) return to;
  to.all = cone_from(end, all.centre(), radius, margin);
  for (std::size_t i = 0; i < primitives_.size(); ++i) {
    const Aabb& box = primitives_[i].world_bounds;
    if (primitives_[i].has_box) {
      to.parts[i] = cone_from(end, box.centre(), 0.5 * length(box.extent()), margin);
    }
  }
  to.uncut = 0;
  for (std::size_t i = 0; i < primitives_.size(); ++i) {
    (to.parts[i].culls && to.all.culls ? to.cut : to.uncut) |= std::uint64_t{1} << i;
  }
  return to;
}

bool Scene::occluded(const Ray& ray, Interval t_range, const SharedEnd& to,
                     TraceCounters* counters) const {
  assert(flat_walk() && to.parts.size() == primitives_.size());
  // The cones speak of the segment from O to E: t must stay in [0, 1].
  if (!(t_range.min >= 0.0 && t_range.max <= 1.0)) return occluded(ray, t_range, counters);
  // The candidates: the primitives no cone leaves out. D = O - E; rays longer than the
  // cones' reach (or not finite) are culled by none.
  const Vec3 d = ray.origin - to.end;
  const double d2 = length_squared(d);
  std::uint64_t candidates = to.uncut;
  if (!(d2 <= to.reach2)) {
    candidates |= to.cut;
  } else if (!cone_misses(to.all, d, d2)) {
    for (std::uint64_t m = to.cut; m != 0; m &= m - 1) {
      const int i = std::countr_zero(m);
      if (!misses_culling(to.parts[static_cast<std::size_t>(i)], d, d2)) {
        candidates |= std::uint64_t{1} << i;
      }
    }
  }
  RayWalk walk(ray);
  unsigned tested = 0;
  const auto test = [&](std::size_t i) {
    ++tested;
    const Primitive& p = primitives_[i];
    if (walk.box_misses(p, t_range)) {
      if (counters) ++counters->box_rejections;
      return false;
    }
    return exact_occluded(p, walk.object(p), t_range, counters);
  };
  // The last blocker first, as occluded() does; then the others in index order. Those left
  // out by their cones count as box rejections.
  ShadowCache* cache = counters ? &counters->shadow_cache : nullptr;
  const int last = cache ? cache->primitive : -1;
  bool blocked = false;
  if (last >= 0 && static_cast<std::size_t>(last) < primitives_.size() &&
      ((candidates >> last) & 1u) != 0) {
    candidates &= ~(std::uint64_t{1} << last);
    blocked = test(static_cast<std::size_t>(last));
  }
  for (; !blocked && candidates != 0; candidates &= candidates - 1) {
    const auto i = static_cast<std::size_t>(std::countr_zero(candidates));
    if (!test(i)) continue;
    if (cache) cache->primitive = static_cast<int>(i);
    blocked = true;
  }
  if (counters && !blocked) counters->box_rejections += primitives_.size() - tested;
  return blocked;
}

std::optional<SceneHit> Scene::intersect_brute_force(const Ray& ray, Interval t_range) const {
  std::optional<SceneHit> best;
  for (int i = 0; i < static_cast<int>(primitives_.size()); ++i) {
    const Primitive& p = primitives_[static_cast<size_t>(i)];
    // The same box rejection as the tree's, so both give the same answers at grazing rays.
    if (p.world_bounds.is_finite() && !p.world_bounds.hit(ray, t_range)) continue;
    const std::optional<Hit> hit = p.shape->intersect(object_ray(p, ray), t_range);
    if (!hit) continue;
    t_range.max = hit->t;  // Later primitives must be no farther to count.
    best = make_scene_hit(ray, i, *hit);
  }
  return best;
}

std::string Scene::hit_name(const SceneHit& hit) const {
  std::string name = path_name(hit.node);
  const Shape* shape = nodes[static_cast<size_t>(hit.node)].shape.get();
  const std::string_view part = shape ? shape->part_name(hit.hit.face) : std::string_view{};
  if (!part.empty()) name += "/" + std::string(part);
  return name;
}

std::string Scene::path_name(int node) const {
  std::string path = nodes[node].name;
  for (int n = nodes[node].parent; n >= 0; n = nodes[n].parent) path = nodes[n].name + "/" + path;
  return path;
}

Point3 Scene::world_centre(int node) const {
  Aabb bounded;    // the union of the finite leaf bounds
  Aabb unbounded;  // the centres of the unbounded leaves, used only when there is no other
  for (const Primitive& p : primitives_) {
    // Is p's leaf inside `node`'s subtree?
    int n = p.node;
    while (n >= 0 && n != node) n = nodes[n].parent;
    if (n != node) continue;
    if (p.world_bounds.is_finite()) {
      bounded.expand(p.world_bounds);
    } else {
      unbounded.expand(p.world_from_object.apply_point(p.shape->centre()));
    }
  }
  if (!bounded.empty()) return bounded.centre();
  if (!unbounded.empty()) return unbounded.centre();
  return world_from_node(node).apply_point({});
}

int Scene::find(const std::string& path) const {
  for (int i = 0; i < static_cast<int>(nodes.size()); ++i) {
    if (path_name(i) == path) return i;
  }
  return -1;
}

}  // namespace rt
