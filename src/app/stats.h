// `render --stats`: the counters and times of one frame as one JSON object.
//
// The names are stable (other tools read them): rays.primary, rays.shadow, tests (exact
// tests by shape kind, in the keyword table's order, plus "mesh/triangle" for triangle tests
// inside meshes), bvh.nodes_visited, samples.per_cell_mean, ms.parse, ms.build, ms.render,
// ms.encode, threads; and the skipping counters skipped.* and specular.terms.
#pragma once

#include <chrono>
#include <string>

#include "render/renderer.h"

namespace rt {

struct FrameTimes {
  using Millis = std::chrono::duration<double, std::milli>;
  Millis parse{0};   // reading and parsing the scene, without the BVH builds
  Millis build{0};   // the BVHs: the meshes' and the scene's top level
  Millis render{0};  // render()
  Millis encode{0};  // image -> cells -> bytes
};

// The times from what can be measured: the parse (which includes the builds), the builds,
// the whole of render_full, and render() within it.
FrameTimes split_times(FrameTimes::Millis parse_and_build, std::chrono::nanoseconds build,
                       FrameTimes::Millis render_and_encode, std::chrono::nanoseconds render);

// One line: {"rays.primary": …, …}. `cells` is columns·rows of the frame.
std::string stats_json(const RenderStats& stats, const FrameTimes& times, long long cells);

}  // namespace rt
