// Bvh: a bounding volume hierarchy over a list of boxes, built with the binned surface area
// heuristic and stored as a flat array of 8-wide, 256-byte nodes.
//
// The tree knows nothing about what the boxes bound. Both queries take a functor that tests
// one primitive,
//     bool hit_primitive(std::uint32_t index, const Ray& ray, Interval& t_range),
// which for intersect() narrows t_range.max to the new closest t and returns true on a
// hit, and for occluded() only answers whether the primitive is hit inside t_range.
// Templates, not std::function, so the hot loop inlines the primitive test. A functor that
// also has `void prefetch(std::uint32_t slot, std::uint32_t count) const` (see
// WithPrefetch) is told the slots of each leaf as soon as the ray enters its box, so a
// caller that keeps its primitives in slot order (use_slot_order) can have their memory on
// its way while the traversal looks at nearer children.
//
// Layout. The build makes a binary tree (see bvh.cpp) and then collapses it: a stored node
// holds up to eight children, taken from the binary tree by opening, at most six times,
// the child with the largest surface. A child is another node, a leaf of 1..kMaxLeafSize
// primitives (a run of slots in order(), which lists primitive indices so that every
// leaf's are contiguous), or empty. The root is node 0; a node's interior children sit
// next to each other in the array, after their parent (entering two of them reads
// neighbouring lines), and the subtrees are laid out depth first. A node stores its eight
// children's boxes side by side, one array of eight floats per plane, so the slab test runs
// on them four or eight at a time (vector instructions; see BaseLanes and WideLanes).
//
// Precision. Boxes are floats rounded outward, so each contains the double-precision box it
// was made from, and the slab test runs in float with every rounding accounted for (see
// BoxRay): no ray that meets a primitive's box is ever rejected.
//
// Every box given to the tree must be finite and inside ±kMaxCoordinate, well within the
// float range the nodes are stored in. Unbounded shapes such as planes, and anything with
// NaN, infinite or huge bounds, are the caller's to keep outside.
#pragma once

#include <bit>  // std::bit_cast, std::countr_zero
#include <cassert>
#include <cmath>
#include <concepts>
#include <cstddef>  // offsetof
#include <cstdint>
#include <cstring>  // std::memcpy
#include <limits>
#include <span>
#include <vector>

#include "geometry/aabb.h"
#include "math/interval.h"
#include "math/ray.h"

// Whether the eight-lane AVX2 node test (bvh_detail::WideLanes) is built: x86-64 with GCC or
// clang. The CPU is asked at run time; the baseline test stays for every other machine.
#if defined(__GNUC__) && defined(__x86_64__) && !defined(RAYTERM_PLAIN_LANES)
#define RAYTERM_WIDE_LANES 1
#else
#define RAYTERM_WIDE_LANES 0
#endif

namespace rt {

// Counters a caller may read after queries; `nodes_visited` is reported as
// "bvh.nodes_visited" by `render --stats`.
struct BvhStats {
  std::uint64_t nodes_visited = 0;      // nodes whose (up to eight) child boxes were tested
  std::uint64_t primitives_tested = 0;  // calls of the primitive functor
};

// A reference to a child, as BvhNode::child stores it: kEmpty; a leaf, kLeafBit set,
// (count - 1) in the next three bits and the first slot of order() below them; or else the
// index of a node.
struct BvhRef {
  static constexpr std::uint32_t kEmpty = 0x7fffffffu;
  static constexpr std::uint32_t kLeafBit = 0x80000000u;
  static constexpr int kCountShift = 28;
  static constexpr std::uint32_t kOffsetMask = (1u << kCountShift) - 1;

  static constexpr std::uint32_t leaf(std::uint32_t offset, std::uint32_t count) {
    return kLeafBit | ((count - 1) << kCountShift) | offset;
  }
  static constexpr bool is_leaf(std::uint32_t ref) { return (ref & kLeafBit) != 0; }
  static constexpr std::uint32_t offset(std::uint32_t ref) { return ref & kOffsetMask; }
  static constexpr std::uint32_t count(std::uint32_t ref) {
    return ((ref >> kCountShift) & 7u) + 1;
  }
};

// Children per node: eight, so one AVX2 operation covers a node's planes (see Lanes below).
inline constexpr int kBvhWidth = 8;

struct alignas(64) BvhNode {
  float bound[3][2][kBvhWidth];    // [axis][0: lo, 1: hi][child]
  std::uint32_t child[kBvhWidth];  // BvhRef encoding
  std::uint32_t occupied;  // bit c set when child[c] is not empty

