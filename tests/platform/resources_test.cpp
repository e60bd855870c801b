// Tests of src/platform/resources.cpp: the peak resident size is in bytes and follows what
// the process touches.
#include "platform/resources.h"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "harness/test.h"

namespace {

constexpr std::uint64_t kMiB = 1024 * 1024;

TEST(Resources, PeakResidentGrowsWithTouchedMemory) {
  const std::optional<std::uint64_t> before = rt::peak_resident_bytes();
  REQUIRE(before.has_value());

  // 64 MiB, every page written through a volatile pointer, so it is resident while we
  // measure (clang drops an allocation whose contents are never observed).
  std::vector<unsigned char> block(64 * kMiB);
  volatile unsigned char* pages = block.data();
  for (std::size_t i = 0; i < block.size(); i += 4096) pages[i] = 1;

  const std::optional<std::uint64_t> after = rt::peak_resident_bytes();
  REQUIRE(after.has_value());
  CHECK(*after >= *before);
  // At least most of the block: a figure in kilobytes taken as bytes would be 1024 times too
  // small, one in bytes taken as kilobytes 1024 times too large (64 GiB).
  CHECK(*after >= 48 * kMiB);
  CHECK(*after < 16 * 1024 * kMiB);
}

}  // namespace
