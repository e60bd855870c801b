rayterm_add_test(terminal
  SOURCES
    glyph_ramp_test.cpp
    ansi_test.cpp
    palette_test.cpp
    detect_test.cpp
  LIBS rayterm_terminal
)
