// NFF, the Neutral File Format of Eric Haines' Standard Procedural Databases: a line-based
// text format with a view (`v` and its from/at/up/angle/hither/resolution lines), a
// background (`b`), point lights (`l`), materials (`f`), spheres (`s`), truncated cones and
// cylinders (`c`), polygons (`p`) and polygon patches with vertex normals (`pp`); `#` starts
// a comment. See README, "NFF and the SPD scenes".
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "geometry/mesh.h"
#include "scene/fnv1a.h"
#include "scene/line_blocks.h"
#include "scene/material.h"
#include "scene/scene.h"
#include "scene/source_file.h"
#include "scene/source_location.h"

namespace rt {

// A loaded NFF file: the scene (its own camera, lights and background, update() called),
// and the warnings, one per kind of thing read but not rendered (transmission, ...), each at
// its first occurrence, for the caller to print.
struct NffScene {
  Scene scene;
  std::vector<ParseError> warnings;
  int resolution_x = 512, resolution_y = 512;  // the view's `resolution` (not used to render)
  double hither = 0.0;                         // the view's `hither` (not used to render)
  int primitives = 0;                          // spheres, cones and polygons as the file gives them
  // The materials, the default included (in `scene.materials`, or told to a PartSink), and
  // FNV-1a over the colour and coefficients of each `f` in file order; the spheres and cones
  // (in `scene.nodes`, or told to the sink), and FNV-1a over the material (the file's index)
  // and bounds of each in file order: what a file read again must give again.
  std::size_t materials = 1;
  std::uint64_t materials_hash = kFnv1aBasis;
  std::size_t leaves = 0;
  std::uint64_t leaves_hash = kFnv1aBasis;
  // The first line of the view (`v`), of a light (`l`) and of the background (`b`); 0: none.
  // A scene's `mesh` line takes only the shapes, and warns about these.
  int view_line = 0, light_line = 0, background_line = 0;
  // The node of the polygons' mesh (every polygon's triangles are in one), in `scene.nodes`;
  // -1: no polygons.
  int polygons_node = -1;
  // Read by load_nff with `build_polygons` false: the polygons' mesh data, not built into a
  // Mesh (the node's shape is left empty); with a PolygonSink, what the sink left of it.
  MeshData polygons;
  // FNV-1a over the material of each triangle of the polygons in file order (as runs of one
  // material), whether or not they were held: what a file read again must give again.
  std::uint64_t face_materials_hash = 0;
};

// Told after each polygon is stored by load_nff's storing pass: `polygons` holds the mesh data
// stored so far (its triangles in file order), `face_materials` the file's material of each
// of those triangles. The sink may take triangles away (folding them into counts of its own):
// it clears both together, positions included, since no polygon refers to another's corners.
using PolygonSink = std::function<void(MeshData& polygons, std::vector<int>& face_materials)>;

// Told of what load_nff's storing pass reads besides the polygons, in file order, in place of
// its joining NffScene::scene: each material (an `f`: the file's material i >= 1, named "fI")
// in place of scene.materials, and each sphere and cone (a leaf node with its name, shape and
// material, the file's index, 0 the default) in place of scene.nodes. A caller that adds them
// to a scene of its own so holds them once. Both must be set.
struct PartSink {
  std::function<void(Material&& material)> material;
  std::function<void(SceneNode&& leaf)> leaf;
};

// Parses NFF text; `file_name` is used in error locations. Spheres and cones become leaf
// nodes; every polygon, triangulated, goes into one mesh node with a material per face.
std::variant<NffScene, ParseError> parse_nff(std::string_view text, const std::string& file_name);
// The same for a file being read (LineBlocks over a SourceStream): one statement's lines are
// held at a time. A reading error comes back as it is.
std::variant<NffScene, ParseError> parse_nff(LineBlocks& blocks, const std::string& file_name);

// The NFF file being read from `in`, its lines from `first_line` on (1, or after the lines a
// format sniff dropped). A regular file whose size lets its polygons store more than the
// budget (SourceStream::must_validate) is read twice: once storing nothing, then, when that
// finds no error, again from its first byte. A pipe is read once. `build_polygons` false
// leaves the polygons' mesh unbuilt (NffScene::polygons), for a caller that may let it go;
// then `sink`, when given, is told of each polygon stored. `parts`, when given, takes the
// materials, spheres and cones as they are read (the validating pass keeps none of them).
std::variant<NffScene, ParseError> load_nff(SourceStream& in, int first_line,
                                            const std::string& file_name,
                                            bool build_polygons = true,
                                            const PolygonSink* sink = nullptr,
                                            const PartSink* parts = nullptr);

// Reads (a block at a time, told to `progress`) and parses the NFF file at `path`.
std::variant<NffScene, ParseError> load_nff(const std::string& path,
                                            const ReadProgress& progress = {});

}  // namespace rt
