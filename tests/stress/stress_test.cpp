// The stress suite of issue 5 for the analytic shapes and triangles: seeded rays in named
// categories, each hit compared with a reference computed independently in long double, the
// worst relative error of t and the worst angle error of the normal printed per category
// against the tolerance stated in its row.
//
// The reference. Every quadric here is written about its own centre (or apex) as
//     F(u) = uᵀ Q u + 2 g·u + f0,   u = P - centre,
// in long double (64-bit mantissa, 11 bits more than double), with the ray shifted to its
// closest approach to the centre, the quadratic solved there, then three Newton steps on
// F(u(t)) = 0 in long double. It shares no code with the shapes and runs at higher precision.
// Normals are the normalised gradient Q u + g at the reference point.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "geometry/cone.h"
#include "geometry/cylinder.h"
#include "geometry/ellipsoid.h"
#include "geometry/offset.h"
#include "geometry/sphere.h"
#include "geometry/triangle.h"
#include "harness/test.h"
#include "rng.h"

namespace {

using rt::Interval;
using rt::Point3;
using rt::Ray;
using rt::Vec3;
using LD = long double;

#ifdef NDEBUG
constexpr int kRaysPerCategory = 20000;
#else
constexpr int kRaysPerCategory = 2000;  // sanitizer builds: fewer rays, same categories
#endif

struct V3 {
  LD x = 0, y = 0, z = 0;
};
V3 ld(const Vec3& v) { return {v.x, v.y, v.z}; }
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 operator*(LD s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
LD dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

// A quadric about its centre in long double: Q (symmetric), g, f0; `valid` keeps a root
// (the finite height of a cylinder or cone, the right nappe).
struct RefQuadric {
  V3 centre;
  LD q[3][3] = {};
  V3 g;
  LD f0 = 0;
  std::function<bool(V3 u)> valid = [](V3) { return true; };
  LD outward = 1;  // -1 when the gradient points into the solid (the cone)

  V3 apply(V3 u) const {
    return {q[0][0] * u.x + q[0][1] * u.y + q[0][2] * u.z,
            q[1][0] * u.x + q[1][1] * u.y + q[1][2] * u.z,
            q[2][0] * u.x + q[2][1] * u.y + q[2][2] * u.z};
  }
  LD f(V3 u) const { return dot(u, apply(u)) + 2 * dot(g, u) + f0; }
};

struct RefHit {
  LD t;
  V3 normal;
};

// The nearest valid root with t > t_min of F(O + tV) = 0, in long double.
std::optional<RefHit> reference(const RefQuadric& s, const Ray& ray, LD t_min) {
  const V3 v = ld(ray.direction);
  const V3 u0 = ld(ray.origin) - s.centre;
  const LD vv = dot(v, v);
  const LD t_c = -dot(u0, v) / vv;
  const V3 uc = u0 + t_c * v;
  const LD a = dot(v, s.apply(v));
  const LD b = 2 * (dot(v, s.apply(uc)) + dot(s.g, v));
  const LD c = s.f(uc);
  std::vector<LD> roots;
  if (std::fabs(a) < 1e-30L * vv) {
    if (b != 0) roots.push_back(-c / b);
  } else {
    const LD disc = b * b - 4 * a * c;
    if (disc < 0) return std::nullopt;
    const LD q = -0.5L * (b + std::copysign(std::sqrt(disc), b));
    roots.push_back(q / a);
    if (q != 0) roots.push_back(c / q);
  }
  std::optional<RefHit> best;
  for (LD sroot : roots) {
    // Newton on F(u(s)) = 0; dF/ds = 2 V·(Q u + g).
    for (int i = 0; i < 3; ++i) {
      const V3 u = uc + sroot * v;
      const LD d = 2 * (dot(v, s.apply(u)) + dot(s.g, v));
      if (d == 0) break;
      sroot -= s.f(u) / d;
    }
    const LD t = t_c + sroot;
    const V3 u = uc + sroot * v;
    if (!(t > t_min) || !s.valid(u) || (best && !(t < best->t))) continue;
    const V3 grad = s.apply(u) + s.g;
    best = RefHit{t, (s.outward / std::sqrt(dot(grad, grad))) * grad};
  }
  return best;
}

RefQuadric ref_sphere(const Point3& c, double r) {
  RefQuadric q;
  q.centre = ld(c);
  q.q[0][0] = q.q[1][1] = q.q[2][2] = 1;
  q.f0 = -LD(r) * r;
  return q;
}
RefQuadric ref_ellipsoid(const Point3& c, const Vec3& radii) {
  RefQuadric q;
  q.centre = ld(c);
  q.q[0][0] = 1 / (LD(radii.x) * radii.x);
  q.q[1][1] = 1 / (LD(radii.y) * radii.y);
  q.q[2][2] = 1 / (LD(radii.z) * radii.z);
  q.f0 = -1;
  return q;
}
// The side of a cylinder about its base: Q = I - d dᵀ, f0 = -R², 0 <= u·d <= H.
RefQuadric ref_cylinder_side(const Point3& base, const Point3& top, double r) {
  RefQuadric q;
  q.centre = ld(base);
  const V3 axis = ld(top) - ld(base);
  const LD h = std::sqrt(dot(axis, axis));
  const V3 d = (1 / h) * axis;
  const LD dv[3] = {d.x, d.y, d.z};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) q.q[i][j] = (i == j ? 1 : 0) - dv[i] * dv[j];
  q.f0 = -LD(r) * r;
  q.valid = [d, h](V3 u) { return dot(u, d) >= 0 && dot(u, d) <= h; };
  return q;
}
// The side of a cone about its apex: Q = v vᵀ - cos²θ I, f0 = 0, 0 <= u·v <= H.
RefQuadric ref_cone_side(const Point3& base, const Point3& apex, double r) {
  RefQuadric q;
  q.centre = ld(apex);
  const V3 axis = ld(base) - ld(apex);
  const LD h = std::sqrt(dot(axis, axis));
  const V3 v = (1 / h) * axis;
  const LD k = h * h / (h * h + LD(r) * r);
  const LD vv[3] = {v.x, v.y, v.z};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) q.q[i][j] = vv[i] * vv[j] - (i == j ? k : 0);
  q.valid = [v, h](V3 u) { return dot(u, v) >= 0 && dot(u, v) <= h; };
  q.outward = -1;
  return q;
}

