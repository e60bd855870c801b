// STL meshes, ASCII and binary: bytes in, MeshData (geometry/mesh.h) or a ParseError out.
//
// Binary: an 80-byte header (free text, which may begin with "solid"), a little-endian
//         uint32 triangle count n, then n records of 50 bytes: the facet normal and three
//         vertices as little-endian float32 triples, and a 2-byte attribute (ignored). The
//         file must be exactly 84 + 50·n bytes.
// ASCII:  one or more `solid NAME … endsolid [NAME]`, NAME the rest of the line (spaces
//         allowed); each facet `facet normal nx ny nz  outer loop  vertex x y z (3 times)
//         endloop  endfacet`. Keywords in any case; line breaks anywhere between words. A
//         missing last `endsolid` is forgiven. Each solid's NAME is the part name of its
//         triangles.
// Told apart: a file of exactly 84 + 50·n bytes (n from bytes 80..83) is binary whatever
// its header says; otherwise a file beginning with "solid" and holding no NUL byte is ASCII,
// and any other is a binary file of the wrong size.
// Facet normals are ignored: the winding decides the outside (counter-clockwise), as the
// format requires, and shading normals come from --smooth.
// Errors: ASCII at the word's line and column; binary at 1:1 with the byte offset in the
// message ("at byte 134: …").
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <variant>

#include "geometry/mesh.h"
#include "scene/source_file.h"
#include "scene/source_location.h"

namespace rt {

// Whether the bytes are a binary STL by their size (see above).
bool is_binary_stl(std::string_view bytes);
// The same for a file of `size` bytes that begins with `head` (at least its 84-byte header).
bool is_binary_stl(std::string_view head, std::uint64_t size);
// The size of a binary STL that begins with `head` (at least its 84-byte header): 84 bytes,
// and 50 for each triangle its count gives.
std::uint64_t binary_stl_size(std::string_view head);
// Whether the first bytes `head` of a file of unknown size (a pipe) may begin a binary STL:
// its count gives a file of at least one triangle within the file cap (so /dev/zero is not
// one; nor is text, whose count bytes give at least 0x20202020 triangles). Such a pipe under a
// bare name is held to be told apart by its size, as a regular file is (format_from_stream).
bool may_be_binary_stl(std::string_view head);

std::variant<MeshData, ParseError> parse_stl(std::string_view bytes, const std::string& file_name);

// The STL file `in`, told apart and refused as parse_stl does, but a binary one's header is
// checked before its body is read, and the body is read a chunk at a time (never held whole).
// An error of the reading itself is in.error(), returned as it is. A header beginning with
// "solid" and holding no NUL byte (and whose count cannot give the file's size) is ASCII: the
// text caps apply from there and the text is read a block of lines at a time, with the
// results of parse_stl (a NUL byte further on still makes it a binary file of the wrong
// size). A pipe or a device that may be binary is held first (SourceStream::hold) as far as
// its count gives and one byte more, and told apart by its size as a regular file is; one
// longer than its count is refused with "… but the file has more".
std::variant<MeshData, ParseError> load_stl(SourceStream& in, const std::string& file_name);

}  // namespace rt
