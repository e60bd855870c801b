#include "app/controls.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "render/camera.h"

namespace rt {

CameraSpec orbit(const CameraSpec& camera, double yaw, double pitch) {
  const Camera cam(camera);
  CameraSpec out = camera;
  const Vec3 offset = camera.eye - camera.at;  // from the target to the eye
  // Pitch about the camera's right axis, kept short of the poles so that `up` never
  // becomes parallel to the view direction.
  const Vec3 up = normalize(camera.up);
  const double elevation = std::asin(std::clamp(dot(normalize(offset), up), -1.0, 1.0));
  constexpr double kLimit = 1.5;  // radians, about 86°
  const double target = std::clamp(elevation + pitch, -kLimit, kLimit);
  const Quaternion q_pitch = Quaternion::from_axis_angle(cam.u(), -(target - elevation));
  const Quaternion q_yaw = Quaternion::from_axis_angle(up, yaw);
  out.eye = camera.at + (q_yaw * q_pitch).normalized().rotate(offset);
  return out;
}

CameraSpec dolly(const CameraSpec& camera, double factor) {
  CameraSpec out = camera;
  out.eye = camera.at + factor * (camera.eye - camera.at);
  return out;
}

CameraSpec pan(const CameraSpec& camera, double right, double up) {
  const Camera cam(camera);
  const double distance = length(camera.eye - camera.at);
  const Vec3 delta = (right * distance) * cam.u() + (up * distance) * cam.v();
  CameraSpec out = camera;
  out.eye += delta;
  out.at += delta;
  return out;
}

CameraSpec zoom(const CameraSpec& camera, double factor) {
  CameraSpec out = camera;
  if (camera.projection == CameraSpec::Projection::FieldOfView) {
    // tan(fov/2) scales by 1/factor: the image magnifies by `factor`.
    const double half = 0.5 * camera.fov_degrees * std::numbers::pi / 180.0;
    const double narrowed = std::atan(std::tan(half) / factor);
    out.fov_degrees = std::clamp(2.0 * narrowed * 180.0 / std::numbers::pi, 1.0, 170.0);
  } else {
    // A window farther from the eye covers a smaller angle: the same magnification.
    out.distance = camera.distance * factor;
  }
  return out;
}

Vec3 arcball_point(double x, double y) {
  const double r2 = x * x + y * y;
  if (r2 <= 1.0) return {x, y, std::sqrt(1.0 - r2)};
  const double r = std::sqrt(r2);
  return {x / r, y / r, 0.0};
}

Quaternion arcball_rotation(const Vec3& from, const Vec3& to) {
  // q = (from × to, from · to) is the rotation by twice the angle between the unit vectors.
  const Vec3 axis = cross(from, to);
  const Quaternion q{axis.x, axis.y, axis.z, dot(from, to)};
  if (q.norm_squared() == 0.0) return Quaternion::identity();  // opposite points
  return q.normalized();
}

}  // namespace rt
