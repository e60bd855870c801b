// PLY meshes (Stanford polygon files): bytes in, MeshData (geometry/mesh.h) or a ParseError
// out.
//
// Header:  `ply`, `format ascii|binary_little_endian|binary_big_endian 1.0`, then `element
//          NAME COUNT` lines each followed by its `property TYPE NAME` and `property list
//          COUNT-TYPE ITEM-TYPE NAME` lines, `comment` and `obj_info` lines anywhere, and
//          `end_header`. TYPE: char uchar short ushort int uint float double, or int8 uint8
//          int16 uint16 int32 uint32 float32 float64.
// Used:    element `vertex`: x y z (required, any numeric type) and nx ny nz (optional, all
//          three), which become per-corner shading normals, and a vertex colour from
//          red green blue (or r g b, or diffuse_red diffuse_green diffuse_blue; all three
//          of one naming, else none): float types as written, 16-bit integers / 65535,
//          other integers / 255, taken as linear RGB like OBJ's `v x y z r g b` (negative
//          and non-finite values count as 0); element `face`: the list
//          `vertex_indices` (or `vertex_index`) of 3 or more 0-based indices, a polygon cut
//          into a fan of triangles from its first corner (right for the convex polygons
//          PLY writers emit). Elements in any order, properties in any order.
// Skipped: every other element and property by its declared type (alpha, face colours).
// Errors:  header and ASCII data at the word's line and column; binary data at 1:1 with the
//          byte offset in the message ("at byte 212: …").
#pragma once

#include <string>
#include <string_view>
#include <variant>

#include "geometry/mesh.h"
#include "scene/source_file.h"
#include "scene/source_location.h"

namespace rt {

std::variant<MeshData, ParseError> parse_ply(std::string_view bytes, const std::string& file_name);

// The PLY file `in`, parsed as parse_ply does, but its header is read first and checked (the
// vertex and face counts against their caps, and for a regular file the fixed-size records
// against its size: "the file ends inside the data" at the byte where the reading would
// stop) before the data is read; a face's list of more corners than the triangle cap allows
// is refused at its count. Binary data is read a chunk at a time, and ASCII data a block of
// lines at a time under the text caps, never held whole (bytes after the data are not read).
// An error of the reading itself is in.error(), returned as it is. The header must end
// within 1 MiB.
std::variant<MeshData, ParseError> load_ply(SourceStream& in, const std::string& file_name);

}  // namespace rt
