// Fuzz target: the OBJ reader. Any text gives mesh data with every index in range (a Mesh
// built from it and hit) or a located error.
//
// An input may carry a material library after a line "#%mtl": the OBJ is the text before
// it, the .mtl the text after (the seeds and the dictionary have both), so that the .mtl
// reader, when it lands, is fuzzed by one more call in LLVMFuzzerTestOneInput.
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <utility>

#include "fuzz/mesh_check.h"
#include "scene/obj_loader.h"

namespace {

constexpr std::string_view kMtlMarker = "\n#%mtl\n";

// The OBJ text and the .mtl text of an input.
std::pair<std::string_view, std::string_view> split_obj_mtl(std::string_view text) {
  const std::size_t at = text.find(kMtlMarker);
  if (at == std::string_view::npos) return {text, {}};
  return {text.substr(0, at + 1), text.substr(at + kMtlMarker.size())};
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto [obj, mtl] = split_obj_mtl(fuzz::as_text(data, size));
  fuzz::check_mesh(rt::parse_obj(obj, "fuzz.obj"));
  (void)mtl;  // The .mtl reader's call goes here.
  return 0;
}
