// Tests of src/render/spd_stats.cpp: the eye-ray grid on a hand-built scene, and the counts
// of the small SPD scenes in scenes/spd/ as tested values (a change of geometry, camera or
// intersection code that moves them must say why).
#include "render/spd_stats.h"

#include <memory>
#include <string>
#include <variant>

#include "geometry/sphere.h"
#include "harness/test.h"
#include "scene/nff_loader.h"

namespace {

// A sphere of radius 1 at distance 10 seen through a 2·atan(0.2) view: tan(fov/2) = 0.2, so
// the ray x, y in [-0.2, 0.2] hits when x² + y² < 1/99 (the tangent cone: sin = 1/10);
// counted by hand on the 5x5 grid of 4x4 pixels, at x, y in {-0.2, -0.1, 0, 0.1, 0.2}:
// x² + y² <= 0.0101 holds for the centre and its 4 neighbours at 0.1 (0.01) only.
TEST(SpdStats, GridOnAHandBuiltScene) {
  rt::Scene scene;
  scene.camera.eye = {0, 0, 10};
  scene.camera.fov_degrees = 2.0 * std::atan(0.2) * 180.0 / 3.141592653589793;
  rt::SceneNode node;
  node.name = "ball";
  node.shape = std::make_shared<rt::Sphere>(rt::Point3{0, 0, 0}, 1.0);
  scene.nodes.push_back(node);
  rt::Light light;
  light.position = {0, 0, 10};  // at the eye: every hit lit, no shadow blocked
  scene.lights.push_back(light);
  scene.update();
  const rt::SpdCounts c = rt::cast_spd_eye_rays(scene, 4);
  CHECK_EQ(c.eye_rays, 25u);
  CHECK_EQ(c.eye_ray_hits, 5u);
  CHECK_EQ(c.shadow_rays, 5u);
  CHECK_EQ(c.shadow_rays_blocked, 0u);
  CHECK_NEAR(c.coverage(), 0.2, 1e-15);
}

rt::SpdCounts spd(const std::string& name, int pixels) {
  auto loaded = rt::load_nff(std::string(RAYTERM_SCENES_DIR) + "/spd/" + name + ".nff");
  if (const auto* e = std::get_if<rt::ParseError>(&loaded)) {
    test::report_failure(__FILE__, __LINE__, e->to_string());
    throw test::RequireFailed{};
  }
  return rt::cast_spd_eye_rays(std::get<rt::NffScene>(loaded).scene, pixels);
}

struct SpdCase {
  const char* name;
  std::uint64_t hits, shadow_rays, blocked;  // on a 128x128 grid of pixels (129² rays)
};

TEST(SpdStats, SmallScenesAt128) {
  const SpdCase cases[] = {
      {"balls_s2", 16641, 45784, 8860},  {"gears_s1", 15049, 73649, 11650},
      {"mount_s3", 10820, 7126, 1053},   {"rings_s2", 16641, 48756, 11531},
      {"teapot_s2", 10052, 19669, 1195}, {"tetra_s3", 3909, 3720, 108},
      {"tree_s4", 10141, 67637, 1869},
  };
  for (const SpdCase& c : cases) {
    TEST_CONTEXT(c.name);
    const rt::SpdCounts n = spd(c.name, 128);
    CHECK_EQ(n.eye_rays, 129u * 129u);
    CHECK_EQ(n.eye_ray_hits, c.hits);
    CHECK_EQ(n.shadow_rays, c.shadow_rays);
    CHECK_EQ(n.shadow_rays_blocked, c.blocked);
  }
}

// The full SPD grid, 513² rays, for the quickest scene.
TEST(SpdStats, TetraS3At512) {
  const rt::SpdCounts n = spd("tetra_s3", 512);
  CHECK_EQ(n.eye_rays, 263169u);
  CHECK_EQ(n.eye_ray_hits, 62788u);
}

}  // namespace
