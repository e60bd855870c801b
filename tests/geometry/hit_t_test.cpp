// The t-only query (Shape::hit_t) and the shadow query (Shape::occluded) against the full
// closest hit (Shape::intersect): for every shape, on seeded random rays near and far, from
// points on the surface (the on-surface rule), grazing the rims and along the axes, the
// three agree ray for ray: the same hit or miss, and bit for bit the same t. A shadow
// decision taken with hit_t() is thus the one intersect() would take.
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "geometry/cone.h"
#include "geometry/cylinder.h"
#include "geometry/ellipsoid.h"
#include "geometry/plane.h"
#include "geometry/quadric.h"
#include "geometry/sphere.h"
#include "geometry/triangle.h"
#include "geometry/truncated_cone.h"
#include "harness/test.h"

namespace {

using rt::Interval;
using rt::Point3;
using rt::Ray;
using rt::Vec3;

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Named {
  std::string name;
  std::unique_ptr<rt::Shape> shape;
};

// One of every shape with a fast hit_t, and the cones (the default), near the origin.
std::vector<Named> shapes() {
  std::vector<Named> all;
  all.push_back({"plane", std::make_unique<rt::Plane>(Point3{0, 0.2, 0}, Vec3{0.1, 1, 0})});
  all.push_back({"triangle", std::make_unique<rt::Triangle>(Point3{-1, 0, -1}, Point3{1, 0, -1},
                                                            Point3{0, 0.3, 1})});
  all.push_back({"sphere", std::make_unique<rt::Sphere>(Point3{0.1, 0, -0.2}, 1.0)});
  all.push_back({"ellipsoid", std::make_unique<rt::Ellipsoid>(Point3{0, 0.1, 0}, Vec3{1, 2, 0.5})});
  all.push_back({"quadric (sphere)", std::make_unique<rt::Quadric>(
                                         std::array<double, 10>{1, 1, 1, 0, 0, 0, 0, 0, 0, -1})});
  all.push_back({"quadric (hyperboloid)",
                 std::make_unique<rt::Quadric>(
                     std::array<double, 10>{1, -1, 1, 0.1, 0, 0, 0, 0, 0, -0.5})});
  all.push_back({"cylinder", std::make_unique<rt::Cylinder>(Point3{0, -1, 0}, Point3{0, 1, 0.2},
                                                            0.8)});
  all.push_back({"open cylinder", std::make_unique<rt::Cylinder>(
                                      Point3{0, -1, 0}, Point3{0.3, 1, 0}, 0.8, false)});
  all.push_back({"cone", std::make_unique<rt::Cone>(Point3{0, -1, 0}, Point3{0, 1, 0}, 1)});
  all.push_back({"truncated cone", std::make_unique<rt::TruncatedCone>(
                                       Point3{0, -1, 0}, 1.0, Point3{0, 1, 0}, 0.4)});
  return all;
}

Vec3 random_unit(std::mt19937_64& e) {
  std::uniform_real_distribution<double> u(-1, 1);
  for (;;) {
    const Vec3 v{u(e), u(e), u(e)};
    if (rt::length_squared(v) > 1e-4 && rt::length_squared(v) <= 1) return rt::normalize(v);
  }
}

// The rays: aimed at the shape from 1 to 1e8 away, from inside its box, from a hit point
// (on the surface, leaving at every angle), and parallel to the axes through the middle.
std::vector<Ray> rays(const rt::Shape& shape, std::mt19937_64& e) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Ray> out;
  for (double d = 1; d <= 1e8; d *= 10) {
    for (int i = 0; i < 300; ++i) {
      const Vec3 dir = random_unit(e);
      const Point3 target{1.2 * u(e), 1.2 * u(e), 1.2 * u(e)};
      out.push_back({target - d * dir, (0.5 + u(e) * u(e)) * dir});
    }
  }
  for (int i = 0; i < 1000; ++i) out.push_back({{u(e), u(e), u(e)}, random_unit(e)});
  for (int i = 0; i < 2000; ++i) {
    const Ray in{Point3{0, 0, 0} - 5.0 * random_unit(e), random_unit(e)};
    const auto hit = shape.intersect(in, Interval::positive());
    if (!hit) continue;
    // From the hit point itself: leaving, entering, grazing (down to 1e-8 from the tangent).
    const Vec3 tangent = rt::normalize(rt::cross(hit->normal, random_unit(e)));
    const double angle = std::pow(10.0, -8.0 * (0.5 + 0.5 * u(e)));
    out.push_back({hit->point, random_unit(e)});
    out.push_back({hit->point, tangent + angle * hit->normal});
    out.push_back({hit->point, tangent - angle * hit->normal});
    out.push_back({hit->point, tangent});
  }
  for (const Vec3& axis : {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}}) {
    out.push_back({Point3{0, 0, 0} - 3.0 * axis, axis});
    out.push_back({Point3{0.8, 0, 0} - 3.0 * axis, axis});
  }
  return out;
}

}  // namespace

TEST(HitT, AgreesWithIntersectRayForRay) {
  for (const Named& s : shapes()) {
    TEST_CONTEXT(s.name);
    std::mt19937_64 e(1415);
    long mismatches = 0, hits = 0;
    std::string first;
    for (const Ray& ray : rays(*s.shape, e)) {
      // The whole positive range, and a shadow ray's range ending short of some hits.
      for (const Interval range : {Interval{0.0, kInf}, Interval{1e-9, 2.5}}) {
        const auto full = s.shape->intersect(ray, range);
        const auto t = s.shape->hit_t(ray, range);
        const bool blocked = s.shape->occluded(ray, range);
        hits += full.has_value();
        const bool same = full.has_value() == t.has_value() && blocked == full.has_value() &&
                          (!full || full->t == *t);
        if (same) continue;
        if (mismatches++ == 0) {
          first = "origin " + std::to_string(ray.origin.x) + " " + std::to_string(ray.origin.y) +
                  " " + std::to_string(ray.origin.z) + ": intersect " +
                  (full ? std::to_string(full->t) : "miss") + ", hit_t " +
                  (t ? std::to_string(*t) : "miss");
        }
      }
    }
    TEST_CONTEXT(first);
    CHECK_EQ(mismatches, 0L);
    CHECK(hits > 100);  // the rays do reach the shape
  }
}