// The worst errors of one category, and its stated tolerances.
struct Category {
  Category(std::string name_, double t_tol_, double angle_tol_, double floor_ = 0)
      : name(std::move(name_)), t_tol(t_tol_), angle_tol(angle_tol_), floor(floor_) {}
  std::string name;
  double t_tol;       // worst relative error of t allowed
  double angle_tol;   // worst normal angle error allowed, radians
  double floor = 0;   // relative errors of t are taken against max(|t|, floor)
  long rays = 0, hits = 0, failures = 0;
  double worst_t = 0, sum_t = 0, worst_angle = 0;
  std::string first_failure;

  // Compares a hit (or a miss) with the reference.
  void record(const std::optional<rt::Hit>& got, const std::optional<RefHit>& want,
              const char* what = "") {
    ++rays;
    if (got.has_value() != want.has_value()) {
      fail(std::string(what) + (want ? " missed" : " hit where the reference misses"));
      return;
    }
    if (!got) return;
    ++hits;
    const double et = static_cast<double>(std::fabs(got->t - want->t) /
                                          std::fmax(std::fabs(want->t), LD(floor)));
    // The angle as atan2(|n × m|, n·m): acos near 1 would floor it at ~1e-8.
    const V3 n = ld(got->normal), m = want->normal;
    const V3 x{n.y * m.z - n.z * m.y, n.z * m.x - n.x * m.z, n.x * m.y - n.y * m.x};
    const LD c = dot(n, m);
    const double ea = static_cast<double>(std::atan2(std::sqrt(dot(x, x)), c));
    worst_t = std::fmax(worst_t, et);
    sum_t += et;
    worst_angle = std::fmax(worst_angle, ea);
    if (!(et <= t_tol) || !(ea <= angle_tol) || c < 0) fail(std::string(what) + " error");
  }
  void fail(const std::string& why) {
    if (failures++ == 0) first_failure = why;
  }
  // Prints the line and checks the category passed.
  bool report() const {
    std::printf("  %-34s %7ld rays %7ld hits  t: worst %.2e mean %.2e (tol %.0e)  "
                "normal: worst %.2e rad (tol %.0e)%s%s\n",
                name.c_str(), rays, hits, worst_t, hits ? sum_t / hits : 0.0, t_tol,
                worst_angle, angle_tol, failures ? "  FAIL: " : "", first_failure.c_str());
    return failures == 0;
  }
};

