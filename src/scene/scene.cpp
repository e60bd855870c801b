// The scene tree flattened into primitives, and the brute-force intersection over them.
#include "scene/scene.h"

#include <cassert>
#include <cmath>

namespace rt {

Transform Scene::world_from_node(int node) const {
  Transform world_from_local;
  for (int n = node; n >= 0; n = nodes[n].parent) {
    world_from_local = nodes[n].parent_from_local * world_from_local;
  }
  return world_from_local;
}

void Scene::update() {
  primitives_.clear();
  for (int i = 0; i < static_cast<int>(nodes.size()); ++i) {
    const SceneNode& n = nodes[i];
    if (n.is_group()) continue;
    Primitive p;
    p.node = i;
    p.shape = n.shape.get();
    p.world_from_object = world_from_node(i);
    p.identity = p.world_from_object.is_identity();
    p.world_bounds = p.identity ? n.shape->bounds()
                                : n.shape->bounds().transformed(p.world_from_object.matrix());
    p.material = n.material;
    if (!n.face_materials.empty()) p.face_materials = &n.face_materials;
    primitives_.push_back(p);
  }
}

namespace {

// The ray in the primitive's object frame. The direction is not renormalised, so t is the
// same in both frames.
Ray object_ray(const Primitive& p, const Ray& world_ray) {
  if (p.identity) return world_ray;
  const Mat4& object_from_world = p.world_from_object.inverse_matrix();
  return {object_from_world.apply_point(world_ray.origin),
          object_from_world.apply_vector(world_ray.direction)};
}

}  // namespace

std::optional<SceneHit> Scene::intersect(const Ray& ray, Interval t_range) const {
  std::optional<SceneHit> best;
  const Vec3 inv_dir{1.0 / ray.direction.x, 1.0 / ray.direction.y, 1.0 / ray.direction.z};
  for (int i = 0; i < static_cast<int>(primitives_.size()); ++i) {
    const Primitive& p = primitives_[i];
    // Bounding-box rejection before the exact test.
    if (p.world_bounds.is_finite() && !p.world_bounds.hit(ray, inv_dir, t_range)) continue;
    const std::optional<Hit> hit = p.shape->intersect(object_ray(p, ray), t_range);
    if (!hit) continue;
    t_range.max = hit->t;  // Later primitives must be nearer to count.
    SceneHit sh{*hit, i, p.node, p.material};
    if (p.face_materials && hit->face < p.face_materials->size())
      sh.material = (*p.face_materials)[hit->face];
    if (!p.identity) {
      sh.hit.point = ray.at(hit->t);
      sh.hit.normal = normalize(p.world_from_object.apply_normal(hit->normal));
      sh.hit.shading_normal = normalize(p.world_from_object.apply_normal(hit->shading_normal));
    }
    best = sh;
  }
  return best;
}

bool Scene::occluded(const Ray& ray, Interval t_range) const {
  const Vec3 inv_dir{1.0 / ray.direction.x, 1.0 / ray.direction.y, 1.0 / ray.direction.z};
  for (const Primitive& p : primitives_) {
    if (p.world_bounds.is_finite() && !p.world_bounds.hit(ray, inv_dir, t_range)) continue;
    if (p.shape->occluded(object_ray(p, ray), t_range)) return true;
  }
  return false;
}

std::string Scene::path_name(int node) const {
  std::string path = nodes[node].name;
  for (int n = nodes[node].parent; n >= 0; n = nodes[n].parent) path = nodes[n].name + "/" + path;
  return path;
}

Point3 Scene::world_centre(int node) const {
  Aabb bounded;    // the union of the finite leaf bounds
  Aabb unbounded;  // the centres of the unbounded leaves, used only when there is no other
  for (const Primitive& p : primitives_) {
    // Is p's leaf inside `node`'s subtree?
    int n = p.node;
    while (n >= 0 && n != node) n = nodes[n].parent;
    if (n != node) continue;
    if (p.world_bounds.is_finite()) {
      bounded.expand(p.world_bounds);
    } else {
      unbounded.expand(p.world_from_object.apply_point(p.shape->centre()));
    }
  }
  if (!bounded.empty()) return bounded.centre();
  if (!unbounded.empty()) return unbounded.centre();
  return world_from_node(node).apply_point({});
}

int Scene::find(const std::string& path) const {
  for (int i = 0; i < static_cast<int>(nodes.size()); ++i) {
    if (path_name(i) == path) return i;
  }
  return -1;
}

}  // namespace rt
