// Building and refitting the BVH.
//
// Binned SAH. For a node with box B holding N primitives, splitting into children L and R
// costs, in units of one primitive test,
//     C(split) = c_trav + (SA(L)·N_L + SA(R)·N_R) / SA(B),
// the expected number of tests if a ray that enters B enters each child with probability
// SA(child)/SA(B); keeping the node as a leaf costs C(leaf) = N. The candidate splits are
// the kBins-1 planes between equal-width bins of the primitives' centroids along the axis
// where the centroids spread most. A node becomes a leaf when it holds at most
// kMaxLeafSize primitives and no split is cheaper; larger nodes are always split.
//
// The binary tree (float boxes, 32-byte nodes) lives only during the build: it is then
// collapsed into the 8-wide nodes the queries read (see bvh.h) and freed.
//
// Threads. Where both sides of a split hold at least kParallelMin primitives, the second
// side may be built on another thread; its nodes are appended after the first side's, where
// one thread puts them, so the tree is the same, bit for bit, for every thread count.
#include "geometry/bvh.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <optional>
#include <string_view>
#include <system_error>
#include <thread>

namespace rt {

// ---- The node test's lanes -----------------------------------------------------------

namespace bvh_detail {

namespace {

bool cpu_has_wide_lanes() {
#if RAYTERM_WIDE_LANES
  __builtin_cpu_init();  // safe before main: the CPU's flags may be asked from a constructor
  return __builtin_cpu_supports("avx2") != 0;
#else
  return false;
#endif
}

std::atomic<bool>& wide_setting() {
  static std::atomic<bool> on{[] {
    const char* lanes = std::getenv("RAYTERM_LANES");
    return cpu_has_wide_lanes() && !(lanes != nullptr && std::string_view(lanes) == "base");
  }()};
  return on;
}

}  // namespace

bool wide_lanes() { return wide_setting().load(std::memory_order_relaxed); }

bool use_wide_lanes(bool on) {
  return wide_setting().exchange(on && cpu_has_wide_lanes(), std::memory_order_relaxed);
}

}  // namespace bvh_detail

namespace {

// A node of the binary tree the build makes: its box (floats rounded outward, so it contains
// the double boxes it was built from), and for a leaf its first slot in order_ and count,
// for an interior node (count 0) the index of its second child (the first is the next
// node).
struct BinaryNode {
  float lo[3];
  float hi[3];
  std::uint32_t offset;
  std::uint32_t count;
  bool is_leaf() const { return count != 0; }
};

// The relative cost of one node's box test against one primitive test.
// Measured (bench scaling, tests/tools/compare_embree.sh): 2 makes leaves fuller than 1
// did, with a third fewer nodes for the same rays per second; 3 and up fill them no more.
constexpr double kTraversalCost = 2.0;
// Below this depth the split is the SAH's; from here on it is the centroid median, which
// halves the count at every level, so no path exceeds kSahDepth + 32 <= kMaxDepth nodes
// for fewer than 2^32 primitives.
constexpr int kSahDepth = 32;
static_assert(kSahDepth + 32 <= Bvh::kMaxDepth);

void set_bounds(BinaryNode& node, const Aabb& box) {
  for (int a = 0; a < 3; ++a) {
    node.lo[a] = bvh_detail::float_below(box.lo[a]);
    node.hi[a] = bvh_detail::float_above(box.hi[a]);
  }
}

// Aabb::expand uses fmin/fmax, which honour NaN and compile to library calls; the build's
// boxes are finite (asserted), so plain comparisons give the same box several times faster.
void grow(Aabb& box, const Point3& p) {
  for (int a = 0; a < 3; ++a) {
    box.lo[a] = std::min(box.lo[a], p[a]);
    box.hi[a] = std::max(box.hi[a], p[a]);
  }
}
void grow(Aabb& box, const Aabb& b) {
  for (int a = 0; a < 3; ++a) {
    box.lo[a] = std::min(box.lo[a], b.lo[a]);
    box.hi[a] = std::max(box.hi[a], b.hi[a]);
  }
}

Aabb node_box(const BinaryNode& node) {
  return {{node.lo[0], node.lo[1], node.lo[2]}, {node.hi[0], node.hi[1], node.hi[2]}};
}

// The union of a run of primitives' boxes, and the box of their centroids.
struct RunBounds {
  Aabb box;
  Aabb centroids;
};

// One pending node of the build: the slots [begin, end) of order_, their bounds when the
// parent's bins already hold them, and, for a second child, the parent whose `offset` must
// name it.
struct BuildTask {
  std::uint32_t begin;
  std::uint32_t end;
  std::int64_t parent_to_patch;  // -1 for a first child (it simply follows its parent)
  int depth;
  bool bounds_known;
  RunBounds bounds;
};

struct Bin {
  RunBounds bounds;
  std::uint32_t count = 0;
};

constexpr int kBins = Bvh::kBins;
constexpr std::uint32_t kMaxLeafSize = Bvh::kMaxLeafSize;

// Below this many primitives on either side, a split is not worth a thread.
constexpr std::uint32_t kParallelMin = 1u << 16;

// The build of the binary tree. Each node takes two passes over its slots: the first bins
// them (and notes each slot's bin beside order_), the second partitions order_ by those
// bins; a child's box and centroid box are the union of its side's bins, so it needs no
// pass of its own. Two subtrees never share a slot, so they can be built at once.
class Builder {
 public:
  Builder(std::span<const Aabb> prims, std::vector<std::uint32_t>& order)
      : prims_(prims), order_(order), slot_bin_(order.size()) {}

