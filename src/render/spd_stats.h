// The Standard Procedural Databases' eye-ray statistics: the rays of a 512x512 image cast
// through its pixel corners, 513x513 of them, from the scene's own view, and a shadow ray
// from each hit toward each light (rayterm stats FILE.nff).
#pragma once

#include <cstdint>

#include "scene/scene.h"

namespace rt {

struct SpdCounts {
  std::uint64_t eye_rays = 0;
  std::uint64_t eye_ray_hits = 0;
  std::uint64_t shadow_rays = 0;          // one per (hit, light) with the light in front
  std::uint64_t shadow_rays_blocked = 0;  // of those, the ones that met something first
  double coverage() const {
    return eye_rays ? static_cast<double>(eye_ray_hits) / static_cast<double>(eye_rays) : 0.0;
  }
};

// `pixels` x `pixels` pixels: (pixels + 1)² eye rays. The camera's field of view spans the
// image edge to edge, so the first and last rows and columns of rays lie on the edges of
// the view, at ±tan(fov/2) in both directions (SPD's views are square). Shadow rays go to
// point and directional lights in front of the surface (its normal turned to the eye), from
// the offset origin every shadow ray uses (make_shadow_ray).
SpdCounts cast_spd_eye_rays(const Scene& scene, int pixels = 512);

}  // namespace rt
