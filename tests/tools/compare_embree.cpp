// rayterm's mesh intersection against Embree 3's rtcIntersect1 on the very same rays and
// meshes, timed alternately in one process so the ratio is not at the mercy of a shared
// machine's load. Built and run by compare_embree.sh; never part of the product or of ctest.
//
// For each mesh of `rayterm bench scaling` (the 3,600-triangle bumpy sphere and the
// 327,680-triangle icosphere) and the same 200 x 120 primary rays, one thread: both are
// timed over the whole set of rays, five rounds each, alternating; the medians give Mrays/s
// and the ratio. Embree gets float vertices and rays (its only precision), rayterm its own
// doubles; the hit/miss answers are compared ray by ray.
#include <embree3/rtcore.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>
#include <vector>

#include "bench/bench_meshes.h"
#include "geometry/mesh.h"

namespace {

using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void compare(RTCDevice device, const char* name, rt::MeshData data,
             const std::vector<rt::Ray>& rays) {
  // Embree's copy of the mesh, as floats.
  RTCScene scene = rtcNewScene(device);
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                        RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                        data.positions.size()));
  for (std::size_t i = 0; i < data.positions.size(); ++i) {
    for (int a = 0; a < 3; ++a) v[3 * i + a] = static_cast<float>(data.positions[i][a]);
  }
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0,
                                                             RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
                                                             data.triangles.size()));
  for (std::size_t t = 0; t < data.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) idx[3 * t + k] = data.triangles[t].v[k];
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(scene);

  const rt::Mesh mesh(std::move(data), rt::MeshShading::Flat);

  std::vector<char> embree_hit(rays.size()), rayterm_hit(rays.size());
  std::vector<double> embree_ms, rayterm_ms;
  RTCIntersectContext context;
  for (int round = 0; round < 5; ++round) {
    auto t0 = Clock::now();
    for (std::size_t i = 0; i < rays.size(); ++i) {
      rtcInitIntersectContext(&context);
      RTCRayHit rh{};
      rh.ray.org_x = static_cast<float>(rays[i].origin.x);
      rh.ray.org_y = static_cast<float>(rays[i].origin.y);
      rh.ray.org_z = static_cast<float>(rays[i].origin.z);
      rh.ray.dir_x = static_cast<float>(rays[i].direction.x);
      rh.ray.dir_y = static_cast<float>(rays[i].direction.y);
      rh.ray.dir_z = static_cast<float>(rays[i].direction.z);
      rh.ray.tnear = 0.0f;
      rh.ray.tfar = std::numeric_limits<float>::infinity();
      rh.ray.mask = ~0u;
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rtcIntersect1(scene, &context, &rh);
      embree_hit[i] = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
    }
    embree_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    t0 = Clock::now();
    for (std::size_t i = 0; i < rays.size(); ++i) {
      rayterm_hit[i] = mesh.intersect(rays[i], rt::Interval::positive()).has_value();
    }
    rayterm_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  std::size_t differ = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) differ += embree_hit[i] != rayterm_hit[i];
  const double embree = static_cast<double>(rays.size()) / (median(embree_ms) * 1e3);
  const double rayterm = static_cast<double>(rays.size()) / (median(rayterm_ms) * 1e3);
  std::printf("%-26s %10zu %12.2f %12.2f %9.2f %9zu\n", name, mesh.triangle_count(), embree,
              rayterm, rayterm / embree, differ);
  rtcReleaseScene(scene);
}

}  // namespace

int main() {
  RTCDevice device = rtcNewDevice("threads=1");
  if (!device) {
    std::fprintf(stderr, "compare_embree: rtcNewDevice failed\n");
    return 1;
  }
  const std::vector<rt::Ray> rays = rt::mesh_bench_rays();
  std::printf("primary rays, 200x120, one thread (Mrays/s, medians of 5 alternating rounds)\n");
  std::printf("%-26s %10s %12s %12s %9s %9s\n", "mesh", "triangles", "Embree", "rayterm", "ratio",
              "differ");
  compare(device, "bumpy sphere", rt::bumpy_sphere(30), rays);
  compare(device, "icosphere, 7 subdivisions", rt::icosphere(7), rays);
  rtcReleaseDevice(device);
  return 0;
}
