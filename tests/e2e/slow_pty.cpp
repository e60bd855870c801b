// The viewer on a terminal that stops reading: a pseudo-terminal whose master side this
// program never reads while it sends rayterm a burst of orbit keys (each a new frame, more
// than the pty buffers) and then `q`. rayterm must still read the `q` and exit at once, with
// the terminal as it was: termios restored and the output blocking again, and the session's
// leave sequence (alternate screen off, mouse off, cursor shown) the last bytes in the pty,
// so that a terminal that resumes reading is restored too.
//
// usage: slow_pty RAYTERM SCENE. Exit 0 on success, 1 on a failure, 77 when no pty can be
// made here.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/ioctl.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>

#include "platform/tty.h"

namespace {

using namespace std::chrono_literals;

// A hang, not a speed: rayterm gets this long to quit after `q` (it takes milliseconds).
constexpr auto kQuitWithin = 10s;

int fail(const char* what) {
  std::printf("FAIL: %s\n", what);
  return 1;
}

void send(int master, const std::string& bytes) {
  if (::write(master, bytes.data(), bytes.size()) != static_cast<ssize_t>(bytes.size())) {
    std::printf("note: a key write was short\n");
  }
}

// Waits for the child to end, up to `limit`; its wait status, or -1 on a timeout.
int wait_for(pid_t child, std::chrono::milliseconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    int status = 0;
    if (::waitpid(child, &status, WNOHANG) == child) return status;
    std::this_thread::sleep_for(10ms);
  }
  return -1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) return fail("usage: slow_pty RAYTERM SCENE");
  // Step 1: the pty, 200x60 (frames larger than what a pty buffers), and its settings before
  // rayterm.
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  if (master < 0 || ::grantpt(master) != 0 || ::unlockpt(master) != 0) {
    std::printf("SKIP: no pseudo-terminal: %s\n", std::strerror(errno));
    return 77;
  }
  const int slave = ::open(::ptsname(master), O_RDWR | O_NOCTTY);
  if (slave < 0) return fail("cannot open the pty's slave side");
  const winsize size{60, 200, 0, 0};
  ::ioctl(master, TIOCSWINSZ, &size);
  termios before{};
  ::tcgetattr(slave, &before);
  const int flags_before = ::fcntl(slave, F_GETFL);

  // Step 2: rayterm on the slave side, in colour, so each frame is many kilobytes.
  const pid_t child = ::fork();
  if (child == 0) {
    ::dup2(slave, STDIN_FILENO);
    ::dup2(slave, STDOUT_FILENO);
    ::setenv("TERM", "xterm-256color", 1);
    ::setenv("COLORTERM", "truecolor", 1);
    ::execl(argv[1], argv[1], argv[2], "--color", "truecolor", static_cast<char*>(nullptr));
    std::_Exit(127);
  }

  // Step 3: orbit keys in bursts, never reading the master, then `q`.
  std::this_thread::sleep_for(300ms);
  for (int burst = 0; burst < 40; ++burst) {
    send(master, "\x1b[C");  // Right: orbit one step, a new frame
    std::this_thread::sleep_for(25ms);
  }
  send(master, "q");
  const int status = wait_for(child, kQuitWithin);
  if (status == -1) {
    ::kill(child, SIGKILL);
    ::waitpid(child, nullptr, 0);
    return fail("rayterm did not quit after q while its output was not read");
  }

  // Step 4: the terminal as it was.
  int failures = 0;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) failures += fail("exit status not 0");
  termios after{};
  ::tcgetattr(slave, &after);
  if (after.c_lflag != before.c_lflag || after.c_iflag != before.c_iflag ||
      after.c_oflag != before.c_oflag || after.c_cflag != before.c_cflag) {
    failures += fail("termios not restored");
  }
  if (::fcntl(slave, F_GETFL) != flags_before) failures += fail("file flags not restored");
  // What the pty still holds, read now that nobody writes: it ends with the leave sequence.
  ::fcntl(master, F_SETFL, ::fcntl(master, F_GETFL) | O_NONBLOCK);
  std::string left;
  char buffer[65536];
  for (ssize_t count; (count = ::read(master, buffer, sizeof buffer)) > 0;) {
    left.append(buffer, static_cast<std::size_t>(count));
  }
  const std::string leave = rt::tty::session_leave_sequence();
  const bool ends_with_leave =
      left.size() >= leave.size() && left.substr(left.size() - leave.size()) == leave;
  if (!ends_with_leave) {
    std::printf("note: %zu bytes left in the pty\n", left.size());
    failures += fail("the pty does not end with the leave sequence");
  }
  if (failures == 0) {
    std::printf("ok: q quit while the output was not read; terminal restored, %zu bytes left\n",
                left.size());
  }
  return failures == 0 ? 0 : 1;
}