  // Appends the subtree of `root` to `out` (an interior node's `offset` indexes `out`),
  // using up to `threads` threads.
  void build(const BuildTask& root, int threads, std::vector<BinaryNode>& out);

 private:
  struct Split {
    BuildTask first;
    BuildTask second;
  };
  RunBounds bounds_of(std::uint32_t begin, std::uint32_t end) const;
  std::optional<Split> split(const BuildTask& task, BinaryNode& node);
  std::optional<Split> sah_split(const BuildTask& task, const RunBounds& bounds, int axis);
  std::uint32_t partition(std::uint32_t first, std::uint32_t last, int plane);
  void build_both(std::uint32_t index, const Split& split, int threads,
                  std::vector<BinaryNode>& out);

  std::span<const Aabb> prims_;
  std::vector<std::uint32_t>& order_;
  std::vector<std::uint8_t> slot_bin_;  // the bin of order_[s] in its node's binning
};

RunBounds Builder::bounds_of(std::uint32_t begin, std::uint32_t end) const {
  RunBounds b;
  for (std::uint32_t i = begin; i < end; ++i) {
    const Aabb& box = prims_[order_[i]];
    grow(b.box, box);
    grow(b.centroids, box.centre());
  }
  return b;
}

}  // namespace

// ---- Quantised 8-wide nodes -----------------------------------------------------------

namespace {

// Sets the boxes of children c < n, rounded outward to float; the rest are empty (lo =
// +inf, hi = -inf: no slab test enters them, and their references are BvhRef::kEmpty).
void set_child_boxes(BvhNode& node, const Aabb* boxes, int n) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  node.occupied = (1u << n) - 1;
  for (int a = 0; a < 3; ++a) {
    for (int c = 0; c < Bvh::kWidth; ++c) {
      node.bound[a][0][c] = c < n ? bvh_detail::float_below(boxes[c].lo[a]) : kInf;
      node.bound[a][1][c] = c < n ? bvh_detail::float_above(boxes[c].hi[a]) : -kInf;
    }
  }
}

double area(const BinaryNode& node) { return node_box(node).surface_area(); }

// Fills node `index` of `out` (already there) from the binary subtree at `root`, then its
// interior children, which are placed next to each other (a node's children share cache
// lines and one prefetch run) and filled depth first.
void collapse(const std::vector<BinaryNode>& binary, std::uint32_t root, std::uint32_t index,
              std::vector<BvhNode>& out) {
  // The children: the binary node's two, then, while there is room, the interior child
  // with the largest surface is replaced by its own two (kept in place, so the order of the
  // binary tree survives). A binary leaf at the root is the one child of the root node.
  std::uint32_t kids[Bvh::kWidth];
  int n = 0;
  if (binary[root].is_leaf()) {
    kids[n++] = root;
  } else {
    kids[n++] = root + 1;
    kids[n++] = binary[root].offset;
    while (n < Bvh::kWidth) {
      int open = -1;
      for (int c = 0; c < n; ++c) {
        if (!binary[kids[c]].is_leaf() &&
            (open < 0 || area(binary[kids[c]]) > area(binary[kids[open]])))
          open = c;
      }
      if (open < 0) break;
      const std::uint32_t opened = kids[open];
      for (int c = n; c > open + 1; --c) kids[c] = kids[c - 1];
      kids[open] = opened + 1;
      kids[open + 1] = binary[opened].offset;
      ++n;
    }
  }
  Aabb boxes[Bvh::kWidth];
  for (int c = 0; c < n; ++c) boxes[c] = node_box(binary[kids[c]]);
  set_child_boxes(out[index], boxes, n);
  // The interior children get the next free indices, side by side.
  std::uint32_t next = static_cast<std::uint32_t>(out.size());
  for (int c = 0; c < Bvh::kWidth; ++c) {
    std::uint32_t ref = BvhRef::kEmpty;
    if (c < n) {
      const BinaryNode& kid = binary[kids[c]];
      ref = kid.is_leaf() ? BvhRef::leaf(kid.offset, kid.count) : next++;
    }
    out[index].child[c] = ref;
  }
  out.resize(next);
  for (int c = 0; c < n; ++c) {
    if (!binary[kids[c]].is_leaf()) collapse(binary, kids[c], out[index].child[c], out);
  }
}

}  // namespace

