# Run by CPack on the staged install tree before it is packaged: for the Debian package, the
# manual page gzip-compressed and the changelog beside the copyright (both `gzip -9n`,
# no timestamp, as lintian asks).
if(NOT CPACK_GENERATOR STREQUAL "DEB")
  return()
endif()
find_program(GZIP gzip REQUIRED)
set(root ${CPACK_TEMPORARY_INSTALL_DIRECTORY}${CPACK_PACKAGING_INSTALL_PREFIX})
execute_process(COMMAND ${GZIP} -9nf ${root}/share/man/man1/rayterm.1 COMMAND_ERROR_IS_FATAL ANY)
configure_file(${CPACK_RAYTERM_CHANGELOG} ${root}/share/doc/rayterm/changelog COPYONLY)
execute_process(COMMAND ${GZIP} -9nf ${root}/share/doc/rayterm/changelog
                COMMAND_ERROR_IS_FATAL ANY)
