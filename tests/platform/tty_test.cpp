// Tests of src/platform/tty.cpp on a pseudo-terminal made here (posix_openpt), so no live
// terminal or external tool is needed. Signal paths run in a forked child, and the parent
// checks what the child left behind on the shared terminal.
#include "platform/tty.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/ioctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "harness/test.h"

namespace {

using namespace std::chrono_literals;
using rt::DecMode;

const std::string kEsc = "\x1b";
const std::string kCsi = kEsc + "[";

// A pseudo-terminal pair: we play the terminal emulator on `master`; the code under test
// gets `slave`, which is not our controlling terminal (O_NOCTTY).
struct Pty {
  int master = -1;
  int slave = -1;

  Pty() {
    master = ::posix_openpt(O_RDWR | O_NOCTTY);
    REQUIRE(master >= 0);
    REQUIRE(::grantpt(master) == 0);
    REQUIRE(::unlockpt(master) == 0);
    const char* name = ::ptsname(master);
    REQUIRE(name != nullptr);
    slave = ::open(name, O_RDWR | O_NOCTTY);
    REQUIRE(slave >= 0);
    ::fcntl(master, F_SETFL, ::fcntl(master, F_GETFL) | O_NONBLOCK);
  }
  ~Pty() {
    ::close(slave);
    ::close(master);
  }
  Pty(const Pty&) = delete;
  Pty& operator=(const Pty&) = delete;

  // What the slave side wrote, read until `expected_size` bytes came or a second passed.
  std::string read_output(std::size_t expected_size) const {
    std::string out;
    for (int waits = 0; out.size() < expected_size && waits < 100; ++waits) {
      pollfd readable{master, POLLIN, 0};
      if (::poll(&readable, 1, 10) <= 0) continue;
      char buffer[1024];
      const ssize_t n = ::read(master, buffer, sizeof buffer);
      if (n > 0) out.append(buffer, static_cast<std::size_t>(n));
    }
    return out;
  }
};

termios attributes(int fd) {
  termios t{};
  REQUIRE(::tcgetattr(fd, &t) == 0);
  return t;
}

bool same_termios(const termios& a, const termios& b) {
  return a.c_iflag == b.c_iflag && a.c_oflag == b.c_oflag && a.c_cflag == b.c_cflag &&
         a.c_lflag == b.c_lflag && std::memcmp(a.c_cc, b.c_cc, sizeof a.c_cc) == 0 &&
         ::cfgetispeed(&a) == ::cfgetispeed(&b) && ::cfgetospeed(&a) == ::cfgetospeed(&b);
}

std::string show(const std::string& bytes) {
  std::string text;
  for (const char c : bytes) text += c == kEsc[0] ? std::string("\\x1b") : std::string(1, c);
  return text;
}

struct ModeCase {
  DecMode mode;
  std::string set;
  std::string reset;
};

}  // namespace

TEST(DecMode, SetAndResetSequences) {
  const std::vector<ModeCase> cases = {
      {DecMode::CursorVisible, kCsi + "?25h", kCsi + "?25l"},
      {DecMode::MouseButtons, kCsi + "?1000h", kCsi + "?1000l"},
      {DecMode::MouseDrag, kCsi + "?1002h", kCsi + "?1002l"},
      {DecMode::MouseAnyMotion, kCsi + "?1003h", kCsi + "?1003l"},
      {DecMode::MouseSgr, kCsi + "?1006h", kCsi + "?1006l"},
      {DecMode::AltScreen, kCsi + "?1049h", kCsi + "?1049l"},
      {DecMode::SyncOutput, kCsi + "?2026h", kCsi + "?2026l"},
  };
  for (const ModeCase& c : cases) {
    CHECK_EQ(show(rt::dec_set(c.mode)), show(c.set));
    CHECK_EQ(show(rt::dec_reset(c.mode)), show(c.reset));
  }
}

TEST(DecMode, SessionLeavesTheModesInReverseOrder) {
  CHECK_EQ(show(rt::tty::session_enter_sequence()),
           show(kCsi + "?1049h" + kCsi + "?25l" + kCsi + "?1000h" + kCsi + "?1002h" + kCsi +
                "?1006h"));
  CHECK_EQ(show(rt::tty::session_leave_sequence()),
           show(kCsi + "?2026l" + kCsi + "0m" + kCsi + "?1006l" + kCsi + "?1002l" + kCsi +
                "?1000l" + kCsi + "?25h" + kCsi +
                "?1049l"));
}

