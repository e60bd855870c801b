// Fuzz target: `trace --rays FILE` lines. Any text gives rays or a located error; the first
// few rays are traced through the snowman, with a shadow ray, into JSON.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <variant>

#include "app/trace.h"
#include "fuzz/fuzz_input.h"
#include "fuzz/small_scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto parsed = rt::parse_rays(fuzz::as_text(data, size), "fuzz.rays");
  if (const auto* e = std::get_if<rt::ParseError>(&parsed)) return fuzz::check_error(*e), 0;
  const auto& rays = std::get<std::vector<rt::Ray>>(parsed);
  rt::TraceOptions options;
  options.light = rt::Point3{-4.0, 6.0, 5.0};
  for (std::size_t i = 0; i < std::min<std::size_t>(rays.size(), 16); ++i) {
    const std::string json = rt::trace_json(fuzz::snowman(), rays[i], options);
    FUZZ_CHECK(json.size() >= 2 && json.front() == '{');
  }
  return 0;
}
