// The scene the interaction targets play their events on: the default snowman, parsed once.
#pragma once

#include <variant>

#include "app/default_scene.h"
#include "scene/parser.h"

namespace fuzz {

inline const rt::Scene& snowman() {
  static const rt::Scene scene =
      std::get<rt::Scene>(rt::parse_scene(rt::kDefaultSceneText, "snowman.scene"));
  return scene;
}

}  // namespace fuzz
