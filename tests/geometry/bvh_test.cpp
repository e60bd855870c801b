// Tests of src/geometry/bvh.cpp: on seeded random triangle soups the BVH's closest hit is
// the brute-force loop's (same primitive, same t), any-hit agrees with closest-hit,
// refitting after moving primitives answers as a rebuild does, and the flat layout keeps
// its invariants.
#include "geometry/bvh.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string_view>
#include <vector>

#include "geometry/mesh.h"
#include "harness/test.h"

namespace {

using rt::Aabb;
using rt::Bvh;
using rt::Interval;
using rt::Point3;
using rt::Ray;
using rt::Vec3;

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Soup {
  std::vector<std::array<Point3, 3>> tris;
  std::vector<Aabb> boxes() const {
    std::vector<Aabb> out;
    for (const auto& t : tris) {
      Aabb b = Aabb::of_points(t[0], t[1]);
      b.expand(t[2]);
      out.push_back(b);
    }
    return out;
  }
};

// n triangles of size about `size`, centred uniformly in the cube [-1, 1]^3.
Soup random_soup(std::mt19937& rng, int n, double size) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Soup s;
  for (int i = 0; i < n; ++i) {
    const Point3 c{u(rng), u(rng), u(rng)};
    s.tris.push_back({c + size * Vec3{u(rng), u(rng), u(rng)},
                      c + size * Vec3{u(rng), u(rng), u(rng)},
                      c + size * Vec3{u(rng), u(rng), u(rng)}});
  }
  return s;
}

Ray random_ray(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  std::normal_distribution<double> g;
  Vec3 d{g(rng), g(rng), g(rng)};
  // Some rays along an axis, so zero direction components (inf in 1/V) are exercised.
  if (rng() % 8 == 0) {
    d = {0, 0, 0};
    d[static_cast<int>(rng() % 3)] = (rng() % 2) ? 1.0 : -1.0;
  }
  return {{u(rng), u(rng), u(rng)}, d};
}

struct Closest {
  bool hit = false;
  std::uint32_t prim = 0;
  double t = 0.0;
  bool operator==(const Closest&) const = default;
};

// The closest hit, ties to the lower index — the rule every query below follows, so that
// the answer does not depend on the visiting order.
struct ClosestFinder {
  const Soup& soup;
  const rt::WatertightRay wray;
  Closest best;
  bool operator()(std::uint32_t i, const Ray&, Interval& range) {
    const auto& t = soup.tris[i];
    const auto h = rt::intersect_watertight(wray, t[0], t[1], t[2], range);
    if (!h) return false;
    if (best.hit && h->t == range.max && i > best.prim) return false;
    best = {true, i, h->t};
    range.max = h->t;
    return true;
  }
};

Closest brute_force(const Soup& soup, const Ray& ray, Interval range) {
  ClosestFinder f{soup, rt::WatertightRay(ray), {}};
  for (std::uint32_t i = 0; i < soup.tris.size(); ++i) f(i, ray, range);
  return f.best;
}

Closest with_bvh(const Bvh& bvh, const Soup& soup, const Ray& ray, Interval range,
                 rt::BvhStats* stats = nullptr) {
  ClosestFinder f{soup, rt::WatertightRay(ray), {}};
  const bool any = bvh.intersect(ray, range, f, stats);
  if (any != f.best.hit) return {true, 0xdeadbeef, -1.0};  // a contradiction: fails below
  return f.best;
}

bool any_hit(const Bvh& bvh, const Soup& soup, const Ray& ray, Interval range) {
  const rt::WatertightRay wray(ray);
  return bvh.occluded(ray, range, [&](std::uint32_t i, const Ray&, Interval& r) {
    const auto& t = soup.tris[i];
    return rt::intersect_watertight(wray, t[0], t[1], t[2], r).has_value();
  });
}

