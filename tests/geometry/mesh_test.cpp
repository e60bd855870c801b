// Tests of src/geometry/mesh.cpp: the watertight ray-triangle test (hand-computed cases,
// shared vertices and edges, a million rays from inside a closed icosphere, agreement with
// the handout's same-sign Triangle away from edges) and the Mesh shape built on it.
#include "geometry/mesh.h"

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <optional>
#include <random>
#include <utility>
#include <vector>

#include "geometry/triangle.h"
#include "harness/test.h"

namespace {

using rt::Interval;
using rt::Mesh;
using rt::MeshData;
using rt::MeshShading;
using rt::MeshTriangle;
using rt::Point3;
using rt::Ray;
using rt::Vec3;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr Interval kPositive{0.0, kInf};

// ---- Test meshes -----------------------------------------------------------------------

MeshTriangle tri(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  MeshTriangle t;
  t.v = {a, b, c};
  return t;
}

// The unit icosphere: an icosahedron whose faces are split in four `levels` times, new
// vertices pushed onto the sphere. 20·4^levels triangles, wound counter-clockwise seen
// from outside; closed, every edge shared by exactly two triangles.
MeshData icosphere(int levels) {
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  MeshData mesh;
  const double raw[12][3] = {{-1, phi, 0}, {1, phi, 0}, {-1, -phi, 0}, {1, -phi, 0},
                             {0, -1, phi}, {0, 1, phi}, {0, -1, -phi}, {0, 1, -phi},
                             {phi, 0, -1}, {phi, 0, 1}, {-phi, 0, -1}, {-phi, 0, 1}};
  for (const auto& p : raw) mesh.positions.push_back(rt::normalize({p[0], p[1], p[2]}));
  const std::uint32_t faces[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                      {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                      {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                      {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (const auto& f : faces) mesh.triangles.push_back(tri(f[0], f[1], f[2]));
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoints;
    const auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      const auto it = midpoints.find(key);
      if (it != midpoints.end()) return it->second;
      const std::uint32_t index = static_cast<std::uint32_t>(mesh.positions.size());
      mesh.positions.push_back(rt::normalize(mesh.positions[a] + mesh.positions[b]));
      midpoints.emplace(key, index);
      return index;
    };
    std::vector<MeshTriangle> finer;
    for (const MeshTriangle& t : mesh.triangles) {
      const std::uint32_t a = t.v[0], b = t.v[1], c = t.v[2];
      const std::uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      finer.push_back(tri(a, ab, ca));
      finer.push_back(tri(b, bc, ab));
      finer.push_back(tri(c, ca, bc));
      finer.push_back(tri(ab, bc, ca));
    }
    mesh.triangles = std::move(finer);
  }
  return mesh;
}

// A point uniformly distributed in the ball of radius r about the origin.
Point3 in_ball(std::mt19937& rng, double r) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (;;) {
    const Point3 p{u(rng), u(rng), u(rng)};
    if (rt::length_squared(p) <= 1.0) return r * p;
  }
}

// A direction uniformly distributed on the sphere (not normalised to unit length on
// purpose: t is in units of |V| and nothing may assume |V| = 1).
Vec3 any_direction(std::mt19937& rng) {
  std::normal_distribution<double> g;
  for (;;) {
    const Vec3 d{g(rng), g(rng), g(rng)};
    if (rt::length_squared(d) > 1e-12) return d;
  }
}

const Point3& vertex(const MeshData& m, std::uint32_t face, int k) {
  return m.positions[m.triangles[face].v[k]];
}

// Every triangle's watertight hit on the ray, by brute force: the t of each hit.
std::vector<double> all_hits(const MeshData& m, const Ray& ray, Interval range) {
  const rt::WatertightRay wray(ray);
  std::vector<double> ts;
  for (std::uint32_t f = 0; f < m.triangles.size(); ++f) {
    if (auto h = rt::intersect_watertight(wray, vertex(m, f, 0), vertex(m, f, 1), vertex(m, f, 2),
                                          range)) {
      ts.push_back(h->t);
    }
  }
  return ts;
}

// ---- The watertight test on single triangles ---------------------------------------------

struct TriangleCase {
  const char* name;
  Ray ray;
  Interval range;
  bool hit;
  double t = 0.0;
  std::array<double, 3> b{};  // barycentrics of p0, p1, p2
};

TEST(Watertight, HandComputedTable) {
  // p0 p1 p2 counter-clockwise seen from +z.
  const Point3 p0{0, 0, 0}, p1{1, 0, 0}, p2{0, 1, 0};
  const Vec3 down{0, 0, -1};
  const std::array<TriangleCase, 12> cases{{
      {"inside", {{0.25, 0.25, 1}, down}, kPositive, true, 1.0, {0.5, 0.25, 0.25}},
      {"from behind", {{0.25, 0.25, -2}, {0, 0, 1}}, kPositive, true, 2.0, {0.5, 0.25, 0.25}},
      {"unnormalised V: t in units of |V|",
       {{0.25, 0.25, 1}, {0, 0, -4}},
       kPositive,
       true,
       0.25,
       {0.5, 0.25, 0.25}},
      {"vertex p1", {{1, 0, 1}, down}, kPositive, true, 1.0, {0, 1, 0}},
      {"edge p1-p2", {{0.5, 0.5, 1}, down}, kPositive, true, 1.0, {0, 0.5, 0.5}},
      {"just outside the hypotenuse", {{0.5, 0.5000001, 1}, down}, kPositive, false},
      {"outside", {{1, 1, 1}, down}, kPositive, false},
      {"behind the origin", {{0.25, 0.25, 1}, {0, 0, 1}}, kPositive, false},
      {"beyond t_max", {{0.25, 0.25, 1}, down}, {0.0, 0.5}, false},
      {"t_max inclusive", {{0.25, 0.25, 1}, down}, {0.0, 1.0}, true, 1.0, {0.5, 0.25, 0.25}},
      {"parallel, in the plane", {{-1, 0.25, 0}, {1, 0, 0}}, kPositive, false},
      {"oblique", {{0, 0, 1}, {0.25, 0.25, -1}}, kPositive, true, 1.0, {0.5, 0.25, 0.25}},
  }};
  for (const TriangleCase& c : cases) {
    TEST_CONTEXT("case \"" << c.name << "\"");
    const auto h = rt::intersect_watertight(rt::WatertightRay(c.ray), p0, p1, p2, c.range);
    CHECK_EQ(h.has_value(), c.hit);
    if (!h || !c.hit) continue;
    CHECK_NEAR(h->t, c.t, 1e-15);
    CHECK_NEAR(h->b0, c.b[0], 1e-15);
    CHECK_NEAR(h->b1, c.b[1], 1e-15);
    CHECK_NEAR(h->b2, c.b[2], 1e-15);
    CHECK_NEAR(h->b0 + h->b1 + h->b2, 1.0, 1e-15);
  }
  // A zero direction never hits.
  CHECK(!rt::WatertightRay(Ray{{0.25, 0.25, 1}, {0, 0, 0}}).valid);
}

// A flat grid of unit squares, each split into two triangles, in the plane z = 0: every
// grid coordinate is exact, so rays aimed at grid vertices and edges make edge functions
// exactly zero and exercise the long-double fallback and the tie rule.
MeshData grid(int n) {
  MeshData m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.positions.push_back({double(i), double(j), 0.0});
  const auto at = [n](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.triangles.push_back(tri(at(i, j), at(i + 1, j), at(i + 1, j + 1)));
      m.triangles.push_back(tri(at(i, j), at(i + 1, j + 1), at(i, j + 1)));
    }
  return m;
}

TEST(Watertight, GridVerticesAndEdgesNeverMissed) {
  const MeshData g = grid(4);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  int rays = 0, misses = 0, spread = 0;
  // Targets: every interior vertex, every interior edge midpoint (horizontal, vertical and
  // diagonal), hit from random eyes above and below the plane.
  std::vector<Point3> targets;
  for (int j = 1; j < 4; ++j)
    for (int i = 1; i < 4; ++i) targets.push_back({double(i), double(j), 0});
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      targets.push_back({i + 0.5, double(j), 0});
      targets.push_back({double(i), j + 0.5, 0});
      targets.push_back({i + 0.5, j + 0.5, 0});
    }
  for (const Point3& target : targets) {
    if (target.x <= 0 || target.y <= 0) continue;  // the outer boundary is not shared
    for (int k = 0; k < 50; ++k) {
      const Point3 eye{target.x + u(rng), target.y + u(rng), (k % 2 ? 1 : -1) * (1 + u(rng) + 3)};
      const Ray ray{eye, target - eye};
      const std::vector<double> ts = all_hits(g, ray, kPositive);
      ++rays;
      if (ts.empty()) {
        ++misses;
        continue;
      }
      const auto [lo, hi] = std::minmax_element(ts.begin(), ts.end());
      if (*hi - *lo > 1e-15) ++spread;
    }
  }
  std::printf("  grid: %d rays at shared vertices and edges, %d misses, %d at two t\n", rays,
              misses, spread);
  CHECK_EQ(misses, 0);
  CHECK_EQ(spread, 0);
}

// ---- The closed icosphere ----------------------------------------------------------------

TEST(Watertight, IcosphereIsClosedAndOutward) {
  const MeshData m = icosphere(3);
  CHECK_EQ(m.triangles.size(), std::size_t{1280});
  CHECK_EQ(m.positions.size(), std::size_t{642});
  // Closed: every directed edge appears once and its reverse once.
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (const MeshTriangle& t : m.triangles)
    for (int k = 0; k < 3; ++k) ++edges[{t.v[k], t.v[(k + 1) % 3]}];
  int bad = 0;
  for (const auto& [e, count] : edges) {
    if (count != 1 || edges.count({e.second, e.first}) != 1) ++bad;
  }
  CHECK_EQ(bad, 0);
  // Outward: each face normal points away from the centre.
  for (std::uint32_t f = 0; f < m.triangles.size(); ++f) {
    const Vec3 n = rt::cross(vertex(m, f, 1) - vertex(m, f, 0), vertex(m, f, 2) - vertex(m, f, 0));
    CHECK(rt::dot(n, vertex(m, f, 0)) > 0.0);
  }
}

// The figure: a million seeded rays from inside a closed mesh, all must hit. An
// unoptimised build under the sanitizers needs about 16 µs a ray (16 s for a million), so
// it casts 200k, still over a hundred per triangle; the figure is printed either way.
#ifdef NDEBUG
constexpr int kInsideRays = 1'000'000;
#else
constexpr int kInsideRays = 200'000;
#endif

TEST(Watertight, MillionRaysFromInsideIcosphereAllHit) {
  const Mesh mesh(icosphere(3));
  std::mt19937 rng(20130601);
  int misses = 0;
  rt::BvhStats stats;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < kInsideRays; ++i) {
    // Origins up to 0.9 of the radius: the inscribed sphere of the level-3 icosphere has
    // radius > 0.98, so every origin is strictly inside.
    const Ray ray{in_ball(rng, 0.9), any_direction(rng)};
    const auto hit = mesh.intersect_counted(ray, kPositive, &stats);
    if (!hit) ++misses;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "  icosphere (1280 triangles): %d rays from inside, %d misses, %.2f s, "
      "%.1f nodes/ray\n",
      kInsideRays, misses, seconds, double(stats.nodes_visited) / kInsideRays);
  CHECK_EQ(misses, 0);
}