// ---- The build ---------------------------------------------------------------------

namespace {

// Makes `node` a leaf, or splits its slots and returns its children's tasks.
std::optional<Builder::Split> Builder::split(const BuildTask& task, BinaryNode& node) {
  const RunBounds bounds = task.bounds_known ? task.bounds : bounds_of(task.begin, task.end);
  set_bounds(node, bounds.box);
  const std::uint32_t count = task.end - task.begin;
  node.offset = task.begin;
  node.count = count;
  if (count == 1) return std::nullopt;

  // Split along the axis where the centroids spread most.
  const Vec3 spread = bounds.centroids.extent();
  int axis = 0;
  if (spread.y > spread[axis]) axis = 1;
  if (spread.z > spread[axis]) axis = 2;
  // A subnormal extent makes the bins' scale infinite (and 0·inf a NaN bin): such
  // centroids are as good as coincident, so the node is split by count like a flat one.
  const double extent = spread[axis];
  const bool binnable = extent > 0.0 && std::isfinite(kBins / extent) && task.depth < kSahDepth;
  if (binnable) {
    std::optional<Split> sah = sah_split(task, bounds, axis);
    if (sah || count <= kMaxLeafSize) {
      node.count = sah ? 0 : count;
      return sah;
    }
  } else if (count <= kMaxLeafSize) {
    // All centroids coincide (or we are deep): splitting cannot separate the boxes much.
    return std::nullopt;
  }
  // No SAH split (coincident centroids, or past kSahDepth): the median along the axis.
  const std::uint32_t mid = task.begin + count / 2;
  std::nth_element(order_.begin() + task.begin, order_.begin() + mid, order_.begin() + task.end,
                   [&](std::uint32_t a, std::uint32_t b) {
                     return prims_[a].centre()[axis] < prims_[b].centre()[axis];
                   });
  node.count = 0;
  return Split{{task.begin, mid, -1, task.depth + 1, false, {}},
               {mid, task.end, -1, task.depth + 1, false, {}}};
}

// The binned SAH split of the task's slots, or nothing when keeping a leaf is cheaper (only
// asked of at most kMaxLeafSize primitives) or no plane leaves both sides occupied.
std::optional<Builder::Split> Builder::sah_split(const BuildTask& task, const RunBounds& bounds,
                                                 int axis) {
  // Bin b holds centroids in [c_lo + b·w, c_lo + (b+1)·w), w = extent / kBins.
  const double c_lo = bounds.centroids.lo[axis];
  const double scale = kBins / bounds.centroids.extent()[axis];
  Bin bins[kBins];
  for (std::uint32_t i = task.begin; i < task.end; ++i) {
    const Aabb& box = prims_[order_[i]];
    const Point3 c = box.centre();
    const int b = std::clamp(static_cast<int>((c[axis] - c_lo) * scale), 0, kBins - 1);
    slot_bin_[i] = static_cast<std::uint8_t>(b);
    grow(bins[b].bounds.box, box);
    grow(bins[b].bounds.centroids, c);
    ++bins[b].count;
  }
  // Sweep from the right to get SA(R)·N_R for every plane, then from the left.
  double right_cost[kBins];
  Aabb acc;
  std::uint32_t acc_count = 0;
  for (int b = kBins - 1; b > 0; --b) {
    grow(acc, bins[b].bounds.box);
    acc_count += bins[b].count;
    right_cost[b] = acc_count ? acc.surface_area() * acc_count : -1.0;
  }
  acc = Aabb{};
  acc_count = 0;
  int best_plane = -1;  // the split puts bins < best_plane on the left
  double best_cost = std::numeric_limits<double>::infinity();
  for (int b = 1; b < kBins; ++b) {
    grow(acc, bins[b - 1].bounds.box);
    acc_count += bins[b - 1].count;
    if (acc_count == 0 || right_cost[b] < 0.0) continue;  // one side would be empty
    const double cost = acc.surface_area() * acc_count + right_cost[b];
    if (cost < best_cost) {
      best_cost = cost;
      best_plane = b;
    }
  }
  const std::uint32_t count = task.end - task.begin;
  const double area = bounds.box.surface_area();
  const double split_cost = area > 0.0 ? kTraversalCost + best_cost / area : kTraversalCost + count;
  if (count <= kMaxLeafSize && !(split_cost < count)) return std::nullopt;
  if (best_plane <= 0) return std::nullopt;

  // Each side's bounds are the union of its bins'.
  Split split{{task.begin, 0, -1, task.depth + 1, true, {}},
              {0, task.end, -1, task.depth + 1, true, {}}};
  for (int b = 0; b < kBins; ++b) {
    RunBounds& side = b < best_plane ? split.first.bounds : split.second.bounds;
    grow(side.box, bins[b].bounds.box);
    grow(side.centroids, bins[b].bounds.centroids);
  }
  const std::uint32_t mid = partition(task.begin, task.end, best_plane);
  split.first.end = mid;
  split.second.begin = mid;
  return split;
}

// Moves the slots whose bin is below `plane` to the front of [first, last), order_ and
// slot_bin_ together, and returns where the rest begin. The same exchanges as std::partition
// makes on bidirectional iterators (from both ends inward), so the slots end in the order the
// build had when it partitioned order_ with the library.
std::uint32_t Builder::partition(std::uint32_t first, std::uint32_t last, int plane) {
  for (;;) {
    while (first != last && slot_bin_[first] < plane) ++first;
    if (first == last) return first;
    --last;
    while (first != last && !(slot_bin_[last] < plane)) --last;
    if (first == last) return first;
    std::swap(order_[first], order_[last]);
    std::swap(slot_bin_[first], slot_bin_[last]);
    ++first;
  }
}

void Builder::build(const BuildTask& root, int threads, std::vector<BinaryNode>& out) {
  std::vector<BuildTask> tasks{root};
  while (!tasks.empty()) {
    const BuildTask task = tasks.back();
    tasks.pop_back();
    const std::uint32_t index = static_cast<std::uint32_t>(out.size());
    out.push_back({});
    if (task.parent_to_patch >= 0) out[task.parent_to_patch].offset = index;
    std::optional<Split> children = split(task, out[index]);
    if (!children) continue;
    const std::uint32_t smaller = std::min(children->first.end - children->first.begin,
                                           children->second.end - children->second.begin);
    if (threads > 1 && smaller >= kParallelMin) {
      build_both(index, *children, threads, out);
      continue;
    }
    // Push the second child first so the first child is built next, right after its parent.
    children->second.parent_to_patch = index;
    tasks.push_back(children->second);
    tasks.push_back(children->first);
  }
}

// Builds the first child's subtree here and the second's on another thread, then appends
// the second's nodes after the first's: the array the one-thread build makes, as it too
// finishes the first subtree before it starts the second.
void Builder::build_both(std::uint32_t index, const Split& split, int threads,
                         std::vector<BinaryNode>& out) {
  const int second_threads = threads / 2;
  std::vector<BinaryNode> second;
  second.reserve(2 * std::size_t{split.second.end - split.second.begin} - 1);
  std::exception_ptr error;
  {
    std::jthread worker;
    try {
      worker = std::jthread([&] {
        try {
          build(split.second, second_threads, second);
        } catch (...) {
          error = std::current_exception();
        }
      });
    } catch (const std::system_error&) {
      build(split.second, second_threads, second);  // no thread to be had: one after the other
    }
    build(split.first, threads - second_threads, out);
  }  // joins the worker
  if (error) std::rethrow_exception(error);
  const std::uint32_t base = static_cast<std::uint32_t>(out.size());
  out[index].offset = base;
  for (BinaryNode node : second) {
    if (!node.is_leaf()) node.offset += base;
    out.push_back(node);
  }
}

}  // namespace

