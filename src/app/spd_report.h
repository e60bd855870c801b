// `rayterm stats SCENE [--json]`: SPD's eye-ray statistics (render/spd_stats.h) with the
// times, as a table of lines or as one JSON object with the keys eye_rays, eye_ray_hits,
// coverage (0..1), shadow_rays, shadow_rays_blocked, primitives and ms (parse, build, cast).
#pragma once

#include <chrono>
#include <string>

#include "render/spd_stats.h"

namespace rt {

struct SpdReport {
  using Millis = std::chrono::duration<double, std::milli>;
  std::string scene;  // the file's name
  long long primitives = 0;
  SpdCounts counts;
  Millis parse{0};  // reading and parsing, without the builds
  Millis build{0};  // the BVHs
  Millis cast{0};   // the eye and shadow rays
};

std::string spd_report_text(const SpdReport& r);
std::string spd_report_json(const SpdReport& r);

}  // namespace rt
