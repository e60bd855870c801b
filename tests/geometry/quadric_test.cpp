// Tests of src/geometry/quadric.cpp: a = VᵀQV, b = 2 V·(QO + g), c = F(O), n = ∇F/||∇F||.
#include "geometry/quadric.h"

#include <array>

#include "geometry/ellipsoid.h"
#include "geometry/hit_case.h"
#include "harness/test.h"

namespace {

using geotest::HitCase;
using geotest::kInf;
using rt::Interval;
using rt::Point3;
using rt::Quadric;
using rt::Vec3;

constexpr Interval kAll{0.0, kInf};
using Coefficients = std::array<double, 10>;  // A B C D E F G H I J

TEST(Quadric, EvaluateUsesTheCoefficientOrder) {
  // At (1,2,3): 1·1 + 2·4 + 3·9 + 2·4·2 + 2·5·6 + 2·6·3 + 2·7·1 + 2·8·2 + 2·9·3 + 10
  //           = 1 + 8 + 27 + 16 + 60 + 36 + 14 + 32 + 54 + 10 = 258.
  const Quadric q(Coefficients{1, 2, 3, 4, 5, 6, 7, 8, 9, 10});
  CHECK_EQ(q.evaluate({1, 2, 3}), 258.0);
}

TEST(Quadric, UnitSphere) {
  // x² + y² + z² - 1: a = 1, b = -10, c = 24 from (0,0,5) down -z: t = 4.
  const Quadric sphere(Coefficients{1, 1, 1, 0, 0, 0, 0, 0, 0, -1});
  const std::array<HitCase, 4> cases{{
      {"down -z", {{0, 0, 5}, {0, 0, -1}}, kAll, true, 4.0, {0, 0, 1}, {0, 0, 1}},
      {"from inside", {{0, 0, 0}, {1, 0, 0}}, kAll, true, 1.0, {1, 0, 0}, {1, 0, 0}},
      {"t_min skips near root", {{0, 0, 5}, {0, 0, -1}}, {5, kInf}, true, 6.0, {0, 0, -1},
       {0, 0, -1}},
      {"miss", {{0, 2, 5}, {0, 0, -1}}, kAll, false},
  }};
  CHECK_CASES(sphere, cases);
}

TEST(Quadric, HyperboloidOfOneSheet) {
  // The README's example x² + y² - z² - 0.2 = 0.
  const Quadric q(Coefficients{1, 1, -1, 0, 0, 0, 0, 0, 0, -0.2});
  const double r = std::sqrt(0.2);
  const double k = 1.0 / std::sqrt(0.52);
  const std::array<HitCase, 4> cases{{
      // Along x at z = 0: x² = 0.2, t = 5 - √0.2; ∇F/2 = (x, y, -z) = (-√0.2, 0, 0).
      {"waist", {{-5, 0, 0}, {1, 0, 0}}, kAll, true, 5 - r, {-r, 0, 0}, {-1, 0, 0}},
      // Down the axis: -t² + 10t - 25.2 = 0 has Δ = 100 - 100.8 < 0, through the hole.
      {"down the axis", {{0, 0, 5}, {0, 0, -1}}, kAll, false},
      // Along the asymptote (1,0,1) from the centre: a = 0, b = 0, c = -0.2, never meets it.
      {"asymptote from centre", {{0, 0, 0}, {1, 0, 1}}, kAll, false},
      // From (1,0,0) along -(1,0,1): a = 0 (linear), b = -2, c = 0.8, t = 0.4,
      // P = (0.6, 0, -0.4): 0.36 - 0.16 - 0.2 = 0; ∇F/2 = (0.6, 0, 0.4).
      {"parallel to asymptote", {{1, 0, 0}, {-1, 0, -1}}, kAll, true, 0.4, {0.6, 0, -0.4},
       {0.6 * k, 0, 0.4 * k}},
  }};
  CHECK_CASES(q, cases);
}

TEST(Quadric, ParaboloidIsLinearAlongItsAxis) {
  // x² + y² - z = 0 (2I = -1). Down the axis a = 0: b = 2 (0,0,-1)·(0,0,-0.5) = 1, c = -5.
  const Quadric q(Coefficients{1, 1, 0, 0, 0, 0, 0, 0, -0.5, 0});
  const double k = 1.0 / std::sqrt(1.25);
  const std::array<HitCase, 3> cases{{
      {"vertex", {{0, 0, 5}, {0, 0, -1}}, kAll, true, 5.0, {0, 0, 0}, {0, 0, -1}},
      // At x = 1 the bowl is at z = 1: t = 4, ∇F/2 = (1, 0, -0.5).
      {"off axis", {{1, 0, 5}, {0, 0, -1}}, kAll, true, 4.0, {1, 0, 1}, {k, 0, -0.5 * k}},
      // Inside the bowl going up: the only root is t = -5.
      {"up and out", {{0, 0, 5}, {0, 0, 1}}, kAll, false},
  }};
  CHECK_CASES(q, cases);
}

TEST(Quadric, LinearTermsAlone) {
  // 2Gx + J with G = 0.5, J = -2: the plane x = 2. From 0 along (1,1,0): t = 2.
  const Quadric plane(Coefficients{0, 0, 0, 0, 0, 0, 0.5, 0, 0, -2});
  // 2Hy + J with H = 1, J = -4: y = 2; 2Iz + J with I = -1, J = 6: z = 3, ∇F/2 = (0,0,-1).
  const Quadric y2(Coefficients{0, 0, 0, 0, 0, 0, 0, 1, 0, -4});
  const Quadric z3(Coefficients{0, 0, 0, 0, 0, 0, 0, 0, -1, 6});
  const std::array<HitCase, 3> cases{{
      {"plane x = 2", {{0, 0, 0}, {1, 1, 0}}, kAll, true, 2.0, {2, 2, 0}, {1, 0, 0}},
      // a = b = 0: parallel to the plane, or (c = 0) lying in it: no single hit.
      {"parallel", {{0, 0, 0}, {0, 1, 0}}, kAll, false},
      {"in the plane", {{2, 0, 0}, {0, 1, 0}}, kAll, false},
  }};
  CHECK_CASES(plane, cases);
  const std::array<HitCase, 1> y_case{
      {{"plane y = 2", {{0, 0, 0}, {0, 1, 0}}, kAll, true, 2.0, {0, 2, 0}, {0, 1, 0}}}};
  CHECK_CASES(y2, y_case);
  const std::array<HitCase, 1> z_case{
      {{"plane z = 3", {{0, 0, 0}, {0, 0, 1}}, kAll, true, 3.0, {0, 0, 3}, {0, 0, -1}}}};
  CHECK_CASES(z3, z_case);
}

TEST(Quadric, CrossTerms) {
  // 2Dxy - 1 (D = 1): along (1,1,0), 2t² = 1, t = √½; ∇F/2 = (y, x, 0). Likewise 2Eyz - 1
  // along (0,1,1) and 2Fxz - 1 along (1,0,1).
  const double t = std::sqrt(0.5);
  const double k = std::sqrt(0.5);
  struct Row {
    Coefficients coefficients;
    Vec3 direction;
    Vec3 other_axis;  // the axis the cross term ignores
  };
  const std::array<Row, 3> rows{{
      {{0, 0, 0, 1, 0, 0, 0, 0, 0, -1}, {1, 1, 0}, {0, 0, 1}},
      {{0, 0, 0, 0, 1, 0, 0, 0, 0, -1}, {0, 1, 1}, {1, 0, 0}},
      {{0, 0, 0, 0, 0, 1, 0, 0, 0, -1}, {1, 0, 1}, {0, 1, 0}},
  }};
  for (const Row& row : rows) {
    const Quadric q(row.coefficients);
    const std::array<HitCase, 2> cases{{
        {"diagonal", {{0, 0, 0}, row.direction}, kAll, true, t, t * row.direction,
         k * row.direction},
        // Along the third axis the cross term vanishes: F = -1 everywhere on the ray.
        {"along the other axis", {{0, 0, 0}, row.other_axis}, kAll, false},
    }};
    CHECK_CASES(q, cases);
  }
}

TEST(Quadric, SingularPointFacesTheRay) {
  // The double cone x² + y² - z² = 0 from (-1,0,0) along +x: (t - 1)² = 0, the apex at t = 1,
  // where ∇F = 0. The hit reports -V/|V| and normal() the zero vector.
  const Quadric cone(Coefficients{1, 1, -1, 0, 0, 0, 0, 0, 0, 0});
  const std::array<HitCase, 1> cases{
      {{"through the apex", {{-1, 0, 0}, {2, 0, 0}}, kAll, true, 0.5, {0, 0, 0}, {-1, 0, 0}}}};
  CHECK_CASES(cone, cases);
  CHECK_EQ(cone.normal({0, 0, 0}), (Vec3{0, 0, 0}));
}

// (x-1)²/4 + (y-2)² + (z-3)² = 1, times 4: x² + 4y² + 4z² - 2x - 16y - 24z + 49 = 0.
const Coefficients kShiftedEllipsoid{1, 4, 4, 0, 0, 0, -1, -8, -12, 49};

TEST(Quadric, Centre) {
  // -Q⁻¹ g = -(1, 1/4, 1/4) ⊙ (-1, -8, -12) = (1, 2, 3).
  CHECK(geotest::near(Quadric(kShiftedEllipsoid).centre(), Point3{1, 2, 3}, 1e-14));
  // (x-1)² + y² - z² - 0.2: the hyperboloid's centre (1, 0, 0).
  CHECK(geotest::near(Quadric(Coefficients{1, 1, -1, 0, 0, 0, -1, 0, 0, 0.8}).centre(),
                      Point3{1, 0, 0}, 1e-14));
  // A paraboloid's Q is singular: the documented fallback is the origin.
  CHECK_EQ(Quadric(Coefficients{1, 1, 0, 0, 0, 0, 3, 0, -0.5, 0}).centre(), (Point3{0, 0, 0}));
}

TEST(Quadric, Bounds) { CHECK(!Quadric(kShiftedEllipsoid).bounds().is_finite()); }

// The quadric written from an ellipsoid agrees with the Ellipsoid shape on every ray.
TEST(Quadric, AgreesWithEllipsoid) {
  geotest::Sampler rng(555);
  const Quadric q(kShiftedEllipsoid);
  const rt::Ellipsoid e({1, 2, 3}, {2, 1, 1});
  int hits = 0;
  for (int i = 0; i < 1000; ++i) {
    const Point3 o = Point3{1, 2, 3} + 5.0 * rng.unit_vector();
    const rt::Ray ray{o, Point3{1, 2, 3} + 1.5 * rng.unit_vector() - o};
    const auto a = q.intersect(ray, kAll);
    const auto b = e.intersect(ray, kAll);
    // Rays within rounding of tangency may disagree on hit or miss; skip those.
    if (a.has_value() != b.has_value()) {
      CHECK(std::fabs(rt::dot(b ? b->normal : a->normal, rt::normalize(ray.direction))) < 1e-6);
      continue;
    }
    if (!a) continue;
    ++hits;
    CHECK(geotest::near(a->t, b->t, 1e-10));
    CHECK(geotest::near(a->normal, b->normal, 1e-8));
    CHECK(geotest::near(q.normal(a->point), a->normal, 1e-12));
  }
  CHECK(hits > 300);
}

// Property: random quadrics made to pass through P = O + t* V (J chosen so F(P) = 0). The
// nearest hit is at t* or before it, F vanishes there, and the normal is along the gradient
// taken by central differences.
TEST(Quadric, RandomQuadricsThroughAPoint) {
  geotest::Sampler rng(2024);
  int at_target = 0;
  for (int i = 0; i < 2000; ++i) {
    Coefficients k{};
    for (int j = 0; j < 9; ++j) k[j] = rng.uniform(-1, 1);
    const Point3 o = 3.0 * rng.unit_vector();
    const Vec3 v = rng.uniform(0.5, 2) * rng.unit_vector();
    const double t_star = rng.uniform(0.5, 5);
    const Point3 p = o + t_star * v;
    k[9] = -Quadric(k).evaluate(p);  // F(P) = 0 now; k[9] was 0
    const Quadric q(k);

    const auto hit = q.intersect({o, v}, kAll);
    REQUIRE(hit.has_value());
    CHECK(hit->t <= t_star * (1 + 1e-9));
    if (geotest::near(hit->t, t_star, 1e-9)) ++at_target;
    // |F| relative to the size of its terms at the point, about (1 + |P|)².
    const double scale = (1 + rt::length(hit->point)) * (1 + rt::length(hit->point));
    CHECK(std::fabs(q.evaluate(hit->point)) <= 1e-9 * scale);

    const double h = 1e-6;
    const Point3 x = hit->point;
    const Vec3 fd{q.evaluate(x + Vec3{h, 0, 0}) - q.evaluate(x - Vec3{h, 0, 0}),
                  q.evaluate(x + Vec3{0, h, 0}) - q.evaluate(x - Vec3{0, h, 0}),
                  q.evaluate(x + Vec3{0, 0, h}) - q.evaluate(x - Vec3{0, 0, h})};
    if (rt::length(fd) > 1e-3 * h) CHECK(geotest::near(hit->normal, rt::normalize(fd), 1e-5));
  }
  // Most of the time P is the nearest root.
  CHECK(at_target > 1000);
}

}  // namespace
