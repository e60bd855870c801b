// POSIX terminal plumbing (see tty.h).
//
// The signal handlers may run at any instruction, so everything they touch is prepared
// beforehand in static storage: the saved and the raw termios, the enter and leave byte
// strings, the fds. A handler calls only async-signal-safe functions (POSIX.1-2017, 2.4.3):
// write, poll, fcntl, tcsetattr, tcflush, tcgetpgrp, getpgrp, sigaction, sigprocmask, raise.
// The static data is written only while the handled signals are blocked.
//
// While the session is on, the output is non-blocking (O_NONBLOCK, put back on leaving), so a
// terminal that reads slowly never stops the viewer: it sends what the terminal takes and
// keeps handling input.
#include "platform/tty.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace rt {

namespace tty {

std::string session_enter_sequence() {
  std::string bytes;
  for (const ModeStep& step : kSessionModes) {
    bytes += step.set ? dec_set(step.mode) : dec_reset(step.mode);
  }
  return bytes;
}

std::string session_leave_sequence() {
  // First end a synchronized update and reset the colours, in case a signal arrived in the
  // middle of writing a frame; then undo the session's modes in reverse order.
  std::string bytes = sync_end() + sgr_reset();
  for (auto step = kSessionModes.rbegin(); step != kSessionModes.rend(); ++step) {
    bytes += step->set ? dec_reset(step->mode) : dec_set(step->mode);
  }
  return bytes;
}

}  // namespace tty

// Free functions.

bool is_terminal(int fd) { return ::isatty(fd) == 1; }

std::optional<TerminalSize> terminal_size(int fd) {
  winsize size{};
  if (::ioctl(fd, TIOCGWINSZ, &size) != 0 || size.ws_col == 0 || size.ws_row == 0) {
    return std::nullopt;
  }
  return TerminalSize{size.ws_col, size.ws_row};
}

std::optional<CellPixelSize> cell_pixel_size(int fd) {
  winsize size{};
  if (::ioctl(fd, TIOCGWINSZ, &size) != 0 || size.ws_col == 0 || size.ws_row == 0) {
    return std::nullopt;
  }
  const int width = size.ws_xpixel / size.ws_col, height = size.ws_ypixel / size.ws_row;
  if (width <= 0 || height <= 0) return std::nullopt;
  return CellPixelSize{width, height};
}

bool write_all(int fd, std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t written = ::write(fd, bytes.data(), bytes.size());
    if (written >= 0) {
      bytes.remove_prefix(static_cast<std::size_t>(written));
    } else if (errno == EAGAIN || errno == EWOULDBLOCK) {
      pollfd writable{fd, POLLOUT, 0};  // A non-blocking fd is full: wait until it drains.
      if (::poll(&writable, 1, -1) < 0 && errno != EINTR) return false;
    } else if (errno != EINTR) {
      return false;
    }
  }
  return true;
}

std::optional<std::size_t> write_available(int fd, std::string_view bytes) {
  std::size_t sent = 0;
  while (sent < bytes.size()) {
    const ssize_t written = ::write(fd, bytes.data() + sent, bytes.size() - sent);
    if (written >= 0) {
      sent += static_cast<std::size_t>(written);
    } else if (errno == EAGAIN || errno == EWOULDBLOCK) {
      break;  // The terminal has no room now; the caller tries again when it has.
    } else if (errno != EINTR) {
      return std::nullopt;
    }
  }
  return sent;
}

std::optional<std::string> read_input(int fd) {
  char buffer[4096];
  const ssize_t count = ::read(fd, buffer, sizeof buffer);
  if (count > 0) return std::string(buffer, static_cast<std::size_t>(count));
  if (count < 0 && (errno == EINTR || errno == EAGAIN || errno == EWOULDBLOCK)) {
    return std::string();
  }
  return std::nullopt;
}

