rayterm_add_test(terminal
  SOURCES
    glyph_ramp_test.cpp
  LIBS rayterm_terminal
)
