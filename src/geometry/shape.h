// Shape: the one interface every primitive implements.
//
// intersect() returns the nearest hit with t inside the closed interval `t_range`, or
// nothing; occluded() answers "is there any hit in t_range" for shadow rays and, by
// default, is built on intersect(). Shapes live in their own (object) frame; the scene
// carries each one's world_from_object transform.
#pragma once

#include <optional>
#include <string_view>

#include "geometry/aabb.h"
#include "geometry/hit.h"
#include "math/interval.h"
#include "math/ray.h"

namespace rt {

enum class ShapeKind { Plane, Triangle, Sphere, Ellipsoid, Quadric, Cylinder, Cone, Mesh };
inline constexpr int kShapeKindCount = 8;

constexpr std::string_view kind_name(ShapeKind kind) {
  switch (kind) {
    case ShapeKind::Plane: return "plane";
    case ShapeKind::Triangle: return "triangle";
    case ShapeKind::Sphere: return "sphere";
    case ShapeKind::Ellipsoid: return "ellipsoid";
    case ShapeKind::Quadric: return "quadric";
    case ShapeKind::Cylinder: return "cylinder";
    case ShapeKind::Cone: return "cone";
    case ShapeKind::Mesh: return "mesh";
  }
  return "?";
}

class Shape {
 public:
  virtual ~Shape() = default;

  virtual ShapeKind kind() const = 0;
  // The nearest hit with t in t_range, or std::nullopt.
  virtual std::optional<Hit> intersect(const Ray& ray, Interval t_range) const = 0;
  // Whether any hit has t in t_range (the shadow query).
  virtual bool occluded(const Ray& ray, Interval t_range) const {
    return intersect(ray, t_range).has_value();
  }
  // The outward unit normal at a point on the surface.
  virtual Vec3 normal(const Point3& p) const = 0;
  // Bounds in the shape's own frame; Aabb::infinite() for unbounded shapes.
  virtual Aabb bounds() const = 0;
  // The point the shape turns about when it is rotated as a whole (its centre).
  virtual Point3 centre() const { return bounds().centre(); }
};

}  // namespace rt
