// The scenes the app tests build: from text, from a file, and the embedded snowman. A scene
// that does not parse fails the test at once, with the parse error as its message.
#pragma once

#include <string>
#include <utility>
#include <variant>

#include "app/default_scene.h"
#include "harness/test.h"
#include "scene/parser.h"

namespace test_scenes {

inline rt::Scene require(std::variant<rt::Scene, rt::ParseError> parsed) {
  if (const auto* e = std::get_if<rt::ParseError>(&parsed)) {
    test::report_failure(__FILE__, __LINE__, e->to_string());
    throw test::RequireFailed{};
  }
  return std::get<rt::Scene>(std::move(parsed));
}

// Scene text, its errors located in "test.scene".
inline rt::Scene parse(const std::string& text) {
  return require(rt::parse_scene(text, "test.scene"));
}

inline rt::Scene load(const std::string& path) { return require(rt::load_scene_file(path)); }

inline rt::Scene snowman() {
  return require(rt::parse_scene(rt::kDefaultSceneText, rt::kDefaultSceneName));
}

}  // namespace test_scenes
