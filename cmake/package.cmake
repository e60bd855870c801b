# `cpack -G DEB` in the build folder: a Debian package of the install layout, under /usr.
set(CPACK_PACKAGE_NAME rayterm)
set(CPACK_PACKAGE_VENDOR "the rayterm authors")
set(CPACK_PACKAGE_CONTACT "rayterm maintainers <rayterm@example.org>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "raycaster that draws 3-D scenes in the terminal")
# The extended description, lines under 80 columns as lintian asks.
string(CONCAT CPACK_PACKAGE_DESCRIPTION
       "rayterm casts rays through a projection window, intersects analytic\n"
       "shapes and triangle meshes, shades them with the Phong model and hard\n"
       "shadows, and draws the picture in the terminal's character grid, in\n"
       "colour or as glyphs. Its viewer moves the camera and the objects;\n"
       "render writes one frame, trace prints a ray's hit as JSON.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)

set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${CPACK_PACKAGE_CONTACT}")
# The dependencies (libc6, libstdc++6, libgcc-s1) from the binary, by dpkg-shlibdeps.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
# Compress the manual page and add the changelog (of a native package), as Debian policy asks.
set(CPACK_RAYTERM_CHANGELOG ${PROJECT_SOURCE_DIR}/packaging/changelog)
set(CPACK_PRE_BUILD_SCRIPTS ${PROJECT_SOURCE_DIR}/cmake/deb_pre_build.cmake)
set(CPACK_GENERATOR TGZ)
include(CPack)