  Aabb child_box(int c) const {
    return {{bound[0][0][c], bound[1][0][c], bound[2][0][c]},
            {bound[0][1][c], bound[1][1][c], bound[2][1][c]}};
  }
};
static_assert(sizeof(BvhNode) == 256, "BvhNode should fill four cache lines");
static_assert(offsetof(BvhNode, bound) == 0, "BoxRay reads the planes at byte offsets");

class Bvh {
 public:
  static constexpr int kMaxLeafSize = 4;
  static constexpr int kWidth = kBvhWidth;
  static constexpr int kBins = 16;
  // No path from the root of the binary tree is longer than this (see the build), and the
  // collapsed tree is no deeper, which sizes the traversal stack.
  static constexpr int kMaxDepth = 64;
  // Boxes must lie inside ±kMaxCoordinate (see the top of the file).
  static constexpr double kMaxCoordinate = 1e30;
  // Primitives a tree can hold: slots must fit BvhRef's offset bits.
  static constexpr std::size_t kMaxPrimitives = BvhRef::kOffsetMask;

  // Whether a box may be given to the tree.
  static bool accepts(const Aabb& box);

  Bvh() = default;
  // Builds over prim_bounds[i] for i = 0..size-1; every box must be accepted. The build
  // splits large subtrees between up to `threads` threads (0: one per core); the tree is
  // the same whatever the count.
  explicit Bvh(std::span<const Aabb> prim_bounds, int threads = 0);
  // The same tree, taking the boxes to free them once the binary tree is built and before
  // it is collapsed into 8-wide nodes, so that a large mesh never holds both at once.
  explicit Bvh(std::vector<Aabb>&& prim_bounds, int threads = 0);

  // Recomputes every node's boxes, bottom-up, from new primitive boxes (same count, same
  // order, all accepted). The topology is kept, so the tree may be less efficient after
  // large motions but it stays correct.
  void refit(std::span<const Aabb> prim_bounds);

  // For a caller that has stored its primitives in order() (its primitive at slot s is the
  // one the build knew as order()[s]): queries then pass slots, so the leaves' primitives
  // are contiguous in the caller's memory, and order() is released (it would only say
  // s -> s). Boxes given to a later refit() must then be in slot order too.
  void use_slot_order();

  bool empty() const { return nodes_.empty(); }
  std::size_t primitive_count() const { return primitive_count_; }
  const std::vector<BvhNode>& nodes() const { return nodes_; }
  // Slot -> primitive index; empty after use_slot_order().
  const std::vector<std::uint32_t>& order() const { return order_; }
  // The root node's box: the union of its children's (empty for an empty tree).
  Aabb bounds() const;
  // The number of nodes on the longest path from the root to a leaf's parent.
  int depth() const;

  // Closest hit: calls hit_primitive for every primitive whose leaf box the ray enters
  // before t_range.max, nearer children first. Returns whether any call returned true;
  // t_range.max is then the closest t.
  template <typename HitPrimitive>
  bool intersect(const Ray& ray, Interval& t_range, HitPrimitive&& hit_primitive,
                 BvhStats* stats = nullptr) const {
    return traverse<false>(ray, t_range, hit_primitive, stats);
  }

  // Any hit: stops at the first primitive for which hit_primitive returns true.
  template <typename HitPrimitive>
  bool occluded(const Ray& ray, Interval t_range, HitPrimitive&& hit_primitive,
                BvhStats* stats = nullptr) const {
    return traverse<true>(ray, t_range, hit_primitive, stats);
  }

