// What the scene-walk tests share: the example scenes in scenes/, a box around a scene's
// bounded primitives, and random points near it.
#pragma once

#include <algorithm>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace rt::test {

// The paths of the `.scene` files in scenes/, sorted, so every run sees them in one order.
inline std::vector<std::string> example_scenes() {
  std::vector<std::string> paths;
  for (const auto& entry : std::filesystem::directory_iterator(RAYTERM_SCENES_DIR)) {
    if (entry.path().extension() == ".scene") paths.push_back(entry.path().string());
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

// The union of the bounded primitives' boxes, or a unit box around the origin without any.
inline Aabb scene_box(const Scene& scene) {
  Aabb box;
  for (const Primitive& p : scene.primitives()) {
    if (p.has_box) box.expand(p.world_bounds);
  }
  return box.empty() ? Aabb{{-1, -1, -1}, {1, 1, 1}} : box;
}

// A point of the box grown by half its size on every side.
inline Point3 point_near(const Aabb& box, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-0.5, 1.5);
  const Vec3 e = box.extent();
  return box.lo + Vec3{u(rng) * e.x, u(rng) * e.y, u(rng) * e.z};
}

}  // namespace rt::test
