# The terminal as a POSIX device: termios, signals, ioctl, poll; the process's resource use
# (getrusage); the terminal's terminfo file. The only non-portable code; used only by app and
# bench.
add_library(rayterm_platform STATIC
  tty.cpp
  resources.cpp
  output_file.cpp
  terminfo_file.cpp
)
target_include_directories(rayterm_platform PUBLIC ${PROJECT_SOURCE_DIR}/src)
# It names the DEC modes with terminal/ansi.h, the one place escape sequences are built.
target_link_libraries(rayterm_platform PUBLIC rayterm_terminal Threads::Threads)