Bvh::Bvh(std::span<const Aabb> prim_bounds, int threads) { build(prim_bounds, threads, nullptr); }

Bvh::Bvh(std::vector<Aabb>&& prim_bounds, int threads) {
  std::vector<Aabb> boxes = std::move(prim_bounds);
  build(boxes, threads, &boxes);
}

void Bvh::build(std::span<const Aabb> prim_bounds, int threads, std::vector<Aabb>* release) {
  const std::size_t n = prim_bounds.size();
  if (n == 0) return;
  assert(n <= kMaxPrimitives);
  order_.resize(n);
  primitive_count_ = n;
  for (std::uint32_t i = 0; i < n; ++i) {
    assert(accepts(prim_bounds[i]) && "unbounded or huge primitives must be kept outside");
    order_[i] = i;
  }
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  // A binary tree with leaves of >= 1 primitive has at most 2N - 1 nodes.
  std::vector<BinaryNode> nodes;
  nodes.reserve(2 * n - 1);
  Builder(prim_bounds, order_)
      .build({0, static_cast<std::uint32_t>(n), -1, 1, false, {}}, threads, nodes);
  if (release != nullptr) *release = std::vector<Aabb>();  // the collapse reads `nodes` only
  // The 8-wide tree has at most one node per binary interior node (fewer, as each takes up
  // to seven): reserving that much touches no memory it does not fill, and no growth copies.
  nodes_.reserve(std::max<std::size_t>(
      1,
      std::count_if(nodes.begin(), nodes.end(), [](const BinaryNode& b) { return !b.is_leaf(); })));
  nodes_.emplace_back();
  collapse(nodes, 0, 0, nodes_);
}

