# The manual page and the shell completions, generated at build time from the program's own
# tables by rayterm-docs (which is not installed).
add_library(rayterm_docs STATIC roff.cpp manual.cpp completion.cpp)
target_link_libraries(rayterm_docs PUBLIC rayterm_app rayterm_bench)

add_executable(rayterm-docs rayterm_docs.cpp)
target_link_libraries(rayterm-docs PRIVATE rayterm_docs)

# The page's date: the configure time, or SOURCE_DATE_EPOCH for a reproducible build.
string(TIMESTAMP rayterm_man_date "%Y-%m-%d" UTC)
set(RAYTERM_MAN_PAGE ${PROJECT_BINARY_DIR}/rayterm.1 PARENT_SCOPE)
set(RAYTERM_BASH_COMPLETION ${PROJECT_BINARY_DIR}/completions/rayterm PARENT_SCOPE)
set(RAYTERM_ZSH_COMPLETION ${PROJECT_BINARY_DIR}/completions/_rayterm PARENT_SCOPE)
add_custom_command(
  OUTPUT ${PROJECT_BINARY_DIR}/rayterm.1 ${PROJECT_BINARY_DIR}/completions/rayterm
         ${PROJECT_BINARY_DIR}/completions/_rayterm
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/completions
  COMMAND rayterm-docs man ${PROJECT_VERSION} ${rayterm_man_date} ${PROJECT_BINARY_DIR}/rayterm.1
  COMMAND rayterm-docs bash ${PROJECT_BINARY_DIR}/completions/rayterm
  COMMAND rayterm-docs zsh ${PROJECT_BINARY_DIR}/completions/_rayterm
  DEPENDS rayterm-docs
  COMMENT "Writing the manual page and the shell completions from the option table")
add_custom_target(rayterm_generated_docs ALL
                  DEPENDS ${PROJECT_BINARY_DIR}/rayterm.1 ${PROJECT_BINARY_DIR}/completions/rayterm
                          ${PROJECT_BINARY_DIR}/completions/_rayterm)
