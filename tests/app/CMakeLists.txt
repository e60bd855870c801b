rayterm_add_test(app SOURCES cli_test.cpp trace_test.cpp golden_test.cpp viewer_test.cpp script_test.cpp
                 key_bindings_test.cpp explain_test.cpp
                 golden_color_test.cpp model_test.cpp golden_nff_test.cpp
                 golden_views_test.cpp
                 asciicast_test.cpp display_choice_test.cpp load_progress_test.cpp
                 frame_test.cpp bad_words_test.cpp
                 LIBS rayterm_app)
target_compile_definitions(app_test PRIVATE
  RAYTERM_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes"
  RAYTERM_GOLDEN_DIR="${PROJECT_SOURCE_DIR}/tests/golden"
  RAYTERM_README="${PROJECT_SOURCE_DIR}/README.md")
# The reader of .cast files for the tmux tests (tests/e2e/cast_tmux.sh).
add_executable(cast_tool cast_tool.cpp)
target_include_directories(cast_tool PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
