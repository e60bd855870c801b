// Polygons into triangles: a planar polygon, convex or not, as triangles over its corners.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "math/vec3.h"

namespace rt {

// The triangles (indices into `corners`) that cover a simple planar polygon, each wound as
// the polygon is, so their normals agree with its Newell normal. A convex polygon becomes
// a fan; any other by ear clipping in the plane of its largest projection. Collinear or
// repeated corners and self-intersecting outlines never stall it: when no ear is left, the
// rest is fanned. Fewer than 3 corners give no triangles.
// Ear clipping takes up to n³ point tests on a degenerate outline (found by fuzzing: a
// minute for 2000 corners); past kEarTestBudget of them the rest is fanned, so a polygon
// costs at most the budget plus linear work. The budget is ample for the concave faces of
// real models, and a fraction of a second of work.
// The OBJ loader keeps its own clipper (scene/obj_loader.cpp, "Ear clipping"): it fans a
// convex face about its last corner, not the first, and its frames were made with those
// triangles, as the SPD scenes' were with these.
inline constexpr std::size_t kEarTestBudget = std::size_t{1} << 24;
std::vector<std::array<std::uint32_t, 3>> triangulate_polygon(std::span<const Point3> corners);
// The same for one of many polygons that share a budget of ear tests (a file's, so that its
// cost stays linear in its size): the tests spent are taken from `tests_left`, and once it is
// spent polygons are fanned as if past their own budget.
std::vector<std::array<std::uint32_t, 3>> triangulate_polygon(std::span<const Point3> corners,
                                                              std::size_t& tests_left);

// The Newell normal: twice the area vector of the polygon (zero when it has no area).
Vec3 newell_normal(std::span<const Point3> corners);

}  // namespace rt
