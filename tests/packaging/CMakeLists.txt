# The installed layout, the manual page's lint, the completions in a real shell, and (in a
# -DRAYTERM_STATIC=ON build) that the binary is static. The shell scripts skip (77) when a
# tool they need is missing.
add_test(NAME install_prefix
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_COMMAND}
                 ${PROJECT_BINARY_DIR} $<TARGET_FILE:rayterm> ${PROJECT_SOURCE_DIR}/scenes)
add_test(NAME man_lint COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/man_lint.sh ${RAYTERM_MAN_PAGE})
add_test(NAME completion_bash
         COMMAND bash --norc ${CMAKE_CURRENT_SOURCE_DIR}/completion_bash.sh
                 ${RAYTERM_BASH_COMPLETION})
add_test(NAME completion_zsh
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/completion_zsh.sh ${RAYTERM_ZSH_COMPLETION})
set_tests_properties(install_prefix man_lint completion_bash completion_zsh
                     PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
if(RAYTERM_STATIC)
  add_test(NAME static_binary
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/static_test.sh $<TARGET_FILE:rayterm>)
endif()
