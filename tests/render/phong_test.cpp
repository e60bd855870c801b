// Phong shading and hard shadows on hand-computed configurations.
#include <cmath>
#include <cstring>
#include <memory>

#include "geometry/plane.h"
#include "geometry/sphere.h"
#include "harness/test.h"
#include "render/phong.h"

namespace {

// A unit sphere at the origin, material colour (0.5, 0.25, 1), k_a 0.1, k_d 0.6, k_s 0.3.
rt::Scene sphere_scene() {
  rt::Scene scene;
  rt::Material m;
  m.name = "m";
  m.color = {0.5, 0.25, 1.0};
  m.ambient = 0.1;
  m.diffuse = 0.6;
  m.specular = 0.3;
  m.shininess = 10;
  scene.materials.push_back(m);
  rt::SceneNode ball;
  ball.name = "ball";
  ball.shape = std::make_shared<rt::Sphere>(rt::Point3{0, 0, 0}, 1.0);
  ball.material = 1;
  scene.nodes.push_back(ball);
  return scene;
}

rt::Light point_light(const rt::Point3& p, double intensity) {
  rt::Light l;
  l.kind = rt::LightKind::Point;
  l.position = p;
  l.intensity = intensity;
  return l;
}

rt::Color shade_center(const rt::Scene& scene, rt::ShadeCounters& counters, bool shadows = true) {
  const rt::Ray ray{{0, 0, 5}, {0, 0, -1}};
  const auto hit = scene.intersect(ray, {1e-9, 1e9});
  REQUIRE(hit.has_value());
  return rt::shade(scene, ray, *hit, {shadows}, counters);
}

}  // namespace

TEST(Phong, DiffusePlusSpecularHeadOn) {
  // Eye and light on +z: P = (0,0,1), N = L = E = (0,0,1), R = 2(N·L)N - L = N, R·E = 1.
  // colour = k_d·color·I + k_s·I = 0.6·(0.5,0.25,1)·2 + 0.3·2 = (1.2, 0.9, 1.8).
  rt::Scene scene = sphere_scene();
  scene.lights.push_back(point_light({0, 0, 10}, 2.0));
  scene.update();
  rt::ShadeCounters counters;
  const rt::Color c = shade_center(scene, counters);
  CHECK_NEAR(c.x, 1.2, 1e-12);
  CHECK_NEAR(c.y, 0.9, 1e-12);
  CHECK_NEAR(c.z, 1.8, 1e-12);
  CHECK_EQ(counters.shadow_rays, 1u);
}

TEST(Phong, AmbientOnly) {
  // k_a·color·I_a = 0.1·(0.5,0.25,1)·0.5.
  rt::Scene scene = sphere_scene();
  rt::Light ambient;
  ambient.kind = rt::LightKind::Ambient;
  ambient.intensity = 0.5;
  scene.lights.push_back(ambient);
  scene.update();
  rt::ShadeCounters counters;
  const rt::Color c = shade_center(scene, counters);
  CHECK_NEAR(c.x, 0.025, 1e-15);
  CHECK_NEAR(c.y, 0.0125, 1e-15);
  CHECK_NEAR(c.z, 0.05, 1e-15);
  CHECK_EQ(counters.shadow_rays, 0u);  // no point or directional light, no shadow ray
}

TEST(Phong, DiffuseAtAnAngle) {
  // Light along (1,0,1)/√2 seen from +z: N·L = 1/√2; R = 2(N·L)N - L = (-1,0,1)/√2, so
  // R·E = 1/√2 and the specular term is 0.3·(1/√2)^10 = 0.3/32.
  rt::Scene scene = sphere_scene();
  rt::Light sun;
  sun.kind = rt::LightKind::Directional;
  sun.direction = rt::normalize(rt::Vec3{-1, 0, -1});
  scene.lights.push_back(sun);
  scene.update();
  rt::ShadeCounters counters;
  const rt::Color c = shade_center(scene, counters);
  const double cos_l = 1.0 / std::sqrt(2.0);
  CHECK_NEAR(c.x, 0.6 * 0.5 * cos_l + 0.3 / 32, 1e-12);
  CHECK_NEAR(c.z, 0.6 * 1.0 * cos_l + 0.3 / 32, 1e-12);
}