// The invariants of the layout (bvh.h): from the root every primitive is reached exactly
// once, inside the box of every child on its way down (boxes dequantised with
// BvhNode::plane, the traversal's own expression; a child's box need not lie inside its
// parent's, each is quantised on its own node's grid, but all must contain the primitive); leaves
// hold 1..kMaxLeafSize primitives; interior children come after their parents; empty slots come
// last.
void check_structure(const Bvh& bvh, const std::vector<Aabb>& boxes) {
  const auto& nodes = bvh.nodes();
  REQUIRE(!nodes.empty());
  const auto inside = [](const Aabb& inner, const Aabb& outer) {
    for (int a = 0; a < 3; ++a) {
      if (inner.lo[a] < outer.lo[a] || inner.hi[a] > outer.hi[a]) return false;
    }
    return true;
  };
  std::vector<int> reached(boxes.size(), 0);
  std::vector<int> node_seen(nodes.size(), 0);
  int bad = 0;
  struct Step {
    std::uint32_t node;
    Aabb box;  // the intersection of the boxes on the path to this node
  };
  const auto intersection = [](const Aabb& a, const Aabb& b) {
    return Aabb{rt::max(a.lo, b.lo), rt::min(a.hi, b.hi)};
  };
  std::vector<Step> todo{{0u, Aabb::infinite()}};
  while (!todo.empty()) {
    const Step step = todo.back();
    todo.pop_back();
    ++node_seen[step.node];
    const rt::BvhNode& node = nodes[step.node];
    bool empty_seen = false;
    for (int c = 0; c < Bvh::kWidth; ++c) {
      const std::uint32_t ref = node.child[c];
      const bool occupied = (node.occupied >> c) & 1u;
      if (occupied != (ref != rt::BvhRef::kEmpty)) ++bad;
      if (ref == rt::BvhRef::kEmpty) {
        empty_seen = true;
        continue;
      }
      if (empty_seen) ++bad;  // a child after an empty slot
      const Aabb child = intersection(node.child_box(c), step.box);
      if (rt::BvhRef::is_leaf(ref)) {
        const std::uint32_t count = rt::BvhRef::count(ref);
        if (count < 1 || count > static_cast<std::uint32_t>(Bvh::kMaxLeafSize)) ++bad;
        for (std::uint32_t k = 0; k < count; ++k) {
          const std::uint32_t prim = bvh.order()[rt::BvhRef::offset(ref) + k];
          ++reached[prim];
          if (!inside(boxes[prim], child)) ++bad;
        }
      } else {
        if (ref <= step.node || ref >= nodes.size()) {
          ++bad;
          continue;
        }
        todo.push_back({ref, child});
      }
    }
  }
  CHECK_EQ(bad, 0);
  CHECK(std::all_of(reached.begin(), reached.end(), [](int c) { return c == 1; }));
  CHECK(std::all_of(node_seen.begin(), node_seen.end(), [](int c) { return c == 1; }));
  CHECK(bvh.depth() <= Bvh::kMaxDepth);
}

TEST(Bvh, NodeIsFourAlignedCacheLines) {
  CHECK_EQ(sizeof(rt::BvhNode), std::size_t{256});
  CHECK_EQ(alignof(rt::BvhNode), std::size_t{64});
}

// The path the process chose is the one it says: the baseline under RAYTERM_LANES=base (the
// geometry_base_lanes run of this suite), otherwise AVX2's exactly when the CPU has it, so
// neither run can pass while the other path is the one that ran.
TEST(Bvh, LanePathIsTheOneChosen) {
  const char* lanes = std::getenv("RAYTERM_LANES");
  if (lanes != nullptr && std::string_view(lanes) == "base") {
    CHECK(!rt::bvh_detail::wide_lanes());
    return;
  }
#if RAYTERM_WIDE_LANES
  __builtin_cpu_init();
  CHECK(rt::bvh_detail::wide_lanes() == (__builtin_cpu_supports("avx2") != 0));
#else
  CHECK(!rt::bvh_detail::wide_lanes());
#endif
}

