// Output files through POSIX calls (mkstemp, write, close, rename, unlink), so that every
// failure has its errno.
#include "platform/output_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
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

// Where a write to `path` goes, as the shell's `>` would write it: `path` itself, or, when it
// is a symbolic link, the file at the end of its chain, so that the link is kept and the file
// it names is replaced. The kernel follows the link (an open by name), so its own rules apply
// (fs.protected_symlinks refuses a link another user planted in a sticky folder); a dangling
// chain is created that way too. What the open finds decides the rest: a device or a pipe,
// or the very file standard output or error writes to (`--out /dev/stdout >> log`), is
// written in place through a descriptor; a regular file is replaced by its real name.
struct Destination {
  std::string name;      // the file to replace by a rename, when in_place is -1
  int in_place = -1;     // else the descriptor to write to where it is
  bool close = false;    // whether in_place is ours to close
  bool created = false;  // the open through a dangling link made `name` (empty)
};

// fd 1 or 2 when `info` is the file it writes to, else -1.
int standard_stream_of(const struct stat& info) {
  for (const int fd : {STDOUT_FILENO, STDERR_FILENO}) {
    struct stat stream {};
    if (::fstat(fd, &stream) == 0 && stream.st_dev == info.st_dev &&
        stream.st_ino == info.st_ino) {
      return fd;
    }
  }
  return -1;
}

// nullopt with errno set when the link cannot be followed: a loop (ELOOP), a refusal by the
// kernel (EACCES), a missing folder (ENOENT).
std::optional<Destination> write_destination(const std::string& path) {
  struct stat info {};
  if (::lstat(path.c_str(), &info) != 0 || !S_ISLNK(info.st_mode)) return Destination{path};
  bool created = false;
  int fd = ::open(path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
  if (fd < 0 && errno == ENOENT) {
    // A dangling chain: its last name is created as `>` would create it (O_EXCL would not
    // follow the link).
    fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_NOCTTY | O_CLOEXEC, 0666);
    created = fd >= 0;
  }
  if (fd < 0) return std::nullopt;
  if (::fstat(fd, &info) != 0) {
    const int error = errno;
    ::close(fd);
    errno = error;
    return std::nullopt;
  }
  if (!S_ISREG(info.st_mode)) return Destination{path, fd, true, false};
  if (const int stream = standard_stream_of(info); stream >= 0) {
    ::close(fd);
    return Destination{path, stream, false, false};
  }
  ::close(fd);
  char* resolved = ::realpath(path.c_str(), nullptr);
  if (resolved == nullptr) return std::nullopt;
  Destination destination{resolved, -1, false, created};
  std::free(resolved);
  return destination;
}

}  // namespace

std::optional<std::string> write_file_replacing(const std::string& given,
                                                std::string_view bytes) {
  // Step 1: a symbolic link is followed to the file it names; a device or pipe is written
  // where it is.
  const std::optional<Destination> destination = write_destination(given);
  if (!destination) return reason(errno);
  if (destination->in_place >= 0) {
    int error = write_all(destination->in_place, bytes) ? 0 : errno;
    if (destination->close && ::close(destination->in_place) != 0 && error == 0) error = errno;
    return error == 0 ? std::nullopt : std::optional<std::string>(reason(error));
  }
  const std::string& path = destination->name;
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
    if (destination->created) ::unlink(path.c_str());  // no empty file left for a failure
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
