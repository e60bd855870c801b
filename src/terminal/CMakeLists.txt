# Image -> character cells -> bytes. Pure: no terminal I/O. Knows images, not shapes.
add_library(rayterm_terminal STATIC
  glyph_ramp.cpp
  ascii.cpp
)
target_link_libraries(rayterm_terminal PUBLIC rayterm_render)
