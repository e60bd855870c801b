// Hit: what a ray-shape intersection reports.
#pragma once

#include <cstdint>

#include "math/vec3.h"

namespace rt {

struct Hit {
  double t = 0.0;          // P(t) = O + t·V, V as given to intersect()
  Point3 point;            // P(t), in the frame of the ray that was intersected
  Vec3 normal;             // the outward geometric unit normal at `point`
  Vec3 shading_normal;     // the normal used for shading (== normal unless interpolated)
  std::uint32_t face = 0;  // which part of the shape: a cap, a side, a mesh triangle
};

}  // namespace rt