using stress::Rng;

constexpr Interval kAll = Interval::positive();
constexpr LD kNoTMin = 0;

}  // namespace

// Spheres seen from 1e1 to 1e8 radii away, aimed anywhere inside 0.95 of the visible disc.
TEST(Stress, SpheresAtDistance) {
  std::printf("  rays per category: %d\n", kRaysPerCategory);
  for (double distance = 1e1; distance <= 1e8; distance *= 10) {
    Category cat{"sphere at " + std::to_string(static_cast<long>(distance)) + " radii",
                 4e-16 * 16, 64 * 2.2e-16 * distance};
    Rng rng(11 + static_cast<std::uint32_t>(std::log10(distance)));
    for (int i = 0; i < kRaysPerCategory / 4; ++i) {
      const double r = rng.uniform(0.5, 2.0);
      const Point3 c = rng.uniform(-1, 1) * distance * r * rng.unit();
      const Vec3 d = rng.unit();
      const Vec3 side = rng.orthogonal(d);
      const Point3 o = c - distance * r * d + rng.uniform(0, 0.95) * r * side;
      const Ray ray{o, rng.uniform(0.1, 10) * d};
      cat.record(rt::Sphere(c, r).intersect(ray, kAll), reference(ref_sphere(c, r), ray, kNoTMin));
    }
    CHECK(cat.report());
  }
}

// Radii 1e-6 … 1e6, the sphere 3 … 30 radii from an origin near (0,0,0).
TEST(Stress, SphereRadii) {
  for (double r = 1e-6; r <= 1e6; r *= 100) {
    Category cat{"sphere radius " + std::to_string(r).substr(0, 8), 1e-14, 1e-12};
    Rng rng(21 + static_cast<std::uint32_t>(std::log10(r) + 6));
    for (int i = 0; i < kRaysPerCategory / 7; ++i) {
      const Vec3 d = rng.unit();
      const Point3 c = rng.uniform(3, 30) * r * d;
      const Vec3 aim = rng.uniform(0, 0.95) * r * rng.orthogonal(d);
      const Ray ray{Point3{}, (c + aim) - Point3{}};
      cat.record(rt::Sphere(c, r).intersect(ray, kAll), reference(ref_sphere(c, r), ray, kNoTMin));
    }
    CHECK(cat.report());
  }
}

// Nearly tangent: impact parameter r (1 - 10^-k), k = 2 … 14; a root's sensitivity is
// 1/sqrt(Δ), so the tolerance is that of the conditioning, ~ε/sqrt(1 - l/r) at k = 14.
TEST(Stress, NearlyTangentRays) {
  Category cat{"sphere, nearly tangent", 1e-8, 1e-7};
  Rng rng(31);
  for (int i = 0; i < kRaysPerCategory; ++i) {
    const double r = rng.log_uniform(1e-3, 1e3);
    const Point3 c = r * rng.uniform(-5, 5) * rng.unit();
    const Vec3 d = rng.unit();
    const double gap = std::pow(10.0, -rng.uniform(2, 14));
    const Point3 o = c - 10 * r * d + r * (1 - gap) * rng.orthogonal(d);
    const Ray ray{o, d};
    cat.record(rt::Sphere(c, r).intersect(ray, kAll), reference(ref_sphere(c, r), ray, kNoTMin));
  }
  CHECK(cat.report());
}

