// The renderer: background where nothing is hit, node ids, determinism.
#include "harness/test.h"
#include "one_sphere_scene.h"
#include "render/renderer.h"

namespace {

// The shared one-sphere scene on a coloured background, so that a miss is told from black.
rt::Scene one_sphere() {
  rt::Scene scene = test_scene::one_sphere();
  scene.background = {0.1, 0.2, 0.3};
  return scene;
}

}  // namespace

TEST(Renderer, CentreHitsCornersMiss) {
  const rt::Scene scene = one_sphere();
  rt::RenderSettings s;
  s.columns = 21;
  s.rows = 11;
  const rt::Image img = rt::render(scene, rt::Camera(scene.camera), s);
  CHECK_EQ(img.width, 21);
  CHECK_EQ(img.height, 11);
  CHECK_EQ(img.node[img.index(10, 5)], 0);
  CHECK_EQ(img.node[img.index(0, 0)], -1);
  CHECK_EQ(img.at(0, 0), scene.background);
  CHECK(img.at(10, 5).x > 0.5);
}

TEST(Renderer, SamplesPerCellMultiplyTheImage) {
  const rt::Scene scene = one_sphere();
  rt::RenderSettings s;
  s.columns = 8;
  s.rows = 4;
  s.samples_x = 2;
  s.samples_y = 3;
  rt::RenderStats stats;
  const rt::Image img = rt::render(scene, rt::Camera(scene.camera), s, &stats);
  CHECK_EQ(img.width, 16);
  CHECK_EQ(img.height, 12);
  CHECK_EQ(stats.primary_rays, 16u * 12u);
}

TEST(Renderer, SameFrameTwice) {
  const rt::Scene scene = one_sphere();
  rt::RenderSettings s;
  const rt::Image a = rt::render(scene, rt::Camera(scene.camera), s);
  const rt::Image b = rt::render(scene, rt::Camera(scene.camera), s);
  CHECK(a.color == b.color);
  CHECK(a.node == b.node);
}
