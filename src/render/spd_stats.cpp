#include "render/spd_stats.h"

#include <cmath>
#include <numbers>

#include "render/camera.h"
#include "render/phong.h"

namespace rt {

namespace {

// A shadow ray from the hit toward each light in front of the surface.
void cast_shadow_rays(const Scene& scene, const Ray& eye_ray, const SceneHit& hit,
                      SpdCounts& counts) {
  const Vec3 e = -eye_ray.direction;
  const Vec3 n = dot(hit.hit.normal, e) < 0.0 ? -hit.hit.normal : hit.hit.normal;
  for (const Light& light : scene.lights) {
    if (light.kind == LightKind::Ambient) continue;
    const bool directional = light.kind == LightKind::Directional;
    const Vec3 to_light = directional ? -light.direction : light.position - hit.hit.point;
    if (!(dot(n, to_light) > 0.0)) continue;
    ++counts.shadow_rays;
    const ShadowRay shadow =
        make_shadow_ray(eye_ray, hit, directional ? to_light : light.position, directional);
    if (scene.occluded(shadow.ray, shadow.range)) ++counts.shadow_rays_blocked;
  }
}

}  // namespace

SpdCounts cast_spd_eye_rays(const Scene& scene, int pixels) {
  const Camera camera(scene.camera);
  // Ray (i, j) points along x u + y v - w, x = (2i/pixels - 1) tan(fov/2), y likewise from
  // the top row down.
  const double half = std::tan(0.5 * scene.camera.fov_degrees * std::numbers::pi / 180.0);
  SpdCounts counts;
  for (int j = 0; j <= pixels; ++j) {
    const double y = (1.0 - 2.0 * j / pixels) * half;
    for (int i = 0; i <= pixels; ++i) {
      const double x = (2.0 * i / pixels - 1.0) * half;
      const Ray ray{camera.eye(), x * camera.u() + y * camera.v() - camera.w()};
      ++counts.eye_rays;
      const auto hit = scene.intersect(ray, Interval::positive());
      if (!hit) continue;
      ++counts.eye_ray_hits;
      cast_shadow_rays(scene, ray, *hit, counts);
    }
  }
  return counts;
}

}  // namespace rt