TEST(Phong, LightBehindSurfaceCastsNoShadowRay) {
  rt::Scene scene = sphere_scene();
  scene.lights.push_back(point_light({0, 0, -10}, 1.0));
  scene.update();
  rt::ShadeCounters counters;
  const rt::Color c = shade_center(scene, counters);
  CHECK_EQ(c, (rt::Color{0, 0, 0}));
  CHECK_EQ(counters.shadow_rays, 0u);
}

TEST(Phong, BlockedLightLeavesOnlyAmbient) {
  // A small sphere at (0,0,3) sits between P = (0,0,1) and the light at (0,0,10); the eye
  // ray starts at z = 2.5, in front of the blocker.
  rt::Scene scene = sphere_scene();
  rt::SceneNode blocker;
  blocker.name = "blocker";
  blocker.shape = std::make_shared<rt::Sphere>(rt::Point3{0, 0, 3}, 0.2);
  scene.nodes.push_back(blocker);
  scene.lights.push_back(point_light({0, 0, 10}, 1.0));
  scene.update();
  const rt::Ray ray{{0, 0, 2.5}, {0, 0, -1}};
  const auto hit = scene.intersect(ray, {1e-9, 1e9});
  REQUIRE(hit.has_value());
  CHECK_EQ(scene.path_name(hit->node), std::string("ball"));
  rt::ShadeCounters counters;
  CHECK_EQ(rt::shade(scene, ray, *hit, {true}, counters), (rt::Color{0, 0, 0}));
  CHECK_EQ(counters.shadow_rays, 1u);
  // Without shadows the light counts.
  rt::ShadeCounters no_shadow;
  CHECK(rt::shade(scene, ray, *hit, {false}, no_shadow).x > 0.1);
  CHECK_EQ(no_shadow.shadow_rays, 0u);
}

TEST(Phong, ZeroSpecularSkipsTheTerm) {
  rt::Scene scene = sphere_scene();
  scene.materials[1].specular = 0.0;
  scene.lights.push_back(point_light({0, 0, 10}, 1.0));
  scene.update();
  rt::ShadeCounters counters;
  shade_center(scene, counters);
  CHECK_EQ(counters.specular_terms, 0u);
}

TEST(Phong, NoAcneOnALitPlane) {
  // A ground plane lit from above: every shadow ray from it must escape, far from the
  // origin too, where a fixed epsilon would be lost in the rounding of the coordinates.
  rt::Scene scene;
  rt::SceneNode ground;
  ground.name = "ground";
  ground.shape = std::make_shared<rt::Plane>(rt::Point3{0, 0, 0}, rt::Vec3{0, 1, 0});
  scene.nodes.push_back(ground);
  rt::Light sun;
  sun.kind = rt::LightKind::Directional;
  sun.direction = rt::normalize(rt::Vec3{0.3, -1, 0.2});
  scene.lights.push_back(sun);
  scene.update();
  for (double far : {1.0, 1e3, 1e6, 1e9}) {
    const rt::Ray ray{{far, far * 0.5, far * 0.7}, {-0.3, -0.5, -0.41}};
    const auto hit = scene.intersect(ray, {1e-300, 1e300});
    REQUIRE(hit.has_value());
    rt::ShadeCounters counters;
    const rt::Color c = rt::shade(scene, ray, *hit, {true}, counters);
    CHECK(c.x > 0.5);  // lit, not self-shadowed
  }
}

