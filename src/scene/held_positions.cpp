// A mesh's positions in memory, then in a temporary file read back through a page cache.
#include "scene/held_positions.h"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdint>
#include <cstring>
#include <system_error>
#include <type_traits>

namespace rt {

namespace {
constexpr std::size_t kNoPage = static_cast<std::size_t>(-1);
// Positions go to the file as their bytes and come back as the same bytes.
static_assert(std::is_trivially_copyable_v<Point3> && sizeof(Point3) == 3 * sizeof(double));

std::string reason(int error) {
  return std::make_error_code(static_cast<std::errc>(error != 0 ? error : EIO)).message();
}
}  // namespace

void HeldPositions::reset(const PositionSpill& spill, bool may_spill, std::uint64_t room_bytes) {
  *this = HeldPositions();
  active_ = true;
  spill_ = spill;
  spill_.page_positions = std::max<std::size_t>(spill_.page_positions, 1);
  spill_.cached_pages = std::max<std::size_t>(spill_.cached_pages, 1);
  may_spill_ = may_spill;
  reads_left_ = spill_.held_reads;
  // The room in positions, rounded down; it fits a size_t once below SIZE_MAX.
  const std::uint64_t room = std::min<std::uint64_t>(room_bytes / sizeof(Point3), SIZE_MAX);
  memory_positions_ = std::max(spill_.memory_positions, static_cast<std::size_t>(room));
}

void HeldPositions::reserve(std::size_t count) {
  head_.reserve(may_spill_ ? std::min(count, memory_positions_) : count);
}

void HeldPositions::push_back(const Point3& p) {
  ++size_;
  if (!file_) {
    if (!may_spill_ || head_.size() < memory_positions_) {
      head_.push_back(p);
      return;
    }
    file_.reset(std::tmpfile());
    if (!file_) {
      may_spill_ = false;
      head_.push_back(p);
      return;
    }
    // Unbuffered: a page is one write and a miss one read of it, never a refill of stdio's
    // buffer that a random read (a seek) throws away.
    std::setvbuf(file_.get(), nullptr, _IONBF, 0);
    writing_ = true;
    tail_.reserve(spill_.page_positions);
  }
  tail_.push_back(p);
  if (writing_ && tail_.size() == spill_.page_positions) write_page();
}

// The page filled in tail_ to the end of the file; if it cannot be written, it and every
// position after it stay in tail_ (the pages written are read back as before).
void HeldPositions::write_page() {
  const std::size_t n = tail_.size();
  bool written = !reading_ || std::fseek(file_.get(), 0, SEEK_END) == 0;
  written = written && std::fwrite(tail_.data(), sizeof(Point3), n, file_.get()) == n;
  reading_ = false;
  if (!written) {
    writing_ = false;
    return;
  }
  ++pages_;
  tail_.clear();
  if (spill_.filed) *spill_.filed = in_file();
}

Point3 HeldPositions::operator[](std::size_t i) const {
  if (i < head_.size()) return head_[i];
  std::size_t j = i - head_.size();
  const std::size_t filed = pages_ * spill_.page_positions;
  if (j >= filed) return tail_[j - filed];
  const Point3* page = read_page(j / spill_.page_positions);
  return page ? page[j % spill_.page_positions] : Point3{};
}

// Page `page` of the file, from the cache or read into it; null when it cannot be read.
const Point3* HeldPositions::read_page(std::size_t page) const {
  const std::size_t n = spill_.page_positions;
  if (cache_.empty()) {
    cache_.resize(n * spill_.cached_pages);
    cached_page_.assign(spill_.cached_pages, kNoPage);
  }
  const std::size_t slot = page % spill_.cached_pages;
  Point3* at = cache_.data() + slot * n;
  if (cached_page_[slot] == page) return at;
  cached_page_[slot] = kNoPage;
  // The offset fits a long: the pages written are bytes of a file the system made.
  const std::size_t offset = page * n * sizeof(Point3);
  errno = 0;
  const bool failed = reads_left_ == 0;  // PositionSpill::held_reads
  if (!failed && reads_left_ != SIZE_MAX) --reads_left_;
  if (failed) errno = EIO;
  const bool read = !failed && offset <= static_cast<std::size_t>(LONG_MAX) &&
                    std::fseek(file_.get(), static_cast<long>(offset), SEEK_SET) == 0 &&
                    std::fread(at, sizeof(Point3), n, file_.get()) == n;
  reading_ = true;
  if (!read) {
    if (!error_) error_ = reason(errno);
    return nullptr;
  }
  cached_page_[slot] = page;
  return at;
}

}  // namespace rt
