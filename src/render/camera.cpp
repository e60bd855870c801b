#include "render/camera.h"

#include <cmath>
#include <numbers>

namespace rt {

Camera::Camera(const CameraSpec& spec) : spec_(spec) {
  // w points from the target back to the eye; u = up × w is "right"; v = w × u is the
  // true up, orthogonal to both. The parser has refused up ∥ (eye - at).
  w_ = normalize(spec.eye - spec.at);
  u_ = normalize(cross(spec.up, w_));
  v_ = cross(w_, u_);
}

Mat4 Camera::world_from_camera() const {
  return Mat4::affine(Mat3::from_columns(u_, v_, w_), spec_.eye);
}

Mat4 Camera::camera_from_world() const {
  // The basis is orthonormal, so its inverse is its transpose: rows u, v, w.
  const Mat3 r = Mat3::from_rows(u_, v_, w_);
  return Mat4::affine(r, -(r * spec_.eye));
}

Window Camera::window(int columns, int rows, double sample_aspect) const {
  Window win;
  win.columns = columns;
  win.rows = rows;
  win.distance = spec_.distance;
  if (spec_.projection == CameraSpec::Projection::FieldOfView) {
    const double half_angle = 0.5 * spec_.fov_degrees * std::numbers::pi / 180.0;
    win.height = 2.0 * spec_.distance * std::tan(half_angle);
    win.dy = win.height / rows;
    win.dx = win.dy / sample_aspect;
    win.width = win.dx * columns;
  } else {
    // Both Wj/W and Hj/(H·aspect) would be Δx; take the larger so the whole window fits.
    win.dx = std::fmax(spec_.window_width / columns, spec_.window_height / (rows * sample_aspect));
    win.dy = win.dx * sample_aspect;
    win.width = win.dx * columns;
    win.height = win.dy * rows;
  }
  return win;
}

Vec3 Camera::window_point(const Window& win, double col, double row, double ox, double oy) {
  const double x_j = -0.5 * win.width + (col + ox) * win.dx;
  const double y_j = 0.5 * win.height - (row + oy) * win.dy;
  return {x_j, y_j, -win.distance};
}

Ray Camera::ray_through(const Window& win, double col, double row, double ox, double oy) const {
  const Vec3 p = window_point(win, col, row, ox, oy);
  return {spec_.eye, p.x * u_ + p.y * v_ + p.z * w_};
}

}  // namespace rt
