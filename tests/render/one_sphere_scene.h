// The smallest lit scene, shared by the render tests: a unit sphere "ball" at the origin,
// seen from the default camera (eye 0 0 5), lit by one directional light from the front.
#pragma once

#include <memory>

#include "geometry/sphere.h"
#include "scene/scene.h"

namespace test_scene {

inline rt::Scene one_sphere() {
  rt::Scene scene;
  rt::SceneNode ball;
  ball.name = "ball";
  ball.shape = std::make_shared<rt::Sphere>(rt::Point3{0, 0, 0}, 1.0);
  scene.nodes.push_back(ball);
  rt::Light sun;
  sun.kind = rt::LightKind::Directional;
  sun.direction = {0, 0, -1};
  scene.lights.push_back(sun);
  scene.update();
  return scene;
}

}  // namespace test_scene
