// Output files through POSIX calls (mkstemp, write, close, rename, unlink), so that every
// failure has its errno.
#include "platform/output_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <vector>

#include "platform/tty.h"

namespace rt {

namespace {

std::string reason(int error) { return std::strerror(error); }

// Writes and closes `fd`; the errno of the first failure, or 0.
int write_and_close(int fd, std::string_view bytes) {
  int error = write_all(fd, bytes) ? 0 : errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  return error;
}

// True when `path` exists and is not a regular file: it cannot be replaced by a rename.
bool names_special_file(const std::string& path) {
  struct stat info {};
  return ::stat(path.c_str(), &info) == 0 && !S_ISREG(info.st_mode);
}

}  // namespace

std::optional<std::string> write_file_replacing(const std::string& path, std::string_view bytes) {
  // Step 1: a device or pipe is written where it is.
  if (names_special_file(path)) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
    if (fd < 0) return reason(errno);
    const int error = write_and_close(fd, bytes);
    return error == 0 ? std::nullopt : std::optional<std::string>(reason(error));
  }
  // Step 2: the bytes into a temporary beside the target (same filesystem, so the rename is
  // atomic), with the permissions a new file would get.
  std::string temporary = path + ".tmp-XXXXXX";
  std::vector<char> name(temporary.begin(), temporary.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) return reason(errno);
  temporary.assign(name.data());
  const mode_t mask = ::umask(0);
  ::umask(mask);
  int error = ::fchmod(fd, 0666 & ~mask) == 0 ? 0 : errno;
  const int write_error = write_and_close(fd, bytes);
  if (error == 0) error = write_error;
  // Step 3: the temporary becomes the file, or goes away.
  if (error == 0 && ::rename(temporary.c_str(), path.c_str()) != 0) error = errno;
  if (error != 0) {
    ::unlink(temporary.c_str());
    return reason(error);
  }
  return std::nullopt;
}

std::optional<std::string> write_standard_output(std::string_view bytes) {
  if (write_all(STDOUT_FILENO, bytes)) return std::nullopt;
  return reason(errno);
}

std::optional<std::string> write_standard_error(std::string_view bytes) {
  if (write_all(STDERR_FILENO, bytes)) return std::nullopt;
  return reason(errno);
}

void ignore_write_fault_signals() {
  std::signal(SIGPIPE, SIG_IGN);
  std::signal(SIGXFSZ, SIG_IGN);
}

}  // namespace rt
