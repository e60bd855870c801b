// What this process has used of the machine, as the operating system counts it: the peak
// memory figure of `rayterm bench scaling`. getrusage(2), so POSIX like the rest of platform/.
#pragma once

#include <cstdint>
#include <optional>

namespace rt {

// The largest resident set size of this process so far, in bytes (never decreasing), or
// nullopt when the system cannot tell.
std::optional<std::uint64_t> peak_resident_bytes();

}  // namespace rt