// The two node tests (bvh.h, BaseLanes and WideLanes) give every node the same mask and
// the same entry floats, bit for bit: on random soups and on far, flat and huge boxes, for
// random rays, rays along axes (infinite 1/V), tiny and huge components (infinite pads),
// a NaN component, origins no float represents, and t ranges cut short. Without AVX2 on
// this CPU only the baseline runs, and the test says so.
TEST(Bvh, BaseAndWideNodeTestsAgreeBitForBit) {
  const bool was = rt::bvh_detail::use_wide_lanes(true);
  const bool wide = rt::bvh_detail::wide_lanes();
  rt::bvh_detail::use_wide_lanes(was);
  if (!wide) {
    std::printf("  no AVX2 here: only the baseline node test runs\n");
    return;
  }
#if RAYTERM_WIDE_LANES
  std::mt19937 rng(88);
  std::vector<Aabb> far_boxes;
  for (int i = 0; i < 40; ++i) {
    const double x = 1e29 + i * 1e23;
    far_boxes.push_back({{x, -1e-30, 5.0}, {x + 1e22, 1e-30, 5.0}});
  }
  const std::vector<Bvh> trees{Bvh(random_soup(rng, 3000, 0.05).boxes()),
                               Bvh(random_soup(rng, 200, 0.8).boxes()), Bvh(far_boxes)};
  std::normal_distribution<double> g;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double odd[] = {0.0, -0.0, 1e-40, -1e-40, 1e46, 1.7014118346046923e38, nan};
  long nodes = 0, differ = 0;
  for (int r = 0; r < 3000; ++r) {
    Ray ray = random_ray(rng);
    if (r % 5 == 1) ray.direction.y = odd[rng() % std::size(odd)];
    if (r % 7 == 2) ray.origin = {1e29 + 1e13 * g(rng), 1e-9 * g(rng), 5.0 + 1e-9 * g(rng)};
    const rt::bvh_detail::BoxRay box_ray(ray);
    const float t_min = r % 3 == 0 ? 0.0f : static_cast<float>(std::fabs(g(rng)));
    const float t_max = r % 4 == 0 ? std::numeric_limits<float>::infinity() : t_min + 1.0f;
    for (const Bvh& bvh : trees) {
      for (const rt::BvhNode& node : bvh.nodes()) {
        float base_t[Bvh::kWidth], wide_t[Bvh::kWidth];
        const unsigned base = rt::bvh_detail::BaseLanes::hits(box_ray, node, t_min, t_max, base_t);
        const unsigned wide = rt::bvh_detail::WideLanes::hits(box_ray, node, t_min, t_max, wide_t);
        ++nodes;
        if (base != wide || std::memcmp(base_t, wide_t, sizeof base_t) != 0) ++differ;
      }
    }
  }
  std::printf("  %ld node tests, %ld differ between the two paths\n", nodes, differ);
  CHECK(nodes > 100000);
  CHECK_EQ(differ, 0);
#endif
}

// A child box is its contents' exact union rounded outward to float: never smaller, and
// larger by at most one float step per side.
TEST(Bvh, ChildBoxesAreTheirContentsRoundedOutward) {
  std::mt19937 rng(77);
  const Soup soup = random_soup(rng, 3000, 0.05);
  const std::vector<Aabb> boxes = soup.boxes();
  const Bvh bvh(boxes);
  check_structure(bvh, boxes);
  int leaves = 0, loose = 0;
  for (const rt::BvhNode& node : bvh.nodes()) {
    for (int c = 0; c < Bvh::kWidth; ++c) {
      const std::uint32_t ref = node.child[c];
      if (ref == rt::BvhRef::kEmpty || !rt::BvhRef::is_leaf(ref)) continue;
      Aabb exact;
      for (std::uint32_t k = 0; k < rt::BvhRef::count(ref); ++k)
        exact.expand(boxes[bvh.order()[rt::BvhRef::offset(ref) + k]]);
      const Aabb f = node.child_box(c);
      ++leaves;
      for (int a = 0; a < 3; ++a) {
        const float lo = static_cast<float>(f.lo[a]), hi = static_cast<float>(f.hi[a]);
        if (!(f.lo[a] <= exact.lo[a] && std::nextafter(lo, 1e30f) > exact.lo[a])) ++loose;
        if (!(f.hi[a] >= exact.hi[a] && std::nextafter(hi, -1e30f) < exact.hi[a])) ++loose;
      }
    }
  }
  CHECK(leaves > 500);
  CHECK_EQ(loose, 0);
}

