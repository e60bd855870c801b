# Terminal input bytes -> key and mouse events. Pure: no I/O; used only by app.
add_library(rayterm_input STATIC
  event.cpp
  input_decoder.cpp
  terminfo.cpp
)
target_include_directories(rayterm_input PUBLIC ${PROJECT_SOURCE_DIR}/src)
