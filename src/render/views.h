// Debug views: pictures of what the renderer computes besides the shaded colour, as images
// of linear RGB like render()'s, so every colour mode, cell encoding and the plain ASCII ramp
// show them unchanged (the ramp reads the luminance of the view's colour).
//
//   shaded   render() itself, the picture as always
//   normal   the unit normal N facing the eye as a colour: channel = (N + 1) / 2, x red,
//            y green, z blue
//   depth    the distance from the eye along the ray, |t·V|, as a grey ramp: the nearest
//            hit white, the farthest dark; the background black
//   object   one colour per scene node (hues a golden angle apart); the background black
//   shadow   each point or directional light reaching the point adds its own colour (the
//            first warm white; with n lights each adds 1/n of its colour); a point that no
//            light reaches is blue when something blocks a light, dark grey when every light
//            is behind the surface; the background black
//   cost     the primary ray's work, BVH nodes visited plus exact intersection tests
//            (triangles inside meshes included), as a heat map from 0 (black) over blue,
//            red and yellow to the frame's maximum (white); misses cost too
//   outside  the scene seen by a second camera back and above the user's, with the user's
//            eye, its projection window and one cell's ray drawn as lines (see below)
//
// The view colours are chosen in a perceptual encoding (a gamma of 2, as the adaptive
// sampler's) and squared into linear RGB, so a ramp that is even on screen is even here.
// Views other than shaded take one ray through each sample-point's centre (no supersampling:
// they show exact values, not means), on the renderer's thread pool, each sample written by
// index, so the image is the same for any thread count.
//
// The outside view. The second camera looks from behind and above the user's eye toward a
// point half way from the eye to its target. Into its image go, as line segments
// rasterised at sample resolution and depth-tested against the second camera's own hits: the
// eye (a small cross) and the outline of its projection window at distance d with the four
// edges from the eye to its corners (yellow), the ray of the chosen cell from the eye to its
// hit (red; to twice the target's distance when it hits nothing), and the hit's normal,
// drawn short (cyan).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "render/camera.h"
#include "render/image.h"
#include "render/renderer.h"
#include "scene/scene.h"

namespace rt {

enum class View { Shaded, Normal, Depth, Object, Shadow, Cost, Outside };

// The views in the order the viewer's `v` cycles them, with their names for --view.
struct ViewName {
  std::string_view name;
  View view;
};
inline constexpr ViewName kViewNames[] = {
    {"shaded", View::Shaded},   {"normal", View::Normal}, {"depth", View::Depth},
    {"object", View::Object},   {"shadow", View::Shadow}, {"cost", View::Cost},
    {"outside", View::Outside},
};
std::string_view view_name(View view);
View next_view(View view);  // the next in kViewNames, after the last the first

// The colour maps, pure functions of the values they show (linear RGB out).
Color normal_color(const Vec3& n);  // ((n + 1) / 2)² per channel
// The grey of a hit at `distance` in a frame whose hits lie in [near, far]: perceptual 1 at
// near, kDepthFar at far (a frame at one distance is all white).
inline constexpr double kDepthFar = 0.2;
Color depth_color(double distance, double near, double far);
Color object_color(int node);  // -1 (the background) black
// The heat ramp at cost / max_cost: perceptual stops black, blue, red, yellow, white at
// 0, 1/4, 1/2, 3/4 and 1, linear between them (max_cost 0: all black).
Color cost_color(std::uint64_t cost, std::uint64_t max_cost);
// A point reached by the lights whose bits are set in `lit` (bit i: the i-th point or
// directional light of the scene, the first 64) out of `sources`; `blocked`: some light
// facing the point was stopped by a blocker.
Color shadow_color(std::uint64_t lit, bool blocked, int sources);
Color light_color(int source);  // the colour of the i-th light in the shadow view (linear)
// The outside view's lines (linear).
inline constexpr Color kEyeLineColor{1.0, 0.7, 0.0};
inline constexpr Color kRayLineColor{1.0, 0.05, 0.05};
inline constexpr Color kNormalLineColor{0.0, 0.8, 1.0};

// The work of one ray as the cost view counts it.
std::uint64_t ray_cost(const TraceCounters& counters);

// What a view needs besides the render settings.
struct ViewRequest {
  View view = View::Shaded;
  // The outside view: the cell (of the user's picture, one sample per cell) whose ray is
  // drawn, and the second camera (none: placed from the user's by outside_camera()).
  int ray_column = 0;
  int ray_row = 0;
  std::optional<CameraSpec> outside;
};

// The second camera of the outside view, placed from the user's.
CameraSpec outside_camera(const CameraSpec& user);

// What a status line says about the picture.
struct ViewInfo {
  double near = 0.0, far = 0.0;  // depth: the range of hit distances (both 0: no hit)
  std::uint64_t max_cost = 0;    // cost: the scale's top
  int sources = 0;               // shadow: point and directional lights
  std::string summary;           // one short line: "depth 3.214 (white) to 7.892 (dark)"
};

// The view of the scene from `camera` (the outside view: from the second camera), sized as
// render() sizes it; View::Shaded is render() itself.
Image render_view(const Scene& scene, const Camera& camera, const RenderSettings& settings,
                  const ViewRequest& request, ViewInfo* info = nullptr,
                  RenderStats* stats = nullptr);

}  // namespace rt