// Boxes far from the origin and boxes of no extent on an axis keep their primitives.
TEST(Bvh, FarAndFlatBoxesAreStillContained) {
  std::vector<Aabb> boxes;
  for (int i = 0; i < 40; ++i) {
    const double x = 1e29 + i * 1e23;
    boxes.push_back({{x, -1e-30, 5.0}, {x + 1e22, 1e-30, 5.0}});  // flat in z
  }
  boxes.push_back({{-Bvh::kMaxCoordinate, 0, 0}, {-Bvh::kMaxCoordinate, 0, 0}});  // a point
  const Bvh bvh(boxes);
  check_structure(bvh, boxes);
  CHECK(Bvh::accepts(boxes.back()));
  CHECK(!Bvh::accepts({{0, 0, 0}, {2e30, 1, 1}}));
  CHECK(!Bvh::accepts(Aabb::infinite()));
  CHECK(!Bvh::accepts(Aabb{}));
}

TEST(Bvh, ClosestHitEqualsBruteForceOnRandomSoups) {
  std::mt19937 rng(1234);
  int rays = 0, mismatches = 0, hits = 0;
  for (int n : {1, 2, 3, 5, 17, 100, 1000, 5000}) {
    for (double size : {0.02, 0.2, 1.0}) {
      const Soup soup = random_soup(rng, n, size);
      const std::vector<Aabb> boxes = soup.boxes();
      const Bvh bvh(boxes);
      check_structure(bvh, boxes);
      for (int r = 0; r < 400; ++r) {
        const Ray ray = random_ray(rng);
        const Interval range{0.0, (r % 4 == 0) ? 0.5 : kInf};
        const Closest expected = brute_force(soup, ray, range);
        const Closest got = with_bvh(bvh, soup, ray, range);
        ++rays;
        hits += expected.hit;
        if (!(got == expected)) ++mismatches;
      }
    }
  }
  std::printf("  %d rays, %d hits, %d mismatches against brute force\n", rays, hits, mismatches);
  CHECK_EQ(mismatches, 0);
  CHECK(hits > 1000);  // the comparison must be about hits, not only misses
}

TEST(Bvh, AnyHitAgreesWithClosestHit) {
  std::mt19937 rng(99);
  int disagreements = 0, occluded = 0, rays = 0;
  for (int n : {1, 10, 300, 3000}) {
    const Soup soup = random_soup(rng, n, 0.1);
    const Bvh bvh(soup.boxes());
    std::uniform_real_distribution<double> len(0.0, 3.0);
    for (int r = 0; r < 1000; ++r) {
      const Ray ray = random_ray(rng);
      const Interval range{0.0, len(rng)};  // a shadow ray to a light at distance len
      const bool closest = with_bvh(bvh, soup, ray, range).hit;
      const bool any = any_hit(bvh, soup, ray, range);
      ++rays;
      occluded += any;
      if (closest != any) ++disagreements;
    }
  }
  std::printf("  %d shadow rays, %d occluded, %d disagreements\n", rays, occluded, disagreements);
  CHECK_EQ(disagreements, 0);
  CHECK(occluded > 0);
}

TEST(Bvh, RefitAfterMovingPrimitivesEqualsRebuild) {
  std::mt19937 rng(4321);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  int mismatches = 0, rays = 0;
  for (int n : {4, 64, 2000}) {
    Soup soup = random_soup(rng, n, 0.1);
    Bvh refitted(soup.boxes());
    // Move every other triangle by a random offset, some far across the scene.
    for (std::size_t i = 0; i < soup.tris.size(); i += 2) {
      const Vec3 delta{u(rng), u(rng), u(rng)};
      for (Point3& p : soup.tris[i]) p += (i % 6 == 0 ? 3.0 : 1.0) * delta;
    }
    const std::vector<Aabb> boxes = soup.boxes();
    refitted.refit(boxes);
    check_structure(refitted, boxes);
    const Bvh rebuilt(boxes);
    for (int r = 0; r < 1000; ++r) {
      const Ray ray = random_ray(rng);
      const Closest a = with_bvh(refitted, soup, ray, Interval::positive());
      const Closest b = with_bvh(rebuilt, soup, ray, Interval::positive());
      const Closest c = brute_force(soup, ray, Interval::positive());
      ++rays;
      if (!(a == b) || !(a == c)) ++mismatches;
    }
  }
  CHECK_EQ(mismatches, 0);
  CHECK(rays == 3000);
}