 private:
  // The constructors' work; `release`, when given, is emptied after the binary build.
  void build(std::span<const Aabb> prim_bounds, int threads, std::vector<Aabb>* release);
  // The one traversal both queries share; kAnyHit stops at the first hit and keeps
  // t_range as given. traverse picks the node test (bvh_detail::wide_lanes) and runs
  // traverse_with, compiled for AVX2 in traverse_wide.
  template <bool kAnyHit, typename HitPrimitive>
  bool traverse(const Ray& ray, Interval& t_range, HitPrimitive& hit_primitive,
                BvhStats* stats) const;
  template <bool kAnyHit, typename NodeTest, typename HitPrimitive>
  [[gnu::always_inline]] bool traverse_with(const Ray& ray, Interval& t_range,
                                            HitPrimitive& hit_primitive, BvhStats* stats) const;
#if RAYTERM_WIDE_LANES
  template <bool kAnyHit, typename HitPrimitive>
  [[gnu::target("avx2")]] bool traverse_wide(const Ray& ray, Interval& t_range,
                                             HitPrimitive& hit_primitive, BvhStats* stats) const;
#endif
  // The primitive in slot s of order().
  std::uint32_t primitive(std::uint32_t slot) const {
    return identity_order_ ? slot : order_[slot];
  }