TEST(Phong, ShadowRayAimsAtThePointLight) {
  // The ground y = 0 at P = (2, 0, 0), a light at (0, 4, 0) and a ball at (1, 2, 0) of
  // radius 0.3 on the segment between them (P + 0.5 (L - P)): P is in shadow. With the
  // ball moved off the segment, P is lit. Neither point is on the light's axis.
  for (const bool on_segment : {true, false}) {
    rt::Scene scene;
    rt::SceneNode ground;
    ground.name = "ground";
    ground.shape = std::make_shared<rt::Plane>(rt::Point3{0, 0, 0}, rt::Vec3{0, 1, 0});
    scene.nodes.push_back(ground);
    rt::SceneNode ball;
    ball.name = "ball";
    ball.shape = std::make_shared<rt::Sphere>(
        on_segment ? rt::Point3{1, 2, 0} : rt::Point3{-1.5, 2, 0}, 0.3);
    scene.nodes.push_back(ball);
    scene.lights.push_back(point_light({0, 4, 0}, 1.0));
    scene.update();
    const rt::Ray ray{{2, 1, 3}, {0, -1, -3}};  // reaches P = (2, 0, 0) at t = 1
    const auto hit = scene.intersect(ray, {1e-9, 1e9});
    REQUIRE(hit.has_value());
    CHECK_EQ(scene.path_name(hit->node), std::string("ground"));
    const rt::ShadowRay shadow = rt::make_shadow_ray(ray, *hit, {0, 4, 0}, false);
    // The shadow ray leaves P toward L: at t = 1 it is at the light.
    CHECK(rt::length(shadow.ray.at(1.0) - rt::Point3{0, 4, 0}) < 1e-9);
    rt::ShadeCounters counters;
    const rt::Color c = rt::shade(scene, ray, *hit, {true}, counters);
    CHECK_EQ(c.x > 0.1, !on_segment);
  }
}

// shade() takes an ambient light's term alone and the others from light_terms()'s body: its
// colour must be the sum of light_terms() (what `explain` prints) in the model's order, to
// the bit, over rays from many directions, lit, unlit and shadowed, with and without shadows.
TEST(Phong, ShadeIsTheSumOfTheLightTerms) {
  rt::Scene scene = sphere_scene();
  rt::SceneNode ground;
  ground.name = "ground";
  ground.shape = std::make_shared<rt::Plane>(rt::Point3{0, -1, 0}, rt::Vec3{0, 1, 0});
  ground.material = 0;
  scene.nodes.push_back(ground);
  rt::Light ambient;
  ambient.kind = rt::LightKind::Ambient;
  ambient.color = {0.9, 1.0, 0.7};
  ambient.intensity = 0.3;
  scene.lights.push_back(ambient);
  scene.lights.push_back(point_light({-3, 4, 2}, 0.8));
  rt::Light sun;
  sun.kind = rt::LightKind::Directional;
  sun.direction = rt::normalize(rt::Vec3{1, -2, -0.5});
  sun.intensity = 0.6;
  scene.lights.push_back(sun);
  scene.lights.push_back(ambient);
  scene.update();
  int shaded = 0;
  for (bool shadows : {true, false}) {
    for (int i = 0; i < 400; ++i) {
      // Eyes on a spiral around the sphere, looking at points near it and on the ground.
      const double a = 0.37 * i, y = -0.5 + 0.01 * i;
      const rt::Point3 eye{6 * std::cos(a), 3 * std::sin(0.11 * i) + 1, 6 * std::sin(a)};
      const rt::Ray ray{eye, rt::Point3{0.3 * std::sin(a), y, 0.2} - eye};
      const auto hit = scene.intersect(ray, {1e-9, 1e9});
      if (!hit) continue;
      rt::ShadeCounters counters;
      const rt::ShadeOptions options{shadows};
      const rt::Color got = rt::shade(scene, ray, *hit, options, counters);
      const rt::ShadeFrame frame = rt::shade_frame(ray, *hit);
      rt::Color want;
      for (const rt::Light& light : scene.lights) {
        const rt::LightTerms t = rt::light_terms(scene, ray, *hit, frame, light, options, counters);
        want += t.ambient;
        if (t.behind || t.blocked) continue;
        want += t.diffuse;
        if (t.r_dot_e > 0.0) want += t.specular;
      }
      CHECK(std::memcmp(&got, &want, sizeof got) == 0);
      ++shaded;
    }
  }
  CHECK(shaded > 400);
}
