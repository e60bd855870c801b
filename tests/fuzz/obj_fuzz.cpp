// Fuzz target: the OBJ reader. Any text gives mesh data with every index in range (a Mesh
// built from it and hit) or a located error.
//
// An input may carry a material library after a line "#%mtl": the OBJ is the text before
// it, the .mtl the text after (the seeds and the dictionary have both). The .mtl is read
// on its own (parse_obj_model would look for the files on disk): every warning is located,
// and every material it defines has finite, non-negative colours and exponent.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>

#include "fuzz/mesh_check.h"
#include "scene/mtl_loader.h"
#include "scene/obj_loader.h"

namespace {

constexpr std::string_view kMtlMarker = "\n#%mtl\n";

// The OBJ text and the .mtl text of an input.
std::pair<std::string_view, std::string_view> split_obj_mtl(std::string_view text) {
  const std::size_t at = text.find(kMtlMarker);
  if (at == std::string_view::npos) return {text, {}};
  return {text.substr(0, at + 1), text.substr(at + kMtlMarker.size())};
}

bool valid(const std::optional<rt::Color>& c) {
  return !c || (std::isfinite(c->x) && std::isfinite(c->y) && std::isfinite(c->z) && c->x >= 0 &&
                c->y >= 0 && c->z >= 0);
}

void check_mtl(std::string_view text) {
  std::set<std::string> warned;
  const rt::MtlLibrary library = rt::parse_mtl(text, "fuzz.mtl", warned);
  for (const rt::ParseError& w : library.warnings) fuzz::check_error(w);
  for (const rt::MtlMaterial& m : library.materials) {
    FUZZ_CHECK(valid(m.ka) && valid(m.kd) && valid(m.ks));
    FUZZ_CHECK(!m.ns || (std::isfinite(*m.ns) && *m.ns >= 0));
    const rt::Material material = rt::to_material(m, rt::Material{});
    FUZZ_CHECK(material.name == m.name && valid(material.color));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto [obj, mtl] = split_obj_mtl(fuzz::as_text(data, size));
  fuzz::check_mesh(rt::parse_obj(obj, "fuzz.obj"));
  check_mtl(mtl);
  return 0;
}
