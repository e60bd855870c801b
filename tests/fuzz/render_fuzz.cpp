// Fuzz target: scene text -> parse -> render (a few cells, one thread) -> every encoder.
// Each cell encoding is rendered once at its sample resolution and turned into cells in
// every colour mode, with and without dithering; each grid is encoded as a full frame and
// as a difference from the previous grid. What a terminal shows after the frame (decoded
// back from its bytes) must be what the grid says, and a grid differs from itself by
// nothing.
#include <array>
#include <cstddef>
#include <cstdint>
#include <variant>

#include "app/frame.h"
#include "fuzz/frame_check.h"
#include "fuzz/fuzz_input.h"
#include "render/camera.h"
#include "scene/parser.h"
#include "terminal/cell_encoder.h"
#include "terminal/frame_encoder.h"

namespace {

constexpr std::array kEncodings = {rt::CellEncoding::Glyphs, rt::CellEncoding::Blocks,
                                   rt::CellEncoding::Quadrants, rt::CellEncoding::Sextants};
constexpr std::array kModes = {rt::ColorMode::Mono, rt::ColorMode::Ansi16, rt::ColorMode::Ansi256,
                               rt::ColorMode::Truecolor};

void encode_all(const rt::Scene& scene, rt::RenderSettings settings) {
  rt::CellGrid previous;
  for (const rt::CellEncoding encoding : kEncodings) {
    const rt::SamplesPerCell spc = rt::samples_per_cell(encoding);
    settings.samples_x = spc.sx;
    settings.samples_y = spc.sy;
    const rt::Image image = rt::render(scene, rt::Camera(scene.camera), settings);
    (void)rt::encode_ppm(image);
    for (const rt::ColorMode mode : kModes) {
      for (const bool dither : {false, true}) {
        const rt::CellGrid grid = rt::encode_cells(image, encoding, mode, {dither});
        fuzz::check_frame(grid);
        (void)rt::encode_frame(grid, {rt::FrameLayout::Screen, 8});
        FUZZ_CHECK(rt::encode_diff(grid, grid).empty());
        (void)rt::encode_diff(previous, grid);
        previous = grid;
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::Options options(data, size);
  rt::RenderSettings settings;
  settings.columns = 1 + options.pick(6);
  settings.rows = 1 + options.pick(4);
  settings.threads = 1;
  settings.shadows = options.pick(2) == 0;
  settings.spp = 1 + options.pick(4);
  settings.adaptive = options.pick(2) == 1;
  settings.adaptive_max = 4;
  const std::string_view text = options.rest();
  if (fuzz::names_other_files(text)) return 0;
  const auto parsed = rt::parse_scene(text, fuzz::kSceneFile);
  if (const auto* scene = std::get_if<rt::Scene>(&parsed)) encode_all(*scene, settings);
  return 0;
}