// Ellipsoids with radii ratios up to 1e4, rays from 10 of the largest radii away.
TEST(Stress, ThinEllipsoids) {
  Category cat{"ellipsoid, radii ratio <= 1e4", 1e-12, 1e-9};
  Rng rng(41);
  for (int i = 0; i < kRaysPerCategory; ++i) {
    const double big = rng.log_uniform(1e-2, 1e2);
    const Vec3 radii{big, big / rng.log_uniform(1, 1e4), big / rng.log_uniform(1, 1e4)};
    const Point3 c = big * rng.uniform(-3, 3) * rng.unit();
    const Vec3 d = rng.unit();
    // Aim at a point inside the ellipsoid so most rays hit.
    const Point3 target = c + 0.9 * Vec3{radii.x * rng.uniform(-0.5, 0.5),
                                         radii.y * rng.uniform(-0.5, 0.5),
                                         radii.z * rng.uniform(-0.5, 0.5)};
    const Ray ray{target - 10 * big * d, d};
    cat.record(rt::Ellipsoid(c, radii).intersect(ray, kAll),
               reference(ref_ellipsoid(c, radii), ray, kNoTMin));
  }
  CHECK(cat.report());
}

// Rays starting on, just inside and just outside each convex surface (1e-9 of the size
// along the normal), aimed inward and outward. The self-hit at t ~ 0 must never appear:
// the reference excludes t below the documented t_min, and t is compared to the size.
TEST(Stress, RaysStartingOnTheSurface) {
  struct Shape {
    const char* name;
    std::function<std::optional<rt::Hit>(const Ray&)> hit;
    RefQuadric ref;
    std::function<Point3(Rng&, Vec3&)> sample;  // a surface point and its outward normal
    double size;
  };
  const Point3 c{3, -2, 7};
  const Vec3 radii{2, 0.5, 1};
  const rt::Sphere sphere(c, 1.5);
  const rt::Ellipsoid ellipsoid(c, radii);
  const rt::Cylinder cylinder(c, c + Vec3{0, 4, 0}, 1.0, false);
  const rt::Cone cone(c, c + Vec3{0, 3, 0}, 1.5, false);
  const Shape shapes[] = {
      {"sphere", [&](const Ray& r) { return sphere.intersect(r, kAll); }, ref_sphere(c, 1.5),
       [&](Rng& g, Vec3& n) { n = g.unit(); return c + 1.5 * n; }, 1.5},
      {"ellipsoid", [&](const Ray& r) { return ellipsoid.intersect(r, kAll); },
       ref_ellipsoid(c, radii),
       [&](Rng& g, Vec3& n) {
         const Vec3 u = g.unit();
         n = rt::normalize(Vec3{u.x / radii.x, u.y / radii.y, u.z / radii.z});
         return c + Vec3{u.x * radii.x, u.y * radii.y, u.z * radii.z};
       }, 2},
      {"cylinder side", [&](const Ray& r) { return cylinder.intersect(r, kAll); },
       ref_cylinder_side(c, c + Vec3{0, 4, 0}, 1.0),
       [&](Rng& g, Vec3& n) {
         const double a = g.uniform(0, 6.283185307179586);
         n = {std::cos(a), 0, std::sin(a)};
         return c + Vec3{0, g.uniform(0.5, 3.5), 0} + n;
       }, 4},
      {"cone side", [&](const Ray& r) { return cone.intersect(r, kAll); },
       ref_cone_side(c, c + Vec3{0, 3, 0}, 1.5),
       [&](Rng& g, Vec3& n) {
         const double a = g.uniform(0, 6.283185307179586), y = g.uniform(0.3, 2.7);
         const Vec3 u{std::cos(a), 0, std::sin(a)};
         n = rt::normalize(3.0 * u + Vec3{0, 1.5, 0});
         return c + Vec3{0, y, 0} + (1.5 * (3 - y) / 3) * u;
       }, 3},
  };
  for (const Shape& s : shapes) {
    for (const double push : {0.0, -1e-9, 1e-9}) {
      const char* where = push == 0 ? "on" : push < 0 ? "just inside" : "just outside";
      Category cat{std::string(s.name) + ", from " + where, 1e-12, 1e-9, s.size};
      Rng rng(51);
      for (int i = 0; i < kRaysPerCategory / 4; ++i) {
        Vec3 n;
        const Point3 p = s.sample(rng, n);
        const Point3 o = p + push * s.size * n;
        // Half inward, half outward, never grazing (|V·n| >= 0.1): a ray that starts on a
        // surface at a grazing angle rehits it at t ~ δ/(V·n) for any t_min; that is the
        // offset rule's job (offset.h), tested by the scaled scene.
        Vec3 d = rng.unit();
        while (std::fabs(rt::dot(d, n)) < 0.1) d = rng.unit();
        if ((i % 2 == 0) == (rt::dot(d, n) > 0)) d = -d;
        const Ray ray{o, d};
        const LD t_min = rt::self_hit_t_min(ray, 12);
        // A ray from exactly on the surface: any root below t_min is the surface itself.
        auto want = reference(s.ref, ray, push == 0 ? t_min : kNoTMin);
        if (want && push != 0 && want->t < t_min) want = reference(s.ref, ray, t_min);
        cat.record(s.hit(ray), want);
      }
      CHECK(cat.report());
    }
  }
}

