// The .scene format: line-based, `#` comments, each line a keyword followed by `key value…`
// pairs in any order (see README, "Scene format").
#pragma once

#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "scene/line_blocks.h"
#include "scene/scene.h"
#include "scene/scene_builder.h"
#include "scene/source_file.h"
#include "scene/source_location.h"

namespace rt {

// Parses scene text; `file_name` is used in error locations and to resolve relative paths
// (meshes). On success the scene has had update() called.
std::variant<Scene, ParseError> parse_scene(std::string_view text, const std::string& file_name);
// The same, also returning the warnings (not errors) in `warnings`, e.g. "12 degenerate
// triangles skipped" for a mesh; the caller prints them as FILE:LINE:COL: warning: ….
// `progress`, when given, reports the reading of each mesh file a `mesh` line names.
std::variant<Scene, ParseError> parse_scene(std::string_view text, const std::string& file_name,
                                            std::vector<ParseError>* warnings,
                                            const ProgressFor& progress = {});
// The same for a file being read (LineBlocks over a SourceStream): each block's lines are
// parsed as they come and dropped, so the file is never held whole. A reading error (a cap
// passed, the system's reason) ends the parse where the reading stopped; an error in the
// lines before it comes first, whatever the chunk size (LineBlocks::next).
// Meshes are kept while they fit the store budget (MeshReading, for all the meshes kept
// together); past it, each is read, checked and let go, standing in by its counts and bounds,
// so that a scene refused on a later line never holds them all. Once the scene is accepted,
// their files are read again and stored (their validating pass is not made again).
std::variant<Scene, ParseError> parse_scene(LineBlocks& blocks, const std::string& file_name,
                                            std::vector<ParseError>* warnings,
                                            const ProgressFor& progress = {},
                                            const MeshReading& reading = {});
// The text form with a MeshReading (tests).
std::variant<Scene, ParseError> parse_scene(std::string_view text, const std::string& file_name,
                                            std::vector<ParseError>* warnings,
                                            const ProgressFor& progress,
                                            const MeshReading& reading);

// Reads and parses a file. A file that cannot be read is a ParseError located at 1:1 of
// that file, its message naming the reason.
std::variant<Scene, ParseError> load_scene_file(const std::string& path);
// The same, also returning the warnings (see parse_scene).
std::variant<Scene, ParseError> load_scene_file(const std::string& path,
                                                std::vector<ParseError>* warnings);

}  // namespace rt
