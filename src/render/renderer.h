// The renderer: primary rays through the projection window, shaded with Phong and hard
// shadows, into an Image of linear RGB with one entry per sample-point.
//
// Sampling. A sample-point (one entry of the image: a cell, or part of a cell) is a small
// rectangle of the window. With spp = 1 its one ray goes through the centre, the handout's
// formula. With spp = N > 1 the rectangle is cut into an nx x ny grid (nx·ny = N, nx the
// largest divisor of N not above sqrt(N)) and one ray goes through each stratum's centre:
// a fixed pattern, no randomness. The colour is the mean; the node is the one seen by the
// stratum nearest the centre. Adaptive sampling first takes the spp pattern everywhere,
// then re-samples with the adaptive_max pattern only the sample-points that differ from a
// neighbour (4-neighbourhood) by another node (a silhouette), or whose colour changes
// abruptly: a second difference across the point, along a row or a column, above
// kAdaptiveContrast in a perceptual encoding (a shadow edge, a highlight; a smooth
// gradient, whose mean is its centre value, is left alone).
//
// Threads. Rows are handed out one at a time to the threads of a pool started once and kept
// (render/worker_pool.h), the calling thread among them; every row is
// computed by the same code whichever thread takes it, and adaptive refinement decides only
// from the first pass's finished image, so the frame is the same for any thread count.
// Counters are kept per thread and summed at the end.
#pragma once

#include <chrono>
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

// A second difference (or, at the border, a difference) of a channel above this (of 1) in
// a perceptual encoding (a gamma of 2) is refined.
inline constexpr double kAdaptiveContrast = 0.04;

struct RenderStats {
  std::uint64_t primary_rays = 0;
  std::uint64_t sample_points = 0;    // entries of the image
  std::uint64_t refined_points = 0;   // sample-points re-sampled by adaptive sampling
  ShadeCounters shading;
  TraceCounters primary_trace;        // the work of the primary rays' closest-hit queries
  int threads = 1;                    // threads used
  std::chrono::nanoseconds elapsed{0};  // wall-clock time of render() (not for tests)
};

// The number of threads render() uses for these settings.
int render_threads(const RenderSettings& settings);

// The window the renderer uses for these settings: columns·samples_x by rows·samples_y
// samples, each cell_aspect·samples_x/samples_y times as tall as wide.
Window render_window(const Camera& camera, const RenderSettings& settings);

Image render(const Scene& scene, const Camera& camera, const RenderSettings& settings,
             RenderStats* stats = nullptr);

// The smallest t a primary ray accepts: hits at t <= 0 (behind or at the eye) never count.
inline constexpr double kPrimaryTMin = 0.0;

}  // namespace rt