namespace {

void drain(int fd) {
  char buffer[64];
  while (::read(fd, buffer, sizeof buffer) > 0) {
  }
}

}  // namespace

WaitResult wait_for_input(int fd, std::optional<std::chrono::milliseconds> timeout,
                          int wake_fd, int output_fd) {
  // Unused slots have fd -1, which poll skips.
  pollfd fds[3] = {{fd, POLLIN, 0}, {wake_fd, POLLIN, 0}, {output_fd, POLLOUT, 0}};
  const nfds_t count = 3;
  const int timeout_ms =
      timeout ? static_cast<int>(std::clamp<std::chrono::milliseconds::rep>(timeout->count(),
                                                                          0, INT_MAX))
              : -1;
  const int ready = ::poll(fds, count, timeout_ms);
  if (ready < 0) return errno == EINTR ? WaitResult::Signal : WaitResult::Error;
  if (ready == 0) return WaitResult::Timeout;
  if (wake_fd >= 0 && fds[1].revents != 0) drain(wake_fd);
  // POLLHUP, POLLERR and POLLNVAL count as input: the read that follows reports the end.
  if (fds[0].revents != 0) return WaitResult::Input;
  return fds[2].revents != 0 ? WaitResult::Output : WaitResult::Signal;
}

// The session's static state, shared with the signal handlers.

namespace {

constexpr std::size_t kSequenceCapacity = 128;

struct RestoreData {
  int input_fd = -1;
  int output_fd = -1;
  termios saved{};  // As found; put back on leaving.
  termios raw{};    // Ours.
  char enter[kSequenceCapacity] = {};
  std::size_t enter_size = 0;
  char leave[kSequenceCapacity] = {};
  std::size_t leave_size = 0;
  int output_flags = -1;  // The output's file status flags as found (F_GETFL).
  int wake_read = -1;  // The self-pipe: handlers write a byte, poll wakes up.
  int wake_write = -1;
};

RestoreData g_restore;
bool g_session_open = false;  // Touched only outside handlers.
volatile std::sig_atomic_t g_entered = 0;  // Raw mode and the session modes are on.
volatile std::sig_atomic_t g_resized = 0;
volatile std::sig_atomic_t g_continued = 0;

// Every signal whose default action ends the process, so that none leaves the terminal in
// raw mode and the alternate screen: a CPU limit (`ulimit -t` sends SIGXCPU), a stray
// `kill -USR1`, an alarm nobody asked for. SIGPIPE and SIGXFSZ are not here: they are
// ignored, and become write errors (output_file.h). SIGKILL and SIGSTOP cannot be caught.
constexpr int kFatalSignals[] = {
    SIGINT,  SIGTERM, SIGHUP,  SIGQUIT, SIGSEGV, SIGABRT,   SIGBUS,  SIGFPE,  SIGILL,
    SIGTRAP, SIGSYS,  SIGUSR1, SIGUSR2, SIGALRM, SIGVTALRM, SIGPROF, SIGXCPU,
#ifdef SIGPOLL
    SIGPOLL,  // SIGIO on Linux.
#elif defined(SIGIO)
    SIGIO,
#endif
#ifdef SIGSTKFLT
    SIGSTKFLT,
#endif
#ifdef SIGPWR
    SIGPWR,
#endif
};
constexpr int kOtherSignals[] = {SIGTSTP, SIGCONT, SIGWINCH};
constexpr std::size_t kFatalCount = sizeof kFatalSignals / sizeof kFatalSignals[0];
constexpr std::size_t kHandledCount = kFatalCount + std::size(kOtherSignals);
constexpr std::array<int, kHandledCount> kHandledSignals = [] {
  std::array<int, kHandledCount> all{};
  std::copy(std::begin(kFatalSignals), std::end(kFatalSignals), all.begin());
  std::copy(std::begin(kOtherSignals), std::end(kOtherSignals), all.begin() + kFatalCount);
  return all;
}();
struct sigaction g_previous_actions[kHandledCount];
struct sigaction g_stop_action;

// The fatal handlers run on their own stack so that a stack overflow still restores.
constexpr std::size_t kAltStackBytes = 64 * 1024;
alignas(16) char g_alt_stack[kAltStackBytes];
stack_t g_previous_alt_stack;

sigset_t handled_set() {
  sigset_t set;
  sigemptyset(&set);
  for (const int sig : kHandledSignals) sigaddset(&set, sig);
  return set;
}

// Raw mode: no echo, no line editing, no signals or flow control from keys, 8-bit bytes,
// read() returns as soon as one byte is there. Output processing is left as it was.
termios make_raw(termios t) {
  t.c_iflag &= ~static_cast<tcflag_t>(IGNBRK | BRKINT | PARMRK | ISTRIP | INLCR | IGNCR |
                                      ICRNL | IXON);
  t.c_lflag &= ~static_cast<tcflag_t>(ECHO | ECHONL | ICANON | ISIG | IEXTEN);
  t.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB);
  t.c_cflag |= CS8;
  t.c_cc[VMIN] = 1;
  t.c_cc[VTIME] = 0;
  return t;
}

