// The watertight ray-triangle test, and the mesh built on it.
//
// Woop, Benthin and Wald (2013). Translate the triangle so the ray starts at the origin,
// permute the axes so the ray's largest component is z, and shear so the ray becomes the
// +z axis:
//     x' = x - S_x z,  y' = y - S_y z,  z' = S_z z,   S_x = V_x/V_z, S_y = V_y/V_z, S_z = 1/V_z.
// The ray now pierces the sheared xy-plane at (0, 0), and the question is 2-D: is the
// origin inside the projected triangle A B C? The edge functions
//     U = C_x B_y - C_y B_x   (edge B->C, the weight of A)
//     V = A_x C_y - A_y C_x   (edge C->A, the weight of B)
//     W = B_x A_y - B_y A_x   (edge A->B, the weight of C)
// are twice the signed areas of the triangles (origin, edge); the origin is inside when
// they share a sign. They are the unnormalised barycentrics of the hit, so with
// det = U + V + W the hit distance is the interpolated z',
//     t = (U A_z' + V B_z' + W C_z') / det.
//
// Why this is watertight: the sheared vertex depends only on the vertex and the ray, and
// the edge function of an edge depends only on its two sheared endpoints. Two triangles
// that share an edge traverse it in opposite directions, and rounding to nearest is
// symmetric, so their edge functions are exactly negatives of each other: the origin
// cannot be outside both. Two conditions keep that exact:
//  - each product is its own statement, so no compiler contracts one side of a difference
//    into a fused multiply-add and not the other (GCC in ISO mode does not contract anyway);
//  - when an edge function rounds to exactly 0 the paper recomputes it in higher precision
//    (double after float there; long double after double here). We recompute only the
//    edges that are 0, so an edge's value still depends on the edge alone and both
//    triangles that share it take the same branch.
// An edge function that is still 0 puts the hit on that edge; the same-sign rule accepts
// zeros, so both triangles may report the hit, at the same point.
#include "geometry/mesh.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <limits>
#include <utility>

#include "geometry/triangle.h"

