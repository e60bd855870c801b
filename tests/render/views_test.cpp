// The debug views: the colour maps with hand-computed values, the scales the views report,
// the outside view's lines, and the same image for any thread count.
#include "render/views.h"

#include <cmath>
#include <variant>

#include "harness/test.h"
#include "one_sphere_scene.h"
#include "scene/parser.h"

namespace {

void check_color(const rt::Color& got, const rt::Color& expected) {
  CHECK_NEAR(got.x, expected.x, 1e-12);
  CHECK_NEAR(got.y, expected.y, 1e-12);
  CHECK_NEAR(got.z, expected.z, 1e-12);
}

using test_scene::one_sphere;

rt::RenderSettings small(int threads) {
  rt::RenderSettings s;
  s.columns = 21;
  s.rows = 11;
  s.threads = threads;
  return s;
}

}  // namespace

TEST(ViewColors, NormalIsHalfOfNPlusOneSquared) {
  // Perceptual (N + 1) / 2, squared into linear RGB.
  check_color(rt::normal_color({0, 0, 1}), {0.25, 0.25, 1.0});
  check_color(rt::normal_color({1, 0, 0}), {1.0, 0.25, 0.25});
  check_color(rt::normal_color({-1, 0, 0}), {0.0, 0.25, 0.25});
  // (0, -0.6, 0.8) -> (0.5, 0.2, 0.9) -> (0.25, 0.04, 0.81).
  check_color(rt::normal_color({0, -0.6, 0.8}), {0.25, 0.04, 0.81});
}

TEST(ViewColors, DepthRampEnds) {
  check_color(rt::depth_color(3.0, 3.0, 7.0), {1, 1, 1});
  // The far end: perceptual kDepthFar = 0.2, linear 0.04.
  check_color(rt::depth_color(7.0, 3.0, 7.0), {0.04, 0.04, 0.04});
  // Half way: 1 - 0.8 / 2 = 0.6, linear 0.36.
  check_color(rt::depth_color(5.0, 3.0, 7.0), {0.36, 0.36, 0.36});
  // A frame at one distance is white; values outside the range are clamped.
  check_color(rt::depth_color(4.0, 4.0, 4.0), {1, 1, 1});
  check_color(rt::depth_color(9.0, 3.0, 7.0), {0.04, 0.04, 0.04});
}

TEST(ViewColors, ObjectColoursDistinct) {
  check_color(rt::object_color(-1), {0, 0, 0});
  // Node 0: hue 0, perceptual (1, 0.3, 0.3), linear (1, 0.09, 0.09).
  check_color(rt::object_color(0), {1.0, 0.09, 0.09});
  // The first 24 nodes differ pairwise by at least 0.05 in some perceptual channel.
  for (int a = 0; a < 24; ++a) {
    for (int b = a + 1; b < 24; ++b) {
      const rt::Color ca = rt::object_color(a), cb = rt::object_color(b);
      const double d = std::fmax(std::fabs(std::sqrt(ca.x) - std::sqrt(cb.x)),
                                 std::fmax(std::fabs(std::sqrt(ca.y) - std::sqrt(cb.y)),
                                           std::fabs(std::sqrt(ca.z) - std::sqrt(cb.z))));
      TEST_CONTEXT("nodes " + std::to_string(a) + " and " + std::to_string(b));
      CHECK(d >= 0.05);
    }
  }
}

TEST(ViewColors, CostScale) {
  check_color(rt::cost_color(5, 0), {0, 0, 0});
  check_color(rt::cost_color(0, 8), {0, 0, 0});
  check_color(rt::cost_color(2, 8), {0, 0, 1});  // 1/4: blue
  check_color(rt::cost_color(4, 8), {1, 0, 0});  // 1/2: red
  check_color(rt::cost_color(6, 8), {1, 1, 0});  // 3/4: yellow
  check_color(rt::cost_color(8, 8), {1, 1, 1});  // the maximum: white
  check_color(rt::cost_color(9, 8), {1, 1, 1});
  // 1/8: half way to blue, perceptual 0.5, linear 0.25; 3/8: half blue, half red.
  check_color(rt::cost_color(1, 8), {0, 0, 0.25});
  check_color(rt::cost_color(3, 8), {0.25, 0, 0.25});
}

TEST(ViewColors, ShadowLitBlockedAndFacingAway) {
  // No light: blue (0.12, 0.16, 0.5) when blocked, grey 0.12 when facing away; squared.
  check_color(rt::shadow_color(0, true, 1), {0.0144, 0.0256, 0.25});
  check_color(rt::shadow_color(0, false, 1), {0.0144, 0.0144, 0.0144});
  // One light of one: warm white (1, 0.85, 0.55) squared.
  check_color(rt::shadow_color(1, false, 1), {1.0, 0.7225, 0.3025});
  check_color(rt::shadow_color(1, false, 1), rt::light_color(0));
  // Two of two: the mean of (1, 0.85, 0.55) and (0.35, 1, 0.45), squared.
  check_color(rt::shadow_color(3, false, 2), {0.455625, 0.855625, 0.25});
}

