// Wavefront OBJ meshes: text in, MeshData (geometry/mesh.h) or a ParseError out.
//
// Read:      v x y z [w …]   positions (a w and vertex colours after x y z are checked as
//                            numbers and ignored)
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
//                            a budget of work is spent.
//            o name, g name  the part name of the faces that follow (g's names are joined by
//                            single spaces)
//            usemtl name     the material name of the faces that follow
// Ignored:   s, mtllib, and the statements of the OBJ spec this viewer has no use for
//            (l, p, vp, curves and surfaces, display attributes).
// Rejected:  any other statement, numbers that do not parse or are not finite, indices
//            that are 0 or out of range, faces of fewer than 3 corners.
// Lexical:   `#` starts a comment; `\r\n` and `\n` both end lines; a `\` at the end of a
//            line (trailing blanks allowed) joins the next line to it, as if by a space;
//            blank lines and a leading UTF-8 byte order mark are skipped.
// Errors are located at the offending token's line and 1-based byte column.
#pragma once

#include <string>
#include <string_view>
#include <variant>

#include "geometry/mesh.h"
#include "scene/source_location.h"

namespace rt {

// Parses OBJ text; `file_name` is used only in error locations.
std::variant<MeshData, ParseError> parse_obj(std::string_view text, const std::string& file_name);

// Reads and parses the file at `path` (used as given, and as the file name in errors). A file
// that cannot be read is a ParseError at 1:1 of that path, worded by read_source_file.
std::variant<MeshData, ParseError> load_obj(const std::string& path);

}  // namespace rt