  std::vector<BvhNode> nodes_;
  std::vector<std::uint32_t> order_;
  std::size_t primitive_count_ = 0;
  bool identity_order_ = false;  // slots are primitive indices (after use_slot_order)
};

// A primitive functor with a prefetch hook: `hit` is the test, `fetch(slot, count)` asks
// the cache for the memory the tests of those slots will read.
template <typename Hit, typename Fetch>
struct WithPrefetch {
  Hit hit;
  Fetch fetch;
  bool operator()(std::uint32_t index, const Ray& ray, Interval& t_range) {
    return hit(index, ray, t_range);
  }
  void prefetch(std::uint32_t slot, std::uint32_t count) const { fetch(slot, count); }
};
// Deduction from the two functors, written out: clang before 17 does not deduce the
// arguments of an aggregate's template by itself (C++20's P1816).
template <typename Hit, typename Fetch>
WithPrefetch(Hit, Fetch) -> WithPrefetch<Hit, Fetch>;

template <typename F>
concept PrefetchesPrimitives = requires(const F& f, std::uint32_t slot) {
  f.prefetch(slot, slot);
};

// A primitive functor that also has
//     bool test_leaf(std::uint32_t first, std::uint32_t count, const Ray&, Interval&,
//                    std::uint64_t& tested)
// is given each leaf's run of slots at once (after use_slot_order, so it can test them side
// by side), meaning the one-primitive call for each slot in turn: for intersect() it
// narrows t_range to the closest hit and returns whether any slot was hit; for occluded()
// it returns whether a slot is hit inside t_range. It adds to `tested` the slots that the
// one-primitive loop would have called: all of them, or for occluded() those up to the
// first blocker.
template <typename F>
concept TestsLeaves = requires(F& f, std::uint32_t slot, const Ray& ray, Interval& range,
                               std::uint64_t& n) {
  { f.test_leaf(slot, slot, ray, range, n) } -> std::same_as<bool>;
};

namespace bvh_detail {

// ---- Floats: the one place for their range and their outward rounding -------------------
//
// The nodes store boxes as floats and the traversal compares t in float. Both round a
// double outward the same way, with the functions below: a node's box (the build and
// refit) is rounded down at lo and up at hi, so it contains the double box it was made
// from; the traversal's t_range is rounded down at t_min and up at t_max, so it contains
// the double range. A finite value beyond the float range becomes ±FLT_MAX on the inner side
// and ±inf on the outer (boxes never get there: they lie inside ±Bvh::kMaxCoordinate).

inline constexpr double kFloatMax = std::numeric_limits<float>::max();

// A double to the nearest float, ±inf beyond the float range (a cast would be undefined).
inline float to_float(double x) {
  if (x > kFloatMax) return std::numeric_limits<float>::infinity();
  if (x < -kFloatMax) return -std::numeric_limits<float>::infinity();
  return static_cast<float>(x);  // NaN stays NaN
}

// The next float above f (f itself for +inf and NaN), by its bits: std::nextafter is a
// library call, and the traversal needs it whenever a hit moves t_range.max.
inline float next_up(float f) {
  if (!(f < std::numeric_limits<float>::infinity())) return f;
  if (f == 0.0f) return std::numeric_limits<float>::denorm_min();
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(f);
  return std::bit_cast<float>(f > 0.0f ? bits + 1 : bits - 1);
}
inline float next_down(float f) { return -next_up(-f); }

// The largest float <= x and the smallest float >= x (NaN stays NaN).
inline float float_below(double x) {
  const float f = to_float(x);
  return static_cast<double>(f) > x ? next_down(f) : f;
}
inline float float_above(double x) {
  const float f = to_float(x);
  return static_cast<double>(f) < x ? next_up(f) : f;
}

// ---- Four lanes: one float per child of a node ----------------------------------------
//
// The baseline slab test works on four of a node's children at once. With GCC and clang,
// Lanes is the compilers' vector extension (one SSE register on x86-64, whatever the target
// flags); elsewhere it is a plain array with the same operations, lane by lane. Both compute
// the same roundings in the same order, so the answers are the same bit for bit (define
// RAYTERM_PLAIN_LANES to build the array form with GCC or clang too).
#if defined(__GNUC__) && !defined(RAYTERM_PLAIN_LANES)
using Lanes = float __attribute__((vector_size(16)));
using LaneBits = std::int32_t __attribute__((vector_size(16)));

inline Lanes load_lanes(const void* p) {
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline Lanes broadcast(float x) { return Lanes{x, x, x, x}; }
// a > b ? a : b and a < b ? a : b lane by lane: b where either is NaN (SSE's maxps, minps).
// With SSE these are maxps and minps themselves: GCC writes the selects as a compare and
// three logic instructions where it cannot prove the operands' order.
#if defined(__SSE__)
inline Lanes lanes_max(Lanes a, Lanes b) { return __builtin_ia32_maxps(a, b); }
inline Lanes lanes_min(Lanes a, Lanes b) { return __builtin_ia32_minps(a, b); }
#else
inline Lanes lanes_max(Lanes a, Lanes b) { return a > b ? a : b; }
inline Lanes lanes_min(Lanes a, Lanes b) { return a < b ? a : b; }
#endif
// Bit c set when lane c of a <= b.
inline unsigned lanes_le(Lanes a, Lanes b) {
  const LaneBits in = a <= b;  // -1 or 0 per lane
#if defined(__SSE__)
  return static_cast<unsigned>(__builtin_ia32_movmskps(reinterpret_cast<Lanes>(in)));
#else
  return unsigned(in[0] & 1) | unsigned(in[1] & 2) | unsigned(in[2] & 4) | unsigned(in[3] & 8);
#endif
}
#else
struct Lanes {
  float v[4];
  float operator[](int c) const { return v[c]; }
};
inline Lanes load_lanes(const void* p) {
  Lanes v;
  std::memcpy(v.v, p, sizeof v.v);
  return v;
}
inline Lanes broadcast(float x) { return {{x, x, x, x}}; }
inline Lanes operator+(Lanes a, Lanes b) {
  return {{a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3]}};
}
inline Lanes operator-(Lanes a, Lanes b) {
  return {{a[0] - b[0], a[1] - b[1], a[2] - b[2], a[3] - b[3]}};
}
inline Lanes operator*(Lanes a, Lanes b) {
  return {{a[0] * b[0], a[1] * b[1], a[2] * b[2], a[3] * b[3]}};
}
inline Lanes lanes_max(Lanes a, Lanes b) {
  Lanes r;
  for (int c = 0; c < 4; ++c) r.v[c] = a[c] > b[c] ? a[c] : b[c];
  return r;
}
inline Lanes lanes_min(Lanes a, Lanes b) {
  Lanes r;
  for (int c = 0; c < 4; ++c) r.v[c] = a[c] < b[c] ? a[c] : b[c];
  return r;
}
inline unsigned lanes_le(Lanes a, Lanes b) {
  unsigned bits = 0;
  for (int c = 0; c < 4; ++c) bits |= unsigned(a[c] <= b[c]) << c;
  return bits;
}
#endif

// The ray as the slab test wants it, in float: for each axis the origin O rounded to float
// (o), 1/V rounded to float, which side of the slab is near (hi when V_a < 0), and a pad
// for the origin's rounding; o, 1/V and the pad are also kept spread over four lanes, so
// a node's test starts without moving them.
//
// Why the float test never rejects a box the ray meets: t = (P - O)/V for a plane P.
// Computing (P - o)·(1/V) in float differs from it by (1) the origin's rounding, at most
// |O - o|·|1/V|, an absolute error that the pad adds to each side, and (2) the rounding of
// the subtraction, of 1/V, of the product and of the pad's addition, each a relative error
// of at most u = 2^-24; widening the entry down and the exit up by kWiden = 8u covers them
// (a lower entry also keeps a deferred child from being culled by a hit at the same t).
// The widening w(x) (x moved towards -inf by the factor 1 ± kWiden, rounded) never
// decreases as x grows, so w(max of the three axes' entries) = max of their w: it is
// applied once, to the entry and the exit that the three axes give, not to each axis.
// A zero component of V makes 1/V infinite and the pad 0: the slab then only asks whether
// o lies between the planes, and rounding to nearest keeps o >= P when O >= P for a float P;
// 0·inf = NaN when o lies on a plane, and the comparisons keep the current bound for NaN,
// i.e. enter the box. A component whose 1/V is finite but not a normal float (|V| below
// about 3e-39 or above 2^126) gets an infinite pad: that slab is always entered,
// conservatively. Entries beyond the float range are +inf; a waiting child with such an
// entry is never culled (the traversal below).
struct BoxRay {
  static constexpr int kPlaneBytes = sizeof(BvhNode::bound[0][0]);  // eight floats
  static constexpr float kWiden = 8.0f * 0.5f * std::numeric_limits<float>::epsilon();
  float origin[3];
  float inv_dir[3];
  float pad[3];
  int near_side[3];  // 0 for lo, 1 for hi
  // Where axis a's near and far planes start in a node, in bytes (`bound` is its first
  // member), so a node's test reads them without working out [a][side] for each.
  int near_plane[3], far_plane[3];
  Lanes origin_lanes[3], inv_lanes[3], pad_lanes[3];

