// Tests of the scene's top-level BVH (src/scene/scene.cpp): on seeded random scenes every
// ray's closest hit equals the brute-force loop's (same node, same t), any-hit agrees with
// closest-hit, refitting after moving an object answers as a rebuild does, and unbounded or
// huge primitives stay outside the tree.
#include <cmath>
#include <memory>
#include <random>
#include <string_view>

#include "geometry/cylinder.h"
#include "geometry/mesh.h"
#include "geometry/plane.h"
#include "geometry/sphere.h"
#include "harness/test.h"
#include "math/quaternion.h"
#include "scene/keywords.h"
#include "scene/scene.h"

namespace {

using rt::Point3;
using rt::Vec3;

// The index of a kind's counter in TraceCounters::tests.
std::size_t kind_index(std::string_view kind) {
  return static_cast<std::size_t>(rt::shape_kind_index(kind));
}

rt::MeshData tetrahedron(const Point3& c, double s) {
  rt::MeshData m;
  m.positions = {c + s * Vec3{1, 1, 1}, c + s * Vec3{1, -1, -1}, c + s * Vec3{-1, 1, -1},
                 c + s * Vec3{-1, -1, 1}};
  for (const auto& v : {std::array<std::uint32_t, 3>{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}}) {
    rt::MeshTriangle t;
    t.v = v;
    m.triangles.push_back(t);
  }
  return m;
}

// n objects of mixed kinds in [-1, 1]^3, some rotated, plus a plane below them.
rt::Scene random_scene(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  rt::Scene scene;
  rt::SceneNode floor;
  floor.name = "floor";
  floor.shape = std::make_shared<rt::Plane>(Point3{0, -1.5, 0}, Vec3{0, 1, 0});
  scene.nodes.push_back(floor);
  for (int i = 0; i < n; ++i) {
    rt::SceneNode node;
    node.name = "o" + std::to_string(i);
    const Point3 c{u(rng), u(rng), u(rng)};
    const double r = 0.05 + 0.1 * (u(rng) + 1.0);
    switch (i % 3) {
      case 0: node.shape = std::make_shared<rt::Sphere>(c, r); break;
      case 1: node.shape = std::make_shared<rt::Cylinder>(c, c + Vec3{0, r, 0}, 0.5 * r); break;
      default: node.shape = std::make_shared<rt::Mesh>(tetrahedron(c, r)); break;
    }
    if (i % 4 == 0) {
      const rt::Quaternion q = rt::Quaternion::from_axis_angle(normalize(Vec3{1, 2, 3}), u(rng));
      node.parent_from_local = rt::Transform::rotate_about(q, c);
    }
    scene.nodes.push_back(node);
  }
  scene.update();
  return scene;
}

rt::Ray random_ray(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Point3 o{3 * u(rng), 3 * u(rng), 3 * u(rng)};
  const Point3 target{u(rng), u(rng), u(rng)};
  return {o, target - o};
}

constexpr rt::Interval kPositive{1e-9, std::numeric_limits<double>::infinity()};

// How many of `rays` rays get a different answer from the tree and the brute-force loop.
int mismatches(const rt::Scene& scene, std::mt19937& rng, int rays) {
  int bad = 0;
  for (int k = 0; k < rays; ++k) {
    const rt::Ray ray = random_ray(rng);
    const auto a = scene.intersect(ray, kPositive);
    const auto b = scene.intersect_brute_force(ray, kPositive);
    if (a.has_value() != b.has_value()) {
      ++bad;
    } else if (a && (a->node != b->node || a->hit.t != b->hit.t || a->hit.face != b->hit.face)) {
      ++bad;
    }
  }
  return bad;
}

}  // namespace

TEST(SceneBvh, ClosestHitEqualsBruteForceOnRandomScenes) {
  std::mt19937 rng(6);
  for (int n : {1, 2, 7, 60, 300}) {
    const rt::Scene scene = random_scene(rng, n);
    CHECK_EQ(scene.unbounded().size(), std::size_t{1});  // the floor
    CHECK_EQ(scene.bounded().size(), static_cast<std::size_t>(n));
    CHECK_EQ(mismatches(scene, rng, 3000), 0);
  }
}

TEST(SceneBvh, AnyHitAgreesWithClosestHit) {
  std::mt19937 rng(61);
  const rt::Scene scene = random_scene(rng, 120);
  int bad = 0;
  for (int k = 0; k < 4000; ++k) {
    const rt::Ray ray = random_ray(rng);
    // A segment: shadow rays ask about t in [min, max] only.
    const rt::Interval range{1e-9, 0.2 + 0.8 * (k % 5)};
    if (scene.occluded(ray, range) != scene.intersect(ray, range).has_value()) ++bad;
  }
  CHECK_EQ(bad, 0);
}

