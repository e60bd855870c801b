// Rays that start exactly on a quadric (issue 15): for every quadric shape, at scales 1e-4 …
// 1e6, rays leave the surface or enter it at angles θ from 1e-8 to 0.3 radians to its tangent
// plane, and tangentially (θ = 0).
//
// Such an origin is a point of the surface: one root of the ray's quadratic is t = 0 (never a
// hit) and the other, the genuine one, is -b/a. The reference computes -b/a in long double
// from the same double origin (b = 2 V·(Q u + g), a = Vᵀ Q V, u = O - centre) and keeps it
// when it lies on the finite part and past t_min. A leaving or tangent ray of a convex shape
// must miss; an entering ray must hit at -b/a within a relative error of K·ε/sin θ: the
// root's own conditioning, since b = 2 |∇F||V| sin θ cancels as θ -> 0 (an error of ε in V
// moves the root by ε/sin θ relative).
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "geometry/cone.h"
#include "geometry/cylinder.h"
#include "geometry/ellipsoid.h"
#include "geometry/offset.h"
#include "geometry/quadric.h"
#include "geometry/sphere.h"
#include "harness/test.h"
#include "rng.h"

namespace {

using rt::Point3;
using rt::Ray;
using rt::Vec3;
using LD = long double;

#ifdef NDEBUG
constexpr int kRaysPerScale = 4000;
#else
constexpr int kRaysPerScale = 400;  // sanitizer builds: fewer rays, same cases
#endif
constexpr double kEps = 2.220446049250313e-16;
constexpr double kTolerance = 64;  // K: the relative error allowed, in units of ε/sin θ

// A quadric in long double: Q symmetric, g, J about the world origin, and the finite part.
struct Ref {
  LD q[3][3] = {};
  LD g[3] = {};
  std::function<bool(const LD p[3])> valid = [](const LD*) { return true; };
};

// -b/a for the ray, or nothing when it is not past t_min on the valid part.
std::optional<LD> far_root(const Ref& f, const Ray& ray, LD t_min) {
  const LD o[3] = {ray.origin.x, ray.origin.y, ray.origin.z};
  const LD v[3] = {ray.direction.x, ray.direction.y, ray.direction.z};
  LD a = 0, half_b = 0;
  for (int i = 0; i < 3; ++i) {
    LD qv = 0, qo = 0;
    for (int j = 0; j < 3; ++j) {
      qv += f.q[i][j] * v[j];
      qo += f.q[i][j] * o[j];
    }
    a += v[i] * qv;
    half_b += v[i] * (qo + f.g[i]);
  }
  if (a == 0) return std::nullopt;
  const LD t = -2 * half_b / a;
  const LD p[3] = {o[0] + t * v[0], o[1] + t * v[1], o[2] + t * v[2]};
  if (!(t > t_min) || !f.valid(p)) return std::nullopt;
  return t;
}

struct Case {
  std::string name;
  std::function<std::optional<rt::Hit>(const Ray&)> hit;
  Ref ref;
  // A point on the surface, its outward unit normal n and a unit tangent τ ⊥ n.
  std::function<Point3(stress::Rng&, Vec3& n, Vec3& tau)> sample;
  double magnitude;  // the shape's max |centre| + size, for t_min
};

// The cases at scale s: the shapes of RaysStartingOnTheSurface, made s times larger.
std::vector<Case> cases(double s) {
  const Point3 c = s * Vec3{3, -2, 7};
  const auto sphere = std::make_shared<rt::Sphere>(c, 1.5 * s);
  const Vec3 radii = s * Vec3{2, 0.5, 1};
  const auto ellipsoid = std::make_shared<rt::Ellipsoid>(c, radii);
  const auto cylinder = std::make_shared<rt::Cylinder>(c, c + Vec3{0, 4 * s, 0}, s, false);
  const auto cone = std::make_shared<rt::Cone>(c, c + Vec3{0, 3 * s, 0}, 1.5 * s, false);
  // The quadric: the ellipsoid again, written with its ten coefficients.
  const Vec3 k{1 / (radii.x * radii.x), 1 / (radii.y * radii.y), 1 / (radii.z * radii.z)};
  const std::array<double, 10> coefficients{
      k.x,        k.y,
      k.z,        0,
      0,          0,
      -k.x * c.x, -k.y * c.y,
      -k.z * c.z, k.x * c.x * c.x + k.y * c.y * c.y + k.z * c.z * c.z - 1};
  const auto quadric = std::make_shared<rt::Quadric>(coefficients);
  const auto on_ellipsoid = [=](stress::Rng& e, Vec3& n, Vec3& tau) {
    const Vec3 u = e.unit();
    n = rt::normalize(Vec3{u.x / radii.x, u.y / radii.y, u.z / radii.z});
    tau = e.orthogonal(n);
    return c + Vec3{u.x * radii.x, u.y * radii.y, u.z * radii.z};
  };
  const LD ls = s, lc[3] = {c.x, c.y, c.z};
  // Q, g, J of the sphere, ellipsoid, cylinder and cone about the world origin.
  Ref ell, sph, cyl, con;
  const LD lk[3] = {k.x, k.y, k.z};
  for (int i = 0; i < 3; ++i) {
    sph.q[i][i] = 1;
    sph.g[i] = -lc[i];
    ell.q[i][i] = lk[i];
    ell.g[i] = -lk[i] * lc[i];
  }
  cyl.q[0][0] = cyl.q[2][2] = 1;
  cyl.g[0] = -lc[0];
  cyl.g[2] = -lc[2];
  cyl.valid = [=](const LD* p) { return p[1] >= lc[1] && p[1] <= lc[1] + 4 * ls; };
  // Cone: apex A = c + 3s y, axis v = -y, cos²θ = 9/(9 + 2.25); (W·v)² - k W·W, W = P - A.
  const LD kc = 9.0L / 11.25L, apex_y = lc[1] + 3 * ls;
  con.q[0][0] = con.q[2][2] = -kc;
  con.q[1][1] = 1 - kc;
  con.g[0] = kc * lc[0];
  con.g[1] = -(1 - kc) * apex_y;
  con.g[2] = kc * lc[2];
  con.valid = [=](const LD* p) { return p[1] >= lc[1] && p[1] <= apex_y; };
  return {
      {"sphere", [=](const Ray& r) { return sphere->intersect(r, rt::Interval::positive()); }, sph,
       [=](stress::Rng& e, Vec3& n, Vec3& tau) {
         n = e.unit();
         tau = e.orthogonal(n);
         return c + (1.5 * s) * n;
       },
       8.5 * s},
      {"ellipsoid", [=](const Ray& r) { return ellipsoid->intersect(r, rt::Interval::positive()); },
       ell, on_ellipsoid, 9 * s},
      {"quadric", [=](const Ray& r) { return quadric->intersect(r, rt::Interval::positive()); },
       ell, on_ellipsoid, 7 * s},
      {"cylinder", [=](const Ray& r) { return cylinder->intersect(r, rt::Interval::positive()); },
       cyl,
       [=](stress::Rng& e, Vec3& n, Vec3& tau) {
         const double a = e.uniform(0, 6.283185307179586);
         n = {std::cos(a), 0, std::sin(a)};
         tau = {-n.z, 0, n.x};  // around the axis: the chord keeps its height
         return c + Vec3{0, e.uniform(0.5, 3.5) * s, 0} + s * n;
       },
       8 * s},
      {"cone", [=](const Ray& r) { return cone->intersect(r, rt::Interval::positive()); }, con,
       [=](stress::Rng& e, Vec3& n, Vec3& tau) {
         const double a = e.uniform(0, 6.283185307179586), y = e.uniform(0.8, 2.2);
         const Vec3 u{std::cos(a), 0, std::sin(a)};
         n = rt::normalize(3.0 * u + Vec3{0, 1.5, 0});
         tau = {-u.z, 0, u.x};
         return c + Vec3{0, y * s, 0} + (1.5 * (3 - y) / 3 * s) * u;
       },
       8.5 * s},
  };
}

// The worst figures of one shape over every scale.
struct Tally {
  long entering = 0, leaving = 0, failures = 0;
  double worst_relative = 0, worst_units = 0;  // |t - t_ref| / t_ref, and that / (ε/sin θ)
  std::string first_failure;
  void fail(const std::string& why) {
    if (failures++ == 0) first_failure = why;
  }
};

}  // namespace

