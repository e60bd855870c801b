# The command line and the viewer, and the rayterm executable.
set(default_scene_cpp ${CMAKE_CURRENT_BINARY_DIR}/default_scene.cpp)
add_custom_command(
  OUTPUT ${default_scene_cpp}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${PROJECT_SOURCE_DIR}/scenes/snowman.scene
          -DOUTPUT=${default_scene_cpp} -DSYMBOL=kDefaultSceneText
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_scene.cmake
  DEPENDS ${PROJECT_SOURCE_DIR}/scenes/snowman.scene ${CMAKE_CURRENT_SOURCE_DIR}/embed_scene.cmake
  COMMENT "Embedding scenes/snowman.scene as the default scene")

add_library(rayterm_app STATIC
  asciicast.cpp
  cast_recorder.cpp
  script_cast.cpp
  cli.cpp
  controls.cpp
  key_bindings.cpp
  frame.cpp
  script.cpp
  stats.cpp
  spd_report.cpp
  trace.cpp
  explain.cpp
  viewer.cpp
  display_choice.cpp
  terminal_query.cpp
  load_progress.cpp
  ${default_scene_cpp}
)
target_link_libraries(rayterm_app PUBLIC rayterm_terminal rayterm_render rayterm_scene rayterm_input
                      rayterm_platform)
target_compile_definitions(rayterm_app PRIVATE RAYTERM_VERSION="${PROJECT_VERSION}")

add_executable(rayterm main.cpp)
target_link_libraries(rayterm PRIVATE rayterm_app rayterm_bench)
set_target_properties(rayterm PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
