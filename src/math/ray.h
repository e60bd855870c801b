// A ray P(t) = O + t·V. V is not normalised: t is measured in units of |V|, exactly as the
// handout writes it, so `trace` reports t for V as given.
#pragma once

#include "math/vec3.h"

namespace rt {

struct Ray {
  Point3 origin;     // O
  Vec3 direction;    // V

  constexpr Point3 at(double t) const { return origin + t * direction; }
};

}  // namespace rt