TEST(Tty, IsTerminalAndSize) {
  Pty pty;
  CHECK(rt::is_terminal(pty.slave));
  winsize size{};
  size.ws_col = 120;
  size.ws_row = 40;
  REQUIRE(::ioctl(pty.master, TIOCSWINSZ, &size) == 0);
  const std::optional<rt::TerminalSize> got = rt::terminal_size(pty.slave);
  REQUIRE(got.has_value());
  CHECK_EQ(got->cols, 120);
  CHECK_EQ(got->rows, 40);

  int pipe_fds[2];
  REQUIRE(::pipe(pipe_fds) == 0);
  CHECK(!rt::is_terminal(pipe_fds[0]));
  CHECK(!rt::terminal_size(pipe_fds[1]).has_value());
  ::close(pipe_fds[0]);
  ::close(pipe_fds[1]);
}

TEST(Tty, SessionRestoresTermiosExactlyAndWritesResetsLast) {
  Pty pty;
  const termios before = attributes(pty.slave);
  struct sigaction winch_before {};
  ::sigaction(SIGWINCH, nullptr, &winch_before);
  {
    rt::TerminalSession session(pty.slave, pty.slave);
    const termios during = attributes(pty.slave);
    CHECK((during.c_lflag & (ICANON | ECHO | ISIG | IEXTEN)) == 0);
    CHECK((during.c_iflag & (ICRNL | IXON)) == 0);
    CHECK_EQ(static_cast<int>(during.c_cc[VMIN]), 1);
    CHECK(!same_termios(before, during));
  }
  CHECK(same_termios(attributes(pty.slave), before));

  const std::string enter = rt::tty::session_enter_sequence();
  const std::string leave = rt::tty::session_leave_sequence();
  const std::string written = pty.read_output(enter.size() + leave.size());
  CHECK_EQ(show(written), show(enter + leave));
  CHECK(written.ends_with(leave));

  struct sigaction winch_after {};
  ::sigaction(SIGWINCH, nullptr, &winch_after);
  CHECK(winch_after.sa_handler == winch_before.sa_handler);
}

TEST(Tty, OneSessionAtATime) {
  Pty pty;
  rt::TerminalSession session(pty.slave, pty.slave);
  bool refused = false;
  try {
    rt::TerminalSession second(pty.slave, pty.slave);
  } catch (const std::logic_error&) {
    refused = true;
  }
  CHECK(refused);
}

TEST(Tty, SessionOnANonTerminalThrowsAndLeavesNoTrace) {
  int pipe_fds[2];
  REQUIRE(::pipe(pipe_fds) == 0);
  bool thrown = false;
  try {
    rt::TerminalSession session(pipe_fds[0], pipe_fds[1]);
  } catch (const std::system_error&) {
    thrown = true;
  }
  CHECK(thrown);
  Pty pty;  // And a session can be opened afterwards.
  rt::TerminalSession session(pty.slave, pty.slave);
  ::close(pipe_fds[0]);
  ::close(pipe_fds[1]);
}

TEST(Tty, WaitForInputWakesOnInputOnResizeAndTimesOut) {
  Pty pty;
  rt::TerminalSession session(pty.slave, pty.slave);
  CHECK(session.wait_for_input(10ms) == rt::WaitResult::Timeout);
  CHECK(!session.take_resized());

  ::raise(SIGWINCH);
  CHECK(session.wait_for_input(1s) == rt::WaitResult::Signal);
  CHECK(session.take_resized());
  CHECK(!session.take_resized());
  CHECK(session.wait_for_input(0ms) == rt::WaitResult::Timeout);  // The pipe was drained.

  REQUIRE(rt::write_all(pty.master, "q"));
  CHECK(session.wait_for_input(1s) == rt::WaitResult::Input);
  const std::optional<std::string> input = rt::read_input(pty.slave);
  REQUIRE(input.has_value());
  CHECK_EQ(*input, std::string("q"));
}

TEST(Tty, WriteAllDeliversALargeFrameThroughAPipe) {
  int pipe_fds[2];
  REQUIRE(::pipe(pipe_fds) == 0);
  std::string frame;
  for (int i = 0; i < (1 << 20); ++i) frame += static_cast<char>('a' + i % 26);
  std::string received;
  std::thread reader([&] {
    while (const std::optional<std::string> chunk = rt::read_input(pipe_fds[0])) {
      received += *chunk;
    }
  });
  CHECK(rt::write_all(pipe_fds[1], frame));
  ::close(pipe_fds[1]);
  reader.join();
  ::close(pipe_fds[0]);
  CHECK(received == frame);
  CHECK_EQ(received.size(), frame.size());
}

