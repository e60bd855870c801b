// Plane through P0 with unit normal n (the handout's "plano").
//
// Derivation. The plane is every P with (P - P0)·n = 0. Substitute the ray P(t) = O + tV:
//     (O + tV - P0)·n = 0   =>   t (V·n) = (P0 - O)·n   =>   t = (w·n) / (V·n),  w = P0 - O.
// When V·n = 0 the ray is parallel to the plane: it misses it, or lies in it and touches it
// everywhere; both are reported as no hit, since no single nearest point exists.
//
// The plane is one-sided by definition: its normal is the n it was given, whichever side
// the ray comes from. The renderer decides what to do with back faces.
#include "geometry/plane.h"

#include <cassert>

#include "geometry/offset.h"

namespace rt {

Plane::Plane(const Point3& point, const Vec3& normal)
    : point_(point), normal_(normalize(normal)), magnitude_(max_component(abs(point))) {
  assert(length_squared(normal) > 0.0 && "a plane needs a non-zero normal");
}

inline std::optional<double> Plane::t_of(const Ray& ray, Interval t_range) const {
  // V·n = 0: parallel to the plane (or inside it), so no single hit.
  const double v_n = dot(ray.direction, normal_);
  if (v_n == 0.0) return std::nullopt;

  // t = (w·n) / (V·n), w = P0 - O.
  const Vec3 w = point_ - ray.origin;
  const double t = dot(w, normal_) / v_n;
  // Most rays miss the range as given (a ray leaving the plane has t < 0), and the self-hit
  // t_min only raises its lower end: they are rejected before it is computed. The tests are
  // written so that a NaN t or a NaN t_range.min leaves the answer to the full test below.
  if (!(t <= t_range.max) || t < t_range.min) return std::nullopt;
  // clamp_t_min(t_range, ray, |P0|), the same bits without a branch per coordinate.
  t_range = clamp_t_min_at_branchless(t_range, ray, max_magnitude(ray.origin, magnitude_));
  if (!t_range.contains(t)) return std::nullopt;
  return t;
}

std::optional<double> Plane::hit_t(const Ray& ray, Interval t_range) const {
  return t_of(ray, t_range);
}

bool Plane::occluded(const Ray& ray, Interval t_range) const {
  return t_of(ray, t_range).has_value();
}

// The hit at hit_t()'s t: the plane's normal everywhere.
std::optional<Hit> Plane::intersect(const Ray& ray, Interval t_range) const {
  const std::optional<double> t = t_of(ray, t_range);
  if (!t) return std::nullopt;
  return Hit{.t = *t, .point = ray.at(*t), .normal = normal_, .shading_normal = normal_, .face = 0};
}

// No structure of its own: the counted queries are the plain ones.
std::optional<Hit> Plane::intersect_counted(const Ray& ray, Interval t_range, BvhStats*) const {
  return intersect(ray, t_range);
}

bool Plane::occluded_counted(const Ray& ray, Interval t_range, BvhStats*) const {
  return occluded(ray, t_range);
}

// The working: N.V, then t = -(N.(O - P0)) / (N.V).
Working Plane::working(const Ray& ray, Interval t_range) const {
  Working w;
  w.equation = "t = -(N.(O - P0)) / (N.V)";
  const double n_v = dot(normal_, ray.direction);
  const double n_o = dot(normal_, ray.origin - point_);
  w.term("N.V", n_v);
  w.term("N.(O - P0)", n_o);
  if (n_v == 0.0) {
    w.note = "N.V = 0: the ray is parallel to the plane";
    return w;
  }
  w.offer("t", -n_o / n_v, clamp_t_min(t_range, ray, magnitude_), "");
  return w;
}

// The same normal everywhere: the plane is flat.
Vec3 Plane::normal(const Point3&) const { return normal_; }

}  // namespace rt