TEST(Watertight, RaysAtSharedVerticesAndEdgeMidpointsHitOnce) {
  const MeshData m = icosphere(2);
  const Mesh mesh(m);
  std::mt19937 rng(11);
  // Aim points: every vertex, every edge's midpoint, and random points along edges.
  std::vector<Point3> targets(m.positions.begin(), m.positions.end());
  std::uniform_real_distribution<double> s(0.0, 1.0);
  for (const MeshTriangle& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      const Point3& a = m.positions[t.v[k]];
      const Point3& b = m.positions[t.v[(k + 1) % 3]];
      targets.push_back(0.5 * (a + b));
      const double w = s(rng);
      targets.push_back((1 - w) * a + w * b);
    }
  int rays = 0, misses = 0, mesh_misses = 0, spread = 0;
  for (const Point3& target : targets) {
    for (int k = 0; k < 4; ++k) {
      const Point3 eye = k == 0 ? Point3{} : in_ball(rng, 0.9);
      const Ray ray{eye, target - eye};
      const std::vector<double> ts = all_hits(m, ray, kPositive);
      ++rays;
      if (ts.empty()) ++misses;
      if (!mesh.intersect(ray, kPositive)) ++mesh_misses;
      // From inside a convex mesh the ray leaves once: hits on several triangles must be
      // the same point (a shared vertex or edge), never two different t.
      if (!ts.empty()) {
        const auto [lo, hi] = std::minmax_element(ts.begin(), ts.end());
        if (*hi - *lo > 1e-12 * *hi) ++spread;
      }
    }
  }
  std::printf("  icosphere: %d rays at vertices and edges, %d misses, %d at two t\n", rays, misses,
              spread);
  CHECK_EQ(misses, 0);
  CHECK_EQ(mesh_misses, 0);
  CHECK_EQ(spread, 0);
}

