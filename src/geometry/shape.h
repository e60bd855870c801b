// Shape: the one interface every primitive implements.
//
// intersect() returns the nearest hit with t inside the closed interval `t_range`, or
// nothing; hit_t() returns that hit's t alone, without building the point, normal or face;
// occluded() answers "is there any hit in t_range" for shadow rays and, by default, is
// built on hit_t(), which by default is built on intersect(). Shapes live in their own (object) frame; the scene
// carries each one's world_from_object transform.
//
// Everything the scene needs to know about a shape is asked through this interface, never
// by testing its type and casting: its name, the counted queries of a shape with its own
// acceleration structure (a mesh's BVH), the names of its parts and how long it took to
// build. The defaults suit a shape with none of these. There is no list of shape kinds
// here: the kinds a scene can hold are the shape rows of the keyword table
// (scene/keywords.h), and a shape's kind_name() is its row's.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

#include "geometry/aabb.h"
#include "geometry/hit.h"
#include "geometry/working.h"
#include "math/interval.h"
#include "math/ray.h"

namespace rt {

struct BvhStats;  // geometry/bvh.h

class Shape {
 public:
  virtual ~Shape() = default;

  // The shape's keyword in a scene file ("sphere", "mesh"): the shape_kind of its row in
  // the keyword table, by which the scene counts its tests.
  virtual std::string_view kind_name() const = 0;
  // The nearest hit with t in t_range, or std::nullopt.
  virtual std::optional<Hit> intersect(const Ray& ray, Interval t_range) const = 0;
  // The t of intersect()'s hit, or std::nullopt: the same answer, bit for bit, without the
  // Hit (no point, no normal). Shapes whose normal costs a square root override it.
  virtual std::optional<double> hit_t(const Ray& ray, Interval t_range) const {
    const std::optional<Hit> hit = intersect(ray, t_range);
    if (!hit) return std::nullopt;
    return hit->t;
  }
  // Whether any hit has t in t_range (the shadow query).
  virtual bool occluded(const Ray& ray, Interval t_range) const {
    return hit_t(ray, t_range).has_value();
  }
  // The same two queries, adding to *stats (when not null) the work of the shape's own
  // acceleration structure; a shape without one answers as intersect() and occluded() do.
  virtual std::optional<Hit> intersect_counted(const Ray& ray, Interval t_range,
                                               BvhStats* /*stats*/) const {
    return intersect(ray, t_range);
  }
  virtual bool occluded_counted(const Ray& ray, Interval t_range, BvhStats* /*stats*/) const {
    return occluded(ray, t_range);
  }
  // The name of the part a hit's Hit.face lies on (a mesh's OBJ group), or empty.
  virtual std::string_view part_name(std::uint32_t /*face*/) const { return {}; }
  // The surface's own colour at the point p of the face (object frame), for shapes whose
  // file gives colours (a mesh's vertex colours); nullopt: its material's colour.
  virtual std::optional<Color> color_at(std::uint32_t /*face*/, const Point3& /*p*/) const {
    return std::nullopt;
  }
  // How long building the shape's own acceleration structure took (zero without one).
  virtual std::chrono::nanoseconds build_time() const { return std::chrono::nanoseconds{0}; }
  // How many triangles the shape holds (a mesh's), for the scene's cap; zero for the others.
  virtual std::size_t triangle_count() const { return 0; }
  // How many vertices the shape holds (a mesh's positions), for the scene's cap; zero for
  // the others.
  virtual std::size_t vertex_count() const { return 0; }
  // The intersection's working in the handout's names (geometry/working.h), for `rayterm
  // explain`. The default lists only intersect()'s answer; each quadric and flat shape
  // overrides it beside its intersect().
  virtual Working working(const Ray& ray, Interval t_range) const {
    Working w;
    w.equation = "the shape's own test (see its source file)";
    if (const std::optional<Hit> hit = intersect(ray, t_range)) {
      w.root("t", hit->t, "");
    } else {
      w.note = "no hit in range";
    }
    return w;
  }
  // The outward unit normal at a point on the surface.
  virtual Vec3 normal(const Point3& p) const = 0;
  // Bounds in the shape's own frame; Aabb::infinite() for unbounded shapes.
  virtual Aabb bounds() const = 0;
  // The point the shape turns about when it is rotated as a whole (its centre).
  virtual Point3 centre() const { return bounds().centre(); }
};

}  // namespace rt
