#include "terminal/cell_grid.h"

#include <array>

namespace rt {

SamplesPerCell samples_per_cell(CellEncoding encoding) {
  switch (encoding) {
    case CellEncoding::Glyphs:
      return {1, 1};
    case CellEncoding::Blocks:
      return {1, 2};
    case CellEncoding::Quadrants:
      return {2, 2};
    case CellEncoding::Sextants:
      return {2, 3};
  }
  return {1, 1};
}

namespace {
struct EncodingName {
  std::string_view name;
  CellEncoding encoding;
};
constexpr std::array<EncodingName, 4> kEncodingNames = {{
    {"glyphs", CellEncoding::Glyphs},
    {"blocks", CellEncoding::Blocks},
    {"quadrants", CellEncoding::Quadrants},
    {"sextants", CellEncoding::Sextants},
}};
}  // namespace

std::optional<CellEncoding> parse_cell_encoding(std::string_view name) {
  for (const EncodingName& e : kEncodingNames)
    if (e.name == name) return e.encoding;
  return std::nullopt;
}

std::string_view to_string(CellEncoding encoding) {
  for (const EncodingName& e : kEncodingNames)
    if (e.encoding == encoding) return e.name;
  return "?";
}

bool same_look(const Cell& a, const Cell& b) {
  using namespace cell_flag;
  if (a.flags != b.flags) return false;
  if (a.flags & kSolid) return a.bg == b.bg;
  if (a.glyph != b.glyph) return false;
  const bool fg_matters = (a.flags & (kFgDefault | kFgUnused)) == 0;
  const bool bg_matters = (a.flags & kBgDefault) == 0;
  return (!fg_matters || a.fg == b.fg) && (!bg_matters || a.bg == b.bg);
}

}  // namespace rt
