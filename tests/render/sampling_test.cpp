// Sampling, threads and the skipping rules of src/render/renderer.cpp and phong.cpp: frames
// are the same for any thread count and, where nothing varies, for any preset; counters are
// exact; the skipped work is zero where the rule says so.
#include <memory>

#include "geometry/plane.h"
#include "geometry/sphere.h"
#include "harness/test.h"
#include "render/renderer.h"

namespace {

// Three spheres on a plane under a point light: silhouettes, shadows and highlights.
rt::Scene lit_scene(double specular) {
  rt::Scene scene;
  scene.background = {0.05, 0.05, 0.1};
  scene.camera.eye = {0, 1.5, 6};
  scene.camera.at = {0, 0.5, 0};
  rt::Material m;
  m.specular = specular;
  scene.materials.push_back(m);
  rt::SceneNode ground;
  ground.name = "ground";
  ground.shape = std::make_shared<rt::Plane>(rt::Point3{0, 0, 0}, rt::Vec3{0, 1, 0});
  scene.nodes.push_back(ground);
  for (int i = 0; i < 3; ++i) {
    rt::SceneNode ball;
    ball.name = "ball" + std::to_string(i);
    ball.shape = std::make_shared<rt::Sphere>(rt::Point3{1.2 * (i - 1), 0.5, 0.3 * i}, 0.5);
    ball.material = 1;
    scene.nodes.push_back(ball);
  }
  rt::Light ambient;
  ambient.kind = rt::LightKind::Ambient;
  ambient.intensity = 0.2;
  scene.lights.push_back(ambient);
  rt::Light lamp;
  lamp.kind = rt::LightKind::Point;
  lamp.position = {-3, 5, 4};
  scene.lights.push_back(lamp);
  scene.update();
  return scene;
}

rt::RenderSettings settings(int threads) {
  rt::RenderSettings s;
  s.columns = 40;
  s.rows = 15;
  s.samples_y = 2;
  s.threads = threads;
  return s;
}

bool same(const rt::Image& a, const rt::Image& b) {
  return a.width == b.width && a.height == b.height && a.color == b.color && a.node == b.node;
}

}  // namespace

TEST(Sampling, FramesAreIdenticalAcrossThreadCounts) {
  const rt::Scene scene = lit_scene(0.4);
  const rt::Camera camera(scene.camera);
  for (int preset = 0; preset < 3; ++preset) {
    rt::RenderSettings base = settings(1);
    if (preset == 1) base.spp = 4;
    if (preset == 2) rt::apply_quality(base, rt::Quality::Best);
    rt::RenderStats stats1;
    const rt::Image one = rt::render(scene, camera, base, &stats1);
    for (int threads : {2, 8}) {
      rt::RenderSettings s = base;
      s.threads = threads;
      rt::RenderStats stats;
      const rt::Image many = rt::render(scene, camera, s, &stats);
      CHECK(same(one, many));
      CHECK_EQ(stats.threads, threads);
      // The counters are exact: the same work whoever did it.
      CHECK_EQ(stats.primary_rays, stats1.primary_rays);
      CHECK_EQ(stats.shading.shadow_rays, stats1.shading.shadow_rays);
      CHECK_EQ(stats.refined_points, stats1.refined_points);
      CHECK_EQ(stats.primary_trace.nodes_visited, stats1.primary_trace.nodes_visited);
    }
  }
}

TEST(Sampling, UniformSamplesCountExactly) {
  const rt::Scene scene = lit_scene(0.4);
  for (int spp : {1, 2, 4, 9, 16}) {
    rt::RenderSettings s = settings(2);
    s.spp = spp;
    rt::RenderStats stats;
    rt::render(scene, rt::Camera(scene.camera), s, &stats);
    CHECK_EQ(stats.primary_rays, 40u * 30u * static_cast<unsigned>(spp));
    CHECK_EQ(stats.sample_points, 40u * 30u);
  }
}

TEST(Sampling, AdaptiveRefinesOnlyWhereNeighboursDiffer) {
  const rt::Scene scene = lit_scene(0.4);
  rt::RenderSettings s = settings(2);
  rt::apply_quality(s, rt::Quality::Best);
  rt::RenderStats stats;
  const rt::Image img = rt::render(scene, rt::Camera(scene.camera), s, &stats);
  CHECK(stats.refined_points > 0);
  CHECK(stats.refined_points < stats.sample_points / 2);
  CHECK_EQ(stats.primary_rays, stats.sample_points + 16 * stats.refined_points);
  // The node ids are the first pass's: the same as the fast frame's, for picking.
  const rt::Image fast = rt::render(scene, rt::Camera(scene.camera), settings(2));
  CHECK(img.node == fast.node);
}