TEST(Bvh, CoincidentBoxesStillBuildAShallowTree) {
  // Every centroid equal: no SAH plane separates them, so the build splits by count.
  std::vector<Aabb> boxes(10000, Aabb{{0, 0, 0}, {1, 1, 1}});
  const Bvh bvh(boxes);
  check_structure(bvh, boxes);
  CHECK(bvh.depth() <= 16);
  int count = 0;
  Interval range = Interval::positive();
  bvh.intersect({{0.5, 0.5, -1}, {0, 0, 1}}, range, [&](std::uint32_t, const Ray&, Interval&) {
    ++count;
    return false;
  });
  CHECK_EQ(count, 10000);  // a ray through the common box meets every primitive
}

TEST(Bvh, CentroidsASubnormalDistanceApartBuildAsCoincident) {
  // The spread 3e-310 makes kBins / spread overflow to infinity; binning with it would turn
  // the lowest centroid's 0 · inf into a NaN bin (undefined behaviour when made an int,
  // found by fuzz_obj). The build must treat such centroids as coincident.
  std::vector<Aabb> boxes;
  for (int i = 0; i < 40; ++i) {
    const double x = (i % 2) * 3e-310;
    boxes.push_back(Aabb{{x, 0, 0}, {x, 1, 1}});
  }
  const Bvh bvh(boxes);
  check_structure(bvh, boxes);
  int count = 0;
  Interval range = Interval::positive();
  bvh.intersect({{-1, 0.5, 0.5}, {1, 0, 0}}, range, [&](std::uint32_t, const Ray&, Interval&) {
    ++count;
    return false;
  });
  CHECK_EQ(count, 40);  // the ray along x crosses every (flat) box
}

TEST(Bvh, CountsNodesVisitedAndSkipsWhatTheRayMisses) {
  std::mt19937 rng(8);
  const Soup soup = random_soup(rng, 4000, 0.02);
  const Bvh bvh(soup.boxes());
  rt::BvhStats stats;
  // A ray that misses the root box visits one node and tests nothing.
  with_bvh(bvh, soup, {{5, 5, 5}, {1, 0, 0}}, Interval::positive(), &stats);
  CHECK_EQ(stats.nodes_visited, std::uint64_t{1});
  CHECK_EQ(stats.primitives_tested, std::uint64_t{0});
  // Rays through the soup test a small fraction of the primitives.
  stats = {};
  for (int r = 0; r < 1000; ++r) with_bvh(bvh, soup, random_ray(rng), Interval::positive(), &stats);
  std::printf("  4000 triangles: %.1f nodes and %.1f triangles per ray\n",
              stats.nodes_visited / 1000.0, stats.primitives_tested / 1000.0);
  CHECK(stats.primitives_tested < 1000u * 400u);
  CHECK(stats.nodes_visited > 1000u);
}

// The slab test runs in float with the ray's origin rounded (bvh.h): it must still enter
// every box that the double-precision test enters. Rays start at points that are not
// floats, far from the origin, and aim exactly at box corners (grazing two faces at once),
// or run inside a box's face plane parallel to an axis.
TEST(Bvh, FloatSlabTestEntersEveryBoxTheDoubleTestEnters) {
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Vec3 far{1000.3, -2000.7, 517.1};
  std::vector<Aabb> boxes;
  for (int i = 0; i < 2000; ++i) {
    const Point3 c = far + Vec3{u(rng), u(rng), u(rng)};
    const Vec3 half{0.01 + 0.02 * std::fabs(u(rng)), 0.01, 0.03 * std::fabs(u(rng))};
    boxes.push_back({c - half, c + half});
  }
  const Bvh bvh(boxes);
  int rays = 0, missed = 0, entered = 0;
  for (int r = 0; r < 4000; ++r) {
    const Aabb& target = boxes[rng() % boxes.size()];
    Ray ray;
    if (r % 4 == 3) {
      // Inside the box's lo-x face plane, parallel to y.
      ray.origin = {target.lo.x, far.y - 3.0 + 1e-9 * u(rng), target.centre().z};
      ray.direction = {0, 1, 0};
    } else {
      ray.origin = far + Vec3{5 * u(rng), 5 * u(rng), 5 * u(rng)} + Vec3{1e-9, 1e-10, 1e-11};
      const Point3 corner{(r & 1) ? target.hi.x : target.lo.x, (r & 2) ? target.hi.y : target.lo.y,
                          target.lo.z};
      ray.direction = corner - ray.origin;
    }
    std::vector<char> visited(boxes.size(), 0);
    Interval range = Interval::positive();
    bvh.intersect(ray, range, [&](std::uint32_t i, const Ray&, Interval&) {
      visited[i] = 1;
      return false;
    });
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      if (!boxes[i].hit(ray, Interval::positive())) continue;
      ++entered;
      if (!visited[i]) ++missed;
    }
    ++rays;
  }
  std::printf("  %d rays, %d boxes entered in double, %d of them missed in float\n", rays, entered,
              missed);
  CHECK(entered >= rays);  // every ray meets at least its target
  CHECK_EQ(missed, 0);
}

