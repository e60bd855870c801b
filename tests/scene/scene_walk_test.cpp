// Tests of the scene walk (src/scene/scene.cpp) on every example scene in scenes/: on seeded
// random rays the closest hit equals the brute-force loop's (same node, same t, same face),
// and the shadow query, with its last-blocker cache carried from ray to ray as the renderer
// carries it along a row, answers as the brute-force loop does.
#include <algorithm>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <variant>
#include <vector>

#include "example_scenes.h"
#include "geometry/sphere.h"
#include "harness/test.h"
#include "scene/parser.h"
#include "scene/scene.h"

namespace {

using rt::Point3;
using rt::Vec3;

using rt::test::example_scenes;
using rt::test::point_near;
using rt::test::scene_box;

bool same_answer(const std::optional<rt::SceneHit>& a, const std::optional<rt::SceneHit>& b) {
  if (a.has_value() != b.has_value()) return false;
  return !a || (a->node == b->node && a->hit.t == b->hit.t && a->hit.face == b->hit.face);
}

constexpr rt::Interval kPositive{1e-9, std::numeric_limits<double>::infinity()};

}  // namespace

TEST(SceneWalk, ClosestHitEqualsBruteForceOnEveryExampleScene) {
  const std::vector<std::string> paths = example_scenes();
  CHECK(paths.size() >= 5);
  std::mt19937 rng(14);
  for (const std::string& path : paths) {
    TEST_CONTEXT("scene " << path);
    auto loaded = rt::load_scene_file(path);
    REQUIRE(std::holds_alternative<rt::Scene>(loaded));
    const rt::Scene& scene = std::get<rt::Scene>(loaded);
    const rt::Aabb box = scene_box(scene);
    int bad = 0;
    for (int k = 0; k < 400; ++k) {
      // Half the rays from near the camera, half from anywhere around the scene.
      const Point3 o = k % 2 == 0 ? scene.camera.eye : point_near(box, rng);
      const rt::Ray ray{o, point_near(box, rng) - o};
      if (!same_answer(scene.intersect(ray, kPositive),
                       scene.intersect_brute_force(ray, kPositive)))
        ++bad;
    }
    CHECK_EQ(bad, 0);
  }
}

TEST(SceneWalk, CachedShadowQueryAgreesWithBruteForceOnEveryExampleScene) {
  std::mt19937 rng(141);
  for (const std::string& path : example_scenes()) {
    TEST_CONTEXT("scene " << path);
    auto loaded = rt::load_scene_file(path);
    REQUIRE(std::holds_alternative<rt::Scene>(loaded));
    const rt::Scene& scene = std::get<rt::Scene>(loaded);
    const rt::Aabb box = scene_box(scene);
    // One light above the scene; shadow rays from the points the camera's rays hit, lifted a
    // little along the normal, toward it (t in [0, 1)), with one cache for all of them.
    const Point3 light = box.hi + box.extent();
    rt::TraceCounters counters;
    int bad = 0;
    for (int k = 0; k < 400; ++k) {
      const rt::Ray primary{scene.camera.eye, point_near(box, rng) - scene.camera.eye};
      const auto hit = scene.intersect(primary, kPositive);
      if (!hit) continue;
      const Point3 from = hit->hit.point + 1e-6 * hit->hit.normal;
      const rt::Ray shadow{from, light - from};
      const rt::Interval range{0.0, std::nextafter(1.0, 0.0)};
      const bool cached = scene.occluded(shadow, range, &counters);
      if (cached != scene.intersect_brute_force(shadow, range).has_value()) ++bad;
      if (cached != scene.occluded(shadow, range)) ++bad;  // and without a cache
    }
    CHECK_EQ(bad, 0);
  }
}

// Three spheres on the x axis; a ray along it from x = -10 meets all three. Blocked by the
// first test of whichever primitive the cache holds, a second query tests only that one.
TEST(SceneWalk, ShadowCacheTriesTheLastBlockerFirst) {
  rt::Scene scene;
  for (double x : {-4.0, 0.0, 4.0}) {
    rt::SceneNode node;
    node.name = "s" + std::to_string(static_cast<int>(x));
    node.shape = std::make_shared<rt::Sphere>(Point3{x, 0, 0}, 1.0);
    scene.nodes.push_back(node);
  }
  scene.update();
  const rt::Ray ray{{-10, 0, 0}, {1, 0, 0}};
  const rt::Interval range{0.0, 20.0};
  const auto exact_tests = [](const rt::TraceCounters& c) {
    std::uint64_t n = 0;
    for (std::uint64_t t : c.tests) n += t;
    return n;
  };
  rt::TraceCounters first;
  CHECK(scene.occluded(ray, range, &first));
  const int blocker = first.shadow_cache.primitive;
  CHECK(blocker >= 0 && blocker < 3);
  rt::TraceCounters second;
  second.shadow_cache = first.shadow_cache;
  CHECK(scene.occluded(ray, range, &second));
  CHECK_EQ(exact_tests(second), std::uint64_t{1});
  CHECK_EQ(second.shadow_cache.primitive, blocker);
  // Past the spheres nothing blocks, and the cache keeps its blocker for the next ray.
  CHECK(!scene.occluded({{10, 0, 0}, {1, 0, 0}}, range, &second));
  CHECK_EQ(second.shadow_cache.primitive, blocker);
}
