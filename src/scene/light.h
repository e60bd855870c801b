// Light sources: ambient (everywhere), point (at a position), directional (from infinitely
// far, travelling along `direction`).
#pragma once

#include "math/vec3.h"

namespace rt {

enum class LightKind { Ambient, Point, Directional };

struct Light {
  LightKind kind = LightKind::Point;
  Color color{1, 1, 1};
  double intensity = 1.0;
  Point3 position;   // Point
  Vec3 direction;    // Directional: the direction the light travels (unit)
};

}  // namespace rt
