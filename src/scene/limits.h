// How much one scene may hold (README, "Limits"), beside the read caps of source_file.h:
// generous for real models (a 10M-triangle scan loads), small enough that a hostile input is
// refused with a clear error long before memory runs out, and so that the walks from a node to
// the root (path names, a group's centre) stay short.
#pragma once

#include <algorithm>
#include <cstddef>
#include <string>
#include <string_view>

namespace rt {

// Scene nodes (objects and groups) in one scene, its models and NFF primitives included. A
// node takes about 700 B while parsing, so a refused scene stays under 256 MB.
inline constexpr std::size_t kMaxObjects = 250'000;

// A `mesh` line's node counts as this many against kMaxObjects: with its mesh (however small:
// its own lists and BVH) it takes about 1.45 KB while parsing, twice a node's 700 B, so a
// scene holds at most 125,000 mesh lines.
inline constexpr std::size_t kMeshLineWeight = 2;

// Lights in one scene (`light` lines, an NFF file's `l` lines). A light takes about 120 B while
// parsing, and each one is shaded at every sample, so a scene at the cap already renders
// slowly; lights are not nodes and do not count against kMaxObjects.
inline constexpr std::size_t kMaxLights = 100'000;

// Triangles in one mesh file and in all the meshes of a scene together: three times a
// 10M-triangle scan.
inline constexpr std::size_t kMaxTriangles = 32'000'000;

// Vertices (`v`) of one mesh file, and its normals (`vn`) apart: a closed mesh has about half as
// many vertices as triangles, so a 32M-triangle one needs 16M; a vertex takes 24 B (48 B with
// a colour), so a mesh at the cap holds 0.8 GB of positions.
inline constexpr std::size_t kMaxVertices = 32'000'000;

// Vertices of all the meshes of a scene together: an STL lists three per triangle, so this
// is what the triangle cap lets unwelded STL meshes hold; it also bounds a scene of many
// OBJ files that list vertices but few faces.
inline constexpr std::size_t kMaxSceneVertices = 3 * kMaxTriangles;

// Distinct part and material names of one mesh file, and the bytes they hold together: a
// name is kept twice (its list and its lookup), so a file of a new name on every line would
// otherwise take several times its size in memory.
inline constexpr std::size_t kMaxNames = 1'000'000;
inline constexpr std::size_t kMaxNameBytes = std::size_t{64} << 20;  // 64 MiB

// Whether one more name of `bytes` bytes passes those caps, after `count` names of `total`.
inline bool passes_name_caps(std::size_t count, std::size_t total, std::size_t bytes) {
  return count >= kMaxNames || bytes > kMaxNameBytes - std::min(total, kMaxNameBytes);
}

// Material blocks (`newmtl`) in the material files of one OBJ, all of them together, and the
// bytes of their names: a block takes about 350 B while read and its name is kept twice, so a
// model at the caps holds under 70 MB of them. Blocks past a cap are left out, with a warning
// (a material file never stops a model from loading).
inline constexpr std::size_t kMaxMtlMaterials = 100'000;
inline constexpr std::size_t kMaxMtlNameBytes = std::size_t{16} << 20;  // 16 MiB

// Groups open inside one another.
inline constexpr std::size_t kMaxNestingDepth = 1'000;

// Corners of one OBJ face that is not convex: ear clipping is quadratic in them, so a larger
// face would take a second or more (10⁴ corners: about 0.4 s). Convex faces of any size
// are cut into a fan in linear time.
inline constexpr std::size_t kMaxConcaveFaceCorners = 4096;

// Ear tests (a corner tested against a candidate ear) that the non-convex faces of one OBJ or
// NFF file may take together, about a second of work: a face takes up to kEarTestBudget
// (geometry/polygon.h), so without a cap per file thousands of such faces would take minutes.
// The concave faces of real models take a few tests per corner; past the cap the non-convex
// faces are fanned, with a warning.
inline constexpr std::size_t kMaxFileEarTests = std::size_t{1} << 28;

// The messages of the caps, the same wherever a cap is checked.
inline std::string too_many_triangles_message(std::string_view where,
                                              std::size_t cap = kMaxTriangles) {
  return "more than " + std::to_string(cap) + " triangles " + std::string(where) +
         ", the most rayterm reads";
}
// `what` is "vertices" or "normals"; `cap` the cap passed (a test may make it small).
inline std::string too_many_vertices_message(std::string_view what, std::string_view where,
                                             std::size_t cap = kMaxVertices) {
  return "more than " + std::to_string(cap) + " " + std::string(what) + " " + std::string(where) +
         ", the most rayterm reads";
}
inline std::string too_many_names_message() {
  return "more than " + std::to_string(kMaxNames) + " part and material names, or more than " +
         std::to_string(kMaxNameBytes >> 20) + " MiB of them, in one mesh: the most rayterm reads";
}
// The same caps on the names a scene's own lines give (objects, groups, materials), each of
// which is kept twice too (its node or material, and its lookup).
inline std::string too_many_scene_names_message() {
  return "more than " + std::to_string(kMaxNames) +
         " object, group and material names, or more than " +
         std::to_string(kMaxNameBytes >> 20) + " MiB of them, in one scene: the most rayterm reads";
}
inline std::string too_many_lights_message() {
  return "more than " + std::to_string(kMaxLights) + " lights, the most a scene holds";
}
inline std::string too_many_materials_message() {
  return "more than " + std::to_string(kMaxMtlMaterials) + " materials, or more than " +
         std::to_string(kMaxMtlNameBytes >> 20) +
         " MiB of their names, in the material files of one mesh, the most rayterm reads: this "
         "block and those after it are left out";
}
inline std::string too_many_ear_tests_message(std::size_t cap = kMaxFileEarTests) {
  return "non-convex faces need more than " + std::to_string(cap) +
         " ear tests in all, the most rayterm spends on one file: from this face on they are "
         "fanned about one corner, which may cross their outline";
}
inline std::string too_many_vertices_message(std::string_view where) {
  return too_many_vertices_message("vertices", where);
}

}  // namespace rt