namespace rt {

WatertightRay::WatertightRay(const Ray& ray) : origin(ray.origin) {
  const Vec3 a = abs(ray.direction);
  kz = (a.x > a.y) ? (a.x > a.z ? 0 : 2) : (a.y > a.z ? 1 : 2);
  kx = (kz + 1) % 3;
  ky = (kx + 1) % 3;
  // Swapping x and y when V_z < 0 keeps the orientation of the sheared triangle (the sign
  // of det) tied to the side the ray sees; no culling depends on it here, but it costs
  // nothing and matches the paper.
  if (ray.direction[kz] < 0.0) std::swap(kx, ky);
  const double dz = ray.direction[kz];
  sx = ray.direction[kx] / dz;
  sy = ray.direction[ky] / dz;
  sz = 1.0 / dz;
  valid = dz != 0.0 && std::isfinite(sx) && std::isfinite(sy) && std::isfinite(sz) &&
          is_finite(ray.origin);
}

namespace {

// The edge function of the sheared edge P->Q: Q_x P_y - Q_y P_x. Swapping P and Q negates
// it exactly (see the top of the file).
template <typename Real>
Real edge_function(Real px, Real py, Real qx, Real qy) {
  const Real first = qx * py;
  const Real second = qy * px;
  return first - second;
}

// The same-sign decision and t, in the precision the edge functions were computed in.
template <typename Real>
std::optional<TriangleHit> finish(Real u, Real v, Real w, double az, double bz, double cz,
                                  Interval t_range) {
  // Inside, or on an edge, when no two edge functions have strictly opposite signs.
  if ((u < 0 || v < 0 || w < 0) && (u > 0 || v > 0 || w > 0)) return std::nullopt;
  const Real det = u + v + w;
  // det = 0: the triangle is seen edge-on (all three edge functions are 0).
  if (det == 0) return std::nullopt;
  const Real t_scaled = u * Real(az) + v * Real(bz) + w * Real(cz);
  const Real inv_det = Real(1) / det;
  const double t = static_cast<double>(t_scaled * inv_det);
  if (!t_range.contains(t)) return std::nullopt;
  return TriangleHit{t, static_cast<double>(u * inv_det), static_cast<double>(v * inv_det),
                     static_cast<double>(w * inv_det)};
}

}  // namespace

namespace {

// The rare case of an edge function that rounded to exactly 0: those edges, and only those,
// are recomputed in long double (see the top of the file). Kept out of line so the common
// path stays small enough to inline into the mesh's traversal.
[[gnu::noinline]] std::optional<TriangleHit> on_an_edge(double u, double v, double w, double ax,
                                                        double ay, double bx, double by, double cx,
                                                        double cy, double az, double bz, double cz,
                                                        Interval t_range) {
  using Long = long double;
  const Long lu = u != 0.0 ? Long(u) : edge_function<Long>(bx, by, cx, cy);
  const Long lv = v != 0.0 ? Long(v) : edge_function<Long>(cx, cy, ax, ay);
  const Long lw = w != 0.0 ? Long(w) : edge_function<Long>(ax, ay, bx, by);
  return finish(lu, lv, lw, az, bz, cz, t_range);
}

// The test itself. The z' coordinates are needed only for t, so they are computed after
// the same-sign decision, which rejects most triangles.
inline std::optional<TriangleHit> watertight(const WatertightRay& ray, const Point3& p0,
                                             const Point3& p1, const Point3& p2, Interval t_range) {
  // Translate to the ray origin, into arrays so the permuted axes are plain indices.
  const double a[3] = {p0.x - ray.origin.x, p0.y - ray.origin.y, p0.z - ray.origin.z};
  const double b[3] = {p1.x - ray.origin.x, p1.y - ray.origin.y, p1.z - ray.origin.z};
  const double c[3] = {p2.x - ray.origin.x, p2.y - ray.origin.y, p2.z - ray.origin.z};
  // Shear x and y.
  const double ax = a[ray.kx] - ray.sx * a[ray.kz];
  const double ay = a[ray.ky] - ray.sy * a[ray.kz];
  const double bx = b[ray.kx] - ray.sx * b[ray.kz];
  const double by = b[ray.ky] - ray.sy * b[ray.kz];
  const double cx = c[ray.kx] - ray.sx * c[ray.kz];
  const double cy = c[ray.ky] - ray.sy * c[ray.kz];

  const double u = edge_function(bx, by, cx, cy);
  const double v = edge_function(cx, cy, ax, ay);
  const double w = edge_function(ax, ay, bx, by);
  const bool zero = u == 0.0 || v == 0.0 || w == 0.0;
  if (!zero && (u < 0 || v < 0 || w < 0) && (u > 0 || v > 0 || w > 0)) return std::nullopt;
  const double az = ray.sz * a[ray.kz];
  const double bz = ray.sz * b[ray.kz];
  const double cz = ray.sz * c[ray.kz];
  if (!zero) return finish(u, v, w, az, bz, cz, t_range);
  return on_an_edge(u, v, w, ax, ay, bx, by, cx, cy, az, bz, cz, t_range);
}

}  // namespace

std::optional<TriangleHit> intersect_watertight(const WatertightRay& ray, const Point3& p0,
                                                const Point3& p1, const Point3& p2,
                                                Interval t_range) {
  if (!ray.valid) return std::nullopt;
  return watertight(ray, p0, p1, p2, t_range);
}

// ---- Mesh ------------------------------------------------------------------------------

namespace {

// Ericson's closest point on triangle ABC to P, by the Voronoi region P falls in
// (Real-Time Collision Detection, 5.1.5).
Point3 closest_point_on_triangle(const Point3& p, const Point3& a, const Point3& b,
                                 const Point3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;  // vertex region A
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;  // vertex region B
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;  // edge AB
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;  // vertex region C
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;  // edge AC
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);  // edge BC
  }
  const double denom = 1.0 / (va + vb + vc);  // inside the face
  return a + (vb * denom) * ab + (vc * denom) * ac;
}

// The mesh's primitive functor for the BVH (bvh.h): the filter on each leaf's triangles,
// four at a time, then `exact(slot, range)`, the double-precision test, on those it lets
// through, in slot order. kAnyHit stops at the first hit.
template <bool kAnyHit, typename Exact, typename Block>
struct LeafTest {
  Exact exact;
  const Block* blocks;
  FilterRay ray;

