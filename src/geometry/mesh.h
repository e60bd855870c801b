// Mesh: a triangle mesh with its own BVH, intersected with the watertight ray-triangle test.
//
// The handout's same-sign test (geometry/triangle.h) decides "inside" from three cross
// products evaluated per triangle, so a ray through an edge shared by two triangles can be
// rounded outside both, leaving a crack. The watertight test of Woop, Benthin and Wald
// ("Watertight Ray/Triangle Intersection", JCGT 2013) evaluates each edge by a formula that
// depends only on the edge's two vertices and the ray, and gives exactly opposite values
// for the two triangles that share it, so a ray through a closed mesh always hits it.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/bvh.h"
#include "geometry/shape.h"
#include "geometry/triangle_filter.h"

namespace rt {

// ---- The watertight test -------------------------------------------------------------

// What the watertight test needs from a ray, computed once per ray: the axes permuted so
// that z is the dominant direction component, and the shear that maps the ray to +z.
struct WatertightRay {
  explicit WatertightRay(const Ray& ray);

  Point3 origin;
  int kx = 0, ky = 1, kz = 2;     // the permutation
  double sx = 0, sy = 0, sz = 0;  // the shear constants V_kx/V_kz, V_ky/V_kz, 1/V_kz
  bool valid = false;             // false for a zero (or non-finite) direction
};

// A hit on a triangle: t and the barycentric weights of p0, p1, p2 (summing to 1).
struct TriangleHit {
  double t;
  double b0, b1, b2;
};

// The watertight ray-triangle test; a hit is reported only for t in t_range. Both sides of
// the triangle are hit (no culling).
std::optional<TriangleHit> intersect_watertight(const WatertightRay& ray, const Point3& p0,
                                                const Point3& p1, const Point3& p2,
                                                Interval t_range);

// ---- Mesh data ----------------------------------------------------------------------

inline constexpr std::uint32_t kNoNormal = 0xffffffffu;

struct MeshTriangle {
  std::array<std::uint32_t, 3> v{};                                 // into MeshData::positions
  std::array<std::uint32_t, 3> n{kNoNormal, kNoNormal, kNoNormal};  // into MeshData::normals
  std::uint32_t part = 0;                                           // into MeshData::part_names
  std::uint32_t material = 0;                                       // into MeshData::material_names
};

// A mesh as a loader produces it. Triangles are wound counter-clockwise seen from outside:
// the outward normal is (p1 - p0) x (p2 - p0). Index 0 of part_names and material_names
// is the empty name, "none given" (triangles before any `o`/`g` or `usemtl`).
struct MeshData {
  std::vector<Point3> positions;
  std::vector<Vec3> normals;  // per-corner shading normals (OBJ `vn`), not necessarily unit
  // Vertex colours (OBJ `v x y z r g b`, PLY red green blue), linear RGB: empty, or one per
  // position.
  std::vector<Color> colors;
  std::vector<MeshTriangle> triangles;
  std::vector<std::string> part_names{""};
  std::vector<std::string> material_names{""};
};

// Where shading normals come from.
//  - Auto: the file's normals for the triangles that give them, flat for the others
//    (what a scene gets when its `mesh` line says nothing about `smooth`).
//  - Flat: the geometric normal everywhere, the file's normals ignored (`smooth off`).
//  - Smooth: the file's normals where given; elsewhere area-weighted vertex normals, the sum
//    of the incident triangles' (p1 - p0) x (p2 - p0), whose length is twice the area
//    (`smooth on`).
enum class MeshShading { Auto, Flat, Smooth };

// The box of a triangle that a Mesh can hit: finite corners, an area that gives a normal, a
// box the BVH takes; nullopt for a triangle the Mesh leaves out (and counts as degenerate).
std::optional<Aabb> hittable_box(const Point3& p0, const Point3& p1, const Point3& p2);
// The bytes the vectors of `data` take (their capacity, names included).
std::uint64_t mesh_data_bytes(const MeshData& data);

// ---- The shape -------------------------------------------------------------------------

class Mesh final : public Shape {
 public:
  // Triangles of zero area (collinear or coincident vertices) and triangles with a
  // non-finite vertex or one beyond ±Bvh::kMaxCoordinate are kept in data() but left out of
  // the BVH, so they are never hit;
  // degenerate_count() says how many, for the loader's single warning. Indices must be in
  // range (the loader checks them).
  explicit Mesh(MeshData data, MeshShading shading = MeshShading::Auto);