  // Written out per axis with the components as plain values: a loop over Vec3's
  // operator[] is neither unrolled nor free of its index tests at -O2.
  explicit BoxRay(const Ray& ray) {
    set_axis(0, ray.origin.x, ray.direction.x);
    set_axis(1, ray.origin.y, ray.direction.y);
    set_axis(2, ray.origin.z, ray.direction.z);
  }

  [[gnu::always_inline]] void set_axis(int a, double o, double v) {
    constexpr double kMax = kFloatMax;
    constexpr double kMinNormal = std::numeric_limits<float>::min();
    constexpr float kInf = std::numeric_limits<float>::infinity();
    const double inv = 1.0 / v;  // ±inf for a zero component
    const double abs_inv = std::fabs(inv);
    // An origin beyond the float range is clamped: the pad below then covers the rest.
    origin[a] = static_cast<float>(o < -kMax ? -kMax : (o > kMax ? kMax : o));
    near_side[a] = inv < 0.0 ? 1 : 0;  // -0.0 gives -inf: treated as negative
    near_plane[a] = (2 * a + near_side[a]) * kPlaneBytes;
    far_plane[a] = (2 * a + 1 - near_side[a]) * kPlaneBytes;
    if (abs_inv >= kMinNormal && abs_inv <= kMax) {
      // The usual case. |O - o| is exact in double; its product with |1/V| is rounded
      // up a little.
      inv_dir[a] = static_cast<float>(inv);
      const double off = std::fabs(o - static_cast<double>(origin[a]));
      const double p = off * abs_inv * (1.0 + 1e-6);
      pad[a] = off == 0.0 ? 0.0f : (p > kMax ? kInf : static_cast<float>(p));
    } else if (std::isinf(inv)) {
      inv_dir[a] = std::copysign(kInf, static_cast<float>(inv));  // a zero component
      pad[a] = 0.0f;
    } else {
      // 1/V finite but not a normal float (|V| below about 3e-39: infinite as a float;
      // above 2^126: subnormal or 0, with a large relative error), or NaN: an infinite
      // pad, so that slab is always entered.
      inv_dir[a] =
          abs_inv > kMax ? std::copysign(kInf, static_cast<float>(inv)) : static_cast<float>(inv);
      pad[a] = kInf;
    }
    origin_lanes[a] = broadcast(origin[a]);
    inv_lanes[a] = broadcast(inv_dir[a]);
    pad_lanes[a] = broadcast(pad[a]);
  }