TEST(OnSurface, EveryQuadricLeavesAndEntersAtEveryScale) {
  std::vector<Tally> tallies(5);
  std::vector<std::string> names;
  for (double s = 1e-4; s <= 1e6; s *= 100) {
    stress::Rng e(91 + static_cast<std::uint32_t>(std::log10(s) + 4));
    const auto all = cases(s);
    if (names.empty())
      for (const Case& c : all) names.push_back(c.name);
    for (std::size_t k = 0; k < all.size(); ++k) {
      const Case& c = all[k];
      Tally& tally = tallies[k];
      for (int i = 0; i < kRaysPerScale; ++i) {
        Vec3 n, tau;
        const Point3 p = c.sample(e, n, tau);
        // θ = 0 (tangent) for one ray in eight, else log-uniform in [1e-8, 0.3].
        const double theta = i % 8 == 0 ? 0.0 : e.log_uniform(1e-8, 0.3);
        const double sin_t = std::sin(theta), cos_t = std::cos(theta);
        const double speed = e.uniform(0.5, 2) * s;  // |V|, on the shape's scale
        for (const double side : {1.0, -1.0}) {       // leaving (+n), entering (-n)
          const Ray ray{p, speed * (cos_t * tau + (side * sin_t) * n)};
          const auto got = c.hit(ray);
          const auto want = far_root(c.ref, ray, rt::self_hit_t_min(ray, c.magnitude));
          const std::string where = c.name + " at scale " + std::to_string(s) + ", θ " +
                                    std::to_string(theta) + (side > 0 ? " leaving" : " entering");
          if (side > 0 || theta == 0) {
            ++tally.leaving;
            if (got) tally.fail(where + ": hit at t " + std::to_string(got->t));
            continue;
          }
          ++tally.entering;
          if (got.has_value() != want.has_value()) {
            tally.fail(where + (got ? ": hit where the reference misses" : ": missed"));
            continue;
          }
          if (!got) continue;
          const double relative = static_cast<double>(std::fabs((got->t - *want) / *want));
          const double units = relative / (kEps / sin_t);
          tally.worst_relative = std::fmax(tally.worst_relative, relative);
          tally.worst_units = std::fmax(tally.worst_units, units);
          if (!(units <= kTolerance)) tally.fail(where + ": t error " + std::to_string(units));
        }
      }
    }
  }
  for (std::size_t k = 0; k < tallies.size(); ++k) {
    const Tally& t = tallies[k];
    std::printf(
        "  on the %-9s %6ld leaving (no hit) %6ld entering: t worst %.2e relative, "
        "%.2f ε/sin θ (tol %.0f)%s%s\n",
        names[k].c_str(), t.leaving, t.entering, t.worst_relative, t.worst_units, kTolerance,
        t.failures ? "  FAIL: " : "", t.first_failure.c_str());
    CHECK_EQ(t.failures, 0L);
  }
}