  std::string_view kind_name() const override { return "mesh"; }
  // Hit.face is the index of the triangle in data().triangles; Hit.normal its geometric
  // normal from the winding; Hit.shading_normal the interpolated normal (unit).
  std::optional<Hit> intersect(const Ray& ray, Interval t_range) const override;
  bool occluded(const Ray& ray, Interval t_range) const override;
  // The same queries, adding to the BVH counters.
  std::optional<Hit> intersect_counted(const Ray& ray, Interval t_range,
                                       BvhStats* stats) const override;
  bool occluded_counted(const Ray& ray, Interval t_range, BvhStats* stats) const override;
  // The BVH's own hit (the watertight test), then the handout's plane and same-sign test
  // on that triangle: N.V, t, s1, s2, s3.
  Working working(const Ray& ray, Interval t_range) const override;
  // The geometric normal of the triangle nearest to p. A linear search: for tools and
  // tests, not the render loop (hits carry their normal).
  Vec3 normal(const Point3& p) const override;
  Aabb bounds() const override { return bounds_; }
  // The vertex colours interpolated at p (object frame, on the face), when data() has them.
  std::optional<Color> color_at(std::uint32_t face, const Point3& p) const override;

  const MeshData& data() const { return data_; }
  std::size_t triangle_count() const override { return data_.triangles.size(); }
  std::size_t vertex_count() const override { return data_.positions.size(); }
  const Bvh& bvh() const { return bvh_; }
  std::size_t degenerate_count() const { return degenerate_; }
  // The bytes the mesh holds (its data, the BVH's nodes, the slots), and about what a Mesh
  // of `data` will hold once built (its nodes guessed): for a caller that keeps meshes within
  // a budget, with `shading` as the Mesh will be built.
  std::uint64_t memory_bytes() const;
  static std::uint64_t predicted_bytes(const MeshData& data, MeshShading shading);
  // The least predicted_bytes of any mesh of `triangles` triangles, whatever its positions,
  // normals and colours (those a weld may yet merge).
  static std::uint64_t predicted_bytes_at_least(std::uint64_t triangles);
  // How long the constructor took to build the BVH (for `render --stats`).
  std::chrono::nanoseconds build_time() const override { return build_time_; }
  std::string_view part_name(std::uint32_t face) const override {
    return data_.part_names[data_.triangles[face].part];
  }
  std::string_view material_name(std::uint32_t face) const {
    return data_.material_names[data_.triangles[face].material];
  }

 private:
  Hit make_hit(std::uint32_t slot, const TriangleHit& th) const;
  // Four slots side by side: their corners as floats for the filter, and the indices of
  // their corners in data().positions for the exact test (three cache lines).
  struct alignas(64) SlotBlock {
    CornerBlock corners;
    std::uint32_t v[3][4];  // [corner][lane]
  };

  // The corners of a slot's triangle, from data().positions.
  const Point3& corner(std::uint32_t slot, int k) const {
    return data_.positions[slot_blocks_[slot / 4].v[k][slot % 4]];
  }
  // The filter's view of a ray (triangle_filter.h).
  FilterRay filter_ray(const WatertightRay& ray) const {
    return FilterRay(ray.origin, ray.kx, ray.ky, ray.kz, ray.sx, ray.sy, max_coordinate_,
                     ray.valid);
  }

  MeshData data_;
  // The triangles that can be hit, in the BVH's leaf order (slot s is BVH primitive s), so a
  // leaf's triangles are contiguous: their face in data().triangles, and their corners as
  // floats for the pre-filter (one run of memory per leaf). The exact test reads the
  // double corners from data().positions, only for the triangles the filter lets through.
  std::vector<std::uint32_t> slot_face_;
  std::vector<SlotBlock> slot_blocks_;  // slot s in block s / 4, lane s % 4
  double max_coordinate_ = 0;           // the largest |coordinate| of a corner in slot_blocks_
  Bvh bvh_;
  Aabb bounds_;
  std::size_t degenerate_ = 0;
  std::chrono::nanoseconds build_time_{0};
  bool corner_normals_ = false;  // whether any triangle has per-corner normals to use
};

}  // namespace rt
