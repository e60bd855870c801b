# Image -> character cells -> bytes. Pure: no terminal I/O. Knows images, not shapes: it uses
# only render/image.h, a header over math, so it links math and not the renderer.
add_library(rayterm_terminal STATIC
  srgb.cpp
  glyph_ramp.cpp
  ascii.cpp
  ansi.cpp
  palette.cpp
  detect.cpp
  cell_grid.cpp
  mosaic.cpp
  cell_encoder.cpp
  frame_encoder.cpp
  decode.cpp
)
target_link_libraries(rayterm_terminal PUBLIC rayterm_math)
target_include_directories(rayterm_terminal PUBLIC ${PROJECT_SOURCE_DIR}/src)