// Rays that touch a box only along an edge, entering and leaving at the same t. The box
// [0, 255]^3 is stored exactly (its corners are floats), so only the slab test's widening
// (bvh.h, BoxRay) keeps these rays in: from far off, the float differences and products
// round by far more than the double test does.
TEST(Bvh, RaysGrazingAnEdgeOfAStoredPlaneStillEnter) {
  const std::vector<Aabb> boxes{{{0, 0, 0}, {255, 255, 255}}};
  const Bvh bvh(boxes);
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int rays = 0, missed = 0;
  for (int r = 0; r < 20000; ++r) {
    // From (255 + a, y, k·a) along (-1, 0, -k): through the edge x = 255, z = 0 at t = a.
    const double a = 10.0 + 5000.0 * u(rng), k = 0.2 + 3.0 * u(rng), y = 10.0 + 200.0 * u(rng);
    const Ray ray{{255.0 + a, y, k * a}, {-1.0, 0.0, -k}};
    if (!boxes[0].hit(ray, Interval::positive())) continue;  // the double test enters it
    ++rays;
    bool entered = false;
    Interval range = Interval::positive();
    bvh.intersect(ray, range, [&](std::uint32_t, const Ray&, Interval&) {
      entered = true;
      return false;
    });
    missed += !entered;
  }
  CHECK(rays > 15000);
  CHECK_EQ(missed, 0);
}

TEST(Bvh, EmptyTreeHitsNothing) {
  const Bvh bvh(std::vector<Aabb>{});
  CHECK(bvh.empty());
  CHECK(bvh.bounds().empty());
  Interval range = Interval::positive();
  CHECK(!bvh.intersect({{0, 0, 0}, {1, 0, 0}}, range,
                       [](std::uint32_t, const Ray&, Interval&) { return true; }));
  CHECK(!bvh.occluded({{0, 0, 0}, {1, 0, 0}}, range,
                      [](std::uint32_t, const Ray&, Interval&) { return true; }));
}

TEST(Bvh, BoundsAreConservativeFloats) {
  // A box whose corners are not floats: the node must still contain it.
  const std::vector<Aabb> boxes{{{0.1, 0.2, 0.3}, {0.4, 0.5, 0.6}},
                                {{1e-30, -1e29, 3.0}, {2e-30, 1e29, 3.0000000001}}};
  const Bvh bvh(boxes);
  check_structure(bvh, boxes);
  const Aabb root = bvh.bounds();
  CHECK(root.lo.x <= 0.1 && root.hi.z >= 3.0000000001);
  CHECK(root.lo.y <= -1e29 && root.hi.y >= 1e29);
}

}  // namespace

namespace {

// next_up / next_down, which round t_range outward to float, agree with std::nextafter.
TEST(Bvh, NextFloatAgreesWithNextafter) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const float values[] = {0.0f, -0.0f, 1.0f, -1.0f, 1e-45f, -1e-45f, 3.4e38f, -3.4e38f,
                          std::numeric_limits<float>::max(), -std::numeric_limits<float>::max(),
                          1.17549435e-38f, 0.1f, -7.5f, kInf, -kInf};
  int wrong = 0;
  for (const float f : values) {
    if (rt::bvh_detail::next_up(f) != std::nextafter(f, kInf)) ++wrong;
    if (rt::bvh_detail::next_down(f) != std::nextafter(f, -kInf)) ++wrong;
  }
  CHECK_EQ(wrong, 0);
  CHECK(std::isnan(rt::bvh_detail::next_up(std::nanf(""))));
}

