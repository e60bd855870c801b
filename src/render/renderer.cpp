#include "render/renderer.h"

#include <cmath>
#include <limits>

namespace rt {

void apply_quality(RenderSettings& settings, Quality quality) {
  switch (quality) {
    case Quality::Fast:
      settings.spp = 1;
      settings.adaptive = false;
      break;
    case Quality::Balanced:
      settings.adaptive = true;
      settings.adaptive_max = 4;
      break;
    case Quality::Best:
      settings.adaptive = true;
      settings.adaptive_max = 16;
      break;
  }
}

Window render_window(const Camera& camera, const RenderSettings& s) {
  const double sample_aspect = s.cell_aspect * s.samples_x / s.samples_y;
  return camera.window(s.columns * s.samples_x, s.rows * s.samples_y, sample_aspect);
}

Image render(const Scene& scene, const Camera& camera, const RenderSettings& settings,
             RenderStats* stats) {
  const Window win = render_window(camera, settings);
  Image image(win.columns, win.rows);
  RenderStats local;
  const ShadeOptions shade_options{settings.shadows};
  // t > 0 strictly: the smallest positive double above kPrimaryTMin.
  const Interval t_range{std::nextafter(kPrimaryTMin, 1.0),
                         std::numeric_limits<double>::infinity()};
  for (int row = 0; row < win.rows; ++row) {
    for (int col = 0; col < win.columns; ++col) {
      const Ray ray = camera.ray_through(win, col, row);
      ++local.primary_rays;
      const std::optional<SceneHit> hit = scene.intersect(ray, t_range);
      if (!hit) {
        image.at(col, row) = scene.background;
        continue;
      }
      image.at(col, row) = shade(scene, ray, *hit, shade_options, local.shading);
      image.node[image.index(col, row)] = hit->node;
    }
  }
  if (stats) *stats = local;
  return image;
}

}  // namespace rt
