// One frame of a scene as bytes: the function both `rayterm render` and the golden tests use.
#pragma once

#include <string>

#include "render/image.h"
#include "render/renderer.h"
#include "render/views.h"
#include "scene/scene.h"
#include "terminal/cell_grid.h"
#include "terminal/palette.h"

namespace rt {

struct FrameRequest {
  RenderSettings render;  // columns and rows in cells; samples per cell come from `cells`
  ColorMode color = ColorMode::Mono;
  CellEncoding cells = CellEncoding::Glyphs;
  bool dither = false;
  int tolerance = 0;  // FrameOptions::color_tolerance: 0 is exact
  ViewRequest view;   // --view (and for the outside view, --pixel): shaded by default
};

struct RenderedFrame {
  Image image;        // the samples, linear RGB
  CellGrid grid;      // the cells
  std::string bytes;  // the frame as written to a file (rows ended by '\n')
  RenderStats stats;
  ViewInfo view;      // the view's scale and summary (empty for the shaded view)
};

// The rows of an encoder spread over up to `threads` workers of the renderer's pool.
ForRows pool_rows(int threads);

// The scene rendered from its own camera at the cell encoding's sample resolution, turned
// into cells and encoded (on as many threads as the render). Mono glyphs is the plain
// ASCII frame.
RenderedFrame render_full(const Scene& scene, const FrameRequest& request);
inline std::string render_frame(const Scene& scene, const FrameRequest& request) {
  return render_full(scene, request).bytes;
}

// The samples as a binary PPM (P6), 8-bit sRGB through to_rgb8.
std::string encode_ppm(const Image& image);

}  // namespace rt
