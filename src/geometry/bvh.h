// Bvh: a bounding volume hierarchy over a list of boxes, built with the binned surface area
// heuristic and stored as a flat array of 32-byte nodes.
//
// The tree knows nothing about what the boxes bound. Queries take a functor that tests one
// primitive,
//     bool hit_primitive(std::uint32_t index, const Ray& ray, Interval& t_range),
// which for intersect() narrows t_range.max to the new closest t and returns true on a
// hit, and for occluded() only answers whether the primitive is hit inside t_range.
// Templates, not std::function, so the hot loop inlines the primitive test.
//
// Layout: nodes are in depth-first order. An interior node's first child is the next node
// in the array and `offset` names the second; a leaf's `offset` is the first of its `count`
// slots in order(), which lists primitive indices so that every leaf's are contiguous.
// Bounds are floats rounded outward, so a node's box always contains the double-precision
// boxes it was built from.
//
// Every box given to the tree must be finite (Aabb::is_finite()); unbounded shapes such as
// planes, and anything with NaN or infinite bounds, are the caller's to keep outside.
#pragma once

#include <cassert>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "geometry/aabb.h"
#include "math/interval.h"
#include "math/ray.h"

namespace rt {

// Counters a caller may read after queries; `nodes_visited` is reported as
// "bvh.nodes_visited" by `render --stats`.
struct BvhStats {
  std::uint64_t nodes_visited = 0;      // node boxes tested
  std::uint64_t primitives_tested = 0;  // calls of the primitive functor
};

struct BvhNode {
  float lo[3];
  float hi[3];
  std::uint32_t offset;  // leaf: first slot in Bvh::order(); interior: second child's index
  std::uint16_t count;   // primitives in a leaf; 0 marks an interior node
  std::uint16_t axis;    // interior: the split axis, which orders the traversal
  bool is_leaf() const { return count != 0; }
};
static_assert(sizeof(BvhNode) == 32, "BvhNode should fill half a cache line");

class Bvh {
 public:
  static constexpr int kMaxLeafSize = 4;
  static constexpr int kBins = 16;
  // No path from the root is longer than this (see the build), which sizes the traversal
  // stack.
  static constexpr int kMaxDepth = 64;

  Bvh() = default;
  // Builds over prim_bounds[i] for i = 0..size-1; every box must be finite.
  explicit Bvh(std::span<const Aabb> prim_bounds);

  // Recomputes every node's box, bottom-up, from new primitive boxes (same count, same
  // order, all finite). The topology is kept, so the tree may be less efficient after large
  // motions but it stays correct.
  void refit(std::span<const Aabb> prim_bounds);

  // For a caller that has stored its primitives in order() (its primitive at slot s is the
  // one the build knew as order()[s]): order() becomes the identity, so queries pass slots
  // and the leaves' primitives are contiguous in the caller's memory. Boxes given to a
  // later refit() must then be in slot order too.
  void use_slot_order();

  bool empty() const { return nodes_.empty(); }
  std::size_t primitive_count() const { return order_.size(); }
  const std::vector<BvhNode>& nodes() const { return nodes_; }
  const std::vector<std::uint32_t>& order() const { return order_; }
  // The root box (empty for an empty tree).
  Aabb bounds() const;
  // The number of nodes on the longest path from the root to a leaf.
  int depth() const;

  // Closest hit: calls hit_primitive for every primitive whose leaf box the ray enters
  // before t_range.max, nearer children first. Returns whether any call returned true;
  // t_range.max is then the closest t.
  template <typename HitPrimitive>
  bool intersect(const Ray& ray, Interval& t_range, HitPrimitive&& hit_primitive,
                 BvhStats* stats = nullptr) const;

  // Any hit: stops at the first primitive for which hit_primitive returns true.
  template <typename HitPrimitive>
  bool occluded(const Ray& ray, Interval t_range, HitPrimitive&& hit_primitive,
                BvhStats* stats = nullptr) const;

 private:
  std::vector<BvhNode> nodes_;
  std::vector<std::uint32_t> order_;
};

namespace bvh_detail {

// 1 + 2·gamma(3), gamma(n) ≈ n·u with u = epsilon/2 the unit roundoff of double.
inline constexpr double kFarWidening =
    1.0 + 2.0 * 3.0 * 0.5 * std::numeric_limits<double>::epsilon();

// The ray as the slab test wants it: origin, 1/V per component and which components are
// negative (so the near plane of each slab is known without a comparison).
struct BoxRay {
  double origin[3];
  double inv_dir[3];
  bool negative[3];

  explicit BoxRay(const Ray& ray) {
    for (int a = 0; a < 3; ++a) {
      origin[a] = ray.origin[a];
      inv_dir[a] = 1.0 / ray.direction[a];  // ±inf for a zero component
      negative[a] = inv_dir[a] < 0.0;       // -0.0 gives -inf: treated as negative
    }
  }