// The handout's same-sign Triangle and the watertight test agree wherever the ray is not
// within rounding of an edge: same hit or miss, and the same t.
TEST(Watertight, AgreesWithSameSignTriangleAwayFromEdges) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int compared = 0, disagreements = 0;
  double worst_t = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const Point3 p0{u(rng), u(rng), u(rng)}, p1{u(rng), u(rng), u(rng)}, p2{u(rng), u(rng), u(rng)};
    const Vec3 n = rt::cross(p1 - p0, p2 - p0);
    if (rt::length(n) < 1e-3) continue;  // slivers are the stress suite's business
    const Ray ray{{3 * u(rng), 3 * u(rng), 3 * u(rng)}, any_direction(rng)};
    // Where does the ray meet the plane, and how far is that from the nearest edge line?
    const double vn = rt::dot(ray.direction, n);
    if (std::fabs(vn) < 1e-3 * rt::length(ray.direction) * rt::length(n)) continue;
    const double t_plane = rt::dot(p0 - ray.origin, n) / vn;
    const Point3 p = ray.at(t_plane);
    const Point3 v[3] = {p0, p1, p2};
    double edge_distance = kInf;
    for (int k = 0; k < 3; ++k) {
      const Vec3 e = v[(k + 1) % 3] - v[k];
      edge_distance = std::min(edge_distance, rt::length(rt::cross(e, p - v[k])) / rt::length(e));
    }
    if (edge_distance < 1e-9) continue;
    const rt::Triangle same_sign(p0, p1, p2);
    const auto a = same_sign.intersect(ray, kPositive);
    const auto b = rt::intersect_watertight(rt::WatertightRay(ray), p0, p1, p2, kPositive);
    ++compared;
    if (a.has_value() != b.has_value()) {
      ++disagreements;
      continue;
    }
    if (a) worst_t = std::max(worst_t, std::fabs(a->t - b->t) / std::max(1.0, a->t));
  }
  std::printf("  same-sign vs watertight: %d compared, %d disagree, worst relative t %.3g\n",
              compared, disagreements, worst_t);
  CHECK(compared > 10000);
  CHECK_EQ(disagreements, 0);
  CHECK(worst_t < 1e-12);
}