TEST(Sampling, PresetsAgreeOnAFlatImage) {
  // A plane filling the view under ambient light only: every sample has the same colour.
  rt::Scene scene;
  scene.camera.eye = {0, 1, 0};
  scene.camera.at = {0, 0, 0};
  scene.camera.up = {0, 0, -1};
  rt::SceneNode ground;
  ground.name = "ground";
  ground.shape = std::make_shared<rt::Plane>(rt::Point3{0, 0, 0}, rt::Vec3{0, 1, 0});
  scene.nodes.push_back(ground);
  rt::Light ambient;
  ambient.kind = rt::LightKind::Ambient;
  scene.lights.push_back(ambient);
  scene.update();
  const rt::Camera camera(scene.camera);
  const rt::Image fast = rt::render(scene, camera, settings(1));
  for (int k = 0; k < 4; ++k) {
    rt::RenderSettings s = settings(k + 1);
    if (k == 0) rt::apply_quality(s, rt::Quality::Balanced);
    if (k == 1) rt::apply_quality(s, rt::Quality::Best);
    if (k == 2) s.spp = 4;
    if (k == 3) s.spp = 16;
    rt::RenderStats stats;
    CHECK(same(rt::render(scene, camera, s, &stats), fast));
    CHECK_EQ(stats.refined_points, 0u);
  }
}

TEST(Skipping, NoPointOrDirectionalLightMeansNoShadowRays) {
  rt::Scene scene = lit_scene(0.4);
  scene.lights.resize(1);  // the ambient light only
  rt::RenderStats stats;
  rt::render(scene, rt::Camera(scene.camera), settings(2), &stats);
  CHECK_EQ(stats.shading.shadow_rays, 0u);
  CHECK_EQ(stats.shading.shadow_trace.nodes_visited, 0u);
  CHECK(stats.shading.skipped_no_lights > 0);
  scene.lights.clear();
  rt::render(scene, rt::Camera(scene.camera), settings(2), &stats);
  CHECK_EQ(stats.shading.shadow_rays, 0u);
}

TEST(Skipping, ZeroSpecularMeansNoSpecularTerms) {
  const rt::Scene dull = lit_scene(0.0);
  rt::RenderStats stats;
  rt::render(dull, rt::Camera(dull.camera), settings(2), &stats);
  CHECK_EQ(stats.shading.specular_terms, 0u);
  CHECK(stats.shading.skipped_specular > 0);
  const rt::Scene shiny = lit_scene(0.4);
  rt::render(shiny, rt::Camera(shiny.camera), settings(2), &stats);
  CHECK(stats.shading.specular_terms > 0);
}

TEST(Skipping, LightsBehindTheSurfaceCastNoShadowRays) {
  const rt::Scene scene = lit_scene(0.4);
  rt::RenderStats stats;
  rt::render(scene, rt::Camera(scene.camera), settings(2), &stats);
  // Every lit hit either casts a shadow ray toward the lamp or is counted as skipped.
  CHECK(stats.shading.skipped_backfacing > 0);
  CHECK(stats.shading.shadow_rays > 0);
}

TEST(Sampling, AdaptiveLeavesSmoothGradientsAlone) {
  // A plane filling the view under a low lamp beside it, nothing to cast a shadow, no
  // highlight: the colour ramps smoothly, and the mean of a ramp over a sample-point is its
  // centre value, so adaptive sampling refines nothing.
  rt::Scene scene;
  scene.camera.eye = {0, 1, 0};
  scene.camera.at = {0, 0, 0};
  scene.camera.up = {0, 0, -1};
  rt::Material m;
  m.specular = 0;
  scene.materials.push_back(m);
  rt::SceneNode ground;
  ground.name = "ground";
  ground.shape = std::make_shared<rt::Plane>(rt::Point3{0, 0, 0}, rt::Vec3{0, 1, 0});
  ground.material = 1;
  scene.nodes.push_back(ground);
  rt::Light lamp;
  lamp.kind = rt::LightKind::Point;
  lamp.position = {1.2, 0.05, 0};
  scene.lights.push_back(lamp);
  scene.update();
  const rt::Camera camera(scene.camera);
  const rt::Image fast = rt::render(scene, camera, settings(1));
  rt::RenderSettings s = settings(2);
  rt::apply_quality(s, rt::Quality::Best);
  rt::RenderStats stats;
  CHECK(same(rt::render(scene, camera, s, &stats), fast));
  CHECK_EQ(stats.refined_points, 0u);
}

TEST(Sampling, AdaptiveRefinesBothSidesOfAShadowEdge) {
  // The lit scene's shadows end abruptly on the ground: some refined points see only the
  // ground (no silhouette next to them), so the contrast test, not the node test, chose them.
  const rt::Scene scene = lit_scene(0.0);
  rt::RenderSettings s = settings(1);
  rt::apply_quality(s, rt::Quality::Best);
  const rt::Image fast = rt::render(scene, rt::Camera(scene.camera), settings(1));
  const rt::Image best = rt::render(scene, rt::Camera(scene.camera), s);
  int ground_only_refined = 0;
  for (int y = 1; y + 1 < fast.height; ++y) {
    for (int x = 1; x + 1 < fast.width; ++x) {
      const int n = fast.node[fast.index(x, y)];
      const bool inside = n == fast.node[fast.index(x - 1, y)] &&
                          n == fast.node[fast.index(x + 1, y)] &&
                          n == fast.node[fast.index(x, y - 1)] &&
                          n == fast.node[fast.index(x, y + 1)];
      if (inside && n == 0 && !(best.at(x, y) == fast.at(x, y))) ++ground_only_refined;
    }
  }
  CHECK(ground_only_refined > 0);
}
