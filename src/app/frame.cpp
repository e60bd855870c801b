#include "app/frame.h"

#include "render/camera.h"
#include "terminal/ascii.h"

namespace rt {

std::string render_frame(const Scene& scene, const FrameOptions& options) {
  const Camera camera(scene.camera);
  const Image image = render(scene, camera, options.render);
  return encode_ascii(image);
}

}  // namespace rt
