// Triangle P1 P2 P3 (the handout's "plano" section, the triangle part).
//
// Derivation. The triangle lies in the plane through P1 with normal
//     n = (P2 - P1) x (P3 - P1) / ||(P2 - P1) x (P3 - P1)||,
// so the ray first meets that plane at t = (w·n) / (V·n), w = P1 - O (see plane.cpp), and
// P = P(t). P is inside the triangle when the three values
//     s1 = (w1 x w2)·n,   s2 = (w2 x w3)·n,   s3 = (w3 x w1)·n,   wi = Pi - P,
// have the same sign. Each si is twice the signed area of the sub-triangle that P forms with
// one edge, measured along n; one of them changes sign as P crosses that edge. Their sum is
// twice the area of the whole triangle, which is positive because n comes from the same
// vertex order, so "the same sign" can only be "all positive": that is what we test.
//
// Edges and vertices count as inside: the test is s1, s2, s3 >= 0, so a ray through an edge
// is never lost between two neighbours. (A shared edge can then be hit by both triangles at
// the same t; the watertight mesh test of issue 5 settles that case.)
//
// The normal is n, following the right-hand rule over the vertex order; it is not flipped
// toward the ray.
#include "geometry/triangle.h"

#include <cassert>
#include <utility>

#include "geometry/offset.h"

namespace rt {

Triangle::Triangle(const Point3& p1, const Point3& p2, const Point3& p3)
    : p_{p1, p2, p3}, normal_(normalize(cross(p2 - p1, p3 - p1))) {
  assert(length_squared(cross(p2 - p1, p3 - p1)) > 0.0 && "a triangle needs a non-zero area");
}

// The hit's t and point, when P(t) is inside: intersect() and hit_t() share them.
std::optional<std::pair<double, Point3>> Triangle::nearest(const Ray& ray,
                                                           Interval t_range) const {
  // The plane of the triangle: t = (w·n) / (V·n), no hit when V·n = 0.
  const double v_n = dot(ray.direction, normal_);
  if (v_n == 0.0) return std::nullopt;
  t_range = clamp_t_min(
      t_range, ray,
      std::fmax(max_component(abs(p_[0])), std::fmax(max_component(abs(p_[1])),
                                                     max_component(abs(p_[2])))));
  const double t = dot(p_[0] - ray.origin, normal_) / v_n;
  if (!t_range.contains(t)) return std::nullopt;
  const Point3 p = ray.at(t);

  // The same-sign test with wi = Pi - P; zero (P on an edge line) counts as inside.
  const Vec3 w1 = p_[0] - p, w2 = p_[1] - p, w3 = p_[2] - p;
  const double s1 = dot(cross(w1, w2), normal_);
  const double s2 = dot(cross(w2, w3), normal_);
  const double s3 = dot(cross(w3, w1), normal_);
  if (!(s1 >= 0.0 && s2 >= 0.0 && s3 >= 0.0)) return std::nullopt;

  return std::pair{t, p};
}

std::optional<Hit> Triangle::intersect(const Ray& ray, Interval t_range) const {
  const auto found = nearest(ray, t_range);
  if (!found) return std::nullopt;
  return Hit{.t = found->first,
             .point = found->second,
             .normal = normal_,
             .shading_normal = normal_,
             .face = 0};
}

std::optional<double> Triangle::hit_t(const Ray& ray, Interval t_range) const {
  const auto found = nearest(ray, t_range);
  if (!found) return std::nullopt;
  return found->first;
}

// The working: the plane's t, then the three same-sign values s1, s2, s3.
Working Triangle::working(const Ray& ray, Interval t_range) const {
  Working w;
  w.equation = "t = -(N.(O - P1)) / (N.V);  s_i = (w_i x w_(i+1)).N, w_i = P_i - P(t)";
  const double v_n = dot(ray.direction, normal_);
  w.term("N.V", v_n);
  if (v_n == 0.0) {
    w.note = "N.V = 0: the ray is parallel to the triangle's plane";
    return w;
  }
  const double m = std::fmax(max_component(abs(p_[0])),
                             std::fmax(max_component(abs(p_[1])), max_component(abs(p_[2]))));
  same_sign_working(w, p_[0], p_[1], p_[2], normal_, ray, v_n, clamp_t_min(t_range, ray, m));
  return w;
}

void Triangle::same_sign_working(Working& w, const Point3& p1, const Point3& p2, const Point3& p3,
                                 const Vec3& n, const Ray& ray, double v_n, Interval range) {
  const double t = dot(p1 - ray.origin, n) / v_n;
  const Point3 p = ray.at(t);
  const Vec3 w1 = p1 - p, w2 = p2 - p, w3 = p3 - p;
  const double s1 = dot(cross(w1, w2), n);
  const double s2 = dot(cross(w2, w3), n);
  const double s3 = dot(cross(w3, w1), n);
  w.term("s1", s1);
  w.term("s2", s2);
  w.term("s3", s3);
  const bool inside = s1 >= 0.0 && s2 >= 0.0 && s3 >= 0.0;
  w.offer("t", t, range, inside ? "" : "outside an edge (some s_i < 0)");
}

// The same normal everywhere on the triangle.
Vec3 Triangle::normal(const Point3&) const { return normal_; }

// The box of the three vertices.
Aabb Triangle::bounds() const {
  Aabb box = Aabb::of_points(p_[0], p_[1]);
  box.expand(p_[2]);
  return box;
}

}  // namespace rt
