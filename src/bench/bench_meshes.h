// The generated meshes of the benchmarks, and the primary rays of the rays-per-second
// figure, shared by `rayterm bench scaling` and the Embree comparison in tests/tools/.
#pragma once

#include <vector>

#include "geometry/mesh.h"
#include "math/ray.h"

namespace rt {

// A bumpy sphere as a latitude-longitude grid of `stacks` x 2·stacks quads, two triangles
// each (about 4·stacks² triangles):
//     r(θ, φ) = 1 + 0.08 sin(7θ) sin(9φ).
MeshData bumpy_sphere(int stacks);

// An icosahedron subdivided `levels` times, vertices pushed onto the unit sphere:
// 20·4^levels triangles (level 7: 327,680).
MeshData icosphere(int levels);

// `count` long thin triangles whose boxes all overlap: each runs from one point of the unit
// circle in a plane z = const to the opposite side (a chord through the middle), 0.01 wide
// at its base, at a z in [-0.5, 0.5]; the angles and depths come from a fixed sequence, so
// the mesh is the same on every run. The hard case for a BVH of boxes: every box spans most
// of the others.
MeshData thin_triangles(int count);

// 200 x 120 primary rays, row by row, through the cell centres of a 45° camera at
// (0, 0, 2.6) looking at the origin, where both meshes above sit (unit radius).
std::vector<Ray> mesh_bench_rays();

}  // namespace rt
