// `rayterm FILE` for any file rayterm opens: a .scene as it is, a bare mesh (OBJ, STL, PLY)
// inside a scene made for it. The made scene frames the model's bounding sphere from a
// three-quarter view above its front right, lights it with a key and a fill light, gives it
// a neutral material (OBJ `usemtl` names have no scene materials to map to) and, when asked,
// a ground plane just under it.
#pragma once

#include <string>
#include <variant>
#include <vector>

#include "geometry/mesh.h"
#include "scene/scene.h"
#include "scene/source_file.h"
#include "scene/source_location.h"

namespace rt {

enum class UpAxis { Y, Z };

struct ModelOptions {
  bool ground = false;    // --ground: a plane under the model
  UpAxis up = UpAxis::Y;  // --up: the model's up axis, up on screen
  bool smooth = false;    // --smooth: weld equal vertices and average their normals
  ProgressFor progress;   // told how much of each file is read (source_file.h)
};

// The scene around a mesh, named `name` (the file's stem), as described above. The camera
// looks along the model's own axes (its data is not moved), so `trace` coordinates are the
// file's. An empty mesh gets the framing of a unit sphere at the origin.
Scene model_scene(MeshData mesh, const std::string& name, const ModelOptions& options);

// Reads the file at `path` and opens it in its format (mesh_file.h): by extension, else by
// content, else a ParseError at 1:1 naming the formats. Warnings (degenerate triangles, …)
// are added to `warnings` when it is not null.
std::variant<Scene, ParseError> load_scene_or_model(const std::string& path,
                                                    const ModelOptions& options,
                                                    std::vector<ParseError>* warnings);

}  // namespace rt