// ---- The Mesh shape ------------------------------------------------------------------------

TEST(Mesh, HitCarriesFaceNormalPointAndT) {
  const MeshData m = icosphere(2);
  const Mesh mesh(m);
  CHECK_EQ(std::string(mesh.kind_name()), std::string("mesh"));
  std::mt19937 rng(3);
  for (int i = 0; i < 2000; ++i) {
    const Point3 eye = 3.0 * rt::normalize(any_direction(rng));
    const Ray ray{eye, in_ball(rng, 0.5) - eye};
    const auto hit = mesh.intersect(ray, kPositive);
    REQUIRE(hit.has_value());
    const Point3 &p0 = vertex(m, hit->face, 0), &p1 = vertex(m, hit->face, 1),
                 &p2 = vertex(m, hit->face, 2);
    const Vec3 n = rt::normalize(rt::cross(p1 - p0, p2 - p0));
    CHECK(rt::length(hit->normal - n) < 1e-15);
    CHECK(rt::dot(hit->normal, ray.direction) < 0.0);  // outward, and we come from outside
    CHECK(rt::length(hit->point - ray.at(hit->t)) < 1e-14);
    CHECK(std::fabs(rt::dot(hit->point - p0, n)) < 1e-15);  // on the face's plane
    CHECK(hit->shading_normal == hit->normal);              // Auto, no normals given
    // The nearest: a brute-force loop finds nothing closer.
    const std::vector<double> ts = all_hits(m, ray, kPositive);
    CHECK_EQ(*std::min_element(ts.begin(), ts.end()), hit->t);
    CHECK(mesh.occluded(ray, {0.0, hit->t}));
    CHECK(!mesh.occluded(ray, {0.0, 0.99 * hit->t}));
  }
}

