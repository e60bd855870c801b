// Reading a user's file: the one place rayterm opens the files it is given (scenes, meshes,
// event and ray lists), so that every format reports a missing, unreadable or directory path
// with the same words.
#pragma once

#include <string>
#include <string_view>
#include <variant>

#include "scene/source_location.h"

namespace rt {

// The whole of the file at `path` (used as given), or a ParseError located at 1:1 of that
// path. `what` names the file in the message: "cannot open WHAT: REASON" when the file cannot
// be opened (it does not exist, or may not be read), "cannot read WHAT: REASON" when it opens
// but its bytes cannot be read (a directory: "Is a directory"). A caller that reports the
// error elsewhere (at the scene line naming a mesh) keeps the message and moves the location.
std::variant<std::string, ParseError> read_source_file(const std::string& path,
                                                       std::string_view what = "file");

}  // namespace rt
