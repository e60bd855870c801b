# End-to-end: the viewer in a real terminal (tmux). Skipped when tmux is missing.
add_test(NAME e2e_viewer
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer_tmux.sh $<TARGET_FILE:rayterm>
                 ${PROJECT_SOURCE_DIR}/scenes/snowman.scene)
set_tests_properties(e2e_viewer PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)

# The viewer on a pty that nobody reads: `q` still quits at once and the terminal is restored,
# the leave sequence being the last bytes in the pty.
add_executable(slow_pty slow_pty.cpp)
target_link_libraries(slow_pty PRIVATE rayterm_platform)
add_test(NAME e2e_slow_pty
         COMMAND slow_pty $<TARGET_FILE:rayterm> ${PROJECT_SOURCE_DIR}/scenes/snowman.scene)
set_tests_properties(e2e_slow_pty PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 60)

# Hostile inputs (the caps) and write faults (/dev/full, a closed pipe, a full disk): exact
# messages and exit statuses, and no partial output file.
add_test(NAME e2e_faults COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/faults.sh $<TARGET_FILE:rayterm>)
set_tests_properties(e2e_faults PROPERTIES TIMEOUT 120)

# Recordings (asciicast): bad paths without a terminal; replay and --record in tmux.
add_test(NAME e2e_cast
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cast_tmux.sh $<TARGET_FILE:rayterm>
                 $<TARGET_FILE:cast_tool> ${PROJECT_SOURCE_DIR}/scenes/snowman.scene)
set_tests_properties(e2e_cast PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)

# The terminal queries in tmux: no stray bytes on the screen, the sentinel ends the wait.
add_test(NAME e2e_query
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/query_tmux.sh $<TARGET_FILE:rayterm>
                 ${PROJECT_SOURCE_DIR}/scenes/snowman.scene)
set_tests_properties(e2e_query PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)

# The loading bar: never when stderr is not a terminal; in tmux, shown and then erased.
add_test(NAME e2e_progress
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/progress_tmux.sh $<TARGET_FILE:rayterm>
                 ${PROJECT_SOURCE_DIR}/scenes/models/icosphere.obj
                 ${PROJECT_SOURCE_DIR}/scenes/spd/tetra_s3.nff)
set_tests_properties(e2e_progress PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