  bool operator()(std::uint32_t slot, const Ray&, Interval& range) {
    return (maybe_hits(ray, blocks[slot / 4].corners) >> (slot % 4) & 1u) != 0 &&
           exact(slot, range);
  }

  // Flattened: the filter and the exact test inlined into the leaf loop, which the
  // compiler does not do by itself (it keeps maybe_hits out of line), is measurably faster.
  [[gnu::flatten]] bool test_leaf(std::uint32_t first, std::uint32_t count, const Ray&,
                                   Interval& range, std::uint64_t& tested) {
    const std::uint32_t end = first + count;
    bool hit = false;
    for (std::uint32_t block = first / 4; block * 4 < end; ++block) {
      // The lanes of this block that belong to the leaf, then those the filter passes.
      const std::uint32_t lo = std::max(first, block * 4) - block * 4;
      const std::uint32_t hi = std::min(end, block * 4 + 4) - block * 4;
      unsigned lanes = ((1u << hi) - 1u) & ~((1u << lo) - 1u);
      for (lanes &= maybe_hits(ray, blocks[block].corners); lanes != 0; lanes &= lanes - 1) {
        const std::uint32_t slot = block * 4 + static_cast<std::uint32_t>(std::countr_zero(lanes));
        if (!exact(slot, range)) continue;
        hit = true;
        if constexpr (kAnyHit) {
          tested += slot - first + 1;  // the one-primitive loop would stop here
          return true;
        }
      }
    }
    tested += count;
    return hit;
  }

  // The cache lines of a leaf's blocks, asked for as soon as the ray enters its box.
  void prefetch(std::uint32_t slot, std::uint32_t count) const {
#if defined(__GNUC__)
    const char* first = reinterpret_cast<const char*>(blocks + slot / 4);
    const char* end = reinterpret_cast<const char*>(blocks + (slot + count - 1) / 4 + 1);
    for (const char* line = first; line < end; line += 64) __builtin_prefetch(line);
#else
    (void)slot;
    (void)count;
#endif
  }
};

template <bool kAnyHit, typename Exact, typename Block>
LeafTest<kAnyHit, Exact, Block> leaf_test(Exact exact, const Block* blocks, FilterRay ray) {
  return {exact, blocks, ray};
}

}  // namespace

namespace {

bool has_area(const Point3& p0, const Point3& p1, const Point3& p2) {
  const Vec3 e1 = p1 - p0, e2 = p2 - p0;
  return is_direction(e1) && is_direction(e2) && is_direction(cross(rescaled(e1), rescaled(e2)));
}

}  // namespace

std::optional<Aabb> hittable_box(const Point3& p0, const Point3& p1, const Point3& p2) {
  if (!has_area(p0, p1, p2)) return std::nullopt;
  Aabb box = Aabb::of_points(p0, p1);
  box.expand(p2);
  // An extent that overflows, or huge: the tree takes neither.
  if (!Bvh::accepts(box)) return std::nullopt;
  return box;
}

std::uint64_t mesh_data_bytes(const MeshData& data) {
  std::uint64_t bytes =
      data.positions.capacity() * sizeof(Point3) + data.normals.capacity() * sizeof(Vec3) +
      data.colors.capacity() * sizeof(Color) + data.triangles.capacity() * sizeof(MeshTriangle);
  for (const auto* names : {&data.part_names, &data.material_names}) {
    bytes += names->capacity() * sizeof(std::string);
    for (const std::string& name : *names) bytes += name.capacity();
  }
  return bytes;
}

std::uint64_t Mesh::predicted_bytes(const MeshData& data, MeshShading shading) {
  // `smooth on` adds a normal a vertex; the triangles' own bytes are mesh_data_bytes' already.
  const std::uint64_t normals =
      shading == MeshShading::Smooth ? std::uint64_t{data.positions.size()} * sizeof(Vec3) : 0;
  const std::uint64_t n = data.triangles.size();
  return mesh_data_bytes(data) + normals + predicted_bytes_at_least(n) - n * sizeof(MeshTriangle);
}

