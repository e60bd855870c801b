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
#include "geometry/bvh.h"

#include <algorithm>
#include <cmath>

namespace rt {

namespace {

// The relative cost of one node's box test against one primitive test.
constexpr double kTraversalCost = 1.0;
// Below this depth the split is the SAH's; from here on it is the centroid median, which
// halves the count at every level, so no path exceeds kSahDepth + 32 <= kMaxDepth nodes
// for fewer than 2^32 primitives.
constexpr int kSahDepth = 32;
static_assert(kSahDepth + 32 <= Bvh::kMaxDepth);

// Outward rounding of a double to float, so a float box contains the double box. Values
// beyond the float range saturate to ±inf on the outer side and to ±FLT_MAX on the inner.
float round_down(double x) {
  constexpr double kMax = std::numeric_limits<float>::max();
  if (x > kMax) return std::numeric_limits<float>::max();
  if (x < -kMax) return -std::numeric_limits<float>::infinity();
  float f = static_cast<float>(x);
  if (static_cast<double>(f) > x) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}
float round_up(double x) {
  constexpr double kMax = std::numeric_limits<float>::max();
  if (x < -kMax) return -std::numeric_limits<float>::max();
  if (x > kMax) return std::numeric_limits<float>::infinity();
  float f = static_cast<float>(x);
  if (static_cast<double>(f) < x) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

void set_bounds(BvhNode& node, const Aabb& box) {
  for (int a = 0; a < 3; ++a) {
    node.lo[a] = round_down(box.lo[a]);
    node.hi[a] = round_up(box.hi[a]);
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

Aabb node_box(const BvhNode& node) {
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

Bvh::Bvh(std::span<const Aabb> prim_bounds) {
  const std::size_t n = prim_bounds.size();
  if (n == 0) return;
  assert(n < (std::size_t{1} << 32));
  order_.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    assert(prim_bounds[i].is_finite() && "unbounded primitives must be kept outside the BVH");
    order_[i] = i;
  }
  // A binary tree with leaves of >= 1 primitive has at most 2N - 1 nodes.
  nodes_.reserve(2 * n - 1);

  const auto centroid = [&](std::uint32_t prim) { return prim_bounds[prim].centre(); };
  std::vector<BuildTask> tasks{{0, static_cast<std::uint32_t>(n), -1, 1}};
  while (!tasks.empty()) {
    const BuildTask task = tasks.back();
    tasks.pop_back();
    const std::uint32_t index = static_cast<std::uint32_t>(nodes_.size());
    nodes_.push_back({});
    if (task.parent_to_patch >= 0) nodes_[task.parent_to_patch].offset = index;

    // The node's box, and the box of its primitives' centroids.
    Aabb box, centroids;
    for (std::uint32_t i = task.begin; i < task.end; ++i) {
      grow(box, prim_bounds[order_[i]]);
      grow(centroids, centroid(order_[i]));
    }
    set_bounds(nodes_[index], box);
    const std::uint32_t count = task.end - task.begin;
    const auto make_leaf = [&] {
      nodes_[index].offset = task.begin;
      nodes_[index].count = static_cast<std::uint16_t>(count);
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
    if (extent > 0.0 && task.depth < kSahDepth) {
      // Bin b holds centroids in [c_lo + b·w, c_lo + (b+1)·w), w = extent / kBins.
      const double scale = kBins / extent;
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
    nodes_[index].count = 0;
    nodes_[index].axis = static_cast<std::uint16_t>(axis);
    // Push the second child first so the first child is built next, right after its parent.
    tasks.push_back({mid, task.end, index, task.depth + 1});
    tasks.push_back({task.begin, mid, -1, task.depth + 1});
  }
  make_pairs();
}

void Bvh::make_pairs() {
  // Interior nodes are numbered in their depth-first order; pair_of[i] is node i's number.
  std::vector<std::uint32_t> pair_of(nodes_.size(), 0);
  std::uint32_t interior = 0;
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    if (!nodes_[i].is_leaf()) pair_of[i] = interior++;
  }
  const auto reference = [&](std::uint32_t i, std::uint32_t& ref, std::uint32_t& count) {
    const BvhNode& node = nodes_[i];
    ref = node.is_leaf() ? node.offset : pair_of[i];
    count = node.count;
  };
  pairs_.assign(interior, BvhPairNode{});
  for (std::uint32_t i = 0; i < nodes_.size(); ++i) {
    if (nodes_[i].is_leaf()) continue;
    BvhPairNode& pair = pairs_[pair_of[i]];
    const std::uint32_t children[2] = {i + 1, nodes_[i].offset};
    for (int c = 0; c < 2; ++c) {
      const BvhNode& child = nodes_[children[c]];
      for (int a = 0; a < 3; ++a) {
        pair.plane[a][0][c] = child.lo[a];
        pair.plane[a][1][c] = child.hi[a];
      }
      reference(children[c], pair.ref[c], pair.count[c]);
    }
  }
  if (!nodes_.empty()) reference(0, root_ref_, root_count_);
}

void Bvh::refit(std::span<const Aabb> prim_bounds) {
  assert(prim_bounds.size() == order_.size());
  // Children always come after their parent, so a backward sweep sees children first.
  for (std::size_t i = nodes_.size(); i-- > 0;) {
    BvhNode& node = nodes_[i];
    Aabb box;
    if (node.is_leaf()) {
      for (std::uint32_t k = 0; k < node.count; ++k) {
        const Aabb& prim = prim_bounds[order_[node.offset + k]];
        assert(prim.is_finite() && "unbounded primitives must be kept outside the BVH");
        grow(box, prim);
      }
    } else {
      box = node_box(nodes_[i + 1]);
      grow(box, node_box(nodes_[node.offset]));
    }
    set_bounds(node, box);
  }
  make_pairs();
}

void Bvh::use_slot_order() {
  for (std::uint32_t i = 0; i < order_.size(); ++i) order_[i] = i;
  identity_order_ = true;
}

Aabb Bvh::bounds() const { return nodes_.empty() ? Aabb{} : node_box(nodes_[0]); }

int Bvh::depth() const {
  if (nodes_.empty()) return 0;
  // Depth-first layout: walk it with an explicit stack of (node, depth).
  int deepest = 0;
  std::vector<std::pair<std::uint32_t, int>> stack{{0u, 1}};
  while (!stack.empty()) {
    const auto [i, d] = stack.back();
    stack.pop_back();
    deepest = std::max(deepest, d);
    if (!nodes_[i].is_leaf()) {
      stack.push_back({i + 1, d + 1});
      stack.push_back({nodes_[i].offset, d + 1});
    }
  }
  return deepest;
}

}  // namespace rt
