// rayterm's mesh intersection against Embree 3's rtcIntersect1 on the very same rays and
// meshes, timed alternately in one process so the ratio is not at the mercy of a shared
// machine's load. Built and run by compare_embree.sh; never part of the product or of ctest.
//
// For each mesh of `rayterm bench scaling` (the 3,600-triangle bumpy sphere and the
// 327,680-triangle icosphere), 10,000 long thin triangles whose boxes all overlap, and each
// OBJ file named on the command line (framed: moved and scaled onto the unit sphere the
// rays look at), the same 200 x 120 primary rays, one thread: both are timed over the whole
// set of rays, five rounds each, alternating, in the thread's CPU time (the machine may be
// shared); the medians give Mrays/s and the ratio. Embree gets float vertices and rays (its
// only precision), rayterm its own doubles; the hit/miss answers are compared ray by ray.
#include <embree3/rtcore.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <limits>
#include <string>
#include <variant>
#include <vector>

#include "bench/bench_meshes.h"
#include "geometry/mesh.h"
#include "scene/obj_loader.h"

namespace {

// The calling thread's CPU time in ms: on a busy machine it counts only our own work.
double thread_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

// Moves and scales a model so its box's centre is the origin and its box's half diagonal 1,
// where the bench rays look.
void frame_unit(rt::MeshData& data) {
  rt::Aabb box;
  for (const rt::Point3& p : data.positions) box.expand(p);
  const rt::Point3 centre = box.centre();
  const double half = 0.5 * rt::length(box.extent());
  const double scale = half > 0.0 && std::isfinite(half) ? 1.0 / half : 1.0;
  for (rt::Point3& p : data.positions) p = rt::Point3{} + scale * (p - centre);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void compare(RTCDevice device, const std::string& name, rt::MeshData data,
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
    double t0 = thread_ms();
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
    embree_ms.push_back(thread_ms() - t0);
    t0 = thread_ms();
    for (std::size_t i = 0; i < rays.size(); ++i) {
      rayterm_hit[i] = mesh.intersect(rays[i], rt::Interval::positive()).has_value();
    }
    rayterm_ms.push_back(thread_ms() - t0);
  }
  std::size_t differ = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) differ += embree_hit[i] != rayterm_hit[i];
  const double embree = static_cast<double>(rays.size()) / (median(embree_ms) * 1e3);
  const double rayterm = static_cast<double>(rays.size()) / (median(rayterm_ms) * 1e3);
  std::printf("%-26s %10zu %12.2f %12.2f %9.2f %9zu\n", name.c_str(), mesh.triangle_count(), embree,
              rayterm, rayterm / embree, differ);
  rtcReleaseScene(scene);
}

}  // namespace

int main(int argc, char** argv) {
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
  compare(device, "thin overlapping", rt::thin_triangles(10'000), rays);
  int status = 0;
  for (int i = 1; i < argc; ++i) {
    auto loaded = rt::load_obj(argv[i]);
    if (const auto* e = std::get_if<rt::ParseError>(&loaded)) {
      std::fprintf(stderr, "%s\n", e->to_string().c_str());
      status = 1;
      continue;
    }
    rt::MeshData data = std::get<rt::MeshData>(std::move(loaded));
    frame_unit(data);
    const std::string path = argv[i];
    compare(device, path.substr(path.find_last_of('/') + 1), std::move(data), rays);
  }
  rtcReleaseDevice(device);
  return status;
}