std::uint64_t Mesh::predicted_bytes_at_least(std::uint64_t triangles) {
  // Each triangle that can be hit takes a slot (its face and a quarter of a block) and a
  // share of the BVH's nodes, known only once built: a grid takes 14 bytes a triangle, a soup
  // of small boxes (8-wide nodes about half full) 63. The guess lies between, so that a
  // 1M-triangle grid (110 MB) fits kStoreBudgetBytes; a soup takes up to 31 bytes more.
  constexpr std::uint64_t kNodeBytesPerTriangle = 32;
  constexpr std::uint64_t per_triangle =
      sizeof(MeshTriangle) + sizeof(std::uint32_t) + sizeof(SlotBlock) / 4 + kNodeBytesPerTriangle;
  return triangles * per_triangle;
}

// The BVH's nodes count by size: its reserve past them is never touched, so never resident.
std::uint64_t Mesh::memory_bytes() const {
  return mesh_data_bytes(data_) + slot_face_.capacity() * sizeof(std::uint32_t) +
         slot_blocks_.capacity() * sizeof(SlotBlock) + bvh_.nodes().size() * sizeof(BvhNode) +
         bvh_.order().capacity() * sizeof(std::uint32_t);
}

Mesh::Mesh(MeshData data, MeshShading shading) : data_(std::move(data)) {
  const auto start = std::chrono::steady_clock::now();
  const auto& pos = data_.positions;
  assert(data_.colors.empty() || data_.colors.size() == pos.size());
  // Keep the triangles that can be hit: finite vertices and an area that gives a normal.
  // The two edges from p0 must be directions (math/vec3.h), and so must the cross product of
  // the edges rescaled to a largest component of 1, so that no product under- or overflows.
  std::vector<Aabb> boxes;
  // The faces left out, in order: box i bounds the i-th face not among them (a list of the
  // faces kept would cost 4 bytes a triangle at the build's peak of memory).
  std::vector<std::uint32_t> skipped;
  boxes.reserve(data_.triangles.size());
  for (std::uint32_t f = 0; f < data_.triangles.size(); ++f) {
    const MeshTriangle& tri = data_.triangles[f];
    assert(tri.v[0] < pos.size() && tri.v[1] < pos.size() && tri.v[2] < pos.size());
    const std::optional<Aabb> box = hittable_box(pos[tri.v[0]], pos[tri.v[1]], pos[tri.v[2]]);
    if (!box) {
      skipped.push_back(f);
      continue;
    }
    boxes.push_back(*box);
    bounds_.expand(*box);
  }
  bvh_ = Bvh(std::move(boxes));  // freed inside, before the collapse and the slot arrays
  // Store the live triangles in leaf order, so a leaf reads one run of memory. Primitive i
  // is face i + #{j : skipped[j] - j <= i}, the faces skipped before it (skipped[j] - j, the
  // live faces before skipped face j, never decreases).
  degenerate_ = skipped.size();
  for (std::size_t j = 0; j < skipped.size(); ++j) skipped[j] -= static_cast<std::uint32_t>(j);
  slot_face_.reserve(data_.triangles.size() - skipped.size());
  for (std::uint32_t prim : bvh_.order()) {
    const auto before = std::upper_bound(skipped.begin(), skipped.end(), prim) - skipped.begin();
    slot_face_.push_back(prim + static_cast<std::uint32_t>(before));
  }
  // The slot blocks, four slots to a block; the lanes past the last slot stay 0.
  slot_blocks_.assign((slot_face_.size() + 3) / 4, SlotBlock{});
  for (std::size_t s = 0; s < slot_face_.size(); ++s) {
    const MeshTriangle& tri = data_.triangles[slot_face_[s]];
    SlotBlock& block = slot_blocks_[s / 4];
    for (int k = 0; k < 3; ++k) {
      block.v[k][s % 4] = tri.v[k];
      for (int a = 0; a < 3; ++a)
        block.corners.p[k][a][s % 4] = static_cast<float>(pos[tri.v[k]][a]);
    }
  }
  for (int a = 0; a < 3; ++a) {
    max_coordinate_ =
        std::max({max_coordinate_, std::fabs(bounds_.lo[a]), std::fabs(bounds_.hi[a])});
  }
  bvh_.use_slot_order();
  build_time_ = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::steady_clock::now() - start);

  // Unit shading normals: interpolating unequal lengths would bias the blend.
  for (Vec3& n : data_.normals) {
    n = unit_or_zero(n);
  }
  if (shading == MeshShading::Smooth) {
    // Area-weighted vertex normals for the corners the file left without one: summing the
    // unnormalised face normals (length = twice the area) weights each face by its area.
    const std::uint32_t base = static_cast<std::uint32_t>(data_.normals.size());
    std::vector<Vec3> sums(pos.size());
    for (std::uint32_t f : slot_face_) {
      const MeshTriangle& tri = data_.triangles[f];
      const Vec3 n = cross(pos[tri.v[1]] - pos[tri.v[0]], pos[tri.v[2]] - pos[tri.v[0]]);
      for (std::uint32_t i : tri.v) sums[i] += n;
    }
    for (Vec3& s : sums) s = unit_or_zero(s);
    data_.normals.insert(data_.normals.end(), sums.begin(), sums.end());
    for (MeshTriangle& tri : data_.triangles) {
      for (int k = 0; k < 3; ++k) {
        if (tri.n[k] == kNoNormal) tri.n[k] = base + tri.v[k];
      }
    }
  }
  corner_normals_ = shading != MeshShading::Flat &&
                    std::any_of(data_.triangles.begin(), data_.triangles.end(),
                                [](const MeshTriangle& tri) { return tri.n[0] != kNoNormal; });
}