void copy_sequence(const std::string& bytes, char (&out)[kSequenceCapacity],
                   std::size_t& size) {
  size = std::min(bytes.size(), kSequenceCapacity);
  std::memcpy(out, bytes.data(), size);
}

// --- Async-signal-safe from here to the handlers' end. ---

// Writes all it can; on a full non-blocking output it waits up to kLeaveWaitMs for room at
// each step, so that leaving never hangs on a terminal that has stopped reading. True when
// every byte was written.
constexpr int kLeaveWaitMs = 250;

bool write_raw(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t written = ::write(fd, data, size);
    if (written < 0) {
      if (errno == EINTR) continue;
      pollfd writable{fd, POLLOUT, 0};
      if ((errno == EAGAIN || errno == EWOULDBLOCK) && ::poll(&writable, 1, kLeaveWaitMs) > 0) {
        continue;
      }
      return false;  // Nothing more can be done from here.
    }
    data += written;
    size -= static_cast<std::size_t>(written);
  }
  return true;
}

// Undoes enter_terminal, in reverse: the modes, the output's flags, then the termios. A frame
// cut short needs nothing first: the leave sequence opens with ESC, which ends any sequence
// the terminal was in the middle of. But a terminal that has stopped reading (a pty nobody
// drains, a stalled ssh client) may have no room left for the leave sequence: then the
// output it has not read yet, frames that would vanish with the alternate screen anyway, is
// discarded (tcflush) and the sequence written again, so that it is the last thing the
// terminal reads when it resumes.
void leave_terminal() {
  if (g_entered == 0) return;
  g_entered = 0;
  if (!write_raw(g_restore.output_fd, g_restore.leave, g_restore.leave_size)) {
    ::tcflush(g_restore.output_fd, TCOFLUSH);
    write_raw(g_restore.output_fd, g_restore.leave, g_restore.leave_size);
  }
  if (g_restore.output_flags >= 0) ::fcntl(g_restore.output_fd, F_SETFL, g_restore.output_flags);
  ::tcsetattr(g_restore.input_fd, TCSAFLUSH, &g_restore.saved);
}

bool enter_terminal() {
  if (::tcsetattr(g_restore.input_fd, TCSAFLUSH, &g_restore.raw) != 0) return false;
  if (g_restore.output_flags >= 0) {
    ::fcntl(g_restore.output_fd, F_SETFL, g_restore.output_flags | O_NONBLOCK);
  }
  write_raw(g_restore.output_fd, g_restore.enter, g_restore.enter_size);
  g_entered = 1;
  return true;
}

