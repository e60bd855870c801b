// Wavefront OBJ meshes: text in, MeshData (geometry/mesh.h) or a ParseError out.
//
// Read:      v x y z [w]     positions; `v x y z r g b` (or x y z w r g b) adds a vertex
//                            colour (negative values count as 0; in a file where only some
//                            vertices have one, the others are white)
//            vn x y z        normals
//            vt u [v [w]]    texture coordinates: counted so `f` indices to them are
//                            checked, otherwise ignored
//            f c1 c2 c3 …    a polygon of 3 or more corners, each `v`, `v/vt`, `v//vn` or
//                            `v/vt/vn`; indices start at 1, negative ones count back from
//                            the last element defined so far (-1 is the last). Polygons are
//                            triangulated by ear clipping in their dominant plane (Newell's
//                            normal), so concave ones work; n corners give n-2 triangles in
//                            the polygon's winding. A degenerate outline of thousands of
//                            corners, whose clipping would take cubic time, is fanned once
//                            a budget of work is spent, and so is every non-convex face
//                            once the file's (kMaxFileEarTests), with a warning.
//            o name, g name  the part name of the faces that follow (g's names are joined by
//                            single spaces)
//            usemtl [name]   the material name of the faces that follow (the rest of the
//                            line, spaces and all); no name: the default material
//            mtllib file…    material files (scene/mtl_loader.h), relative to the OBJ's
//                            folder: the rest of the line as one name if that file exists,
//                            else each word; a file that cannot be read is a warning;
//                            a file named again (./ and // aside) is read once
// Ignored:   s and the statements of the OBJ spec this viewer has no use for (l, p, vp,
//            curves and surfaces, display attributes), with one warning per kind.
// Rejected:  any other statement, numbers that do not parse or are not finite, indices
//            that are 0 or out of range, faces of fewer than 3 corners.
// Lexical:   scene/obj_lines.h (comments, CRLF, `\` continuations, a UTF-8 BOM skipped).
// Errors are located at the offending token's line and 1-based byte column.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "geometry/mesh.h"
#include "scene/limits.h"
#include "scene/mtl_loader.h"
#include "scene/obj_lines.h"
#include "scene/source_file.h"
#include "scene/source_location.h"

namespace rt {

// A mesh with what its material files said, and the warnings of both.
struct ObjModel {
  MeshData mesh;
  // Per mesh.material_names entry: the .mtl block of that name, nullopt when no material
  // file defines it (always for entry 0, the default).
  std::vector<std::optional<MtlMaterial>> materials;
  // Per material_names entry: where a `usemtl` first named it (entry 0: unused), for the
  // caller's warning about a name that nothing defines.
  std::vector<SourceLocation> first_use{SourceLocation{}};
  std::vector<ParseError> warnings;
};

// The caps an OBJ is read under (scene/limits.h); tests make them small.
struct ObjCaps {
  std::size_t triangles = kMaxTriangles;
  std::size_t vertices = kMaxVertices;  // `v` statements, and `vn` ones apart
  std::size_t ear_tests = kMaxFileEarTests;  // of all the non-convex faces together
  // Whether `mtllib` files are read: a second reading of a file whose materials are known
  // leaves them unread (a FIFO gives its bytes once).
  bool material_files = true;
};

// Parses OBJ text and reads the .mtl files it names (relative to `file_name`'s folder);
// `file_name` is also the file named in error and warning locations. The text is counted
// first (ObjCounter): a file over a cap is refused at the statement that passes it before
// anything is parsed, and the mesh's vectors get their exact room.
std::variant<ObjModel, ParseError> parse_obj_model(std::string_view text,
                                                   const std::string& file_name,
                                                   const ObjCaps& caps = {});

// The OBJ file being read by `in` (its limits must have a line cap), parsed a block of lines
// at a time (LineBlocks) and never held in memory whole, by the same code as parse_obj_model.
// It is counted first, a chunk at a time, then read again: one over a cap is refused unheld,
// a valid one parsed with exact room. A pipe or a device is held first (SourceStream::hold),
// in a temporary file past kHoldMemoryBytes, to be read twice as a regular file is.
// `read_failed`, when given, tells an error of the reading (a cap of source_file.h, the
// system's reason, a foreign byte-order mark) from an error inside the file.
std::variant<ObjModel, ParseError> load_obj(SourceStream& in, const std::string& path,
                                            const ObjCaps& caps = {}, bool* read_failed = nullptr);

// The mesh of parse_obj_model, its materials and warnings dropped.
std::variant<MeshData, ParseError> parse_obj(std::string_view text, const std::string& file_name);

// Reads and parses the file at `path` (used as given, and as the file name in errors), as the
// load_obj above. A file that cannot be read is a ParseError at 1:1 of that path, worded by
// read_source_file.
std::variant<MeshData, ParseError> load_obj(const std::string& path);

}  // namespace rt
