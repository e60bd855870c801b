#include "platform/resources.h"

#include <sys/resource.h>

namespace rt {

std::optional<std::uint64_t> peak_resident_bytes() {
  rusage usage{};
  if (::getrusage(RUSAGE_SELF, &usage) != 0 || usage.ru_maxrss < 0) return std::nullopt;
  const auto maxrss = static_cast<std::uint64_t>(usage.ru_maxrss);
  // ru_maxrss is in bytes on macOS and in kilobytes (1024 bytes) on Linux and the BSDs.
#if defined(__APPLE__)
  return maxrss;
#else
  return maxrss * 1024;
#endif
}

}  // namespace rt