Hit Mesh::make_hit(std::uint32_t slot, const TriangleHit& th) const {
  const Point3 &p0 = corner(slot, 0), &p1 = corner(slot, 1), &p2 = corner(slot, 2);
  const std::uint32_t face = slot_face_[slot];
  Hit hit;
  hit.t = th.t;
  // The point from the barycentrics lies on the triangle to within rounding, unlike
  // O + t V, whose error grows with t: a better start for a shadow ray.
  hit.point = th.b0 * p0 + th.b1 * p1 + th.b2 * p2;
  hit.normal = normalize(cross(p1 - p0, p2 - p0));
  hit.shading_normal = hit.normal;
  hit.face = face;
  if (!corner_normals_) return hit;
  const MeshTriangle& tri = data_.triangles[face];
  if (tri.n[0] != kNoNormal && tri.n[1] != kNoNormal && tri.n[2] != kNoNormal) {
    const Vec3 ns = th.b0 * data_.normals[tri.n[0]] + th.b1 * data_.normals[tri.n[1]] +
                    th.b2 * data_.normals[tri.n[2]];
    // Opposite corner normals can cancel; then the geometric normal is the only answer.
    if (const Vec3 unit = unit_or_zero(ns); unit != Vec3{}) hit.shading_normal = unit;
  }
  return hit;
}

std::optional<Hit> Mesh::intersect_counted(const Ray& ray, Interval t_range,
                                           BvhStats* stats) const {
  const WatertightRay wray(ray);
  if (!wray.valid) return std::nullopt;
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  std::uint32_t best = kNone, best_slot = 0;
  TriangleHit best_hit{};
  const auto exact = [&](std::uint32_t slot, Interval& range) {
    const auto th = watertight(wray, corner(slot, 0), corner(slot, 1), corner(slot, 2), range);
    if (!th) return false;
    const std::uint32_t face = slot_face_[slot];
    // A tie in t (a hit on a shared edge) goes to the lower face index, so the answer
    // does not depend on the order the BVH visits triangles in.
    if (best != kNone && th->t == range.max && face > best) return false;
    range.max = th->t;
    best = face;
    best_slot = slot;
    best_hit = *th;
    return true;
  };
  bvh_.intersect(ray, t_range, leaf_test<false>(exact, slot_blocks_.data(), filter_ray(wray)),
                 stats);
  if (best == kNone) return std::nullopt;
  return make_hit(best_slot, best_hit);
}

