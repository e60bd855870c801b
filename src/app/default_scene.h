// The embedded default scene: the text of scenes/snowman.scene, built into the binary.
#pragma once

namespace rt {

extern const char* const kDefaultSceneText;
inline constexpr const char* kDefaultSceneName = "snowman.scene";

}  // namespace rt