// Rays that start on a cylinder's cap (the disc rule of disc.h): tilted capped cylinders at
// scales 1e-4 … 1e6, origins on the top cap within half the radius of its centre, leaving
// (upward, away from the solid) or entering at angles θ from 1e-8 to 0.3 to the cap, and in
// the cap's plane (θ = 0). The origin itself is never a hit: a leaving ray misses, an
// entering one reaches the side, at the root of |M(O - B) + t MV|² = R² found in long
// double (within half a radius of the centre and below 0.3 rad the ray meets the side above
// the base), and a ray in the plane leaves through the rim, on the side as well.
TEST(OnSurface, CylinderCapsLeaveAndEnterAtEveryScale) {
  long leaving = 0, entering = 0, failures = 0;
  double worst = 0;
  std::string first;
  for (double s = 1e-4; s <= 1e6; s *= 100) {
    stress::Rng e(7 + static_cast<std::uint32_t>(std::log10(s) + 4));
    const Point3 b = s * Vec3{3, -2, 7};
    const Vec3 d = rt::normalize(Vec3{1, 2, 3});
    const double height = 4 * s, radius = s;
    const Point3 top = b + height * d;
    const rt::Cylinder cylinder(b, top, radius);
    // Two unit vectors across the axis.
    const Vec3 x = rt::normalize(rt::cross(d, Vec3{0, 0, 1})), y = rt::cross(d, x);
    for (int i = 0; i < kRaysPerScale; ++i) {
      const double a = e.uniform(0, 6.283185307179586), r = e.uniform(0, 0.5) * radius;
      const Point3 o = top + (r * std::cos(a)) * x + (r * std::sin(a)) * y;
      const double heading = e.uniform(0, 6.283185307179586);
      const Vec3 tau = std::cos(heading) * x + std::sin(heading) * y;
      const double theta = i % 8 == 0 ? 0.0 : e.log_uniform(1e-8, 0.3);
      const double speed = e.uniform(0.5, 2) * s;
      for (const double side : {1.0, -1.0}) {  // leaving (+d), entering (-d)
        const Ray ray{o, speed * (std::cos(theta) * tau + (side * std::sin(theta)) * d)};
        const auto got = cylinder.intersect(ray, rt::Interval::positive());
        const std::string where = "scale " + std::to_string(s) + ", θ " + std::to_string(theta) +
                                  (side > 0 ? " leaving" : " entering");
        if (side > 0 && theta > 0) {
          ++leaving;
          if (got && failures++ == 0) first = where + ": hit at t " + std::to_string(got->t);
          continue;
        }
        ++entering;
        // The side's far root in long double: α t² + β t + γ = 0 about O - B.
        LD mu[3], mv[3], alpha = 0, beta = 0, gamma = 0, ud = 0, vd = 0;
        const LD u[3] = {LD(o.x) - b.x, LD(o.y) - b.y, LD(o.z) - b.z};
        const LD v[3] = {ray.direction.x, ray.direction.y, ray.direction.z};
        const LD ld[3] = {d.x, d.y, d.z};
        for (int k = 0; k < 3; ++k) ud += u[k] * ld[k], vd += v[k] * ld[k];
        for (int k = 0; k < 3; ++k) {
          mu[k] = u[k] - ud * ld[k];
          mv[k] = v[k] - vd * ld[k];
          alpha += mv[k] * mv[k];
          beta += 2 * mu[k] * mv[k];
          gamma += mu[k] * mu[k];
        }
        gamma -= LD(radius) * radius;
        const LD want = (-beta + std::sqrt(beta * beta - 4 * alpha * gamma)) / (2 * alpha);
        if (!got) {
          if (failures++ == 0) first = where + ": missed";
          continue;
        }
        const double relative = static_cast<double>(std::fabs((got->t - want) / want));
        worst = std::fmax(worst, relative);
        if (!(relative <= 1e-12) && failures++ == 0) {
          first = where + ": t " + std::to_string(got->t) + ", want " +
                  std::to_string(static_cast<double>(want));
        }
      }
    }
  }
  std::printf("  on the cylinder's cap %6ld leaving (no hit) %6ld entering or in the plane: "
              "t worst %.2e relative%s%s\n",
              leaving, entering, worst, failures ? "  FAIL: " : "", first.c_str());
  CHECK_EQ(failures, 0L);
}
