// What every mesh reader's fuzz target checks of its result: a located error, or mesh data
// whose indices are all in range, which a Mesh (its BVH) accepts and a ray can be cast into.
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <variant>

#include "fuzz/fuzz_input.h"
#include "geometry/mesh.h"
#include "math/interval.h"
#include "math/ray.h"

namespace fuzz {

inline void check_indices(const rt::MeshData& data) {
  // Vertex colours: none, or one per position, each channel finite and not negative.
  FUZZ_CHECK(data.colors.empty() || data.colors.size() == data.positions.size());
  for (const rt::Color& c : data.colors) {
    for (int i = 0; i < 3; ++i) FUZZ_CHECK(std::isfinite(c[i]) && c[i] >= 0);
  }
  for (const rt::MeshTriangle& tri : data.triangles) {
    for (const std::uint32_t v : tri.v) FUZZ_CHECK(v < data.positions.size());
    for (const std::uint32_t n : tri.n) FUZZ_CHECK(n == rt::kNoNormal || n < data.normals.size());
    FUZZ_CHECK(tri.part < data.part_names.size());
    FUZZ_CHECK(tri.material < data.material_names.size());
  }
}

// The mesh built (BVH included) and hit along z through its first triangle's centroid: any
// hit lies in the ray's range with a unit normal.
inline void check_mesh(const std::variant<rt::MeshData, rt::ParseError>& loaded) {
  if (const auto* e = std::get_if<rt::ParseError>(&loaded)) return check_error(*e);
  const rt::MeshData& data = std::get<rt::MeshData>(loaded);
  check_indices(data);
  const rt::Mesh mesh(data, rt::MeshShading::Smooth);
  if (data.triangles.empty()) return;
  const auto& v = data.triangles[0].v;
  const rt::Point3 c =
      (1.0 / 3.0) * (data.positions[v[0]] + data.positions[v[1]] + data.positions[v[2]]);
  const rt::Ray ray{c - rt::Vec3{0.0, 0.0, 1.0}, rt::Vec3{0.0, 0.0, 1.0}};
  const rt::Interval range(1e-9, std::numeric_limits<double>::infinity());
  if (const auto hit = mesh.intersect(ray, range)) {
    FUZZ_CHECK(hit->t >= range.min);
    FUZZ_CHECK(std::fabs(length(hit->normal) - 1.0) < 1e-6);
  }
}

}  // namespace fuzz