TEST(ViewColors, RayCostCountsNodesAndTests) {
  rt::TraceCounters c;
  c.nodes_visited = 5;
  c.tests[0] = 2;
  c.tests[3] = 1;
  c.mesh_triangles = 7;
  c.box_rejections = 4;  // a rejection is counted as the node it visited, not again
  CHECK_EQ(rt::ray_cost(c), std::uint64_t{15});
}

TEST(Views, CycleVisitsEveryViewOnce) {
  rt::View v = rt::View::Shaded;
  for (const rt::ViewName& n : rt::kViewNames) {
    CHECK_EQ(rt::view_name(v), n.name);
    v = rt::next_view(v);
  }
  CHECK(v == rt::View::Shaded);
}

TEST(Views, DepthRangeOfASphere) {
  const rt::Scene scene = one_sphere();
  rt::ViewInfo info;
  rt::ViewRequest request;
  request.view = rt::View::Depth;
  const rt::Image img = rt::render_view(scene, rt::Camera(scene.camera), small(1), request, &info);
  // The centre ray meets the sphere at distance 5 - 1 = 4, the nearest of the frame.
  CHECK_NEAR(info.near, 4.0, 1e-12);
  CHECK(info.far > info.near);
  check_color(img.at(10, 5), {1, 1, 1});
  check_color(img.at(0, 0), {0, 0, 0});
  CHECK_EQ(img.node[img.index(10, 5)], 0);
}

TEST(Views, ShadedIsTheRenderer) {
  const rt::Scene scene = one_sphere();
  const rt::Image a = rt::render(scene, rt::Camera(scene.camera), small(1));
  const rt::Image b = rt::render_view(scene, rt::Camera(scene.camera), small(1), {});
  CHECK(a.color == b.color);
  CHECK(a.node == b.node);
}

TEST(Views, OutsideDrawsTheRayAndNormal) {
  const rt::Scene scene = one_sphere();
  rt::ViewRequest request;
  request.view = rt::View::Outside;
  request.ray_column = 40;  // the centre cell: its ray hits the sphere head on
  request.ray_row = 20;
  rt::RenderSettings s = small(1);
  s.columns = 80;
  s.rows = 40;
  const rt::Image img = rt::render_view(scene, rt::Camera(scene.camera), s, request);
  int eye = 0, ray = 0, normal = 0;
  for (const rt::Color& c : img.color) {
    eye += c == rt::kEyeLineColor ? 1 : 0;
    ray += c == rt::kRayLineColor ? 1 : 0;
    normal += c == rt::kNormalLineColor ? 1 : 0;
  }
  CHECK(eye > 20);
  CHECK(ray > 5);
  CHECK(normal > 0);
}

TEST(Views, SameImageForAnyThreadCount) {
  auto loaded = rt::load_scene_file(std::string(RAYTERM_SCENES_DIR) + "/snowman.scene");
  REQUIRE(std::holds_alternative<rt::Scene>(loaded));
  const rt::Scene& scene = std::get<rt::Scene>(loaded);
  for (const rt::ViewName& n : rt::kViewNames) {
    TEST_CONTEXT(std::string(n.name));
    rt::ViewRequest request;
    request.view = n.view;
    request.ray_column = 30;
    request.ray_row = 12;
    rt::RenderSettings s;
    s.samples_y = 2;
    s.threads = 1;
    const rt::Image one = rt::render_view(scene, rt::Camera(scene.camera), s, request);
    s.threads = 4;
    const rt::Image four = rt::render_view(scene, rt::Camera(scene.camera), s, request);
    CHECK(one.color == four.color);
    CHECK(one.node == four.node);
  }
}

// The counters too: the shadow cache a worker carries from one row to the next made
// skipped.box depend on which rows a worker took (238, 220, 172 or 139 on the cylinder scene
// at 33x11 with three threads, for 238 with one).
TEST(Views, SameCountersForAnyThreadCount) {
  for (const char* name : {"/cylinder.scene", "/snowman.scene"}) {
    TEST_CONTEXT(name);
    auto loaded = rt::load_scene_file(std::string(RAYTERM_SCENES_DIR) + name);
    REQUIRE(std::holds_alternative<rt::Scene>(loaded));
    const rt::Scene& scene = std::get<rt::Scene>(loaded);
    rt::ViewRequest request;
    request.view = rt::View::Outside;
    rt::RenderSettings s;
    s.columns = 33;
    s.rows = 11;
    s.samples_y = 2;
    s.threads = 1;
    rt::RenderStats one;
    rt::render_view(scene, rt::Camera(scene.camera), s, request, nullptr, &one);
    for (int threads : {2, 3, 4, 8}) {
      TEST_CONTEXT("threads " + std::to_string(threads));
      s.threads = threads;
      for (int run = 0; run < 20; ++run) {
        rt::RenderStats many;
        rt::render_view(scene, rt::Camera(scene.camera), s, request, nullptr, &many);
        const rt::TraceCounters& a = one.shading.shadow_trace;
        const rt::TraceCounters& b = many.shading.shadow_trace;
        CHECK(a.box_rejections == b.box_rejections);
        CHECK(a.nodes_visited == b.nodes_visited);
        CHECK(a.tests == b.tests);
        CHECK(one.shading.shadow_rays == many.shading.shadow_rays);
      }
    }
  }
}
