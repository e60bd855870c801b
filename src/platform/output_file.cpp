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

// The target of the symbolic link `link`, relative to the link's folder as the kernel reads
// it; nullopt with errno set on failure.
std::optional<std::string> link_target(const std::string& link) {
  constexpr std::size_t kLongestTarget = 64 * 1024;  // Far past PATH_MAX.
  for (std::size_t capacity = 256; capacity <= kLongestTarget; capacity *= 2) {
    std::vector<char> buffer(capacity);
    const ssize_t count = ::readlink(link.c_str(), buffer.data(), buffer.size());
    if (count < 0) return std::nullopt;
    const auto length = static_cast<std::size_t>(count);
    if (length == capacity) continue;  // Perhaps cut short: again with more room.
    std::string target(buffer.data(), length);
    if (!target.empty() && target.front() == '/') return target;
    const std::size_t slash = link.rfind('/');
    return slash == std::string::npos ? target : link.substr(0, slash + 1) + target;
  }
  errno = ENAMETOOLONG;
  return std::nullopt;
}

// The name a write to `path` replaces or creates, as the shell's `>` does: `path` itself,
// or, when it is a symbolic link, the end of its chain of links, so that the link is kept
// and the file it names is replaced. An existing target is found by realpath; a dangling
// chain is followed link by link to the name it would create. A link to a device or a pipe
// (/dev/stdout) stays as it is: it is written in place. nullopt with errno set: a loop of
// links (ELOOP), or a chain that cannot be read.
std::optional<std::string> write_destination(const std::string& path) {
  constexpr int kMostLinks = 40;  // Linux's own limit for one path.
  struct stat info {};
  if (::lstat(path.c_str(), &info) != 0 || !S_ISLNK(info.st_mode)) return path;
  if (::stat(path.c_str(), &info) == 0) {
    if (!S_ISREG(info.st_mode)) return path;
    char* resolved = ::realpath(path.c_str(), nullptr);
    if (resolved == nullptr) return std::nullopt;
    std::string destination(resolved);
    std::free(resolved);
    return destination;
  }
  if (errno != ENOENT) return std::nullopt;  // ELOOP, for one.
  std::string name = path;
  for (int link = 0; link < kMostLinks; ++link) {
    // The first name that does not exist is the one to create; a missing folder on the way
    // is reported when the temporary cannot be made there.
    if (::lstat(name.c_str(), &info) != 0 || !S_ISLNK(info.st_mode)) return name;
    std::optional<std::string> target = link_target(name);
    if (!target) return std::nullopt;
    name = std::move(*target);
  }
  errno = ELOOP;
  return std::nullopt;
}

}  // namespace

std::optional<std::string> write_file_replacing(const std::string& given,
                                                std::string_view bytes) {
  // Step 1: a symbolic link is followed to the file it names; a device or pipe is written
  // where it is.
  const std::optional<std::string> destination = write_destination(given);
  if (!destination) return reason(errno);
  const std::string& path = *destination;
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
