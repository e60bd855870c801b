// Fuzz target: the STL reader, ASCII and binary (told apart by size). Any bytes give mesh data
// with every index in range (a Mesh built from it and hit) or a located error.
#include <cstddef>
#include <cstdint>

#include "fuzz/mesh_check.h"
#include "scene/stl_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::check_mesh(rt::parse_stl(fuzz::as_text(data, size), "fuzz.stl"));
  return 0;
}
