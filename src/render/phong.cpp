#include "render/phong.h"

#include <cmath>

#include "geometry/offset.h"

namespace rt {

ShadowRay make_shadow_ray(const Ray& view_ray, const SceneHit& hit, const Vec3& light,
                          bool is_direction) {
  // The hit was computed from O + t·V: its rounding error scales with |O| + t·|V|.
  const double scale = max_component(abs(view_ray.origin)) +
                       std::fabs(hit.hit.t) * max_component(abs(view_ray.direction));
  const Vec3 toward = is_direction ? light : light - hit.hit.point;
  const Point3 origin = offset_ray_origin(hit.hit.point, hit.hit.normal, toward, scale);
  if (is_direction) return {{origin, light}, Interval::positive()};
  // V = light - origin puts the light at t = 1; a blocker must lie strictly before it.
  return {{origin, light - origin}, {0.0, std::nextafter(1.0, 0.0)}};
}

Color shade(const Scene& scene, const Ray& view_ray, const SceneHit& hit,
            const ShadeOptions& options, ShadeCounters& counters) {
  const Material& m = scene.materials[static_cast<size_t>(hit.material)];
  // The surface's colour: its vertex colour where the mesh has them, else its material's.
  const Color albedo = hit.color.value_or(m.color);
  const Point3& p = hit.hit.point;
  // E: unit vector from P toward the eye.
  const Vec3 e = -normalize(view_ray.direction);
  // Surfaces are two-sided: turn both normals toward the viewer.
  const bool flip = dot(hit.hit.normal, e) < 0.0;
  const Vec3 n_geometric = flip ? -hit.hit.normal : hit.hit.normal;
  Vec3 n = flip ? -hit.hit.shading_normal : hit.hit.shading_normal;
  if (dot(n, e) < 0.0) n = n_geometric;  // an interpolated normal must not face away

  Color result;
  bool any_source = false;  // a point or directional light, the only ones with shadows
  for (const Light& light : scene.lights) {
    const Color radiance = light.intensity * light.color;
    if (light.kind == LightKind::Ambient) {
      result += m.ambient * hadamard(albedo, radiance);
      continue;
    }
    any_source = true;
    const bool directional = light.kind == LightKind::Directional;
    const Vec3 to_light = directional ? -light.direction : light.position - p;
    const Vec3 l = normalize(to_light);
    const double n_dot_l = dot(n, l);
    // A light behind the surface: no contribution, no shadow ray.
    if (n_dot_l <= 0.0 || dot(n_geometric, l) <= 0.0) {
      ++counters.skipped_backfacing;
      continue;
    }
    if (options.shadows) {
      ++counters.shadow_rays;
      const ShadowRay shadow =
          make_shadow_ray(view_ray, hit, directional ? to_light : light.position, directional);
      if (scene.occluded(shadow.ray, shadow.range, &counters.shadow_trace)) continue;
    }
    result += (m.diffuse * n_dot_l) * hadamard(albedo, radiance);
    if (m.specular > 0.0) {
      ++counters.specular_terms;
      const Vec3 r = 2.0 * n_dot_l * n - l;  // R = 2 (N·L) N - L
      const double r_dot_e = dot(r, e);
      if (r_dot_e > 0.0) result += (m.specular * std::pow(r_dot_e, m.shininess)) * radiance;
    } else {
      ++counters.skipped_specular;
    }
  }
  // No point or directional light: only ambient light, and no shadow ray was considered.
  if (!any_source) ++counters.skipped_no_lights;
  return result;
}

}  // namespace rt
