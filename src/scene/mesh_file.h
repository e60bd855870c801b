// Mesh files of every format rayterm reads, told apart by extension or, failing that, by
// their first bytes; each format's reader turns the bytes into MeshData (geometry/mesh.h).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "geometry/mesh.h"
#include "scene/material.h"
#include "scene/mtl_loader.h"
#include "scene/source_file.h"
#include "scene/source_location.h"

namespace rt {

// The files `rayterm FILE` opens: a scene, or a bare model that gets a scene around it.
enum class FileFormat { Scene, Obj, Stl, Ply, Nff };

// The format a file's name says (".obj", ".STL": the extension, case-insensitive), or
// nullopt when the name has no extension rayterm knows.
std::optional<FileFormat> format_from_name(std::string_view path);
// The format the bytes look like: a binary STL by its size (84 + 50 per triangle, whatever
// its header says), an ASCII STL by "solid", a PLY by its "ply" line, a scene or an OBJ by
// the first word of the first statement. nullopt when they look like none of these.
std::optional<FileFormat> format_from_content(std::string_view bytes);
// The format of a file being read, as format_from_content tells it, read only as far as that
// needs (a binary STL's header, the first word of the first statement) and handed back
// (SourceStream::put_back), so that its reader starts at the first byte. Leading blank and
// comment lines beyond one chunk are dropped as read, not held: a scene or NFF reader then
// starts at `first_line`; for the other formats they come back as empty lines (a count,
// SourceStream::put_back_newlines). An error of the reading is returned as it is. A binary
// STL (by its header, count and size: a pipe that may be one is held to know its size) or a
// PLY is told apart before a line is counted; once the file is text, SourceStream::count_lines
// switches its line caps on (a no-op when they are on already).
struct SniffedFormat {
  std::optional<FileFormat> format;
  int first_line = 1;
};
std::variant<SniffedFormat, ParseError> format_from_stream(SourceStream& in);
// "a .scene, .obj, .stl, .ply or .nff file": the formats, for messages.
std::string format_list();

// The caps a file of this name is read with: a format that may be binary (.stl, .ply), or a
// name that says nothing (a pipe, `model`), has its lines counted only once its reader (or
// format_from_stream) knows it is text (ReadLimits::lines_later), since binary bytes are not
// lines; every other file has the text formats' caps from its start.
ReadLimits read_limits(std::string_view path);

// The format of a mesh file named on a scene's `mesh` line: by name, else by content, else
// OBJ (what every mesh file was before the other formats).
FileFormat mesh_format(std::string_view path, std::string_view bytes);
// The same for the file being read from `in` (its first bytes by format_from_stream).
std::variant<SniffedFormat, ParseError> mesh_format(SourceStream& in);

// The mesh in `bytes` in the given mesh format (not Scene); `file_name` is used only in
// error locations.
std::variant<MeshData, ParseError> parse_mesh(std::string_view bytes, FileFormat format,
                                              const std::string& file_name);

// A mesh file as read: the mesh, what its material files say (OBJ's .mtl), and warnings.
struct MeshFile {
  MeshData data;
  // Per data.material_names entry: the material file's block of that name, or nullopt.
  std::vector<std::optional<MtlMaterial>> materials;
  // Per data.material_names entry: where the file first named it (OBJ `usemtl`).
  std::vector<SourceLocation> first_use;
  std::vector<ParseError> warnings;
};

// parse_mesh, keeping the materials and the warnings.
std::variant<MeshFile, ParseError> parse_mesh_file(std::string_view bytes, FileFormat format,
                                                   const std::string& file_name);

// The mesh file being read from `in` in the given mesh format: STL and PLY header first and
// a chunk at a time (load_stl, load_ply), OBJ a block of lines at a time (load_obj), never
// held whole; NFF or a scene is the error saying it is not a mesh. `read_failed`, when given,
// tells an error of the reading (see load_streamed_mesh_file) from one inside the file.
// `material_files` false leaves an OBJ's material files unread (ObjCaps::material_files).
std::variant<MeshFile, ParseError> load_mesh_stream(SourceStream& in, FileFormat format,
                                                    const std::string& path,
                                                    bool* read_failed = nullptr,
                                                    bool material_files = true);

// The mesh file at `path` when its name says STL, PLY or OBJ (format_from_name), read a chunk
// at a time and never held whole, so that a device, a pipe or a large file over a cap is
// refused unheld: STL and PLY header first (load_stl, load_ply); OBJ a block of lines at a
// time (load_obj), counted first (one over a cap is refused before any room is made, a valid
// one parsed with exact room; a pipe or a device is held for it, SourceStream::hold). nullopt for
// any other name, read whole by the caller. `what` and `progress` as for read_source_file.
// `read_failed` tells an error of the reading (cannot open, cannot read, a cap of source_file.h),
// which a caller may report elsewhere, from an error inside the file. `limits`, when given,
// replaces read_limits(path) (a scene's store budget); `material_files` as for load_mesh_stream.
std::optional<std::variant<MeshFile, ParseError>> load_streamed_mesh_file(
    const std::string& path, std::string_view what, const ReadProgress& progress, bool& read_failed,
    const ReadLimits* limits = nullptr, bool material_files = true);

// Scene materials for the faces of `data` (the mesh of `file`, which may have been moved out
// of it), one per triangle: a name the caller already has a
// material for (`known`, may be empty) gets it; else the material file's block, added to
// `materials` as built on `base`; else `fallback`, with a warning at the name's first use
// saying it is defined nowhere (`where`: "in the scene or its material files", …). The
// empty name (no usemtl, or usemtl alone) is `fallback`.
std::vector<int> face_materials(const MeshData& data, const MeshFile& file,
                                std::vector<Material>& materials,
                                const Material& base, int fallback,
                                const std::function<std::optional<int>(const std::string&)>& known,
                                std::string_view where, std::vector<ParseError>& warnings);

// Merges the positions that are exactly equal into one, so that triangles which share a
// corner share its index (STL repeats every corner per triangle): what smooth shading needs
// to average normals across triangles. Triangles keep their order and winding.
void weld_vertices(MeshData& mesh);

}  // namespace rt
