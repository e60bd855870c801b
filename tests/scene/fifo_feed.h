// A FIFO fed from a child process, for the tests of readers that must work on a pipe as on
// a regular file (as `<(generate-scene)` or a device would give them).
#pragma once

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <string>

namespace rt_test {

// A new FIFO at `path`, in place of whatever was there; false when the system refuses one.
inline bool make_fifo(const std::string& path) {
  std::error_code ignored;
  std::filesystem::remove(path, ignored);
  return ::mkfifo(path.c_str(), 0600) == 0;
}

// Feeds the FIFO at `path` from a child process: `bytes`, then `filler` over and over until
// the reader closes its end (when `filler` is not empty). Returns the child, for waitpid.
inline pid_t feed_fifo(const std::string& path, const std::string& bytes,
                       const std::string& filler = {}) {
  const pid_t pid = fork();
  if (pid != 0) return pid;
  std::signal(SIGPIPE, SIG_IGN);
  const int fd = ::open(path.c_str(), O_WRONLY);
  for (bool first = true; fd >= 0 && (first || !filler.empty()); first = false) {
    const std::string& out = first ? bytes : filler;
    for (std::size_t at = 0; at < out.size();) {
      const ssize_t n = ::write(fd, out.data() + at, out.size() - at);
      if (n <= 0) _exit(0);
      at += static_cast<std::size_t>(n);
    }
  }
  _exit(0);
}

// Waits for the child feed_fifo started.
inline void wait_for(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
}

}  // namespace rt_test