TEST(Mesh, SmoothShadingInterpolatesNormals) {
  // Computed area-weighted normals on a sphere are close to the radial direction, and
  // interpolate continuously; flat shading ignores the file's normals.
  const Mesh smooth(icosphere(3), MeshShading::Smooth);
  std::mt19937 rng(9);
  double worst_smooth = 0.0, worst_flat = 0.0;
  const Mesh flat(icosphere(3), MeshShading::Auto);
  for (int i = 0; i < 2000; ++i) {
    const Ray ray{in_ball(rng, 0.5), any_direction(rng)};
    const auto hs = smooth.intersect(ray, kPositive);
    const auto hf = flat.intersect(ray, kPositive);
    REQUIRE(hs && hf);
    CHECK_NEAR(rt::length(hs->shading_normal), 1.0, 1e-15);
    const Vec3 radial = rt::normalize(hs->point);
    worst_smooth = std::max(worst_smooth, rt::length(hs->shading_normal - radial));
    worst_flat = std::max(worst_flat, rt::length(hf->shading_normal - radial));
    CHECK(hs->normal == hf->normal);  // the geometric normal is shading-independent
  }
  std::printf("  smooth vs radial: worst %.3g (flat: %.3g)\n", worst_smooth, worst_flat);
  CHECK(worst_smooth < 0.25 * worst_flat);

  // Given normals: with all three corners pointing +z the shading normal is +z (Auto and
  // Smooth), and the geometric one is the winding's (Flat ignores the given ones).
  MeshData m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.normals = {{0, 0.6, 0.8}, {0, 0, 2}, {0.6, 0, 0.8}};
  MeshTriangle t = tri(0, 1, 2);
  t.n = {0, 1, 2};
  m.triangles = {t};
  const Ray down{{0.25, 0.25, 1}, {0, 0, -1}};
  const auto auto_hit = Mesh(m).intersect(down, kPositive);
  const auto flat_hit = Mesh(m, MeshShading::Flat).intersect(down, kPositive);
  REQUIRE(auto_hit && flat_hit);
  // b = (0.5, 0.25, 0.25): 0.5·(0,.6,.8) + 0.25·(0,0,1) + 0.25·(.6,0,.8) = (.15,.3,.85).
  CHECK(rt::length(auto_hit->shading_normal - rt::normalize(Vec3{0.15, 0.3, 0.85})) < 1e-15);
  CHECK(flat_hit->shading_normal == (Vec3{0, 0, 1}));
}

TEST(Mesh, DegenerateTrianglesAreSkippedAndCounted) {
  MeshData m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}, {kInf, 0, 0}, {0, 0, 2e30}};
  m.triangles = {tri(0, 1, 2),
                 tri(0, 1, 3) /* collinear */,
                 tri(1, 1, 2) /* repeated */,
                 tri(0, 4, 2) /* non-finite */,
                 tri(2, 1, 0),
                 tri(0, 1, 5) /* beyond what the BVH takes */};
  const Mesh mesh(m);
  CHECK_EQ(mesh.degenerate_count(), std::size_t{4});
  CHECK_EQ(mesh.triangle_count(), std::size_t{6});
  CHECK_EQ(mesh.bvh().primitive_count(), std::size_t{2});
  CHECK(mesh.bounds().is_finite());
  CHECK(mesh.bounds().hi == (Point3{1, 1, 0}));
  // A ray along the collinear triangle's line hits nothing but the good ones.
  const auto hit = mesh.intersect({{0.2, 0.2, 1}, {0, 0, -1}}, kPositive);
  REQUIRE(hit.has_value());
  CHECK(hit->face == 0u);  // faces 0 and 4 tie at t = 1; the lower index wins
  CHECK(!mesh.intersect({{1.5, 0, 1}, {0, 0, -1}}, kPositive).has_value());
}

TEST(Mesh, PartAndMaterialNames) {
  MeshData m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.part_names = {"", "lid"};
  m.material_names = {"", "red"};
  MeshTriangle a = tri(0, 1, 2), b = tri(0, 1, 3);
  b.part = 1;
  b.material = 1;
  m.triangles = {a, b};
  const Mesh mesh(m);
  CHECK_EQ(std::string(mesh.part_name(1)), std::string("lid"));
  CHECK_EQ(std::string(mesh.material_name(1)), std::string("red"));
  CHECK_EQ(std::string(mesh.part_name(0)), std::string(""));
  const auto hit = mesh.intersect({{0.2, -1, 0.2}, {0, 1, 0}}, kPositive);
  REQUIRE(hit.has_value());
  CHECK_EQ(hit->face, 1u);
  CHECK(rt::length(mesh.normal({0.2, 0.01, 0.2}) - Vec3{0, -1, 0}) < 1e-15);
  CHECK(rt::length(mesh.normal({0.2, 0.2, -0.01}) - Vec3{0, 0, 1}) < 1e-15);
}

