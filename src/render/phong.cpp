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

ShadeFrame shade_frame(const Ray& view_ray, const SceneHit& hit) {
  ShadeFrame f;
  // E: unit vector from P toward the eye.
  f.e = -normalize(view_ray.direction);
  // Surfaces are two-sided: turn both normals toward the viewer.
  const bool flip = dot(hit.hit.normal, f.e) < 0.0;
  f.n_geometric = flip ? -hit.hit.normal : hit.hit.normal;
  f.n = flip ? -hit.hit.shading_normal : hit.hit.shading_normal;
  if (dot(f.n, f.e) < 0.0) f.n = f.n_geometric;  // an interpolated normal must not face away
  return f;
}

namespace {

// The surface's colour: its vertex colour where the mesh has them, else its material's.
Color albedo_of(const SceneHit& hit, const Material& m) { return hit.color.value_or(m.color); }

// An ambient light's term, k_a · color · c · I.
Color ambient_term(const Material& m, const Color& albedo, const Light& light) {
  return m.ambient * hadamard(albedo, light.intensity * light.color);
}

// light_terms() itself, inlined into shade() so that the compiler drops the working shade()
// does not read (R, the shadow ray kept for `explain`) and keeps the rest in registers; both
// run this one body, so their terms are the same to the bit.
[[gnu::always_inline]] inline LightTerms terms_of(const Scene& scene, const Ray& view_ray,
                                                  const SceneHit& hit, const ShadeFrame& frame,
                                                  const Light& light, const ShadeOptions& options,
                                                  ShadeCounters& counters, const SharedEnd* end) {
  const Material& m = scene.materials[static_cast<size_t>(hit.material)];
  const Color albedo = albedo_of(hit, m);
  const Color radiance = light.intensity * light.color;
  LightTerms out;
  if (light.kind == LightKind::Ambient) {
    out.ambient = ambient_term(m, albedo, light);
    return out;
  }
  const bool directional = light.kind == LightKind::Directional;
  const Vec3 to_light = directional ? -light.direction : light.position - hit.hit.point;
  out.l = normalize(to_light);
  out.n_dot_l = dot(frame.n, out.l);
  // A light behind the surface: no contribution, no shadow ray.
  if (out.n_dot_l <= 0.0 || dot(frame.n_geometric, out.l) <= 0.0) {
    ++counters.skipped_backfacing;
    out.behind = true;
    return out;
  }
  if (options.shadows) {
    ++counters.shadow_rays;
    out.shadow_cast = true;
    out.shadow =
        make_shadow_ray(view_ray, hit, directional ? to_light : light.position, directional);
    // The flat walk toward the light's position, when render() made one for it.
    out.blocked =
        end && !directional
            ? scene.occluded(out.shadow.ray, out.shadow.range, *end, &counters.shadow_trace)
            : scene.occluded(out.shadow.ray, out.shadow.range, &counters.shadow_trace);
    if (out.blocked) return out;
  }
  out.diffuse = (m.diffuse * out.n_dot_l) * hadamard(albedo, radiance);
  if (m.specular > 0.0) {
    ++counters.specular_terms;
    out.r = 2.0 * out.n_dot_l * frame.n - out.l;  // R = 2 (N·L) N - L
    out.r_dot_e = dot(out.r, frame.e);
    if (out.r_dot_e > 0.0)
      out.specular = (m.specular * std::pow(out.r_dot_e, m.shininess)) * radiance;
  } else {
    ++counters.skipped_specular;
  }
  return out;
}

}  // namespace

LightTerms light_terms(const Scene& scene, const Ray& view_ray, const SceneHit& hit,
                       const ShadeFrame& frame, const Light& light, const ShadeOptions& options,
                       ShadeCounters& counters, const SharedEnd* end) {
  return terms_of(scene, view_ray, hit, frame, light, options, counters, end);
}

Color shade(const Scene& scene, const Ray& view_ray, const SceneHit& hit,
            const ShadeOptions& options, ShadeCounters& counters) {
  const ShadeFrame frame = shade_frame(view_ray, hit);
  Color result;
  bool any_source = false;  // a point or directional light, the only ones with shadows
  // The counts taken once: the shadow queries called below could, for all the compiler
  // knows, change the vectors.
  const std::size_t lights = scene.lights.size(), ends = options.light_ends.size();
  for (std::size_t k = 0; k < lights; ++k) {
    const Light& light = scene.lights[k];
    // An ambient light needs none of the working: its term alone.
    if (light.kind == LightKind::Ambient) {
      const Material& m = scene.materials[static_cast<size_t>(hit.material)];
      result += ambient_term(m, albedo_of(hit, m), light);
      continue;
    }
    const SharedEnd* end = k < ends && options.light_ends[k] ? &*options.light_ends[k] : nullptr;
    const LightTerms terms = terms_of(scene, view_ray, hit, frame, light, options, counters, end);
    any_source = true;
    // The terms in the order of the model; a term that is not there adds nothing.
    if (terms.behind || terms.blocked) continue;
    result += terms.diffuse;
    if (terms.r_dot_e > 0.0) result += terms.specular;
  }
  // No point or directional light: only ambient light, and no shadow ray was considered.
  if (!any_source) ++counters.skipped_no_lights;
  return result;
}

}  // namespace rt