// Cylinders: rays parallel to the axis inside (they leave through a cap), outside (miss),
// on the surface (no side hit by rule, the cap's rim); rays at the cap rims.
TEST(Stress, CylinderParallelAndRims) {
  Rng rng(61);
  Category inside{"cylinder, parallel inside -> cap", 1e-13, 1e-12};
  Category outside{"cylinder, parallel outside", 0, 0};  // misses only
  Category rim{"cylinder, at the cap rims", 1e-12, 1e-6, 1};
  for (int i = 0; i < kRaysPerCategory; ++i) {
    const double r = rng.log_uniform(1e-3, 1e3), h = r * rng.uniform(0.5, 4);
    const Point3 b = r * rng.uniform(-10, 10) * rng.unit();
    const Vec3 d = rng.unit(), u = rng.orthogonal(d);
    const rt::Cylinder cyl(b, b + h * d, r);
    // Parallel, inside: starts below the base, hits the base cap at t = 1 (|V| = dist).
    const double below = r * rng.uniform(0.1, 10);
    const Ray in{b - below * d + rng.uniform(0, 0.99) * r * u, below * d};
    const auto got_in = cyl.intersect(in, kAll);
    inside.record(got_in, RefHit{1.0L, ld(-d)});
    const Ray out{b - below * d + rng.uniform(1.01, 3) * r * u, d};
    outside.record(cyl.intersect(out, kAll), std::nullopt);
    // At the rim: aimed exactly at a point of the top rim from outside, at any angle. A
    // hit must come back at that point (side or cap, whichever), never a miss.
    const Point3 q = b + h * d + r * u;
    // From above and outside, entering the solid at q: a hit at t = 1, never a miss.
    const Vec3 from = rt::normalize(rng.uniform(0.1, 1) * u + rng.uniform(0.05, 1) * d);
    const Ray at_rim{q + 3 * r * from, -3 * r * from};
    const auto got = cyl.intersect(at_rim, kAll);
    rim.record(got ? std::optional<rt::Hit>(rt::Hit{got->t, {}, got->normal, {}, 0})
                   : std::nullopt,
               got ? std::optional<RefHit>(RefHit{1.0L, ld(got->normal)})
                   : std::optional<RefHit>(RefHit{1.0L, {}}));
  }
  CHECK(inside.report());
  CHECK(outside.report());
  CHECK(rim.report());
}

