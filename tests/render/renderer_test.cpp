// The renderer: background where nothing is hit, node ids, determinism.
#include "render/renderer.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <variant>
#include <vector>

#include "harness/test.h"
#include "one_sphere_scene.h"
#include "scene/parser.h"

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

// The flat walk's window rectangles (renderer.cpp's PrimaryCull) leave out only primitives a
// sample-point's ray cannot meet: on every example scene, with one sample and with a 3x3
// pattern, each sample-point sees the node the brute-force loop finds for its central ray.
TEST(Renderer, FlatWalkSeesWhatTheBruteForceLoopSees) {
  std::vector<std::string> paths;
  for (const auto& entry : std::filesystem::directory_iterator(RAYTERM_SCENES_DIR)) {
    if (entry.path().extension() == ".scene") paths.push_back(entry.path().string());
  }
  std::sort(paths.begin(), paths.end());
  int flat = 0;
  for (const std::string& path : paths) {
    TEST_CONTEXT("scene " << path);
    auto loaded = rt::load_scene_file(path);
    REQUIRE(std::holds_alternative<rt::Scene>(loaded));
    const rt::Scene& scene = std::get<rt::Scene>(loaded);
    if (!scene.flat_walk()) continue;
    ++flat;
    const rt::Camera camera(scene.camera);
    for (int spp : {1, 9}) {
      rt::RenderSettings s;
      s.columns = 37;
      s.rows = 13;
      s.samples_y = 2;
      s.spp = spp;
      s.threads = 1;
      const rt::Image img = rt::render(scene, camera, s);
      const rt::Window win = rt::render_window(camera, s);
      const rt::Interval t_range{std::nextafter(rt::kPrimaryTMin, 1.0),
                                 std::numeric_limits<double>::infinity()};
      int bad = 0;
      for (int row = 0; row < win.rows; ++row) {
        for (int col = 0; col < win.columns; ++col) {
          const auto hit = scene.intersect_brute_force(camera.ray_through(win, col, row), t_range);
          if ((hit ? hit->node : -1) != img.node[img.index(col, row)]) ++bad;
        }
      }
      CHECK_EQ(bad, 0);
    }
  }
  CHECK(flat >= 5);
}
