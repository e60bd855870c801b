// The camera basis and the handout's window formulas, against hand-computed values.
#include <cmath>

#include "harness/test.h"
#include "harness/vec_check.h"
#include "render/camera.h"

namespace {

rt::CameraSpec window_spec(double wj, double hj, double d) {
  rt::CameraSpec s;
  s.eye = {0, 0, 0};
  s.at = {0, 0, -1};
  s.projection = rt::CameraSpec::Projection::Window;
  s.window_width = wj;
  s.window_height = hj;
  s.distance = d;
  return s;
}

}  // namespace

TEST(Camera, HandoutCameraIsTheIdentity) {
  // Eye at the origin looking down -z with y up: u = x, v = y, w = z (the handout's frame).
  const rt::Camera cam(window_spec(4, 2, 1));
  CHECK_VEC_NEAR(cam.u(), {1, 0, 0}, 0);
  CHECK_VEC_NEAR(cam.v(), {0, 1, 0}, 0);
  CHECK_VEC_NEAR(cam.w(), {0, 0, 1}, 0);
}

TEST(Camera, BasisIsOrthonormalAndRightHanded) {
  rt::CameraSpec s;
  s.eye = {3, 2, 5};
  s.at = {-1, 0.5, 0};
  s.up = {0.1, 1, 0};
  const rt::Camera cam(s);
  CHECK_NEAR(rt::length(cam.u()), 1, 1e-15);
  CHECK_NEAR(rt::length(cam.v()), 1, 1e-15);
  CHECK_NEAR(rt::dot(cam.u(), cam.v()), 0, 1e-15);
  CHECK_NEAR(rt::dot(cam.u(), cam.w()), 0, 1e-15);
  CHECK_VEC_NEAR(rt::cross(cam.u(), cam.v()), cam.w(), 1e-15);
  // w points from the target toward the eye.
  CHECK_VEC_NEAR(cam.w(), rt::normalize(s.eye - s.at), 1e-15);
  // The change of basis maps the eye to the origin and the target onto -z.
  const rt::Point3 at_cam = cam.camera_from_world().apply_point(s.at);
  CHECK_VEC_NEAR(at_cam, {0, 0, -rt::length(s.eye - s.at)}, 1e-14);
  CHECK_VEC_NEAR(cam.world_from_camera().apply_point(at_cam), s.at, 1e-14);
}

TEST(Camera, HandoutWindowFormulas) {
  // Wj = 4, Hj = 2 on 4 x 2 square samples: Δx = 1, Δy = 1.
  // x_j = -Wj/2 + Δx/2 + col·Δx = -2 + 0.5 + col;  y_j = Hj/2 - Δy/2 - row·Δy = 0.5 - row.
  const rt::Camera cam(window_spec(4, 2, 1));
  const rt::Window win = cam.window(4, 2, 1.0);
  CHECK_NEAR(win.dx, 1.0, 0);
  CHECK_NEAR(win.dy, 1.0, 0);
  CHECK_VEC_NEAR(rt::Camera::window_point(win, 0, 0), {-1.5, 0.5, -1}, 0);
  CHECK_VEC_NEAR(rt::Camera::window_point(win, 3, 1), {1.5, -0.5, -1}, 0);
  // The ray goes from the eye through that point: V = (x_j, y_j, -d).
  const rt::Ray r = cam.ray_through(win, 3, 0);
  CHECK_VEC_NEAR(r.origin, {0, 0, 0}, 0);
  CHECK_VEC_NEAR(r.direction, {1.5, 0.5, -1}, 0);
}

TEST(Camera, CellAspectKeepsSamplesSquareInTheWorld) {
  // 80 x 24 cells twice as tall as wide: Δy = 2 Δx, so a circle stays round.
  rt::CameraSpec s;
  s.fov_degrees = 90;
  s.distance = 1;
  const rt::Camera cam(s);
  const rt::Window win = cam.window(80, 24, 2.0);
  CHECK_NEAR(win.height, 2.0, 1e-15);  // 2 d tan(45°)
  CHECK_NEAR(win.dy, 2.0 / 24, 1e-15);
  CHECK_NEAR(win.dy, 2.0 * win.dx, 1e-15);
  CHECK_NEAR(win.width, 80 * win.dx, 1e-15);
}

TEST(Camera, ExplicitWindowIsKeptWhole) {
  // A 2 x 2 window on 10 x 5 cells of aspect 2: Wj/W = 0.2, Hj/(H·2) = 0.2 — exact fit.
  const rt::Camera cam(window_spec(2, 2, 1));
  const rt::Window fit = cam.window(10, 5, 2.0);
  CHECK_NEAR(fit.width, 2, 1e-15);
  CHECK_NEAR(fit.height, 2, 1e-15);
  // On 20 x 5 cells the window would be squeezed sideways: it widens instead, Hj stays.
  const rt::Window wide = cam.window(20, 5, 2.0);
  CHECK_NEAR(wide.height, 2, 1e-15);
  CHECK_NEAR(wide.width, 4, 1e-15);
}
