rayterm_add_test(terminal
  SOURCES
    glyph_ramp_test.cpp
    cell_grid_test.cpp
    ansi_test.cpp
    palette_test.cpp
    detect_test.cpp
    cell_encoder_test.cpp
    frame_encoder_test.cpp
    decode_test.cpp
    terminal_model.cpp
  LIBS rayterm_terminal Threads::Threads
)