TEST(Mesh, EmptyMeshHitsNothing) {
  const Mesh mesh(MeshData{});
  CHECK(!mesh.intersect({{0, 0, 1}, {0, 0, -1}}, kPositive).has_value());
  CHECK(!mesh.occluded({{0, 0, 1}, {0, 0, -1}}, kPositive));
  CHECK(mesh.bounds().empty());
}

}  // namespace

namespace {

// The closest hit over every triangle of `data` by intersect_watertight alone, ties to the
// lower face: what Mesh::intersect must answer through its BVH and its leaf-ordered corners.
struct Reference {
  bool hit = false;
  std::uint32_t face = 0;
  double t = 0.0;
};
Reference reference_hit(const MeshData& data, const Ray& ray, Interval range) {
  const rt::WatertightRay wray(ray);
  Reference best;
  for (std::uint32_t f = 0; f < data.triangles.size(); ++f) {
    const auto& v = data.triangles[f].v;
    const auto h = rt::intersect_watertight(wray, data.positions[v[0]], data.positions[v[1]],
                                            data.positions[v[2]], range);
    if (!h || (best.hit && h->t == range.max && f > best.face)) continue;
    best = {true, f, h->t};
    range.max = h->t;
  }
  return best;
}

// Traces every ray through `mesh` (closest hit and any-hit) and through the brute-force loop
// over `data`: checks that they agree (hit or miss, face, t to the bit) and returns the hits.
// Both node tests run (bvh.h: the baseline lanes, then AVX2's where the CPU has it), so the
// two paths agree ray for ray as well.
int hits_agreeing_with_brute_force(const MeshData& data, const Mesh& mesh,
                                   const std::vector<Ray>& rays) {
  int differ = 0, hits = 0;
  const bool was = rt::bvh_detail::use_wide_lanes(false);
  for (const bool wide : {false, true}) {
    rt::bvh_detail::use_wide_lanes(wide);
    hits = 0;
    for (const Ray& ray : rays) {
      const Reference want = reference_hit(data, ray, kPositive);
      const std::optional<rt::Hit> got = mesh.intersect(ray, kPositive);
      hits += want.hit;
      if (got.has_value() != want.hit || (got && (got->face != want.face || got->t != want.t)))
        ++differ;
      if (mesh.occluded(ray, kPositive) != want.hit) ++differ;
    }
    std::printf("  %s lanes: %zu rays, %d hits, %d differ from the reference so far\n",
                rt::bvh_detail::wide_lanes() ? "AVX2" : "baseline", rays.size(), hits, differ);
  }
  rt::bvh_detail::use_wide_lanes(was);
  CHECK_EQ(differ, 0);
  return hits;
}

}  // namespace

TEST(Mesh, AgreesWithBruteForceRayForRay) {
  // Seeded random rays in every direction (all six axis permutations of the watertight
  // test), rays at vertices (apex) from far off, at edge midpoints, and grazing along an
  // edge: the same hit or miss, the same face and exactly the same t, since the mesh runs
  // the same arithmetic on copies of the same corners; any-hit agrees too.
  const MeshData data = icosphere(2);
  const Mesh mesh(data, MeshShading::Flat);
  std::mt19937 rng(2024);
  std::normal_distribution<double> g;
  std::vector<Ray> rays;
  for (int i = 0; i < 3000; ++i) {
    const Point3 o{g(rng) * 2, g(rng) * 2, g(rng) * 2};
    rays.push_back({o, Vec3{g(rng), g(rng), g(rng)}});
  }
  for (const MeshTriangle& t : data.triangles) {
    const Point3 &a = data.positions[t.v[0]], &b = data.positions[t.v[1]];
    const Point3 far{1e6 * g(rng), 1e6 * g(rng), 1e6 * g(rng)};
    const Point3 mid = 0.5 * (a + b);
    rays.push_back({far, a - far});              // at a vertex, from far off
    rays.push_back({3.0 * mid, -mid});           // at an edge's midpoint
    rays.push_back({a - 2.0 * (b - a), b - a});  // grazing: along an edge
  }
  const int hits = hits_agreeing_with_brute_force(data, mesh, rays);
  CHECK(hits > 1000);
}

