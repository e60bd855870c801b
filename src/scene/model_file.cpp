// A scene made around a bare model, and the one dispatch from a file to a scene.
#include "scene/model_file.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>
#include <utility>

#include "geometry/plane.h"
#include "scene/line_blocks.h"
#include "scene/mesh_file.h"
#include "scene/nff_loader.h"
#include "scene/parser.h"
#include "scene/source_file.h"

namespace rt {

namespace {

// The smallest sphere about the box centre of the positions that holds all of them.
struct Sphere3 {
  Point3 centre;
  double radius = 0.0;
};

Sphere3 bounding_sphere(const Mesh& mesh) {
  const Aabb box = mesh.bounds();
  if (!box.is_finite()) return {{0, 0, 0}, 1.0};
  Sphere3 s{box.centre(), 0.0};
  for (const MeshTriangle& t : mesh.data().triangles) {
    for (const std::uint32_t v : t.v) {
      s.radius = std::max(s.radius, length(mesh.data().positions[v] - s.centre));
    }
  }
  if (!(s.radius > 0.0) || !std::isfinite(s.radius)) s.radius = 1.0;
  return s;
}

// The model's axes as the camera sees them: `up` on screen, `front` toward the viewer and
// `right`. A z-up model is seen as a y-up one turned +90 degrees about x: its front is -y.
struct ModelAxes {
  Vec3 right, up, front;
};

ModelAxes model_axes(UpAxis up) {
  if (up == UpAxis::Z) return {{1, 0, 0}, {0, 0, 1}, {0, -1, 0}};
  return {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
}

// The camera 35 degrees to the right of the front and 25 degrees above it, far enough that
// the bounding sphere fits the vertical field of view with a 10% margin:
//     sin(fov/2) = R / D  =>  D = 1.1 R / sin(fov/2).
CameraSpec framing(const Sphere3& s, const ModelAxes& axes) {
  constexpr double kDegree = std::numbers::pi / 180.0;
  constexpr double kAzimuth = 35 * kDegree, kElevation = 25 * kDegree;
  CameraSpec c;
  const double distance = 1.1 * s.radius / std::sin(0.5 * c.fov_degrees * kDegree);
  const Vec3 toward_eye = std::cos(kElevation) * std::sin(kAzimuth) * axes.right +
                          std::sin(kElevation) * axes.up +
                          std::cos(kElevation) * std::cos(kAzimuth) * axes.front;
  c.at = s.centre;
  c.eye = s.centre + distance * toward_eye;
  c.up = axes.up;
  return c;
}

// A key light from above the camera's left, a weaker fill from its right, and a little
// ambient light: directions in the camera's axes, so every model is lit the same way.
std::vector<Light> model_lights(const CameraSpec& c) {
  const Vec3 w = normalize(c.eye - c.at);
  const Vec3 u = normalize(cross(c.up, w));
  const Vec3 v = cross(w, u);
  Light ambient;
  ambient.kind = LightKind::Ambient;
  ambient.intensity = 0.25;
  Light key;
  key.kind = LightKind::Directional;
  key.direction = -normalize(0.8 * w + 1.0 * v - 0.6 * u);
  key.intensity = 0.85;
  Light fill = key;
  fill.direction = -normalize(0.6 * w + 0.1 * v + 1.0 * u);
  fill.intensity = 0.3;
  return {ambient, key, fill};
}

Material neutral_material() {
  Material m;
  m.name = "model";
  m.color = {0.78, 0.76, 0.72};
  m.ambient = 0.4;
  m.diffuse = 0.8;
  m.specular = 0.2;
  m.shininess = 40;
  return m;
}

Material ground_material() {
  Material m;
  m.name = "ground";
  m.color = {0.28, 0.3, 0.33};
  m.ambient = 0.4;
  m.diffuse = 0.8;
  return m;
}

// The plane just under the model: below its lowest point along `up` by a thousandth of its
// radius, so faces lying on the bottom do not meet the plane.
std::shared_ptr<const Shape> ground_plane(const Mesh& mesh, const Sphere3& s, const Vec3& up) {
  const double lowest =
      mesh.bounds().is_finite() ? dot(mesh.bounds().lo, up) : dot(s.centre, up) - s.radius;
  return std::make_shared<Plane>(lowest * up - 1e-3 * s.radius * up, up);
}

std::string stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }

std::shared_ptr<const Mesh> model_mesh(MeshData data, const ModelOptions& options) {
  if (options.smooth) weld_vertices(data);
  return std::make_shared<const Mesh>(std::move(data),
                                      options.smooth ? MeshShading::Smooth : MeshShading::Auto);
}

Scene scene_around(const std::shared_ptr<const Mesh>& mesh, const std::string& name,
                   const ModelOptions& options) {
  const Sphere3 sphere = bounding_sphere(*mesh);
  const ModelAxes axes = model_axes(options.up);
  Scene scene;
  scene.camera = framing(sphere, axes);
  scene.background = {0.004, 0.005, 0.02};
  scene.lights = model_lights(scene.camera);
  scene.materials.push_back(neutral_material());
  SceneNode node;
  node.name = name.empty() ? "model" : name;
  node.shape = mesh;
  node.material = 1;
  scene.nodes.push_back(node);
  if (options.ground) {
    scene.materials.push_back(ground_material());
    SceneNode ground;
    ground.name = node.name == "ground" ? "ground2" : "ground";
    ground.shape = ground_plane(*mesh, sphere, axes.up);
    ground.material = 2;
    scene.nodes.push_back(ground);
  }
  return scene;
}

// The model's faces get their material files' materials (on the neutral one, which those
// files do not name), when any face has one.
void add_file_materials(Scene& scene, const Mesh& mesh, const MeshFile& file,
                        std::vector<ParseError>* warnings) {
  std::vector<ParseError> said;
  SceneNode& model = scene.nodes[0];
  std::vector<int> faces = face_materials(mesh.data(), file, scene.materials, neutral_material(),
                                          model.material, {}, "in its material files", said);
  if (std::any_of(faces.begin(), faces.end(), [&](int m) { return m != model.material; })) {
    model.face_materials = std::move(faces);
  }
  if (warnings) warnings->insert(warnings->end(), said.begin(), said.end());
}


// An NFF file carries its own view, lights and background: its scene as it is.
std::variant<Scene, ParseError> nff_scene(SourceStream& in, int first_line, const std::string& path,
                                          std::vector<ParseError>* warnings) {
  std::variant<NffScene, ParseError> nff = load_nff(in, first_line, path);
  if (auto* e = std::get_if<ParseError>(&nff)) return std::move(*e);
  NffScene& loaded = std::get<NffScene>(nff);
  if (warnings) warnings->insert(warnings->end(), loaded.warnings.begin(), loaded.warnings.end());
  return std::move(loaded.scene);
}

}  // namespace

Scene model_scene(MeshData mesh, const std::string& name, const ModelOptions& options) {
  Scene scene = scene_around(model_mesh(std::move(mesh), options), name, options);
  scene.update();
  return scene;
}

// The scene around a mesh file as read.
Scene mesh_file_scene(MeshFile& file, const std::string& path, const ModelOptions& options,
                      std::vector<ParseError>* warnings) {
  if (warnings) warnings->insert(warnings->end(), file.warnings.begin(), file.warnings.end());
  const auto shape = model_mesh(std::move(file.data), options);
  if (const std::size_t n = shape->degenerate_count(); n > 0 && warnings) {
    warnings->push_back({{path, 1, 1},
                         std::to_string(n) + " degenerate triangle" + (n == 1 ? "" : "s") +
                             " skipped (zero area)"});
  }
  Scene scene = scene_around(shape, stem(path), options);
  add_file_materials(scene, *shape, file, warnings);
  scene.update();
  return scene;
}

std::variant<Scene, ParseError> load_scene_or_model(const std::string& path,
                                                    const ModelOptions& options,
                                                    std::vector<ParseError>* warnings) {
  const ReadProgress progress = options.progress ? options.progress(path) : ReadProgress{};
  // STL, PLY and OBJ by name: read a chunk at a time, never held whole.
  bool read_failed = false;
  if (auto streamed = load_streamed_mesh_file(path, "file", progress, read_failed)) {
    if (auto* e = std::get_if<ParseError>(&*streamed)) return std::move(*e);
    return mesh_file_scene(std::get<MeshFile>(*streamed), path, options, warnings);
  }
  // Every other file is read as it is parsed: its format from its name, else from its first
  // bytes, which are handed back to its reader.
  auto opened = SourceStream::open(path, "file", read_limits(path), progress);
  if (auto* e = std::get_if<ParseError>(&opened)) return std::move(*e);
  SourceStream& in = std::get<SourceStream>(opened);
  SniffedFormat sniffed{format_from_name(path), 1};
  if (!sniffed.format) {
    auto found = format_from_stream(in);
    if (auto* e = std::get_if<ParseError>(&found)) return std::move(*e);
    sniffed = std::get<SniffedFormat>(found);
  }
  if (!sniffed.format) {
    return ParseError{{path, 1, 1},
                      "cannot tell what kind of file this is: rayterm opens " + format_list()};
  }
  if (*sniffed.format == FileFormat::Nff) return nff_scene(in, sniffed.first_line, path, warnings);
  if (*sniffed.format == FileFormat::Scene) {
    LineBlocks blocks(in, LineBlocks::Joins::None, sniffed.first_line);
    return parse_scene(blocks, path, warnings, options.progress);
  }
  std::variant<MeshFile, ParseError> loaded = load_mesh_stream(in, *sniffed.format, path);
  if (auto* e = std::get_if<ParseError>(&loaded)) return std::move(*e);
  return mesh_file_scene(std::get<MeshFile>(loaded), path, options, warnings);
}

}  // namespace rt
