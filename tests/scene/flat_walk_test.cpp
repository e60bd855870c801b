// Tests of the flat walks (Scene's SharedOrigin and SharedEnd queries, src/scene/scene.cpp) on
// every example scene in scenes/ that has few primitives: on seeded random rays, on rays aimed
// at the corners of every box (where the slab test grazes) and from near and far, the answer
// equals the brute-force loop's (same node, same t bits, same face) and the tree walk's.
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <variant>
#include <vector>

#include "example_scenes.h"
#include "geometry/plane.h"
#include "geometry/sphere.h"
#include "harness/test.h"
#include "scene/parser.h"
#include "scene/scene.h"

namespace {

using rt::Point3;
using rt::Vec3;

std::vector<rt::Scene> flat_example_scenes() {
  std::vector<rt::Scene> scenes;
  for (const std::string& path : rt::test::example_scenes()) {
    auto loaded = rt::load_scene_file(path);
    if (!std::holds_alternative<rt::Scene>(loaded)) continue;
    if (std::get<rt::Scene>(loaded).flat_walk()) scenes.push_back(std::get<rt::Scene>(loaded));
  }
  return scenes;
}

using rt::test::point_near;
using rt::test::scene_box;

// Targets for rays: random points around the scene, and every primitive box's corners and
// centre, nudged by a few ulps-worth either way so that some rays graze the slabs.
std::vector<Point3> targets(const rt::Scene& scene, std::mt19937& rng) {
  const rt::Aabb box = scene_box(scene);
  std::vector<Point3> out;
  for (int k = 0; k < 300; ++k) out.push_back(point_near(box, rng));
  for (const rt::Primitive& p : scene.primitives()) {
    if (!p.has_box) continue;
    out.push_back(p.world_bounds.centre());
    for (int c = 0; c < 8; ++c) {
      const rt::Aabb& b = p.world_bounds;
      const Point3 corner{(c & 1) ? b.hi.x : b.lo.x, (c & 2) ? b.hi.y : b.lo.y,
                          (c & 4) ? b.hi.z : b.lo.z};
      for (double nudge : {-1e-15, 0.0, 1e-15}) out.push_back(corner * (1.0 + nudge));
    }
  }
  return out;
}

bool same_answer(const std::optional<rt::SceneHit>& a, const std::optional<rt::SceneHit>& b) {
  if (a.has_value() != b.has_value()) return false;
  return !a || (a->node == b->node && a->primitive == b->primitive && a->hit.t == b->hit.t &&
                a->hit.face == b->hit.face);
}

constexpr rt::Interval kPositive{1e-9, std::numeric_limits<double>::infinity()};

}  // namespace

TEST(FlatWalk, TheExampleScenesHaveFewPrimitives) {
  // The snowman and most example scenes take the flat walk.
  CHECK(flat_example_scenes().size() >= 5);
}

TEST(FlatWalk, SharedOriginEqualsBruteForceOnEveryFlatExampleScene) {
  std::mt19937 rng(1414);
  for (const rt::Scene& scene : flat_example_scenes()) {
    const rt::Aabb box = scene_box(scene);
    // From the eye, from inside the scene's box and from far away.
    for (const Point3& o : {scene.camera.eye, point_near(box, rng), box.hi + 1e3 * box.extent()}) {
      const rt::SharedOrigin from = scene.shared_origin(o);
      int bad = 0;
      for (const Point3& target : targets(scene, rng)) {
        const rt::Ray ray{o, target - o};
        rt::TraceCounters counters;
        const auto flat = scene.intersect(ray, kPositive, from, ~std::uint64_t{0}, &counters);
        if (!same_answer(flat, scene.intersect_brute_force(ray, kPositive))) ++bad;
        if (!same_answer(flat, scene.intersect(ray, kPositive))) ++bad;
        // Without counters, the same answer.
        if (!same_answer(flat, scene.intersect(ray, kPositive, from, ~std::uint64_t{0}, nullptr)))
          ++bad;
      }
      CHECK_EQ(bad, 0);
    }
  }
}

TEST(FlatWalk, SharedEndEqualsBruteForceOnEveryFlatExampleScene) {
  std::mt19937 rng(1415);
  const rt::Interval range{0.0, std::nextafter(1.0, 0.0)};
  for (const rt::Scene& scene : flat_example_scenes()) {
    const rt::Aabb box = scene_box(scene);
    // Lights above the scene, beside it and far off; and each point light of the scene.
    std::vector<Point3> ends{box.hi + box.extent(), box.lo - 3.0 * box.extent(),
                             box.hi + 1e4 * box.extent()};
    for (const rt::Light& light : scene.lights) {
      if (light.kind == rt::LightKind::Point) ends.push_back(light.position);
    }
    for (const Point3& end : ends) {
      const rt::SharedEnd to = scene.shared_end(end);
      rt::TraceCounters counters;  // one cache for all, as the renderer carries it
      int bad = 0;
      for (const Point3& from : targets(scene, rng)) {
        const rt::Ray shadow{from, end - from};
        const bool flat = scene.occluded(shadow, range, to, &counters);
        if (flat != scene.intersect_brute_force(shadow, range).has_value()) ++bad;
        if (flat != scene.occluded(shadow, range)) ++bad;
        if (flat != scene.occluded(shadow, range, to, nullptr)) ++bad;
      }
      CHECK_EQ(bad, 0);
    }
  }
}

