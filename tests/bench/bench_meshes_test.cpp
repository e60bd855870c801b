// Tests of src/bench/bench_meshes.cpp: the generated meshes have the triangle counts that
// `rayterm bench scaling`, the README's figures and tests/tools/compare_embree rely on.
#include "bench/bench_meshes.h"

#include <cmath>
#include <cstddef>

#include "harness/test.h"

namespace {

TEST(BenchMeshes, BumpySphereHasTwoTrianglesPerQuad) {
  // stacks x 2·stacks quads, two triangles each: 30 stacks are the 3,600-triangle mesh.
  for (const int stacks : {2, 30}) {
    TEST_CONTEXT("stacks " << stacks);
    const rt::MeshData m = rt::bumpy_sphere(stacks);
    CHECK_EQ(m.triangles.size(), static_cast<std::size_t>(4 * stacks * stacks));
    // r = 1 + 0.08 sin(7θ) sin(9φ) stays within [0.92, 1.08].
    for (const rt::Point3& p : m.positions) CHECK(std::fabs(rt::length(p) - 1.0) <= 0.08 + 1e-12);
  }
}

TEST(BenchMeshes, IcosphereHasTwentyTimesFourToTheLevelsTriangles) {
  for (const int levels : {0, 1, 3}) {
    TEST_CONTEXT("levels " << levels);
    const rt::MeshData m = rt::icosphere(levels);
    CHECK_EQ(m.triangles.size(), static_cast<std::size_t>(20) << (2 * levels));
    for (const rt::Point3& p : m.positions) CHECK_NEAR(rt::length(p), 1.0, 1e-12);
  }
}

TEST(BenchMeshes, RaysAre200By120FromTheEye) {
  const std::vector<rt::Ray> rays = rt::mesh_bench_rays();
  CHECK_EQ(rays.size(), std::size_t{200 * 120});
  for (const rt::Ray& r : rays) CHECK(rt::length(r.origin - rt::Point3{0, 0, 2.6}) < 1e-12);
}

}  // namespace
