// Scene: the model every loader produces and the renderer reads.
//
// Objects form a tree of nodes: a group node has children, a leaf node has a shape. Each
// node has its own transform `parent_from_local` (the translate/scale/rotate of its line);
// a point of a leaf's shape reaches the world through every enclosing group:
//     world_from_object = parent_from_local(root group) · … · parent_from_local(leaf).
// update() flattens the tree into primitives with their world transforms and bounds; call
// it after changing any node's transform.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "geometry/shape.h"
#include "math/transform.h"
#include "scene/light.h"
#include "scene/material.h"

namespace rt {

struct CameraSpec {
  enum class Projection { FieldOfView, Window };
  Point3 eye{0, 0, 5};
  Point3 at{0, 0, 0};
  Vec3 up{0, 1, 0};
  Projection projection = Projection::FieldOfView;
  double fov_degrees = 45.0;   // vertical field of view (FieldOfView)
  double window_width = 2.0;   // Wj (Window)
  double window_height = 2.0;  // Hj (Window)
  double distance = 1.0;       // d, from the eye to the window
};

struct SceneNode {
  std::string name;
  int parent = -1;                    // the enclosing group's index, -1 at top level
  std::vector<int> children;          // a group's parts, in file order
  Transform parent_from_local;        // this node's own transform
  std::shared_ptr<const Shape> shape; // null for a group
  int material = 0;                   // index into Scene::materials (leaves)
  // Meshes: a material per face (index into Scene::materials, from `usemtl`); empty when
  // every face uses `material`.
  std::vector<int> face_materials;
  bool is_group() const { return !shape; }
};

// One leaf of the tree, ready for intersection.
struct Primitive {
  int node = -1;
  const Shape* shape = nullptr;
  Transform world_from_object;
  bool identity = true;  // world_from_object is the identity: no ray transform needed
  Aabb world_bounds;     // infinite for unbounded shapes
  int material = 0;
  const std::vector<int>* face_materials = nullptr;  // the node's, when not empty
};

struct SceneHit {
  Hit hit;            // in world space; normal and shading normal unit length
  int primitive = -1; // index into Scene::primitives()
  int node = -1;      // the leaf node that was hit
  int material = 0;   // index into Scene::materials: the primitive's, or its face's
};

class Scene {
 public:
  CameraSpec camera;
  Color background{0, 0, 0};
  std::vector<Material> materials{Material{}};  // index 0 is the default material
  std::vector<Light> lights;
  std::vector<SceneNode> nodes;

  // Rebuilds the primitives from the node tree.
  void update();
  const std::vector<Primitive>& primitives() const { return primitives_; }

  // The nearest hit with t in t_range over every primitive.
  std::optional<SceneHit> intersect(const Ray& ray, Interval t_range) const;
  // Whether anything is hit with t in t_range (shadow rays).
  bool occluded(const Ray& ray, Interval t_range) const;

  // "snowman/nose": the node's name preceded by the names of its groups.
  std::string path_name(int node) const;
  // The product of the transforms from the world down to (and including) the node.
  Transform world_from_node(int node) const;
  // The world-space centre of the node's bounds (a group's: of all its leaves), the point
  // it turns about when rotated as a whole. Unbounded leaves use their shape's centre().
  Point3 world_centre(int node) const;
  // Index of the top-level node named `name`, or of the node at path "a/b"; -1 if none.
  int find(const std::string& path) const;

 private:
  std::vector<Primitive> primitives_;
};

}  // namespace rt
