// FNV-1a, 64 bits: what tells that a file read again gives what it gave (an NFF on a mesh line
// whose parts were not held, StoodInMesh). Words go in a byte at a time, low byte first.
#pragma once

#include <cstdint>

namespace rt {

inline constexpr std::uint64_t kFnv1aBasis = 14695981039346656037ull;

inline void fnv1a_add(std::uint64_t& hash, std::uint64_t word) {
  for (int byte = 0; byte < 8; ++byte) {
    hash = (hash ^ ((word >> (8 * byte)) & 0xff)) * 1099511628211ull;
  }
}

}  // namespace rt