// In a child: open a session on the pty, then die by `sig`. The parent sees the child end by
// that signal, with the terminal restored and the resets written.
TEST(Tty, SignalsRestoreTheTerminalThenTakeTheirDefaultAction) {
  // Every signal whose default action ends the process (but SIGPIPE and SIGXFSZ, ignored).
  const int signals[] = {
      SIGINT,  SIGTERM, SIGHUP,  SIGQUIT, SIGABRT, SIGSEGV,   SIGBUS,  SIGFPE,  SIGILL,
      SIGTRAP, SIGSYS,  SIGUSR1, SIGUSR2, SIGALRM, SIGVTALRM, SIGPROF, SIGXCPU,
#ifdef SIGPOLL
      SIGPOLL,
#endif
#ifdef SIGSTKFLT
      SIGSTKFLT,
#endif
#ifdef SIGPWR
      SIGPWR,
#endif
  };
  const std::string enter = rt::tty::session_enter_sequence();
  const std::string leave = rt::tty::session_leave_sequence();
  for (const int sig : signals) {
    Pty pty;
    const termios before = attributes(pty.slave);
    const pid_t child = ::fork();
    REQUIRE(child >= 0);
    if (child == 0) {
      const rlimit no_core{0, 0};
      ::setrlimit(RLIMIT_CORE, &no_core);
      rt::TerminalSession session(pty.slave, pty.slave);
      ::raise(sig);
      ::_exit(99);  // Not reached.
    }
    int status = 0;
    REQUIRE(::waitpid(child, &status, 0) == child);
    CHECK(WIFSIGNALED(status));
    if (WIFSIGNALED(status)) CHECK_EQ(WTERMSIG(status), sig);
    CHECK(same_termios(attributes(pty.slave), before));
    CHECK_EQ(show(pty.read_output(enter.size() + leave.size())), show(enter + leave));
  }
}

// A signal ignored when the session opens (`nohup`, `trap '' USR1`) stays ignored: the child
// lives on past it, and the session still restores the terminal when it closes.
TEST(Tty, SignalsIgnoredBeforeTheSessionStayIgnored) {
  for (const int sig : {SIGHUP, SIGUSR1, SIGALRM}) {
    Pty pty;
    const termios before = attributes(pty.slave);
    const pid_t child = ::fork();
    REQUIRE(child >= 0);
    if (child == 0) {
      ::signal(sig, SIG_IGN);
      {
        rt::TerminalSession session(pty.slave, pty.slave);
        ::raise(sig);
      }
      struct sigaction after {};
      ::sigaction(sig, nullptr, &after);
      ::_exit(after.sa_handler == SIG_IGN ? 0 : 3);
    }
    int status = 0;
    REQUIRE(::waitpid(child, &status, 0) == child);
    CHECK(WIFEXITED(status));
    if (WIFEXITED(status)) CHECK_EQ(WEXITSTATUS(status), 0);
    CHECK(same_termios(attributes(pty.slave), before));
  }
}

// Ctrl-Z: suspend() restores and stops; SIGCONT brings raw mode back and asks for a redraw.
TEST(Tty, SuspendRestoresStopsAndResumesRaw) {
  Pty pty;
  const termios before = attributes(pty.slave);
  const std::string enter = rt::tty::session_enter_sequence();
  const std::string leave = rt::tty::session_leave_sequence();
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    ::setpgid(0, 0);  // Its own job, not orphaned, so the stop really happens.
    int code = 0;
    {
      rt::TerminalSession session(pty.slave, pty.slave);
      session.suspend();
      termios resumed{};
      ::tcgetattr(pty.slave, &resumed);
      if ((resumed.c_lflag & ICANON) != 0) code |= 1;
      if (!session.take_redraw()) code |= 2;
      if (session.take_redraw()) code |= 4;
    }
    ::_exit(code);
  }
  int status = 0;
  REQUIRE(::waitpid(child, &status, WUNTRACED) == child);
  REQUIRE(WIFSTOPPED(status));
  CHECK(same_termios(attributes(pty.slave), before));
  CHECK_EQ(show(pty.read_output(enter.size() + leave.size())), show(enter + leave));

  REQUIRE(::kill(child, SIGCONT) == 0);
  REQUIRE(::waitpid(child, &status, 0) == child);
  REQUIRE(WIFEXITED(status));
  CHECK_EQ(WEXITSTATUS(status), 0);
  CHECK(same_termios(attributes(pty.slave), before));
  CHECK_EQ(show(pty.read_output(enter.size() + leave.size())), show(enter + leave));
}
