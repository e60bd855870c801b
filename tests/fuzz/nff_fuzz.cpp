// Fuzz target: the NFF reader (view, background, lights, materials, spheres, cones,
// polygons and patches). Any text gives a scene or a located error; warnings are located.
#include <cstddef>
#include <cstdint>
#include <variant>

#include "fuzz/fuzz_input.h"
#include "scene/nff_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto parsed = rt::parse_nff(fuzz::as_text(data, size), "fuzz.nff");
  if (const auto* e = std::get_if<rt::ParseError>(&parsed)) return fuzz::check_error(*e), 0;
  const rt::NffScene& nff = std::get<rt::NffScene>(parsed);
  FUZZ_CHECK(nff.primitives >= 0);
  for (const rt::ParseError& w : nff.warnings) fuzz::check_error(w);
  return 0;
}
