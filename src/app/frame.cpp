#include "app/frame.h"

#include "render/camera.h"
#include "render/worker_pool.h"
#include "terminal/cell_encoder.h"
#include "terminal/frame_encoder.h"
#include "terminal/rgb8.h"

namespace rt {

ForRows pool_rows(int threads) {
  if (threads <= 1) return {};
  return [threads](int rows, const std::function<void(int)>& body) {
    WorkerPool::shared().run(rows, threads, [&](int row, int) { body(row); });
  };
}

RenderedFrame render_full(const Scene& scene, const FrameRequest& request) {
  RenderedFrame out;
  RenderSettings settings = request.render;
  const SamplesPerCell spc = samples_per_cell(request.cells);
  settings.samples_x = spc.sx;
  settings.samples_y = spc.sy;
  out.image =
      render_view(scene, Camera(scene.camera), settings, request.view, &out.view, &out.stats);
  const ForRows rows = pool_rows(render_threads(settings));
  out.grid =
      encode_cells(out.image, request.cells, request.color, CellOptions{request.dither}, rows);
  FrameOptions frame_options;
  frame_options.color_tolerance = request.tolerance;
  out.bytes = encode_frame(out.grid, frame_options, rows);
  return out;
}

std::string encode_ppm(const Image& image) {
  std::string out = "P6\n" + std::to_string(image.width) + " " + std::to_string(image.height) +
                    "\n255\n";
  out.reserve(out.size() + image.color.size() * 3);
  // to_rgb8 takes three pow calls; a run of equal colours (the background) takes them once.
  // Equal values differ at most in the sign of a zero, which encodes to 0 either way.
  Color last;
  Rgb8 p = to_rgb8(last);
  for (const Color& c : image.color) {
    if (!(c.x == last.x && c.y == last.y && c.z == last.z)) {
      p = to_rgb8(c);
      last = c;
    }
    out += static_cast<char>(p.r);
    out += static_cast<char>(p.g);
    out += static_cast<char>(p.b);
  }
  return out;
}

}  // namespace rt