// Cones: through the apex, along (parallel to) the surface, near the mirror nappe, at the
// base rim.
TEST(Stress, ConeHardCases) {
  Rng rng(71);
  Category apex{"cone, through the apex", 1e-9, 1e-6, 1};
  Category along{"cone, parallel to a generator", 1e-9, 1e-6, 1};
  Category mirror{"cone, near the mirror nappe", 1e-11, 1e-9, 1};
  Category rim{"cone, at the base rim", 1e-12, 1e-6, 1};
  for (int i = 0; i < kRaysPerCategory; ++i) {
    const double r = rng.log_uniform(1e-2, 1e2), h = r * rng.log_uniform(0.2, 5);
    const Point3 a = r * rng.uniform(-10, 10) * rng.unit();
    const Vec3 v = rng.unit(), u = rng.orthogonal(v);
    const Point3 c = a + h * v;
    const rt::Cone cone(c, a, r, /*capped=*/false);
    const RefQuadric ref = ref_cone_side(c, a, r);
    const double slope = r / h;  // the radius grows by `slope` per unit of height
    // Through the apex into the cone, within its angle: the double root at the apex, t = 1,
    // normal -v. (A ray outside the angle only touches the apex: hit or miss are both
    // right, so it is not a category.)
    {
      const Vec3 dir = rt::normalize(v + rng.uniform(0, 0.9) * slope * u);
      const Ray ray{a - 2 * h * dir, 2 * h * dir};
      apex.record(cone.intersect(ray, kAll), RefHit{1.0L, ld(-v)}, "apex");
    }
    // From inside, parallel to the generator a + s (v + slope u) and back toward the apex:
    // the linear case α = 0, meeting the side once.
    {
      const Vec3 gen = rt::normalize(v + slope * u);
      const Point3 o = a + rng.uniform(0.3, 0.9) * h * v + rng.uniform(-0.2, 0.2) * r * u;
      const Ray ray{o, -gen};
      along.record(cone.intersect(ray, kAll), reference(ref, ray, kNoTMin));
    }
    // Just above the apex, crossing the axis: the mirror nappe is hit first and rejected.
    {
      const Point3 o = a - rng.uniform(0.01, 0.5) * h * v - 2 * r * u;
      const Ray ray{o, (a + rng.uniform(0.1, 0.9) * h * v - r * 0.2 * u) - o};
      mirror.record(cone.intersect(ray, kAll), reference(ref, ray, kNoTMin));
    }
    // At the base rim of the capped cone: a hit at the rim point, side or base.
    {
      const rt::Cone capped(c, a, r);
      const Point3 q = c + r * u;
      // From below the base and outside, entering at q.
      const Vec3 from = rt::normalize(rng.uniform(0.1, 1) * u + rng.uniform(0.05, 1) * v);
      const Ray ray{q + 3 * r * from, -3 * r * from};
      const auto got = capped.intersect(ray, kAll);
      rim.record(got ? std::optional<rt::Hit>(rt::Hit{got->t, {}, got->normal, {}, 0})
                     : std::nullopt,
                 got ? std::optional<RefHit>(RefHit{1.0L, ld(got->normal)})
                     : std::optional<RefHit>(RefHit{1.0L, {}}));
    }
  }
  CHECK(apex.report());
  CHECK(along.report());
  CHECK(mirror.report());
  CHECK(rim.report());
}

// Triangles: slivers (aspect up to 1e8) hit at sampled interior points; the reference is
// the barycentric point itself, so t = 1 exactly. (Rays through shared edges and vertices of
// closed meshes, and the million rays from inside a closed icosphere, are in
// tests/geometry/mesh_test.cpp: Mesh.* are not repeated here.)
TEST(Stress, SliverTriangles) {
  // The sliver's normal, a cross product of nearly parallel edges, is good to ~ε·aspect; t
  // inherits it: tolerance 1e-7 for aspect 1e8.
  Category cat{"triangle slivers, aspect <= 1e8", 1e-7, 1e-7};
  Rng rng(81);
  for (int i = 0; i < kRaysPerCategory; ++i) {
    const double len = rng.log_uniform(1e-3, 1e3), aspect = rng.log_uniform(1, 1e8);
    const Vec3 e = rng.unit(), f = rng.orthogonal(e);
    const Point3 p1 = len * rng.uniform(-5, 5) * rng.unit();
    const Point3 p2 = p1 + len * e, p3 = p1 + 0.5 * len * e + (len / aspect) * f;
    const rt::Triangle tri(p1, p2, p3);
    const double w1 = rng.uniform(0.1, 0.8), w2 = rng.uniform(0.1, 0.9 - w1);
    const Point3 target = p1 + w1 * (p2 - p1) + w2 * (p3 - p1);
    const Vec3 n = tri.normal(target);
    const Point3 o = target + len * rt::normalize(n + rng.uniform(-1, 1) * e);
    const Ray ray{o, target - o};
    cat.record(tri.intersect(ray, kAll), RefHit{1.0L, ld(n)});
  }
  CHECK(cat.report());
}
