// One frame of a scene as bytes: the function both `rayterm render` and the golden tests use.
#pragma once

#include <string>

#include "render/renderer.h"
#include "scene/scene.h"

namespace rt {

struct FrameOptions {
  RenderSettings render;
};

// The scene rendered from its own camera and encoded as a plain ASCII frame.
std::string render_frame(const Scene& scene, const FrameOptions& options);

}  // namespace rt
