// The terminal as a POSIX device: raw mode, screen modes, size, signals, waiting and I/O.
// The only non-portable code in rayterm (termios, signals, ioctl, poll).
//
// `TerminalSession` is a guard: its constructor saves the termios settings, enters raw mode,
// then sets the DEC private modes of kSessionModes in order; its destructor undoes the modes
// in reverse order and puts the saved termios back exactly. The same restore runs, async-
// signal-safely, on every way out the process can take:
//
//   SIGINT SIGTERM SIGHUP SIGQUIT   restore, then die by the signal (the shell sees 128+sig)
//   SIGSEGV SIGABRT SIGBUS SIGFPE   restore, then the default action (core dump), re-raised
//   SIGILL
//   SIGTSTP                         restore, then stop; on SIGCONT (`fg`) re-enter raw mode
//                                   and the modes, and flag a redraw
//   SIGWINCH                        flag a resize and wake wait_for_input
//
// Raw mode turns ISIG off, so Ctrl-C and Ctrl-Z arrive as the bytes 0x03 and 0x1A (the
// decoder's Ctrl+c and Ctrl+z) instead of signals: the viewer quits on Ctrl+c and calls
// suspend() on Ctrl+z. Output post-processing (OPOST) stays on, so "\n" still returns the
// carriage.
#pragma once

#include <array>
#include <chrono>
#include <optional>
#include <string>
#include <string_view>

#include "terminal/ansi.h"

namespace rt {

namespace tty {

// The DEC private modes are named once, in terminal/ansi.h (DecMode, dec_set, dec_reset).
using rt::DecMode;

// One step of entering a session: set or reset a mode. Leaving applies the inverse steps in
// reverse order.
struct ModeStep {
  DecMode mode;
  bool set;
};

// The alternate screen, the cursor hidden, mouse buttons, drag and SGR reports, in order.
inline constexpr std::array kSessionModes{
    ModeStep{DecMode::AltScreen, true},    ModeStep{DecMode::CursorVisible, false},
    ModeStep{DecMode::MouseButtons, true}, ModeStep{DecMode::MouseDrag, true},
    ModeStep{DecMode::MouseSgr, true},
};

// The bytes entering kSessionModes, and those leaving them: the end of any synchronized
// update and an SGR reset (a signal may cut a frame short), then the inverses in reverse order.
std::string session_enter_sequence();
std::string session_leave_sequence();

}  // namespace tty

struct TerminalSize {
  int cols = 0;
  int rows = 0;
  friend constexpr bool operator==(const TerminalSize&, const TerminalSize&) = default;
};

// True when `fd` is a terminal.
bool is_terminal(int fd);

// The size of the terminal on `fd` in cells (ioctl TIOCGWINSZ); nullopt if `fd` is not a
// terminal or reports a zero size.
std::optional<TerminalSize> terminal_size(int fd);

// The size of one cell in pixels, from the pixel size TIOCGWINSZ reports divided by the
// cells; nullopt when the terminal reports no pixels (many do not, and ssh may not pass them).
struct CellPixelSize {
  int width = 0;
  int height = 0;
};
std::optional<CellPixelSize> cell_pixel_size(int fd);

// Writes all of `bytes` to `fd`: one write() when the kernel takes it all, looping on
// partial writes, EINTR and (for a non-blocking fd) EAGAIN. False on any other error.
bool write_all(int fd, std::string_view bytes);

// Writes as much of `bytes` as `fd` takes now without waiting (the session's output is
// non-blocking), looping on EINTR and partial writes: the count written, possibly 0 when the
// terminal has no room, or nullopt on an error.
std::optional<std::size_t> write_available(int fd, std::string_view bytes);

// What is available on `fd` now, up to 4 KiB: the bytes (empty if interrupted or nothing is
// ready on a non-blocking fd), or nullopt at end of input or on an error.
std::optional<std::string> read_input(int fd);

enum class WaitResult {
  Input,    // `fd` is readable (or hung up: read_input then reports the end)
  Signal,   // woken by a signal (the wake fd or EINTR) with no input
  Timeout,  // `timeout` passed
  Output,   // no input, but `output_fd` can take bytes again
  Error,    // poll failed
};

// Sleeps in poll() until `fd` is readable, `wake_fd` (if >= 0) is readable, a signal arrives
// or `timeout` passes (nullopt: no timeout), or `output_fd` (if >= 0) is writable. Bytes on
// `wake_fd` are drained.
WaitResult wait_for_input(int fd, std::optional<std::chrono::milliseconds> timeout,
                          int wake_fd = -1, int output_fd = -1);

struct SessionOptions {
  // Install the signal handlers described at the top; off, only the destructor restores.
  bool handle_signals = true;
  // Enter kSessionModes (and leave them); off, raw mode only, for a moment of questions to
  // the terminal with nothing on the screen changed.
  bool screen_modes = true;
};

// The terminal session guard (see the top of this file). One at a time per process: its
// restore data lives in static storage for the signal handlers. The constructor throws
// std::system_error when `input_fd` is not a terminal or a system call fails, and
// std::logic_error when a session is already open; it then leaves everything as it was.
class TerminalSession {
 public:
  TerminalSession(int input_fd, int output_fd, SessionOptions options = {});
  ~TerminalSession();
  TerminalSession(const TerminalSession&) = delete;
  TerminalSession& operator=(const TerminalSession&) = delete;

  int input_fd() const { return input_fd_; }
  int output_fd() const { return output_fd_; }

  // wait_for_input on the session's input, also woken by SIGWINCH and SIGCONT, and (when
  // `output_pending`) by room on the output. After any result, check take_resized() and
  // take_redraw().
  WaitResult wait_for_input(std::optional<std::chrono::milliseconds> timeout,
                            bool output_pending = false);

  // True once after each SIGWINCH: query terminal_size and re-render.
  bool take_resized();

  // True once after the process was continued (SIGCONT, e.g. `fg` after Ctrl-Z): the
  // screen was lost, so redraw it in full.
  bool take_redraw();

  // Ctrl-Z: restores the terminal and stops the process (SIGTSTP); returns once continued,
  // with raw mode and the screen modes back and take_redraw() set.
  void suspend();

 private:
  int input_fd_;
  int output_fd_;
  bool handle_signals_;
};

}  // namespace rt
