// The scene a stand-in test compares: `text` loaded as dir/s.scene under a store budget, as
// text ("error …", or for each node with a shape its kind, counts, bounds, material, face
// materials and degenerate triangles, then the warnings), so that a mesh standing in and one
// held whole can be told apart only by a difference that matters.
#pragma once

#include <cstdint>
#include <filesystem>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "geometry/mesh.h"
#include "scene/parser.h"

namespace stand_in_test {

inline std::string load(const std::filesystem::path& dir, const std::string& text,
                        std::uint64_t budget) {
  rt::MeshReading reading;
  reading.store_budget_bytes = budget;
  std::vector<rt::ParseError> warnings;
  const auto parsed = rt::parse_scene(text, (dir / "s.scene").string(), &warnings, {}, reading);
  if (const auto* e = std::get_if<rt::ParseError>(&parsed)) return "error " + e->to_string();
  std::ostringstream out;
  out.precision(17);
  for (const rt::SceneNode& node : std::get<rt::Scene>(parsed).nodes) {
    if (!node.shape) continue;
    const rt::Aabb b = node.shape->bounds();
    out << node.shape->kind_name() << ' ' << node.shape->triangle_count() << ' '
        << node.shape->vertex_count() << ' ' << b.lo.x << ' ' << b.lo.y << ' ' << b.lo.z << ' '
        << b.hi.x << ' ' << b.hi.y << ' ' << b.hi.z << " material " << node.material << " faces";
    for (int m : node.face_materials) out << ' ' << m;
    if (const auto* mesh = dynamic_cast<const rt::Mesh*>(node.shape.get())) {
      out << " degenerate " << mesh->degenerate_count();
    }
    out << '\n';
  }
  for (const rt::ParseError& w : warnings) out << "warning " << w.to_string() << '\n';
  return out.str();
}

}  // namespace stand_in_test