  // Slab test of a node's eight child boxes for t in [t_min, t_max] (floats, already
  // rounded outward), four lanes at a time. Returns a mask with bit c set when the ray
  // passes through child c's box; t_entry[c] is where it enters (clamped to t_min, never
  // above the true entry).
  unsigned hits(const BvhNode& node, float t_min, float t_max, float t_entry[kBvhWidth]) const {
    static_assert(kBvhWidth == 8, "two halves of four lanes");
    return (half_hits(node, 0, t_min, t_max, t_entry) |
            half_hits(node, 1, t_min, t_max, t_entry + 4) << 4) &
           node.occupied;
  }

  // Children 4h..4h+3: their planes start 16h bytes into each plane of eight floats.
  unsigned half_hits(const BvhNode& node, int h, float t_min, float t_max, float t_entry[4]) const {
    constexpr float kInf = std::numeric_limits<float>::infinity();
    // The latest entry and the earliest exit over the three slabs; a NaN (o on a plane of
    // an infinite-1/V slab) keeps the bound it meets, so each starts from the identity.
    Lanes near = broadcast(-kInf), far = broadcast(kInf);
    const unsigned char* half = reinterpret_cast<const unsigned char*>(&node) + 16 * h;
    slab(half, 0, near, far);  // written out: a loop over the axes is not unrolled at -O2
    slab(half, 1, near, far);
    slab(half, 2, near, far);
    // Moved down and up by kWiden whatever their signs (and kept infinite if infinite).
    const Lanes less = broadcast(1.0f - kWiden), more = broadcast(1.0f + kWiden);
    const Lanes t0 = lanes_max(lanes_min(near * less, near * more), broadcast(t_min));
    const Lanes t1 = lanes_min(lanes_max(far * less, far * more), broadcast(t_max));
    std::memcpy(t_entry, &t0, sizeof t0);
    // Empty slots are never entered (their boxes are inverted), except by a ray with a NaN
    // component, which enters everything: `occupied` keeps those out too.
    return lanes_le(t0, t1);
  }

  // One axis: four children's entries and exits through its slab narrow near and far.
  void slab(const unsigned char* half, int a, Lanes& near, Lanes& far) const {
    const Lanes near_lanes = load_lanes(half + near_plane[a]);
    const Lanes far_lanes = load_lanes(half + far_plane[a]);
    near = lanes_max((near_lanes - origin_lanes[a]) * inv_lanes[a] - pad_lanes[a], near);
    far = lanes_min((far_lanes - origin_lanes[a]) * inv_lanes[a] + pad_lanes[a], far);
  }
};

// How the traversal tests a node: BaseLanes in two halves of four lanes (SSE on x86-64,
// plain arrays elsewhere), WideLanes all eight at once with AVX2 where the compiler and the
// CPU have it. Both compute every lane's entry and exit by the same float operations in the
// same order, none fused (the project compiles with -ffp-contract=off, and the AVX2 target
// has no FMA), so they agree bit for bit and the rounding argument above holds for both.
struct BaseLanes {
  static unsigned hits(const BoxRay& ray, const BvhNode& node, float t_min, float t_max,
                       float t_entry[kBvhWidth]) {
    return ray.hits(node, t_min, t_max, t_entry);
  }
};

#if RAYTERM_WIDE_LANES
struct WideLanes {
  using Wide = float __attribute__((vector_size(32)));

  // The same steps as BoxRay::half_hits on eight lanes.
  [[gnu::target("avx2")]] static unsigned hits(const BoxRay& ray, const BvhNode& node, float t_min,
                                               float t_max, float t_entry[kBvhWidth]) {
    constexpr float kInf = std::numeric_limits<float>::infinity();
    const unsigned char* bytes = reinterpret_cast<const unsigned char*>(&node);
    Wide near = spread(-kInf), far = spread(kInf);
    slab(ray, bytes, 0, near, far);
    slab(ray, bytes, 1, near, far);
    slab(ray, bytes, 2, near, far);
    const Wide less = spread(1.0f - BoxRay::kWiden), more = spread(1.0f + BoxRay::kWiden);
    const Wide t0 =
        __builtin_ia32_maxps256(__builtin_ia32_minps256(near * less, near * more), spread(t_min));
    const Wide t1 =
        __builtin_ia32_minps256(__builtin_ia32_maxps256(far * less, far * more), spread(t_max));
    std::memcpy(t_entry, &t0, sizeof t0);
    const Wide in = reinterpret_cast<Wide>(t0 <= t1);
    return static_cast<unsigned>(__builtin_ia32_movmskps256(in)) & node.occupied;
  }

