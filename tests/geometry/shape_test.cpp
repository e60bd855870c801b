// Tests of src/geometry/shape.h: every shape answers what the scene asks of it (its name,
// counted queries, part names, build time) through the interface, with no cast.
#include "geometry/shape.h"

#include <array>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "geometry/bvh.h"
#include "geometry/cone.h"
#include "geometry/cylinder.h"
#include "geometry/ellipsoid.h"
#include "geometry/mesh.h"
#include "geometry/plane.h"
#include "geometry/quadric.h"
#include "geometry/sphere.h"
#include "geometry/triangle.h"
#include "harness/test.h"

namespace {

using rt::Interval;
using rt::Ray;

constexpr Interval kPositive{0.0, std::numeric_limits<double>::infinity()};

// A tetrahedron's two faces at the origin; the second is part "lid".
rt::MeshData two_faces() {
  rt::MeshData m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.part_names = {"", "lid"};
  rt::MeshTriangle a, b;
  a.v = {0, 1, 2};
  b.v = {0, 1, 3};
  b.part = 1;
  m.triangles = {a, b};
  return m;
}

// One of every shape, each with some part near the origin.
std::vector<std::unique_ptr<rt::Shape>> every_shape() {
  std::vector<std::unique_ptr<rt::Shape>> shapes;
  shapes.push_back(std::make_unique<rt::Plane>(rt::Point3{0, 0, 0}, rt::Vec3{0, 1, 0}));
  shapes.push_back(std::make_unique<rt::Triangle>(rt::Point3{0, 0, 0}, rt::Point3{1, 0, 0},
                                                  rt::Point3{0, 0, 1}));
  shapes.push_back(std::make_unique<rt::Sphere>(rt::Point3{0, 0, 0}, 1.0));
  shapes.push_back(std::make_unique<rt::Ellipsoid>(rt::Point3{0, 0, 0}, rt::Vec3{1, 2, 3}));
  shapes.push_back(
      std::make_unique<rt::Quadric>(std::array<double, 10>{1, 1, 1, 0, 0, 0, 0, 0, 0, -1}));
  shapes.push_back(std::make_unique<rt::Cylinder>(rt::Point3{0, -1, 0}, rt::Point3{0, 1, 0}, 1));
  shapes.push_back(std::make_unique<rt::Cone>(rt::Point3{0, -1, 0}, rt::Point3{0, 1, 0}, 1));
  shapes.push_back(std::make_unique<rt::Mesh>(two_faces()));
  return shapes;
}

// Each shape has its own name, the keyword of its row in the scene's keyword table (checked
// there, in tests/scene/keywords_test.cpp).
TEST(Shape, KindNamesAreDistinct) {
  std::set<std::string> names;
  for (const auto& shape : every_shape()) {
    TEST_CONTEXT(shape->kind_name());
    CHECK(!shape->kind_name().empty());
    CHECK(names.insert(std::string(shape->kind_name())).second);
  }
}

// The counted queries give the answers of the plain ones; only the mesh has work to count.
TEST(Shape, CountedQueriesAgreeWithPlainOnes) {
  const Ray ray{{0.2, -3, 0.2}, {0, 1, 0}};
  for (const auto& shape : every_shape()) {
    rt::BvhStats stats;
    const auto plain = shape->intersect(ray, kPositive);
    const auto counted = shape->intersect_counted(ray, kPositive, &stats);
    REQUIRE(plain.has_value() && counted.has_value());
    CHECK_EQ(counted->t, plain->t);
    CHECK_EQ(counted->face, plain->face);
    CHECK(shape->occluded_counted(ray, kPositive, &stats));
    CHECK(shape->intersect_counted(ray, kPositive, nullptr).has_value());
    const bool is_mesh = shape->kind_name() == "mesh";
    CHECK_EQ(stats.nodes_visited > 0, is_mesh);
    CHECK_EQ(stats.primitives_tested > 0, is_mesh);
  }
}

// Part names and build times: empty and zero by default, the mesh's own otherwise.
TEST(Shape, PartNamesAndBuildTimes) {
  for (const auto& shape : every_shape()) {
    if (shape->kind_name() == "mesh") continue;
    CHECK(shape->part_name(0).empty());
    CHECK(shape->build_time() == std::chrono::nanoseconds{0});
  }
  const std::unique_ptr<rt::Shape> mesh = std::make_unique<rt::Mesh>(two_faces());
  CHECK_EQ(std::string(mesh->part_name(1)), std::string("lid"));
  CHECK(mesh->part_name(0).empty());
  CHECK(mesh->build_time() >= std::chrono::nanoseconds{0});
}

}  // namespace
