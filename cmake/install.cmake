# What `cmake --install build [--prefix P]` installs: the binary, its manual page, the example
# scenes with their models, the shell completions and the README. rayterm reads nothing from
# the source tree at run time (the default scene is embedded).
include(GNUInstallDirs)

install(TARGETS rayterm RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${RAYTERM_MAN_PAGE} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/rayterm/scenes)
install(FILES ${RAYTERM_BASH_COMPLETION}
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)
install(FILES ${RAYTERM_ZSH_COMPLETION} DESTINATION ${CMAKE_INSTALL_DATADIR}/zsh/site-functions)
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/packaging/copyright
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
