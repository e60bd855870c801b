// Camera and object controls of the viewer, as pure functions on values.
//
// Camera moves act on the scene's CameraSpec (eye, at, up, fov or window distance):
//   orbit  turns the eye around `at` (yaw about the world up, pitch about the camera's u);
//   dolly  moves the eye toward or away from `at`;
//   pan    moves eye and `at` together along the camera's u and v;
//   zoom   narrows or widens the field of view (or moves the window: distance d).
// Each move has an exact inverse (orbit by -angle, dolly by 1/factor, …), which the tests
// check.
#pragma once

#include "math/quaternion.h"
#include "math/vec3.h"
#include "scene/scene.h"

namespace rt {

CameraSpec orbit(const CameraSpec& camera, double yaw_radians, double pitch_radians);
CameraSpec dolly(const CameraSpec& camera, double factor);  // distance to `at` times factor
CameraSpec pan(const CameraSpec& camera, double right, double up);  // in units of that distance
CameraSpec zoom(const CameraSpec& camera, double factor);  // > 1 zooms in

// The arcball (Shoemake): a point of the screen, in coordinates where the ball's silhouette
// is the unit circle, lifted onto the unit sphere (or onto its rim when outside it).
Vec3 arcball_point(double x, double y);
// The rotation carrying arcball point `from` to `to`: axis from × to, angle twice the angle
// between them (Shoemake's choice, so a drag across the ball turns it a full half turn),
// as a unit quaternion in the same frame as the points.
Quaternion arcball_rotation(const Vec3& from, const Vec3& to);

}  // namespace rt
