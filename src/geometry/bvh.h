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
// Queries do not walk nodes() but a copy made for them (BvhPairNode): one 64-byte,
// cache-line-aligned record per interior node holding both children's boxes and what they
// are, so each step of the traversal reads one cache line instead of three scattered nodes.
// It is derived from nodes() after every build and refit; the two describe the same tree.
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

// An interior node as the traversal reads it: both children's boxes, plane[axis][0] their
// lo and plane[axis][1] their hi along that axis (index [child] last, so the two children
// are tested side by side), and for child c either a leaf (count[c] primitives from slot
// ref[c] of order()) or, for count[c] == 0, the interior node pairs()[ref[c]].
struct alignas(64) BvhPairNode {
  float plane[3][2][2];
  std::uint32_t ref[2];
  std::uint32_t count[2];
};
static_assert(sizeof(BvhPairNode) == 64, "BvhPairNode should fill one cache line");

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
  // The interior nodes in the layout the queries use (see the top of the file).
  const std::vector<BvhPairNode>& pairs() const { return pairs_; }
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
  // Rebuilds pairs_ and the root's reference from nodes_.
  void make_pairs();
  // The primitive in slot s of order().
  std::uint32_t primitive(std::uint32_t slot) const {
    return identity_order_ ? slot : order_[slot];
  }

  std::vector<BvhNode> nodes_;
  std::vector<std::uint32_t> order_;
  std::vector<BvhPairNode> pairs_;
  std::uint32_t root_ref_ = 0;    // what the root is, as BvhPairNode::ref and count say
  std::uint32_t root_count_ = 0;
  bool identity_order_ = false;  // order()[s] == s for every slot (after use_slot_order)
};

namespace bvh_detail {

// 1 + 2·gamma(3), gamma(n) ≈ n·u with u = epsilon/2 the unit roundoff of double.
inline constexpr double kFarWidening =
    1.0 + 2.0 * 3.0 * 0.5 * std::numeric_limits<double>::epsilon();

// The ray as the slab test wants it: origin, 1/V per component, and which side of each
// slab is near (hi when V_a < 0), so the slab test has no comparison to choose it.
struct BoxRay {
  double origin[3];
  double inv_dir[3];
  int near_side[3];  // 0 for lo, 1 for hi

  explicit BoxRay(const Ray& ray) {
    for (int a = 0; a < 3; ++a) {
      origin[a] = ray.origin[a];
      inv_dir[a] = 1.0 / ray.direction[a];  // ±inf for a zero component
      near_side[a] = inv_dir[a] < 0.0 ? 1 : 0;  // -0.0 gives -inf: treated as negative
    }
  }

  // Slab test for t in t_range; on a hit, t_entry is where the ray enters the box (clamped
  // to t_range.min). A zero direction component with the origin on a slab plane gives
  // 0·inf = NaN; the comparisons are written so that NaN keeps the current bound, i.e. the
  // box is conservatively entered.
  bool hits(const BvhNode& node, const Interval& t_range, double& t_entry) const {
    double t0 = t_range.min;
    double t1 = t_range.max;
    for (int a = 0; a < 3; ++a) {
      const double near_plane = near_side[a] ? node.hi[a] : node.lo[a];
      const double far_plane = near_side[a] ? node.lo[a] : node.hi[a];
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

  // The same test, with the same arithmetic, on both children of a pair node at once.
  void hits(const BvhPairNode& node, const Interval& t_range, bool hit[2],
            double t_entry[2]) const {
    double t0[2] = {t_range.min, t_range.min};
    double t1[2] = {t_range.max, t_range.max};
    for (int a = 0; a < 3; ++a) {
      const float* near_plane = node.plane[a][near_side[a]];
      const float* far_plane = node.plane[a][1 - near_side[a]];
      for (int c = 0; c < 2; ++c) {
        const double t_near = (double(near_plane[c]) - origin[a]) * inv_dir[a];
        const double t_far = (double(far_plane[c]) - origin[a]) * inv_dir[a] * kFarWidening;
        t0[c] = t_near > t0[c] ? t_near : t0[c];
        t1[c] = t_far < t1[c] ? t_far : t1[c];
      }
    }
    for (int c = 0; c < 2; ++c) {
      t_entry[c] = t0[c];
      hit[c] = t0[c] <= t1[c];
    }
  }
};

// A child still to visit: what it is (as BvhPairNode::ref and count) and where the ray
// enters it.
struct Deferred {
  std::uint32_t ref;
  std::uint32_t count;
  double t_entry;
};

// One step of the traversal at an interior node: both children's boxes are tested; the
// nearer entered one (by entry t; the first child on a tie) becomes (ref, count), and the
// farther one, if also entered, is pushed with its entry t. Returns false when neither
// child is entered.
inline bool descend(const BvhPairNode& node, const BoxRay& box_ray, const Interval& t_range,
                    std::uint32_t& ref, std::uint32_t& count, Deferred* stack, int& top) {
  bool hit[2];
  double t[2];
  box_ray.hits(node, t_range, hit, t);
  const bool hit_first = hit[0], hit_second = hit[1];
  const double t_first = t[0], t_second = t[1];
  if (hit_first && hit_second) {
    const int near = t_second < t_first ? 1 : 0;
    stack[top] = {node.ref[1 - near], node.count[1 - near], near ? t_first : t_second};
    ++top;
    ref = node.ref[near];
    count = node.count[near];
    return true;
  }
  if (!hit_first && !hit_second) return false;
  const int c = hit_first ? 0 : 1;
  ref = node.ref[c];
  count = node.count[c];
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
  bvh_detail::Deferred stack[kMaxDepth];  // the far children still to visit
  int top = 0;
  std::uint32_t ref = root_ref_, count = root_count_;
  std::uint64_t visited = 1, tested = 0;
  bool any = false;
  double t_root = 0;
  bool live = box_ray.hits(nodes_[0], t_range, t_root);
  while (live) {
    if (count == 0) {
      assert(top < kMaxDepth);
      visited += 2;
      if (bvh_detail::descend(pairs_[ref], box_ray, t_range, ref, count, stack, top)) continue;
    } else {
      for (std::uint32_t k = 0; k < count; ++k) {
        ++tested;
        if (hit_primitive(primitive(ref + k), ray, t_range)) any = true;
      }
    }
    // The next deferred child that the ray still enters before the closest hit so far.
    live = false;
    while (top > 0) {
      --top;
      if (stack[top].t_entry <= t_range.max) {
        ref = stack[top].ref;
        count = stack[top].count;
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
  bvh_detail::Deferred stack[kMaxDepth];
  int top = 0;
  std::uint32_t ref = root_ref_, count = root_count_;
  std::uint64_t visited = 1, tested = 0;
  bool any = false;
  double t_root = 0;
  bool live = box_ray.hits(nodes_[0], t_range, t_root);
  while (live && !any) {
    if (count == 0) {
      // Any blocker will do, but the nearer child is still the likelier one to hold it.
      assert(top < kMaxDepth);
      visited += 2;
      if (bvh_detail::descend(pairs_[ref], box_ray, t_range, ref, count, stack, top)) continue;
    } else {
      for (std::uint32_t k = 0; k < count && !any; ++k) {
        ++tested;
        Interval range = t_range;
        any = hit_primitive(primitive(ref + k), ray, range);
      }
      if (any) break;  // The first blocker ends the query.
    }
    live = top > 0;
    if (live) {
      --top;
      ref = stack[top].ref;
      count = stack[top].count;
    }
  }
  if (stats) {
    stats->nodes_visited += visited;
    stats->primitives_tested += tested;
  }
  return any;
}

}  // namespace rt