// Two spheres, one between the origin and E; a cone test must keep it and leave out the
// other, whose box the segment passes far from.
TEST(FlatWalk, SharedEndLeavesOutOnlyBoxesTheSegmentMisses) {
  rt::Scene scene;
  for (double x : {0.0, 10.0}) {
    rt::SceneNode node;
    node.name = "s" + std::to_string(static_cast<int>(x));
    node.shape = std::make_shared<rt::Sphere>(Point3{x, 0, 0}, 1.0);
    scene.nodes.push_back(node);
  }
  scene.update();
  const Point3 end{0, 20, 0};
  const rt::SharedEnd to = scene.shared_end(end);
  const rt::Interval range{0.0, std::nextafter(1.0, 0.0)};
  rt::TraceCounters c;
  // From below the first sphere, straight up through it: blocked, one exact test.
  CHECK(scene.occluded({{0, -5, 0}, end - Point3{0, -5, 0}}, range, to, &c));
  CHECK_EQ(c.tests[static_cast<std::size_t>(scene.primitives()[0].kind)], std::uint64_t{1});
  CHECK_EQ(c.shadow_cache.primitive, 0);
  // From beside both, x = -5: the segment to E misses both boxes; no exact test at all.
  rt::TraceCounters d;
  CHECK(!scene.occluded({{-5, 0, 0}, end - Point3{-5, 0, 0}}, range, to, &d));
  CHECK_EQ(d.tests[static_cast<std::size_t>(scene.primitives()[0].kind)], std::uint64_t{0});
  CHECK_EQ(d.box_rejections, std::uint64_t{2});
  // A range beyond the segment falls back to the tree walk, with the same answer.
  CHECK(scene.occluded({{-5, 0, 0}, {1, 0, 0}}, {0.0, 20.0}, to, &d));
}

// A shadow ray whose only candidate after the cones is a plane needs no box test (nor 1/V):
// it answers as the tree walk and the brute-force loop do, blocked or not, and counts the
// same work.
TEST(FlatWalk, SharedEndWithOnlyAnUnboundedCandidate) {
  rt::Scene scene;
  rt::SceneNode ground;
  ground.name = "ground";
  ground.shape = std::make_shared<rt::Plane>(Point3{0, 0, 0}, Vec3{0, 1, 0});
  scene.nodes.push_back(ground);
  rt::SceneNode ball;
  ball.name = "ball";
  ball.shape = std::make_shared<rt::Sphere>(Point3{10, 1, 0}, 1.0);
  scene.nodes.push_back(ball);
  scene.update();
  const Point3 end{0, 20, 0};
  const rt::SharedEnd to = scene.shared_end(end);
  const rt::Interval range{0.0, std::nextafter(1.0, 0.0)};
  const auto plane_tests = [&](const rt::TraceCounters& c) {
    return c.tests[static_cast<std::size_t>(scene.primitives()[0].kind)];
  };
  // From above the ground, straight up: nothing blocks; the plane is tested, the ball is not.
  const rt::Ray up{{0, 0.5, 0}, end - Point3{0, 0.5, 0}};
  rt::TraceCounters c;
  CHECK(!scene.occluded(up, range, to, &c));
  CHECK(!scene.intersect_brute_force(up, range).has_value());
  CHECK_EQ(plane_tests(c), std::uint64_t{1});
  CHECK_EQ(c.box_rejections, std::uint64_t{1});
  CHECK_EQ(c.tests[static_cast<std::size_t>(scene.primitives()[1].kind)], std::uint64_t{0});
  // From below the ground: the plane blocks, at t = 1/21, and becomes the cached blocker.
  const rt::Ray below{{0, -1, 0}, end - Point3{0, -1, 0}};
  rt::TraceCounters d;
  CHECK(scene.occluded(below, range, to, &d));
  CHECK(scene.occluded(below, range));
  CHECK(scene.intersect_brute_force(below, range).has_value());
  CHECK_EQ(plane_tests(d), std::uint64_t{1});
  CHECK_EQ(d.shadow_cache.primitive, 0);
}