bool Mesh::occluded_counted(const Ray& ray, Interval t_range, BvhStats* stats) const {
  const WatertightRay wray(ray);
  if (!wray.valid) return false;
  const auto exact = [&](std::uint32_t slot, Interval& range) {
    return watertight(wray, corner(slot, 0), corner(slot, 1), corner(slot, 2), range).has_value();
  };
  return bvh_.occluded(ray, t_range, leaf_test<true>(exact, slot_blocks_.data(), filter_ray(wray)),
                       stats);
}

std::optional<Hit> Mesh::intersect(const Ray& ray, Interval t_range) const {
  return intersect_counted(ray, t_range, nullptr);
}

bool Mesh::occluded(const Ray& ray, Interval t_range) const {
  return occluded_counted(ray, t_range, nullptr);
}

// The working: the BVH finds the triangle (the watertight test, which keeps shared edges
// closed); that triangle is then shown as the handout solves it: its plane's t, then the
// three same-sign values s_i = (w_i x w_(i+1)).N, w_i = P_i - P(t) (triangle.cpp).
Working Mesh::working(const Ray& ray, Interval t_range) const {
  Working w;
  w.equation =
      "the BVH's watertight test finds the triangle P1 P2 P3;  "
      "t = -(N.(O - P1)) / (N.V),  N = (P2 - P1) x (P3 - P1) / |...|;  "
      "s_i = (w_i x w_(i+1)).N, w_i = P_i - P(t)";
  const std::optional<Hit> hit = intersect(ray, t_range);
  if (!hit) {
    w.note = "the BVH found no triangle in range";
    return w;
  }
  const MeshTriangle& tri = data_.triangles[hit->face];
  const Point3& p1 = data_.positions[tri.v[0]];
  const Point3& p2 = data_.positions[tri.v[1]];
  const Point3& p3 = data_.positions[tri.v[2]];
  const Vec3 n = normalize(cross(p2 - p1, p3 - p1));
  const double n_v = dot(n, ray.direction);
  w.term("triangle", static_cast<double>(hit->face));
  w.term("N.V", n_v);
  if (n_v == 0.0) {
    w.note = "N.V = 0: the ray runs along the triangle's plane (the watertight test's edge hit)";
    return w;
  }
  // The range as given: the BVH's hit is in it, and the triangle's own t_min is not asked.
  Triangle::same_sign_working(w, p1, p2, p3, n, ray, n_v, t_range);
  return w;
}

// The barycentric weights of p in the face's triangle, from the areas of the triangles p
// makes with each edge: b0 = |(p1 - p) x (p2 - p)| / |(p1 - p0) x (p2 - p0)|, and so on,
// signed along the face's normal so that they sum to 1 for p in the plane.
std::optional<Color> Mesh::color_at(std::uint32_t face, const Point3& p) const {
  if (data_.colors.empty() || face >= data_.triangles.size()) return std::nullopt;
  const MeshTriangle& tri = data_.triangles[face];
  const Point3 &p0 = data_.positions[tri.v[0]], &p1 = data_.positions[tri.v[1]],
               &p2 = data_.positions[tri.v[2]];
  const Vec3 n = cross(p1 - p0, p2 - p0);
  const double area = dot(n, n);
  if (!(area > 0.0)) return data_.colors[tri.v[0]];
  const double b0 = dot(cross(p1 - p, p2 - p), n) / area;
  const double b1 = dot(cross(p2 - p, p0 - p), n) / area;
  const double b2 = 1.0 - b0 - b1;
  return b0 * data_.colors[tri.v[0]] + b1 * data_.colors[tri.v[1]] +
         b2 * data_.colors[tri.v[2]];
}

Vec3 Mesh::normal(const Point3& p) const {
  double best = std::numeric_limits<double>::infinity();
  Vec3 n{0, 0, 1};  // a mesh with no live triangle has no normal; any unit vector will do
  for (std::uint32_t f : slot_face_) {
    const MeshTriangle& tri = data_.triangles[f];
    const Point3 &p0 = data_.positions[tri.v[0]], &p1 = data_.positions[tri.v[1]],
                 &p2 = data_.positions[tri.v[2]];
    const double d = length_squared(closest_point_on_triangle(p, p0, p1, p2) - p);
    if (d < best) {
      best = d;
      n = normalize(cross(p1 - p0, p2 - p0));
    }
  }
  return n;
}

}  // namespace rt
