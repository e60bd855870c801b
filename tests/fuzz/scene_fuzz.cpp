// Fuzz target: the .scene parser (tokenizer, statements, keyword table, scene builder, and
// the mesh files of tests/fuzz/meshes/ it may name). Any text is parsed into a scene or a
// located error; nothing may crash, hang or leak.
#include <cstddef>
#include <cstdint>
#include <variant>
#include <vector>

#include "fuzz/fuzz_input.h"
#include "scene/parser.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = fuzz::as_text(data, size);
  if (fuzz::names_other_files(text)) return 0;
  std::vector<rt::ParseError> warnings;
  const auto parsed = rt::parse_scene(text, fuzz::kSceneFile, &warnings);
  if (const auto* e = std::get_if<rt::ParseError>(&parsed)) fuzz::check_error(*e);
  for (const rt::ParseError& w : warnings) fuzz::check_error(w);
  return 0;
}