// float_below / float_above, the one outward rounding of node boxes and of t_range: the
// nearest floats on either side, exact floats kept, FLT_MAX inside and inf outside beyond
// the float range.
TEST(Bvh, OutwardFloatRounding) {
  using rt::bvh_detail::float_above;
  using rt::bvh_detail::float_below;
  constexpr float kInf = std::numeric_limits<float>::infinity();
  constexpr float kMax = std::numeric_limits<float>::max();
  CHECK_EQ(float_below(0.5), 0.5f);
  CHECK_EQ(float_above(0.5), 0.5f);
  // 0.1 is not a float: 0.1f = 0.100000001490116..., above 0.1.
  CHECK_EQ(float_above(0.1), 0.1f);
  CHECK_EQ(float_below(0.1), std::nextafter(0.1f, 0.0f));
  CHECK_EQ(float_below(-0.1), -0.1f);
  CHECK_EQ(float_above(1e-300), 1e-45f);  // the smallest subnormal float
  CHECK_EQ(float_below(1e-300), 0.0f);
  CHECK_EQ(float_below(1e300), kMax);
  CHECK_EQ(float_above(1e300), kInf);
  CHECK_EQ(float_below(-1e300), -kInf);
  CHECK_EQ(float_above(-1e300), -kMax);
  CHECK_EQ(float_below(std::numeric_limits<double>::infinity()), kInf);
  CHECK(std::isnan(float_below(std::nan(""))) && std::isnan(float_above(std::nan(""))));
}

}  // namespace

namespace {

// Directions whose 1/V is finite but not a normal float (tiny or huge components), and
// entries beyond the float range: the double test enters these boxes, so must the BVH
// (found by review: the float test used to reject them).
TEST(Bvh, DirectionsAndDistancesBeyondFloatStillEnter) {
  struct Case {
    Aabb box;
    Ray ray;
  };
  const std::vector<Case> cases{
      // V_y = 1e-40: 1/V_y = 1e40 overflows float; the box starts at y = 0.5 > O_y.
      {{{1, 0.5e-40, -1}, {2, 3e-40, 1}}, {{0, 0, 0}, {1, 1e-40, 0}}},
      // |V| = 1e46: 1/V rounds to 0 in float (boxes stay inside ±kMaxCoordinate).
      {{{1, -1, -1}, {3, 1, 1}}, {{0, 0, 0}, {1e46, 0, 0}}},
      // |V| = 2^127: 1/V is subnormal in float.
      {{{1, -1, -1}, {4, 1, 1}}, {{0, 0, 0}, {1.7014118346046923e38, 0, 0}}},
  };
  int missed = 0;
  for (const Case& c : cases) {
    REQUIRE(c.box.hit(c.ray, Interval::positive()));
    const Bvh bvh(std::vector<Aabb>{c.box});
    bool entered = false;
    Interval range = Interval::positive();
    bvh.intersect(c.ray, range, [&](std::uint32_t, const Ray&, Interval&) {
      entered = true;
      return false;
    });
    missed += !entered;
  }
  CHECK_EQ(missed, 0);

  // A far leaf waits with an entry beyond FLT_MAX (+inf as a float) while a nearer hit is
  // found at a t beyond that entry but finite: the far leaf must still be tested. Four
  // boxes near x = 1e29 and four near 2e29 (more than a leaf holds, so two leaves);
  // V_x = 1e-10 puts the entries at 1e39 and 2e39, both beyond float; the near boxes
  // report a hit at 3e39.
  std::vector<Aabb> eight;
  for (int i = 0; i < 4; ++i) eight.push_back({{1e29, -1.0 - i, -1}, {1.5e29, 1.0 + i, 1}});
  for (int i = 0; i < 4; ++i) eight.push_back({{2e29, -1.0 - i, -1}, {2.5e29, 1.0 + i, 1}});
  const Bvh bvh(eight);
  const Ray slow{{0, 0, 0}, {1e-10, 0, 0}};
  bool far_tested = false;
  Interval range = Interval::positive();
  bvh.intersect(slow, range, [&](std::uint32_t i, const Ray&, Interval& r) {
    if (i >= 4) {
      far_tested = true;
      return false;
    }
    r.max = 3e39;
    return true;
  });
  CHECK(far_tested);
}

}  // namespace