  [[gnu::target("avx2")]] static Wide spread(float x) { return Wide{x, x, x, x, x, x, x, x}; }

  [[gnu::target("avx2")]] static void slab(const BoxRay& ray, const unsigned char* bytes, int a,
                                           Wide& near, Wide& far) {
    Wide near_planes, far_planes;
    std::memcpy(&near_planes, bytes + ray.near_plane[a], sizeof near_planes);
    std::memcpy(&far_planes, bytes + ray.far_plane[a], sizeof far_planes);
    const Wide o = spread(ray.origin[a]), inv = spread(ray.inv_dir[a]);
    const Wide pad = spread(ray.pad[a]);
    near = __builtin_ia32_maxps256((near_planes - o) * inv - pad, near);
    far = __builtin_ia32_minps256((far_planes - o) * inv + pad, far);
  }
};
#endif

// Whether the traversal takes WideLanes: true when built with them and the CPU has AVX2,
// unless the environment variable RAYTERM_LANES is "base" at start-up or a test has set it
// with use_wide_lanes (the two paths give the same answers; this is for comparing them).
bool wide_lanes();
// Returns the previous setting; `on` is ignored (false) where WideLanes is not built or
// the CPU lacks AVX2.
bool use_wide_lanes(bool on);

// A child still to visit, with the t where the ray enters its box.
struct Deferred {
  std::uint32_t ref;
  float t_entry;
};

// Asks the cache for both lines of a node the traversal will likely read soon, so the
// waits for memory overlap instead of following one another down the tree. Only a hint:
// where the compiler has no such builtin it does nothing.
inline void prefetch_node(const BvhNode& node) {
#if defined(__GNUC__)
  __builtin_prefetch(&node);
  __builtin_prefetch(reinterpret_cast<const char*>(&node) + 64);
#else
  (void)node;
#endif
}

}  // namespace bvh_detail

// From the root down: at a node all eight child boxes are tested; the entered children are
// ordered by entry t, the nearest is visited next (front to back, so the first leaves
// reached are the likeliest to hold the closest hit) and the others wait on the stack, the
// farthest deepest. A waiting child is dropped when popped if a hit nearer than its entry
// has been found since. The any-hit query keeps the order (the nearer child is still the
// likelier to hold a blocker) and ends at the first hit.
template <bool kAnyHit, typename HitPrimitive>
bool Bvh::traverse(const Ray& ray, Interval& t_range, HitPrimitive& hit_primitive,
                   BvhStats* stats) const {
#if RAYTERM_WIDE_LANES
  if (bvh_detail::wide_lanes()) return traverse_wide<kAnyHit>(ray, t_range, hit_primitive, stats);
#endif
  return traverse_with<kAnyHit, bvh_detail::BaseLanes>(ray, t_range, hit_primitive, stats);
}

#if RAYTERM_WIDE_LANES
// The same traversal with every function it inlines compiled for AVX2 (no FMA).
template <bool kAnyHit, typename HitPrimitive>
[[gnu::target("avx2")]] bool Bvh::traverse_wide(const Ray& ray, Interval& t_range,
                                                HitPrimitive& hit_primitive,
                                                BvhStats* stats) const {
  return traverse_with<kAnyHit, bvh_detail::WideLanes>(ray, t_range, hit_primitive, stats);
}
#endif

template <bool kAnyHit, typename NodeTest, typename HitPrimitive>
[[gnu::always_inline]] inline bool Bvh::traverse_with(const Ray& ray, Interval& t_range,
                                                      HitPrimitive& hit_primitive,
                                                      BvhStats* stats) const {
  if (nodes_.empty()) return false;
  const bvh_detail::BoxRay box_ray(ray);
  // Each node pushes at most kWidth - 1 children and no path is longer than kMaxDepth.
  bvh_detail::Deferred stack[(kWidth - 1) * kMaxDepth];
  int top = 0;
  const float t_min = bvh_detail::float_below(t_range.min);
  // t_range.max as a float, rounded up.
  double t_max = t_range.max;
  float t_max_float = bvh_detail::float_above(t_max);
  std::uint32_t ref = 0;  // the root node
  std::uint64_t visited = 0, tested = 0;
  bool any = false;
  for (;;) {
    if (!BvhRef::is_leaf(ref)) {
      ++visited;
      const BvhNode& node = nodes_[ref];
      if (t_range.max != t_max) {  // a hit has moved it
        t_max = t_range.max;
        t_max_float = bvh_detail::float_above(t_max);
      }
      float t[kWidth];
      unsigned mask = NodeTest::hits(box_ray, node, t_min, t_max_float, t);
      if (mask != 0 && (mask & (mask - 1)) == 0) {  // one child entered: nothing to order
        ref = node.child[std::countr_zero(mask)];
        continue;
      }
      if (mask != 0) {
        for (unsigned m = mask; m != 0; m &= m - 1) {
          const std::uint32_t child = node.child[std::countr_zero(m)];
          if (!BvhRef::is_leaf(child)) {
            bvh_detail::prefetch_node(nodes_[child]);
          } else if constexpr (PrefetchesPrimitives<HitPrimitive>) {
            hit_primitive.prefetch(BvhRef::offset(child), BvhRef::count(child));
          }
        }
        const unsigned rest = mask & (mask - 1);
        if ((rest & (rest - 1)) == 0) {
          // Two children, the commonest case after one: the nearer is next and the other
          // waits, a tie going to the lower child, which is the order the sort below gives.
          const int a = std::countr_zero(mask), b = std::countr_zero(rest);
          const bool swap = t[a] > t[b];
          const int nearer = swap ? b : a, farther = swap ? a : b;
          assert(top + 1 <= (kWidth - 1) * kMaxDepth);
          stack[top++] = {node.child[farther], t[farther]};
          ref = node.child[nearer];
          continue;
        }
        // The entered children, sorted by entry t (insertion sort: ties keep child order);
        // the nearest is next, the others wait, the farthest deepest in the stack.
        bvh_detail::Deferred entered[kWidth];
        int n = 0;
        for (; mask != 0; mask &= mask - 1) {
          const int c = std::countr_zero(mask);
          const std::uint32_t child = node.child[c];
          int k = n++;
          for (; k > 0 && entered[k - 1].t_entry > t[c]; --k) entered[k] = entered[k - 1];
          entered[k] = {child, t[c]};
        }
        assert(top + n - 1 <= (kWidth - 1) * kMaxDepth);
        for (int k = n - 1; k > 0; --k) stack[top++] = entered[k];
        ref = entered[0].ref;
        continue;
      }
    } else {
      const std::uint32_t first = BvhRef::offset(ref), count = BvhRef::count(ref);
      if constexpr (TestsLeaves<HitPrimitive>) {
        assert(identity_order_);
        Interval range = t_range;
        if (hit_primitive.test_leaf(first, count, ray, kAnyHit ? range : t_range, tested))
          any = true;
      }
      for (std::uint32_t k = 0; !TestsLeaves<HitPrimitive> && k < count; ++k) {
        ++tested;
        if constexpr (kAnyHit) {
          Interval range = t_range;
          any = hit_primitive(primitive(first + k), ray, range);
          if (any) break;
        } else {
          if (hit_primitive(primitive(first + k), ray, t_range)) any = true;
        }
      }
      if (kAnyHit && any) break;  // The first blocker ends the query.
    }
    // The next waiting child that the ray still enters before the closest hit so far. An
    // entry beyond the float range is +inf and says nothing: such a child is kept.
    bool live = false;
    while (top > 0) {
      --top;
      if (kAnyHit || stack[top].t_entry <= t_range.max ||
          stack[top].t_entry == std::numeric_limits<float>::infinity()) {
        ref = stack[top].ref;
        live = true;
        break;
      }
    }
    if (!live) break;
  }
  if (stats) {
    stats->nodes_visited += visited;
    stats->primitives_tested += tested;
  }
  return any;
}

}  // namespace rt
