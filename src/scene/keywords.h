// The .scene keywords: one row per statement form, the single description that the parser
// dispatches on, that its messages list, that the README's keyword table is tested against,
// and whose shape rows name the kinds of shape a scene can hold. The format itself is
// described in the README ("Scene format").
#pragma once

#include <optional>
#include <span>
#include <string_view>

#include "scene/source_location.h"
#include "scene/statement.h"

namespace rt {

class SceneBuilder;
struct KeywordRow;

// Checks what involves several keys of a statement already read against the row's keys, then
// adds to the scene.
using KeywordHandler = std::optional<ParseError> (*)(SceneBuilder&, const Statement&,
                                                     const KeywordRow&);

struct KeywordRow {
  std::string_view keyword;
  std::string_view kind;          // the word after the keyword that selects this row, or ""
  bool leading_name = false;      // the first word is the value of `name` (material)
  bool transformable = false;     // also takes transform_keys()
  std::span<const KeySpec> keys;  // in the order the messages list them
  KeywordHandler handler = nullptr;
  std::string_view shape_kind;  // kind_name() of the shape the row builds, or "" (no shape)
  std::string_view builds;      // for the docs: what the statement adds to the scene
  std::string_view example;     // a whole line that parses alone (shape rows; "" otherwise)

  // The keys the statement reader checks the line against.
  StatementForm form() const;
};

// Every row, keywords in the order of the messages' lists; rows with the same keyword (light)
// are next to each other and told apart by their kind.
std::span<const KeywordRow> keyword_table();

// The second pass over a scene whose meshes did not all fit the store budget while it was
// parsed (SceneBuilder::stood_in): each such mesh file is read again and its mesh put in its
// node. Called once the scene is accepted; an error is the reading's, or a file changed since.
std::optional<ParseError> store_stood_in_meshes(SceneBuilder& b);

// The kinds of shape a scene can hold: the shape_kind of each shape row, in table order.
std::span<const std::string_view> shape_kinds();
// The index of a shape's kind_name() in shape_kinds(), or -1 when no row builds that kind.
int shape_kind_index(std::string_view kind_name);

}  // namespace rt