TEST(Mesh, ThinOverlappingTrianglesAgreeWithBruteForce) {
  // Long slivers across a unit circle at random angles and heights, whose boxes all
  // overlap: nodes where two, three or four children are entered at close t, so every
  // branch of the traversal's ordering (one child, two, the sort) runs. Seeded rays from
  // the front and from random places, rays at apexes and along a sliver's long edge: the
  // same hit or miss, face and t as the brute-force loop, and the same any-hit answer.
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  MeshData data;
  for (std::uint32_t i = 0; i < 600; ++i) {
    const double angle = 6.283185307179586 * unit(rng), z = unit(rng) - 0.5;
    const double c = std::cos(angle), s = std::sin(angle);
    data.positions.push_back({c + 0.004 * s, s - 0.004 * c, z});
    data.positions.push_back({c - 0.004 * s, s + 0.004 * c, z});
    data.positions.push_back({-c, -s, z + 0.01 * (unit(rng) - 0.5)});
    MeshTriangle t;
    t.v = {3 * i, 3 * i + 1, 3 * i + 2};
    data.triangles.push_back(t);
  }
  const Mesh mesh(data, MeshShading::Flat);
  std::normal_distribution<double> g;
  std::vector<Ray> rays;
  for (int i = 0; i < 2000; ++i) {
    rays.push_back({{0.0, 0.0, 2.6}, Vec3{0.4 * (unit(rng) - 0.5), 0.4 * (unit(rng) - 0.5), -1}});
    rays.push_back({{2 * g(rng), 2 * g(rng), 2 * g(rng)}, Vec3{g(rng), g(rng), g(rng)}});
  }
  for (std::size_t i = 0; i < data.triangles.size(); i += 3) {
    const Point3 &a = data.positions[3 * i], &apex = data.positions[3 * i + 2];
    rays.push_back({{0.1 * g(rng), 0.1 * g(rng), 3.0}, apex - Point3{0.0, 0.0, 3.0}});
    rays.push_back({a + 2.0 * (a - apex), apex - a});  // grazing: along the long edge
  }
  const int hits = hits_agreeing_with_brute_force(data, mesh, rays);
  CHECK(hits > 1500);
}

// Mesh::predicted_bytes (before the build) against Mesh::memory_bytes (after), on the two
// ends the guess lies between: a grid (few BVH nodes a triangle) and a soup of small scattered
// triangles (more); flat and with the normals `smooth` adds. The guess is within a margin of
// what the mesh holds (-15% to +20%), so that meshes that fit a store budget are kept.
TEST(Mesh, PredictedBytesAgreeWithMemoryBytes) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> coordinate(0.0, 100.0), offset(0.0, 0.5);
  MeshData soup;
  for (std::uint32_t k = 0; k < 60000; ++k) {
    const Point3 p{coordinate(random), coordinate(random), coordinate(random)};
    soup.positions.push_back(p);
    soup.positions.push_back(p + Vec3{offset(random) + 0.1, offset(random), 0});
    soup.positions.push_back(p + Vec3{0, offset(random), offset(random) + 0.1});
    soup.triangles.push_back(tri(3 * k, 3 * k + 1, 3 * k + 2));
  }
  const std::pair<const char*, MeshData> cases[] = {{"grid", grid(200)}, {"soup", soup}};
  for (const auto& [name, data] : cases) {
    for (const MeshShading shading : {MeshShading::Flat, MeshShading::Smooth}) {
      MeshData copy = data;  // the capacities the Mesh will hold
      const double predicted = static_cast<double>(Mesh::predicted_bytes(copy, shading));
      const double held = static_cast<double>(Mesh(std::move(copy), shading).memory_bytes());
      std::printf("  %s %s: predicted %.0f, holds %.0f bytes (%.3f)\n", name,
                  shading == MeshShading::Smooth ? "smooth" : "flat", predicted, held,
                  predicted / held);
      TEST_CONTEXT(name << (shading == MeshShading::Smooth ? " smooth" : " flat"));
      CHECK(predicted >= 0.85 * held && predicted <= 1.20 * held);  // grid 1.15, soup 0.96
    }
  }
}
