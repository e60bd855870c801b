// Fuzz target: the PLY reader: header, ASCII and both binary byte orders. Any bytes give mesh data
// with every index in range (a Mesh built from it and hit) or a located error.
#include <cstddef>
#include <cstdint>

#include "fuzz/mesh_check.h"
#include "scene/ply_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::check_mesh(rt::parse_ply(fuzz::as_text(data, size), "fuzz.ply"));
  return 0;
}