TEST(SceneBvh, RefitAfterMovingAnObjectEqualsRebuild) {
  std::mt19937 rng(62);
  rt::Scene refitted = random_scene(rng, 80);
  // Turn a few objects and move one far across the scene, as the viewer does.
  for (int i : {3, 10, 41}) {
    refitted.nodes[i].parent_from_local =
        rt::Transform::rotate(rt::Quaternion::from_axis_angle({0, 1, 0}, 0.7 * i));
  }
  refitted.nodes[20].parent_from_local = rt::Transform::translate({1.5, 0.5, -1.0});
  const std::size_t nodes_before = refitted.top_level().nodes().size();
  rt::Scene rebuilt = refitted;
  refitted.update();  // same leaves: refit
  rebuilt.rebuild();
  CHECK_EQ(refitted.top_level().nodes().size(), nodes_before);  // the topology was kept
  int bad = 0;
  for (int k = 0; k < 4000; ++k) {
    const rt::Ray ray = random_ray(rng);
    const auto a = refitted.intersect(ray, kPositive);
    const auto b = rebuilt.intersect(ray, kPositive);
    if (a.has_value() != b.has_value() || (a && (a->node != b->node || a->hit.t != b->hit.t)))
      ++bad;
  }
  CHECK_EQ(bad, 0);
  CHECK_EQ(mismatches(refitted, rng, 2000), 0);
}

TEST(SceneBvh, HugeAndUnboundedPrimitivesStayOutsideTheTree) {
  rt::Scene scene;
  rt::SceneNode plane, huge, small;
  plane.name = "plane";
  plane.shape = std::make_shared<rt::Plane>(Point3{0, -2, 0}, Vec3{0, 1, 0});
  huge.name = "huge";
  huge.shape = std::make_shared<rt::Sphere>(Point3{0, 0, 0}, 1e13);
  small.name = "small";
  small.shape = std::make_shared<rt::Sphere>(Point3{0, 0, 0}, 1.0);
  scene.nodes = {plane, huge, small};
  scene.update();
  CHECK_EQ(scene.unbounded().size(), std::size_t{2});
  CHECK_EQ(scene.bounded().size(), std::size_t{1});
  // The tree's root is the small sphere's box, not swollen by the huge one.
  CHECK(scene.top_level().bounds().extent().x < 3.0);
  // Both are still hit: from inside the huge sphere, the small one is nearer.
  const auto hit = scene.intersect({{0, 0, 5}, {0, 0, -1}}, kPositive);
  REQUIRE(hit.has_value());
  CHECK_EQ(hit->node, 2);
  const auto out = scene.intersect({{0, 0, 5}, {0, 0, 1}}, kPositive);
  REQUIRE(out.has_value());
  CHECK_EQ(out->node, 1);
}

TEST(SceneBvh, CountersByShapeKind) {
  rt::Scene scene;
  rt::SceneNode plane, ball, mesh;
  plane.name = "plane";
  plane.shape = std::make_shared<rt::Plane>(Point3{0, -2, 0}, Vec3{0, 1, 0});
  ball.name = "ball";
  ball.shape = std::make_shared<rt::Sphere>(Point3{0, 0, 0}, 1.0);
  mesh.name = "mesh";
  mesh.shape = std::make_shared<rt::Mesh>(tetrahedron({5, 0, 0}, 0.5));
  scene.nodes = {plane, ball, mesh};
  scene.update();
  CHECK_EQ(scene.primitives()[1].kind, rt::shape_kind_index("sphere"));
  rt::TraceCounters c;
  // Straight down through the ball: the plane and the ball are tested, the mesh is not.
  scene.intersect({{0, 5, 0}, {0, -1, 0}}, kPositive, &c);
  CHECK_EQ(c.tests[kind_index("plane")], 1u);
  CHECK_EQ(c.tests[kind_index("sphere")], 1u);
  CHECK_EQ(c.tests[kind_index("mesh")], 0u);
  CHECK_EQ(c.mesh_triangles, 0u);
  CHECK(c.nodes_visited > 0);
  // Through the mesh: its triangles are counted too.
  scene.intersect({{5, 5, 0}, {0, -1, 0}}, kPositive, &c);
  CHECK_EQ(c.tests[kind_index("mesh")], 1u);
  CHECK(c.mesh_triangles > 0);
}
