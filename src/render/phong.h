// Shading: the Phong reflection model with hard shadows.
//
// For a hit point P with unit normal N (turned to face the viewer), unit direction to the
// eye E, and for each light of colour c and intensity I:
//     ambient light:            k_a · color · c · I
//     point / directional:      k_d · color · c · I · max(N·L, 0)             (diffuse)
//                             + k_s · c · I · max(R·E, 0)^shininess            (specular)
// with L the unit direction toward the light and R = 2 (N·L) N - L the mirror of L about N
// (Phong's reflection vector, not Blinn's half vector). A light counts only when a shadow
// ray from P toward it reaches it unblocked. A light behind the surface (N·L ≤ 0) adds
// nothing and casts no shadow ray.
#pragma once

#include <cstdint>
#include <optional>
#include <span>

#include "math/ray.h"
#include "scene/scene.h"

namespace rt {

struct ShadeOptions {
  bool shadows = true;
  // The flat walk's constants for the shadow rays toward each point light, by index into
  // scene.lights (render() makes them for a scene of few primitives); where there are none,
  // Scene::occluded walks the tree. Either gives the same answer.
  std::span<const std::optional<SharedEnd>> light_ends{};
};

// Counters of the work done, and of the work skipped by each rule, so skipped work can be
// seen (render --stats).
struct ShadeCounters {
  std::uint64_t shadow_rays = 0;
  std::uint64_t specular_terms = 0;
  // Skipping rules, one count per (hit, light) pair or per hit:
  std::uint64_t skipped_backfacing = 0;   // a light behind the surface: no shadow ray
  std::uint64_t skipped_no_lights = 0;    // hits in a scene with no point/directional light
  std::uint64_t skipped_specular = 0;     // lit terms with specular 0: no specular term
  TraceCounters shadow_trace;             // the work of the shadow rays' any-hit queries

  ShadeCounters& operator+=(const ShadeCounters& o) {
    shadow_rays += o.shadow_rays;
    specular_terms += o.specular_terms;
    skipped_backfacing += o.skipped_backfacing;
    skipped_no_lights += o.skipped_no_lights;
    skipped_specular += o.skipped_specular;
    shadow_trace += o.shadow_trace;
    return *this;
  }
};

// The shadow ray from a hit toward `light`: the light's position for a point light, or the
// direction toward the light (minus its travel direction) when `is_direction`. It starts
// off the surface by offset_ray_origin; `range` is the t in which a blocker counts (for a
// point light, strictly before the light at t = 1). Shared with `trace --light`.
struct ShadowRay {
  Ray ray;
  Interval range;
};
ShadowRay make_shadow_ray(const Ray& view_ray, const SceneHit& hit, const Vec3& to_light,
                          bool is_direction);

// The colour seen along `view_ray` at `hit`.
Color shade(const Scene& scene, const Ray& view_ray, const SceneHit& hit,
            const ShadeOptions& options, ShadeCounters& counters);

// The shading frame at a hit: E toward the eye, and both normals turned toward it.
struct ShadeFrame {
  Vec3 e;            // E, unit, from P toward the eye
  Vec3 n;            // N, the shading normal used (facing E)
  Vec3 n_geometric;  // the geometric normal, facing E
};
ShadeFrame shade_frame(const Ray& view_ray, const SceneHit& hit);

// One light's share of shade(), with its working (`rayterm explain`). shade() adds
// ambient, then diffuse, then specular of each light in order, so summing these terms in
// that order gives its colour to the last bit.
struct LightTerms {
  Vec3 l;                  // L, unit, toward the light (point and directional)
  double n_dot_l = 0.0;    // N·L
  Vec3 r;                  // R = 2 (N·L) N - L (when lit and specular)
  double r_dot_e = 0.0;    // R·E
  bool behind = false;     // N·L <= 0 (or behind the geometric normal): no shadow ray
  bool shadow_cast = false;
  bool blocked = false;    // the shadow ray was blocked: no diffuse or specular
  ShadowRay shadow{};      // when shadow_cast
  Color ambient, diffuse, specular;
};
// `end`: the flat walk's constants for this (point) light's shadow rays, if any.
LightTerms light_terms(const Scene& scene, const Ray& view_ray, const SceneHit& hit,
                       const ShadeFrame& frame, const Light& light, const ShadeOptions& options,
                       ShadeCounters& counters, const SharedEnd* end = nullptr);

}  // namespace rt