// A background job must not take the terminal (tcsetattr would stop it with SIGTTOU); a
// terminal that is not our controlling one (tcgetpgrp fails) has no foreground to wait for.
bool in_foreground() {
  const pid_t foreground = ::tcgetpgrp(g_restore.input_fd);
  return foreground == -1 || foreground == ::getpgrp();
}

void wake() {
  if (g_restore.wake_write < 0) return;
  const char byte = 0;
  const ssize_t ignored = ::write(g_restore.wake_write, &byte, 1);  // Full pipe: awake anyway.
  (void)ignored;
}

void set_default_and_unblock(int sig) {
  struct sigaction default_action {};
  default_action.sa_handler = SIG_DFL;
  sigemptyset(&default_action.sa_mask);
  ::sigaction(sig, &default_action, nullptr);
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, sig);
  ::sigprocmask(SIG_UNBLOCK, &set, nullptr);
}

// SIGINT, SIGTERM, SIGHUP, a crash, any other of kFatalSignals: restore, then let the default
// action end the process, so its status says which signal it was.
void on_fatal_signal(int sig) {
  leave_terminal();
  set_default_and_unblock(sig);
  ::raise(sig);
}

// SIGTSTP: restore and stop; once continued, take the terminal back.
void on_stop_signal(int) {
  const int saved_errno = errno;
  leave_terminal();
  set_default_and_unblock(SIGTSTP);
  ::raise(SIGTSTP);  // Stops here until SIGCONT (ignored in an orphaned process group).
  ::sigaction(SIGTSTP, &g_stop_action, nullptr);
  if (g_entered == 0 && in_foreground()) enter_terminal();
  g_continued = 1;
  wake();
  errno = saved_errno;
}

// SIGCONT, also after a SIGSTOP we did not see coming: the screen needs a redraw, and raw
// mode may have been reset by the shell.
void on_continue_signal(int) {
  const int saved_errno = errno;
  if (in_foreground()) {
    if (g_entered == 0) {
      enter_terminal();
    } else {
      ::tcsetattr(g_restore.input_fd, TCSAFLUSH, &g_restore.raw);
    }
  }
  g_continued = 1;
  wake();
  errno = saved_errno;
}

void on_resize_signal(int) {
  const int saved_errno = errno;
  g_resized = 1;
  wake();
  errno = saved_errno;
}

// --- End of the async-signal-safe part. ---

bool is_fatal(int sig) {
  return std::find(std::begin(kFatalSignals), std::end(kFatalSignals), sig) !=
         std::end(kFatalSignals);
}

void install_handlers() {
  stack_t alt_stack{};
  alt_stack.ss_sp = g_alt_stack;
  alt_stack.ss_size = kAltStackBytes;
  ::sigaltstack(&alt_stack, &g_previous_alt_stack);

  for (std::size_t i = 0; i < kHandledCount; ++i) {
    const int sig = kHandledSignals[i];
    // A signal that ends the process but was ignored when rayterm started (`nohup`,
    // `trap '' USR1`) stays ignored, as the one who started it asked.
    ::sigaction(sig, nullptr, &g_previous_actions[i]);
    if (is_fatal(sig) && g_previous_actions[i].sa_handler == SIG_IGN) continue;
    struct sigaction action {};
    action.sa_mask = handled_set();  // Handlers never interrupt each other.
    action.sa_flags = SA_RESTART;
    if (is_fatal(sig)) {
      action.sa_handler = on_fatal_signal;
      action.sa_flags |= SA_ONSTACK;
    } else if (sig == SIGTSTP) {
      action.sa_handler = on_stop_signal;
      g_stop_action = action;
    } else if (sig == SIGCONT) {
      action.sa_handler = on_continue_signal;
    } else {
      action.sa_handler = on_resize_signal;
    }
    ::sigaction(sig, &action, &g_previous_actions[i]);
  }
}

void uninstall_handlers() {
  for (std::size_t i = kHandledCount; i-- > 0;) {
    ::sigaction(kHandledSignals[i], &g_previous_actions[i], nullptr);
  }
  ::sigaltstack(&g_previous_alt_stack, nullptr);
}

