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
// collapsed into the 4-wide nodes the queries read (see bvh.h) and freed.
#include "geometry/bvh.h"

#include <algorithm>
#include <cmath>

namespace rt {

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

// One pending node of the build: the slots [begin, end) of order_, and, for a second child,
// the parent whose `offset` must name it.
struct BuildTask {
  std::uint32_t begin;
  std::uint32_t end;
  std::int64_t parent_to_patch;  // -1 for a first child (it simply follows its parent)
  int depth;
};

struct Bin {
  Aabb box;
  std::uint32_t count = 0;
};

}  // namespace

// ---- Quantised 4-wide nodes -----------------------------------------------------------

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

Bvh::Bvh(std::span<const Aabb> prim_bounds) {
  const std::size_t n = prim_bounds.size();
  if (n == 0) return;
  assert(n <= kMaxPrimitives);
  order_.resize(n);
  primitive_count_ = n;
  for (std::uint32_t i = 0; i < n; ++i) {
    assert(accepts(prim_bounds[i]) && "unbounded or huge primitives must be kept outside");
    order_[i] = i;
  }
  // A binary tree with leaves of >= 1 primitive has at most 2N - 1 nodes.
  std::vector<BinaryNode> nodes;
  nodes.reserve(2 * n - 1);

  const auto centroid = [&](std::uint32_t prim) { return prim_bounds[prim].centre(); };
  std::vector<BuildTask> tasks{{0, static_cast<std::uint32_t>(n), -1, 1}};
  while (!tasks.empty()) {
    const BuildTask task = tasks.back();
    tasks.pop_back();
    const std::uint32_t index = static_cast<std::uint32_t>(nodes.size());
    nodes.push_back({});
    if (task.parent_to_patch >= 0) nodes[task.parent_to_patch].offset = index;

    // The node's box, and the box of its primitives' centroids.
    Aabb box, centroids;
    for (std::uint32_t i = task.begin; i < task.end; ++i) {
      grow(box, prim_bounds[order_[i]]);
      grow(centroids, centroid(order_[i]));
    }
    set_bounds(nodes[index], box);
    const std::uint32_t count = task.end - task.begin;
    const auto make_leaf = [&] {
      nodes[index].offset = task.begin;
      nodes[index].count = count;
    };
    if (count == 1) {
      make_leaf();
      continue;
    }

    // Split along the axis where the centroids spread most.
    const Vec3 spread = centroids.extent();
    int axis = 0;
    if (spread.y > spread[axis]) axis = 1;
    if (spread.z > spread[axis]) axis = 2;
    const double c_lo = centroids.lo[axis];
    const double extent = spread[axis];

    std::uint32_t mid = task.begin;
    // Bin b holds centroids in [c_lo + b·w, c_lo + (b+1)·w), w = extent / kBins. A
    // subnormal extent makes the scale infinite (and 0·inf a NaN bin): such centroids are
    // as good as coincident, so the node is split by count like a flat one.
    const double scale = kBins / extent;
    if (extent > 0.0 && std::isfinite(scale) && task.depth < kSahDepth) {
      const auto bin_of = [&](std::uint32_t prim) {
        const int b = static_cast<int>((centroid(prim)[axis] - c_lo) * scale);
        return std::clamp(b, 0, kBins - 1);
      };
      Bin bins[kBins];
      for (std::uint32_t i = task.begin; i < task.end; ++i) {
        Bin& bin = bins[bin_of(order_[i])];
        grow(bin.box, prim_bounds[order_[i]]);
        ++bin.count;
      }
      // Sweep from the right to get SA(R)·N_R for every plane, then from the left.
      double right_cost[kBins];
      Aabb acc;
      std::uint32_t acc_count = 0;
      for (int b = kBins - 1; b > 0; --b) {
        grow(acc, bins[b].box);
        acc_count += bins[b].count;
        right_cost[b] = acc_count ? acc.surface_area() * acc_count : -1.0;
      }
      acc = Aabb{};
      acc_count = 0;
      int best_plane = -1;  // the split puts bins < best_plane on the left
      double best_cost = std::numeric_limits<double>::infinity();
      for (int b = 1; b < kBins; ++b) {
        grow(acc, bins[b - 1].box);
        acc_count += bins[b - 1].count;
        if (acc_count == 0 || right_cost[b] < 0.0) continue;  // one side would be empty
        const double cost = acc.surface_area() * acc_count + right_cost[b];
        if (cost < best_cost) {
          best_cost = cost;
          best_plane = b;
        }
      }
      const double area = box.surface_area();
      const double split_cost =
          area > 0.0 ? kTraversalCost + best_cost / area : kTraversalCost + count;
      if (count <= kMaxLeafSize && !(split_cost < count)) {
        make_leaf();
        continue;
      }
      if (best_plane > 0) {
        mid = static_cast<std::uint32_t>(
            std::partition(order_.begin() + task.begin, order_.begin() + task.end,
                           [&](std::uint32_t prim) { return bin_of(prim) < best_plane; }) -
            order_.begin());
      }
    } else if (count <= kMaxLeafSize) {
      // All centroids coincide (or we are deep): splitting cannot separate the boxes much.
      make_leaf();
      continue;
    }
    if (mid == task.begin || mid == task.end) {
      // No SAH split (coincident centroids, or past kSahDepth): the median along the axis.
      mid = task.begin + count / 2;
      std::nth_element(
          order_.begin() + task.begin, order_.begin() + mid, order_.begin() + task.end,
          [&](std::uint32_t a, std::uint32_t b) { return centroid(a)[axis] < centroid(b)[axis]; });
    }
    nodes[index].count = 0;
    // Push the second child first so the first child is built next, right after its parent.
    tasks.push_back({mid, task.end, index, task.depth + 1});
    tasks.push_back({task.begin, mid, -1, task.depth + 1});
  }
  // The 4-wide tree has at most one node per binary interior node (fewer, as each takes up
  // to three): reserving that much touches no memory it does not fill, and no growth copies.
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