  // Slab test against a node's box for t in t_range; on a hit, t_entry is where the ray
  // enters the box (clamped to t_range.min). A zero direction component with the origin on
  // a slab plane gives 0·inf = NaN; the comparisons are written so that NaN keeps the
  // current bound, i.e. the box is conservatively entered.
  bool hits(const BvhNode& node, const Interval& t_range, double& t_entry) const {
    double t0 = t_range.min;
    double t1 = t_range.max;
    for (int a = 0; a < 3; ++a) {
      const double near_plane = negative[a] ? node.hi[a] : node.lo[a];
      const double far_plane = negative[a] ? node.lo[a] : node.hi[a];
      const double t_near = (near_plane - origin[a]) * inv_dir[a];
      // Widen the exit by 2·gamma(3) (as pbrt does) so rounding in the subtraction and
      // product never rejects a ray that grazes the box.
      const double t_far = (far_plane - origin[a]) * inv_dir[a] * kFarWidening;
      t0 = t_near > t0 ? t_near : t0;
      t1 = t_far < t1 ? t_far : t1;
    }
    t_entry = t0;
    return t0 <= t1;
  }
};

// One step of the traversal at an interior node: both children's boxes are tested, the
// nearer one (by entry t) is returned in `next` and the farther one, if also entered, is
// pushed with its entry t. Returns false when neither child is entered.
inline bool descend(const std::vector<BvhNode>& nodes, const BoxRay& box_ray,
                    const Interval& t_range, std::uint32_t current, std::uint32_t& next,
                    std::uint32_t* stack, double* stack_t, int& top, std::uint64_t& visited) {
  std::uint32_t a = current + 1;
  std::uint32_t b = nodes[current].offset;
  double ta = 0, tb = 0;
  const bool hit_a = box_ray.hits(nodes[a], t_range, ta);
  const bool hit_b = box_ray.hits(nodes[b], t_range, tb);
  visited += 2;
  if (hit_a && hit_b) {
    if (tb < ta) {
      std::swap(a, b);
      std::swap(ta, tb);
    }
    stack[top] = b;
    stack_t[top] = tb;
    ++top;
    next = a;
    return true;
  }
  if (!hit_a && !hit_b) return false;
  next = hit_a ? a : b;
  return true;
}

}  // namespace bvh_detail

// Both queries: the root box first; at an interior node both children are tested and the
// nearer entered one is visited next (front to back by entry t, not by the split axis, so
// the first leaves reached are the likeliest to hold the closest hit); the farther one
// waits on the stack with its entry t and is dropped when popped if a hit nearer than that
// entry has been found since.
template <typename HitPrimitive>
bool Bvh::intersect(const Ray& ray, Interval& t_range, HitPrimitive&& hit_primitive,
                    BvhStats* stats) const {
  if (nodes_.empty()) return false;
  const bvh_detail::BoxRay box_ray(ray);
  std::uint32_t stack[kMaxDepth];  // the far children still to visit
  double stack_t[kMaxDepth];       // and where the ray enters them
  int top = 0;
  std::uint32_t current = 0;
  std::uint64_t visited = 1, tested = 0;
  bool any = false;
  double t_root = 0;
  bool live = box_ray.hits(nodes_[0], t_range, t_root);
  while (live) {
    const BvhNode& node = nodes_[current];
    if (!node.is_leaf()) {
      assert(top < kMaxDepth);
      if (bvh_detail::descend(nodes_, box_ray, t_range, current, current, stack, stack_t, top,
                              visited))
        continue;
    } else {
      for (std::uint32_t k = 0; k < node.count; ++k) {
        ++tested;
        if (hit_primitive(order_[node.offset + k], ray, t_range)) any = true;
      }
    }
    // The next deferred child that the ray still enters before the closest hit so far.
    live = false;
    while (top > 0) {
      --top;
      if (stack_t[top] <= t_range.max) {
        current = stack[top];
        live = true;
        break;
      }
    }
  }
  if (stats) {
    stats->nodes_visited += visited;
    stats->primitives_tested += tested;
  }
  return any;
}

template <typename HitPrimitive>
bool Bvh::occluded(const Ray& ray, Interval t_range, HitPrimitive&& hit_primitive,
                   BvhStats* stats) const {
  if (nodes_.empty()) return false;
  const bvh_detail::BoxRay box_ray(ray);
  std::uint32_t stack[kMaxDepth];
  double stack_t[kMaxDepth];
  int top = 0;
  std::uint32_t current = 0;
  std::uint64_t visited = 1, tested = 0;
  bool any = false;
  double t_root = 0;
  bool live = box_ray.hits(nodes_[0], t_range, t_root);
  while (live && !any) {
    const BvhNode& node = nodes_[current];
    if (!node.is_leaf()) {
      // Any blocker will do, but the nearer child is still the likelier one to hold it.
      assert(top < kMaxDepth);
      if (bvh_detail::descend(nodes_, box_ray, t_range, current, current, stack, stack_t, top,
                              visited))
        continue;
    } else {
      for (std::uint32_t k = 0; k < node.count && !any; ++k) {
        ++tested;
        Interval range = t_range;
        any = hit_primitive(order_[node.offset + k], ray, range);
      }
      if (any) break;  // The first blocker ends the query.
    }
    live = top > 0;
    if (live) current = stack[--top];
  }
  if (stats) {
    stats->nodes_visited += visited;
    stats->primitives_tested += tested;
  }
  return any;
}

}  // namespace rt
