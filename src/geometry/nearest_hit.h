// NearestHit: the nearest of the candidate hits of a shape made of parts, such as a
// cylinder's side and caps or a cone's side and base.
//
// Each part offers the hits it finds; the nearest one with t in the ray's range is kept.
// The range's lower end is raised to self_hit_t_min (offset.h), so no part reports a hit
// the ray's own rounding could have made.
//
// Rims. Where a disc meets the side along a rim, a ray through the rim hits both parts at
// the same point, and their two computed t differ only by rounding: which one is smaller
// depends on the last bit (and on whether the compiler contracts to fma). offer_rim() turns
// that into a rule: a disc candidate within rounding of a side hit (same_t) never replaces
// it, so the rim belongs to the side in every build. The tie is with the side only: two
// discs of one shape are a whole height apart, and the nearer one wins as usual.
//
// NearestT is the same accumulator for the t-only query (Shape::hit_t): it keeps the t and
// the part of the nearest candidate and no normal, with the same rules, so that a shape
// that offers the same candidates to both gets the same t from both.
#pragma once

#include <cstdint>
#include <optional>

#include "geometry/disc.h"
#include "geometry/hit.h"
#include "geometry/offset.h"
#include "math/interval.h"
#include "math/ray.h"

namespace rt {

// What NearestHit and NearestT share: the ray, its magnitude m and the range a candidate must
// lie in, and the rule that a candidate is kept only when nearer than the best so far.
class NearestRange {
 public:
  // `magnitude` is the shape's largest coordinate plus its size (not NaN): the scale of t_min
  // and of ties. `ray` must outlive the accumulator. m and the range are ray_magnitude() and
  // clamp_t_min_at() to the bit, taken with max instructions (offset.h): which coordinate of
  // O or V is largest changes from ray to ray, and the branches on it were mispredicted.
  NearestRange(const Ray& ray, Interval t_range, double magnitude)
      : ray_(ray),
        m_(max_magnitude(ray.origin, magnitude)),
        range_(clamp_t_min_at_branchless(t_range, ray, m_)),
        magnitude_(magnitude) {}

  // The range a candidate must lie in: t_range with its lower end raised to the t_min.
  const Interval& range() const { return range_; }

  // m = max(|O|, magnitude) (offset.h: ray_magnitude), for the parts' slack and bands.
  double m() const { return m_; }

 protected:
  // Whether a candidate at t is in range and nearer than a best one at best_t (when `found`);
  // at an equal t the earlier candidate stays.
  bool keeps(double t, bool found, double best_t) const {
    return range_.contains(t) && (!found || t < best_t);
  }
  // Whether a disc candidate at t ties a side hit (on part `side`) at best_t: the rim rule.
  bool ties_side(double t, bool found, std::uint32_t best_face, double best_t,
                 std::uint32_t side) const {
    return found && best_face == side && same_t(t, best_t, ray_, magnitude_);
  }

  const Ray& ray_;

 private:
  double m_;
  Interval range_;
  double magnitude_;
};

class NearestHit : public NearestRange {
 public:
  using NearestRange::NearestRange;

  // A candidate at t on part `face`, with outward unit normal n: kept when t is in range
  // and nearer than the best so far (at an equal t the earlier candidate stays).
  void offer(double t, const Vec3& n, std::uint32_t face) {
    offer_lazy(
        t, [&n] { return n; }, face);
  }

  // The same, the normal built by normal_at() only when the candidate is kept (a NearestT
  // never builds it).
  template <class NormalAt>
  void offer_lazy(double t, NormalAt normal_at, std::uint32_t face) {
    if (!keeps(t, best_.has_value(), best_ ? best_->t : 0.0)) return;
    const Vec3 n = normal_at();
    best_ = Hit{.t = t, .point = ray_.at(t), .normal = n, .shading_normal = n, .face = face};
  }

  // A candidate on a disc that meets part `side` along a rim: as offer(), except that it
  // does not replace a hit on `side` within rounding of it (see the top of the file).
  void offer_rim(double t, const Vec3& n, std::uint32_t face, std::uint32_t side) {
    if (best_ && ties_side(t, true, best_->face, best_->t, side)) return;
    offer(t, n, face);
  }

  // A disc that meets part `side` along its rim: its crossing, if any, offered as by
  // offer_rim() with the disc's normal.
  void offer_disc(const Disc& disc, double slack, std::uint32_t face, std::uint32_t side) {
    if (const auto t = disc.intersect(ray_, slack, m())) offer_rim(*t, disc.normal, face, side);
  }

  const std::optional<Hit>& hit() const { return best_; }

 private:
  std::optional<Hit> best_;
};

// NearestHit without the normal and point: the candidates' t and part alone (see the top).
class NearestT : public NearestRange {
 public:
  using NearestRange::NearestRange;

  // As NearestHit::offer, offer_lazy (the normal never built), offer_rim and offer_disc.
  void offer(double t, std::uint32_t face) {
    if (!keeps(t, found_, t_)) return;
    found_ = true;
    t_ = t;
    face_ = face;
  }
  template <class NormalAt>
  void offer_lazy(double t, NormalAt /*normal_at*/, std::uint32_t face) {
    offer(t, face);
  }
  void offer_rim(double t, std::uint32_t face, std::uint32_t side) {
    if (ties_side(t, found_, face_, t_, side)) return;
    offer(t, face);
  }
  void offer_disc(const Disc& disc, double slack, std::uint32_t face, std::uint32_t side) {
    if (const auto t = disc.intersect(ray_, slack, m())) offer_rim(*t, face, side);
  }

  std::optional<double> t() const {
    if (!found_) return std::nullopt;
    return t_;
  }

 private:
  bool found_ = false;
  double t_ = 0.0;
  std::uint32_t face_ = 0;
};

}  // namespace rt
