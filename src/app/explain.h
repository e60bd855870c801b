// `rayterm explain SCENE --pixel COL ROW`: the whole computation of one cell, in the
// handout's symbols (../shared/HANDOUT.md): the camera basis and the window, the ray, every
// object's equation and roots, the nearest hit, each light's Phong terms and shadow ray, and
// how the colour became a glyph and an SGR colour.
//
// explain_cell() gathers the numbers from the product's own functions: the camera's window
// and ray, each shape's working() (geometry/working.h) beside its real intersect(), the
// scene's nearest hit (the one `trace --pixel` prints), phong's light_terms() (the terms
// shade() sums) and the terminal's glyph ramp and palette. explain_text() and
// explain_json() only format them.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "geometry/working.h"
#include "render/camera.h"
#include "render/phong.h"
#include "scene/scene.h"
#include "terminal/ansi.h"
#include "terminal/palette.h"

namespace rt {

struct ExplainRequest {
  std::string scene_label = "snowman";  // how the text names the scene
  int columns = 80;                     // the frame, as --size
  int rows = 24;
  int col = 0;  // the cell, as --pixel
  int row = 0;
  double cell_aspect = 2.0;
  bool shadows = true;
  ColorMode color = ColorMode::Mono;
  int spp = 1;            // samples per cell: the first is explained
  bool adaptive = false;  // adaptive sampling may add up to adaptive_max
  int adaptive_max = 16;
};

// One primitive of the scene, in order, tested with the whole primary range.
struct ObjectExplained {
  std::string name;
  std::string kind;
  bool bounded = false;    // has a finite box (unbounded primitives are always tested)
  bool box_hit = true;     // the ray meets the box (or there is none)
  Working working;         // the textbook's working, in the object's frame
  std::optional<Hit> hit;  // the product's own intersect() for this object (object frame)
  std::uint64_t triangles_tested = 0;  // meshes: the BVH's triangle tests
  std::uint64_t nodes_visited = 0;     // meshes: the BVH's node visits
  bool transformed = false;            // the object frame differs from the world's
};

struct LightExplained {
  LightKind kind = LightKind::Point;
  LightTerms terms;
  std::optional<std::string> blocker;  // what the shadow ray hit first, when blocked
  double blocker_t = 0.0;
};

struct CellColor {
  Color linear;            // the sample's colour, as shade() returned it
  double luminance = 0.0;  // Y = 0.2126 R + 0.7152 G + 0.0722 B
  double lightness = 0.0;  // sRGB-encoded Y, which picks the ramp's bin
  int bin = 0;             // index into kGlyphRamp
  char glyph = ' ';
  Color srgb;                     // the encoded colour the encoder quantises
  Rgb8 shown;                     // what the colour mode shows
  TermColor term;                 // how it is sent
  double palette_distance = 0.0;  // 256 / 16: OKLab distance from the 8-bit colour
};

struct Explanation {
  ExplainRequest request;
  Point3 eye;
  Vec3 u, v, w;
  Window window;
  double ox = 0.5, oy = 0.5;  // the explained sample's offsets inside the cell
  int samples = 1;            // samples the cell takes (before adaptive refinement)
  Vec3 window_point;          // (x_j, y_j, -d) in camera space
  Ray ray;                    // O and V in world space
  Interval t_range;
  std::vector<ObjectExplained> objects;
  std::optional<SceneHit> hit;
  std::string hit_name;
  ShadeFrame frame;
  std::vector<LightExplained> lights;
  CellColor color;
};

Explanation explain_cell(const Scene& scene, const ExplainRequest& request);
std::string explain_text(const Explanation& e);
std::string explain_json(const Explanation& e);

}  // namespace rt
