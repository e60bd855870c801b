// The renderer: one primary ray per sample through the projection window, shaded with
// Phong and hard shadows, into an Image of linear RGB.
#pragma once

#include <cstdint>

#include "render/camera.h"
#include "render/image.h"
#include "render/phong.h"
#include "scene/scene.h"

namespace rt {

struct RenderSettings {
  int columns = 80;          // terminal cells across
  int rows = 24;             // terminal cells down
  double cell_aspect = 2.0;  // a cell's height over its width on screen
  int samples_x = 1;         // samples per cell across (from the cell encoding)
  int samples_y = 1;         // samples per cell down
  bool shadows = true;
  // Sampling and threads (see README "Performance"):
  int threads = 0;        // 0: std::thread::hardware_concurrency()
  int spp = 1;            // uniform stratified samples per sample-point (spp = n², or any n)
  bool adaptive = false;  // refine only where neighbouring samples differ
  int adaptive_max = 16;  // the cap of samples per sample-point when adaptive
};

// --quality presets: fast (1 sample), balanced (adaptive, cap 4), best (adaptive, cap 16).
enum class Quality { Fast, Balanced, Best };
void apply_quality(RenderSettings& settings, Quality quality);

struct RenderStats {
  std::uint64_t primary_rays = 0;
  ShadeCounters shading;
};

// The window the renderer uses for these settings: columns·samples_x by rows·samples_y
// samples, each cell_aspect·samples_x/samples_y times as tall as wide.
Window render_window(const Camera& camera, const RenderSettings& settings);

Image render(const Scene& scene, const Camera& camera, const RenderSettings& settings,
             RenderStats* stats = nullptr);

// The smallest t a primary ray accepts: hits at t <= 0 (behind or at the eye) never count.
inline constexpr double kPrimaryTMin = 0.0;

}  // namespace rt
