// The benchmarks' generated meshes and rays (see bench_meshes.h).
#include "bench/bench_meshes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "render/camera.h"

namespace rt {

// The poles' quads are included, so there are about 4·stacks² triangles.
MeshData bumpy_sphere(int stacks) {
  const int slices = 2 * stacks;
  const double pi = std::acos(-1.0);
  MeshData data;
  data.positions.reserve(static_cast<size_t>(stacks + 1) * slices);
  for (int i = 0; i <= stacks; ++i) {
    const double theta = pi * i / stacks;
    for (int j = 0; j < slices; ++j) {
      const double phi = 2 * pi * j / slices;
      const double r = 1.0 + 0.08 * std::sin(7 * theta) * std::sin(9 * phi);
      data.positions.push_back({r * std::sin(theta) * std::cos(phi), r * std::cos(theta),
                                r * std::sin(theta) * std::sin(phi)});
    }
  }
  const auto at = [&](int i, int j) {
    return static_cast<std::uint32_t>(i * slices + (j % slices));
  };
  data.triangles.reserve(static_cast<size_t>(stacks) * slices * 2);
  for (int i = 0; i < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      MeshTriangle a, b;
      a.v = {at(i, j), at(i, j + 1), at(i + 1, j)};
      b.v = {at(i, j + 1), at(i + 1, j + 1), at(i + 1, j)};
      data.triangles.push_back(a);
      data.triangles.push_back(b);
    }
  }
  return data;
}

// Each level splits every triangle into four at its edges' midpoints, shared through a
// map keyed by the edge's two vertex indices.
MeshData icosphere(int levels) {
  const double g = (1.0 + std::sqrt(5.0)) / 2.0;
  MeshData data;
  data.positions = {{-1, g, 0},  {1, g, 0},  {-1, -g, 0}, {1, -g, 0}, {0, -1, g},  {0, 1, g},
                    {0, -1, -g}, {0, 1, -g}, {g, 0, -1},  {g, 0, 1},  {-g, 0, -1}, {-g, 0, 1}};
  for (Point3& p : data.positions) p = normalize(p);
  std::vector<std::array<std::uint32_t, 3>> tris = {
      {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int level = 0; level < levels; ++level) {
    std::unordered_map<std::uint64_t, std::uint32_t> midpoints;
    const auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const std::uint64_t key = (std::uint64_t{std::min(a, b)} << 32) | std::max(a, b);
      const auto [it, added] = midpoints.try_emplace(key, 0u);
      if (added) {
        it->second = static_cast<std::uint32_t>(data.positions.size());
        data.positions.push_back(normalize(0.5 * (data.positions[a] + data.positions[b])));
      }
      return it->second;
    };
    std::vector<std::array<std::uint32_t, 3>> finer;
    finer.reserve(tris.size() * 4);
    for (const auto& t : tris) {
      const std::uint32_t ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]),
                          ca = midpoint(t[2], t[0]);
      finer.push_back({t[0], ab, ca});
      finer.push_back({t[1], bc, ab});
      finer.push_back({t[2], ca, bc});
      finer.push_back({ab, bc, ca});
    }
    tris = std::move(finer);
  }
  data.triangles.reserve(tris.size());
  for (const auto& t : tris) {
    MeshTriangle mt;
    mt.v = t;
    data.triangles.push_back(mt);
  }
  return data;
}

MeshData thin_triangles(int count) {
  const double pi = std::acos(-1.0);
  MeshData data;
  // A 64-bit linear congruential sequence (Knuth's MMIX constants): fixed, portable.
  std::uint64_t state = 12345;
  const auto next = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) * 0x1.0p-53;  // in [0, 1)
  };
  for (int i = 0; i < count; ++i) {
    const double angle = 2 * pi * next(), z = next() - 0.5;
    const double c = std::cos(angle), s = std::sin(angle);
    // The base across the chord's start, 0.01 wide, and the apex on the far side.
    const Point3 base{c, s, z}, apex{-c, -s, z};
    const Vec3 across{-s * 0.005, c * 0.005, 0.0};
    const auto first = static_cast<std::uint32_t>(data.positions.size());
    data.positions.push_back(base - across);
    data.positions.push_back(base + across);
    data.positions.push_back(apex);
    MeshTriangle t;
    t.v = {first, first + 1, first + 2};
    data.triangles.push_back(t);
  }
  return data;
}

std::vector<Ray> mesh_bench_rays() {
  CameraSpec spec;
  spec.eye = {0, 0, 2.6};
  spec.fov_degrees = 45;
  const Camera camera(spec);
  const Window win = camera.window(200, 120, 1.0);
  std::vector<Ray> rays;
  rays.reserve(static_cast<std::size_t>(win.rows) * win.columns);
  for (int row = 0; row < win.rows; ++row)
    for (int col = 0; col < win.columns; ++col) rays.push_back(camera.ray_through(win, col, row));
  return rays;
}

}  // namespace rt
