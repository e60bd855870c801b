// The camera: eye, at and up give an orthonormal basis (the handout's "câmera" section), and
// the projection window at distance d in front of the eye maps each cell to a ray.
//
// Camera axes (right-handed): u points right, v up, w backward (from `at` toward the eye),
//     w = (eye - at) / ||eye - at||,  u = (up × w) / ||up × w||,  v = w × u,
// so the camera looks down -w, as the handout's camera looks down -z. A point in camera
// coordinates (x, y, z) is the world point eye + x·u + y·v + z·w.
#pragma once

#include "math/mat4.h"
#include "math/ray.h"
#include "scene/scene.h"

namespace rt {

// The projection window for a grid of W x H samples: Wj x Hj world units at distance d,
// and the size of one sample, Δx = Wj/W, Δy = Hj/H.
struct Window {
  int columns = 0;     // W
  int rows = 0;        // H
  double width = 0.0;  // Wj
  double height = 0.0; // Hj
  double dx = 0.0;     // Δx
  double dy = 0.0;     // Δy
  double distance = 1.0;  // d
};

class Camera {
 public:
  explicit Camera(const CameraSpec& spec);

  const CameraSpec& spec() const { return spec_; }
  const Point3& eye() const { return spec_.eye; }
  const Vec3& u() const { return u_; }
  const Vec3& v() const { return v_; }
  const Vec3& w() const { return w_; }

  // world_from_camera = [u v w | eye]; camera_from_world is its inverse (the change of
  // basis to the camera's frame: x = (P - eye)·u, y = (P - eye)·v, z = (P - eye)·w).
  Mat4 world_from_camera() const;
  Mat4 camera_from_world() const;

  // The window for `columns` x `rows` samples, each sample `sample_aspect` times as tall as
  // it is wide on screen (a terminal cell is about 2). With a field of view the window is
  // Hj = 2 d tan(fov/2) tall and as wide as keeps samples at that aspect. With an explicit
  // window Wj x Hj the whole window stays visible: the side that would be squeezed is
  // widened so that Δy = sample_aspect · Δx (with sample_aspect 1 and a grid of the same
  // proportions this is exactly the handout's Δx = Wj/W, Δy = Hj/H).
  Window window(int columns, int rows, double sample_aspect) const;

  // The point (x_j, y_j, -d) of the window, in camera coordinates, at fractional offsets
  // (ox, oy) inside sample (col, row); the centre (0.5, 0.5) gives the handout's
  //     x_j = -Wj/2 + Δx/2 + col·Δx,   y_j = Hj/2 - Δy/2 - row·Δy.
  static Vec3 window_point(const Window& win, double col, double row, double ox = 0.5,
                           double oy = 0.5);

  // The ray from the eye through that window point, in world coordinates: O = eye,
  // V = x_j·u + y_j·v - d·w (V is not normalised; at t = 1 the ray is on the window).
  Ray ray_through(const Window& win, double col, double row, double ox = 0.5,
                  double oy = 0.5) const;

 private:
  CameraSpec spec_;
  Vec3 u_, v_, w_;
};

}  // namespace rt