void close_wake_pipe() {
  ::close(g_restore.wake_read);
  ::close(g_restore.wake_write);
  g_restore.wake_read = -1;
  g_restore.wake_write = -1;
}

}  // namespace

TerminalSession::TerminalSession(int input_fd, int output_fd, SessionOptions options)
    : input_fd_(input_fd), output_fd_(output_fd), handle_signals_(options.handle_signals) {
  if (g_session_open) throw std::logic_error("rt::TerminalSession: a session is already open");

  // Step 1: what the terminal is like now, and the self-pipe.
  termios saved{};
  if (::tcgetattr(input_fd, &saved) != 0) {
    throw std::system_error(errno, std::generic_category(), "tcgetattr");
  }
  int wake[2];
  if (::pipe(wake) != 0) throw std::system_error(errno, std::generic_category(), "pipe");
  for (const int fd : wake) {
    ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
    ::fcntl(fd, F_SETFD, FD_CLOEXEC);
  }

  // Step 2: with the handled signals held back, prepare the restore data, install the
  // handlers, and enter raw mode and the session modes. A signal that came meanwhile is
  // delivered on unblocking, and then restores like any other.
  const sigset_t handled = handled_set();
  sigset_t previous_mask;
  ::pthread_sigmask(SIG_BLOCK, &handled, &previous_mask);

  g_restore.input_fd = input_fd;
  g_restore.output_fd = output_fd;
  g_restore.saved = saved;
  g_restore.raw = make_raw(saved);
  g_restore.output_flags = ::fcntl(output_fd, F_GETFL);
  const bool modes = options.screen_modes;
  copy_sequence(modes ? tty::session_enter_sequence() : "", g_restore.enter, g_restore.enter_size);
  copy_sequence(modes ? tty::session_leave_sequence() : "", g_restore.leave, g_restore.leave_size);
  g_restore.wake_read = wake[0];
  g_restore.wake_write = wake[1];
  g_resized = 0;
  g_continued = 0;

  if (handle_signals_) install_handlers();
  if (!enter_terminal()) {
    const int error = errno;
    if (handle_signals_) uninstall_handlers();
    close_wake_pipe();
    ::pthread_sigmask(SIG_SETMASK, &previous_mask, nullptr);
    throw std::system_error(error, std::generic_category(), "tcsetattr");
  }
  g_session_open = true;
  ::pthread_sigmask(SIG_SETMASK, &previous_mask, nullptr);
}

TerminalSession::~TerminalSession() {
  // The constructor's steps in reverse, with the handlers held back so none sees half.
  const sigset_t handled = handled_set();
  sigset_t previous_mask;
  ::pthread_sigmask(SIG_BLOCK, &handled, &previous_mask);
  leave_terminal();
  if (handle_signals_) uninstall_handlers();
  close_wake_pipe();
  g_session_open = false;
  ::pthread_sigmask(SIG_SETMASK, &previous_mask, nullptr);
}

WaitResult TerminalSession::wait_for_input(std::optional<std::chrono::milliseconds> timeout,
                                           bool output_pending) {
  return rt::wait_for_input(input_fd_, timeout, g_restore.wake_read,
                            output_pending ? output_fd_ : -1);
}

bool TerminalSession::take_resized() {
  if (g_resized == 0) return false;
  g_resized = 0;
  return true;
}

bool TerminalSession::take_redraw() {
  if (g_continued == 0) return false;
  g_continued = 0;
  return true;
}

void TerminalSession::suspend() {
  if (handle_signals_) {
    ::raise(SIGTSTP);  // on_stop_signal does the rest.
    return;
  }
  leave_terminal();
  ::raise(SIGTSTP);
  if (g_entered == 0) enter_terminal();
  g_continued = 1;
}

}  // namespace rt