bool Bvh::accepts(const Aabb& box) {
  if (!box.is_finite()) return false;
  for (int a = 0; a < 3; ++a) {
    if (std::fabs(box.lo[a]) > kMaxCoordinate || std::fabs(box.hi[a]) > kMaxCoordinate)
      return false;
  }
  return true;
}

void Bvh::refit(std::span<const Aabb> prim_bounds) {
  assert(prim_bounds.size() == primitive_count_);
  // Children come after their parent, so a backward sweep sees them first; box[i] is the
  // union of node i's children, in double.
  std::vector<Aabb> box(nodes_.size());
  for (std::size_t i = nodes_.size(); i-- > 0;) {
    BvhNode& node = nodes_[i];
    Aabb boxes[kWidth];
    int n = 0;
    for (; n < kWidth && node.child[n] != BvhRef::kEmpty; ++n) {
      const std::uint32_t ref = node.child[n];
      if (!BvhRef::is_leaf(ref)) {
        boxes[n] = box[ref];
        continue;
      }
      for (std::uint32_t k = 0; k < BvhRef::count(ref); ++k) {
        const Aabb& prim = prim_bounds[primitive(BvhRef::offset(ref) + k)];
        assert(accepts(prim) && "unbounded or huge primitives must be kept outside");
        grow(boxes[n], prim);
      }
    }
    set_child_boxes(node, boxes, n);
    for (int c = 0; c < n; ++c) grow(box[i], boxes[c]);
  }
}

void Bvh::use_slot_order() {
  order_ = std::vector<std::uint32_t>();
  identity_order_ = true;
}

Aabb Bvh::bounds() const {
  Aabb all;
  if (nodes_.empty()) return all;
  for (int c = 0; c < kWidth && nodes_[0].child[c] != BvhRef::kEmpty; ++c) {
    grow(all, nodes_[0].child_box(c));
  }
  return all;
}

int Bvh::depth() const {
  if (nodes_.empty()) return 0;
  // Depth-first layout: walk it with an explicit stack of (node, depth).
  int deepest = 0;
  std::vector<std::pair<std::uint32_t, int>> stack{{0u, 1}};
  while (!stack.empty()) {
    const auto [i, d] = stack.back();
    stack.pop_back();
    deepest = std::max(deepest, d);
    for (const std::uint32_t ref : nodes_[i].child) {
      if (ref != BvhRef::kEmpty && !BvhRef::is_leaf(ref)) stack.push_back({ref, d + 1});
    }
  }
  return deepest;
}

}  // namespace rt
