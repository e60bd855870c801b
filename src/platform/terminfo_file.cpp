// The terminfo search (see terminfo_file.h): plain string work, then POSIX file reads.
#include "platform/terminfo_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>

namespace rt {

namespace {

constexpr std::array<std::string_view, 3> kSystemDirectories{"/etc/terminfo", "/lib/terminfo",
                                                             "/usr/share/terminfo"};

std::optional<std::string> variable(const char* name) {
  const char* value = std::getenv(name);
  if (value == nullptr) return std::nullopt;
  return std::string(value);
}

// The directories to search, in order; an empty element of TERMINFO_DIRS stands for the
// system directories.
std::vector<std::string> directories(const TerminfoEnvironment& env) {
  std::vector<std::string> dirs;
  if (env.terminfo && !env.terminfo->empty()) dirs.push_back(*env.terminfo);
  if (env.home && !env.home->empty()) dirs.push_back(*env.home + "/.terminfo");
  if (env.terminfo_dirs) {
    std::string_view rest = *env.terminfo_dirs;
    while (true) {
      const std::size_t colon = rest.find(':');
      const std::string_view dir = rest.substr(0, colon);
      if (dir.empty()) {
        dirs.insert(dirs.end(), kSystemDirectories.begin(), kSystemDirectories.end());
      } else {
        dirs.emplace_back(dir);
      }
      if (colon == std::string_view::npos) break;
      rest.remove_prefix(colon + 1);
    }
  }
  dirs.insert(dirs.end(), kSystemDirectories.begin(), kSystemDirectories.end());
  return dirs;
}

// The whole of a regular file of at most `max_bytes`, read with POSIX calls.
std::optional<std::string> read_small_file(const std::string& path, std::size_t max_bytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return std::nullopt;
  struct stat info {};
  std::optional<std::string> bytes;
  if (::fstat(fd, &info) == 0 && S_ISREG(info.st_mode) &&
      static_cast<std::size_t>(info.st_size) <= max_bytes) {
    std::string data(max_bytes + 1, '\0');
    std::size_t size = 0;
    while (size < data.size()) {
      const ssize_t n = ::read(fd, data.data() + size, data.size() - size);
      if (n == 0) break;
      if (n < 0) {
        size = data.size();  // A read error: treat as unusable.
        break;
      }
      size += static_cast<std::size_t>(n);
    }
    if (size <= max_bytes) bytes = data.substr(0, size);  // Refused if it grew past the cap.
  }
  ::close(fd);
  return bytes;
}

}  // namespace

TerminfoEnvironment terminfo_environment() {
  return {variable("TERMINFO"), variable("HOME"), variable("TERMINFO_DIRS")};
}

std::vector<std::string> terminfo_paths(std::string_view name, const TerminfoEnvironment& env) {
  if (name.empty() || name.find('/') != std::string_view::npos || name[0] == '.') return {};
  std::array<char, 3> hex{};
  std::snprintf(hex.data(), hex.size(), "%02x", static_cast<unsigned char>(name[0]));
  std::vector<std::string> paths;
  for (const std::string& dir : directories(env)) {
    paths.push_back(dir + "/" + name[0] + "/" + std::string(name));
    paths.push_back(dir + "/" + hex.data() + "/" + std::string(name));
  }
  return paths;
}

std::optional<std::string> read_terminfo_entry(std::string_view name,
                                               const TerminfoEnvironment& env,
                                               std::size_t max_bytes) {
  for (const std::string& path : terminfo_paths(name, env)) {
    if (std::optional<std::string> bytes = read_small_file(path, max_bytes)) return bytes;
  }
  return std::nullopt;
}

}  // namespace rt
