# End-to-end: the viewer in a real terminal (tmux). Skipped when tmux is missing.
add_test(NAME e2e_viewer
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer_tmux.sh $<TARGET_FILE:rayterm>
                 ${PROJECT_SOURCE_DIR}/scenes/snowman.scene)
set_tests_properties(e2e_viewer PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