// ---- The build on several threads ---------------------------------------------------------

namespace {

// Whether two trees are the same bit for bit: every node's bytes and the slot order.
bool same_tree(const Bvh& a, const Bvh& b) {
  if (a.nodes().size() != b.nodes().size() || a.order() != b.order()) return false;
  return std::memcmp(a.nodes().data(), b.nodes().data(), a.nodes().size() * sizeof(rt::BvhNode)) ==
         0;
}

// Builds over `boxes` on 1, 2, 3 and 4 threads, checks each tree's structure and that all
// are the same tree.
void check_same_on_every_thread_count(const std::vector<Aabb>& boxes) {
  const Bvh one(boxes, 1);
  check_structure(one, boxes);
  for (int threads = 2; threads <= 4; ++threads) {
    const Bvh many(boxes, threads);
    CHECK(same_tree(one, many));
  }
}

}  // namespace

TEST(Bvh, ThreadsBuildTheSameTreeOnARandomSoup) {
  // Enough primitives that both halves of the root, and of its children, go to threads.
  std::mt19937 rng(13);
  check_same_on_every_thread_count(random_soup(rng, 300000, 0.01).boxes());
}

TEST(Bvh, ThreadsBuildTheSameTreeOnIdenticalBoxes) {
  // No SAH plane: every split is the median by count, on threads as well.
  const std::vector<Aabb> boxes(150000, Aabb{{-1, 2, 3}, {4, 5, 6}});
  check_same_on_every_thread_count(boxes);
  const Bvh bvh(boxes, 2);
  CHECK(bvh.depth() <= 20);
}

TEST(Bvh, ThreadsBuildTheSameTreeOnSubnormalSpreads) {
  // Half the centroids a subnormal step apart along x, half spread along y: the first
  // splits are SAH splits, the subnormal runs below them split by count.
  std::vector<Aabb> boxes;
  for (int i = 0; i < 200000; ++i) {
    const double x = (i % 3) * 4e-320;
    const double y = i < 100000 ? 0.0 : 1.0 + (i % 7);
    boxes.push_back(Aabb{{x, y, 0}, {x, y + 0.5, 1}});
  }
  check_same_on_every_thread_count(boxes);
}

TEST(Bvh, OneAndTwoPrimitives) {
  const std::vector<Aabb> one{Aabb{{0, 0, 0}, {1, 1, 1}}};
  const Bvh a(one, 4);
  check_structure(a, one);
  CHECK_EQ(a.nodes().size(), std::size_t{1});
  CHECK_EQ(a.nodes()[0].child[0], rt::BvhRef::leaf(0, 1));
  CHECK_EQ(a.nodes()[0].occupied, 1u);
  // Two equal boxes: the centroids coincide, so they stay one leaf of two.
  const std::vector<Aabb> two{Aabb{{0, 0, 0}, {1, 1, 1}}, Aabb{{0, 0, 0}, {1, 1, 1}}};
  const Bvh b(two, 4);
  check_structure(b, two);
  CHECK_EQ(b.nodes()[0].child[0], rt::BvhRef::leaf(0, 2));
  // Two unit boxes 10 apart: splitting costs 2 + (6·1 + 6·1) / 46 > 2 tests (the union is
  // 11 x 1 x 1, area 46), so they too stay one leaf.
  const std::vector<Aabb> apart{Aabb{{0, 0, 0}, {1, 1, 1}}, Aabb{{10, 0, 0}, {11, 1, 1}}};
  const Bvh c(apart, 4);
  check_structure(c, apart);
  CHECK_EQ(c.nodes()[0].child[0], rt::BvhRef::leaf(0, 2));
}
