// Distinct positions counted by runs: sorted runs in a temporary file, merged to count.
#include "scene/distinct_count.h"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <functional>
#include <queue>
#include <system_error>
#include <type_traits>
#include <utility>

namespace rt {

namespace {
// Positions go to the file as their bytes and come back as the same bytes.
static_assert(std::is_trivially_copyable_v<Point3> && sizeof(Point3) == 3 * sizeof(double));

// The order runs are sorted in, lexicographic in x, y, z; no position compared holds a NaN.
bool less(const Point3& a, const Point3& b) {
  return a.x != b.x ? a.x < b.x : a.y != b.y ? a.y < b.y : a.z < b.z;
}

std::string reason(int error) {
  return std::make_error_code(static_cast<std::errc>(error != 0 ? error : EIO)).message();
}
}  // namespace

std::size_t weld_in_place(std::vector<Point3>& positions) {
  // 0.0 and -0.0 are the same point: adding 0.0 makes both +0.0, as weld_vertices does.
  for (Point3& p : positions) p = p + Vec3{0.0, 0.0, 0.0};
  const auto nans = std::remove_if(positions.begin(), positions.end(), has_nan);
  const auto nan_count = static_cast<std::size_t>(positions.end() - nans);
  positions.erase(nans, positions.end());
  std::sort(positions.begin(), positions.end(), less);
  positions.erase(std::unique(positions.begin(), positions.end()), positions.end());
  return nan_count;
}

void DistinctCount::reset(std::size_t run_positions, bool may_spill, std::uint64_t room_bytes,
                          std::size_t merge_positions) {
  *this = DistinctCount();
  active_ = true;
  may_spill_ = may_spill;
  merge_positions_ = merge_positions;
  // The room in positions, rounded down; it fits a size_t once below SIZE_MAX.
  const std::uint64_t room = std::min<std::uint64_t>(room_bytes / sizeof(Point3), SIZE_MAX);
  run_positions_ = std::max({run_positions, std::size_t{1}, static_cast<std::size_t>(room)});
}

void DistinctCount::add(const Point3& p) {
  ++added_;
  if (has_nan(p)) {
    ++nans_;
    return;
  }
  if (may_spill_ && memory_.empty()) memory_.reserve(run_positions_);
  memory_.push_back(p);
  if (may_spill_) {
    if (memory_.size() == run_positions_) write_run();
  } else if (memory_.size() - welded_ >= welded_ + run_positions_) {
    // Welded each time they double, so that about the distinct ones are kept.
    weld_in_memory();
  }
}

// The full run in memory_, sorted and distinct, to the end of the file; where no file can be
// made or the write fails, it stays in memory, and so does every position after it.
void DistinctCount::write_run() {
  nans_ += weld_in_place(memory_);
  if (!file_) {
    file_.reset(std::tmpfile());
    if (!file_) {
      may_spill_ = false;
      welded_ = memory_.size();
      return;
    }
    // Unbuffered: a run is one write, a refill of a merge buffer one read.
    std::setvbuf(file_.get(), nullptr, _IONBF, 0);
  }
  const std::size_t n = memory_.size();
  if (std::fseek(file_.get(), 0, SEEK_END) != 0 ||
      std::fwrite(memory_.data(), sizeof(Point3), n, file_.get()) != n) {
    may_spill_ = false;
    welded_ = memory_.size();
    return;
  }
  runs_.push_back({filed_, n});
  filed_ += n;
  if (told_) ++*told_;
  memory_.clear();
}

void DistinctCount::weld_in_memory() {
  nans_ += weld_in_place(memory_);
  welded_ = memory_.size();
}

// A k-way merge of the runs in the file and what memory holds (sorted first), each read
// through a buffer of its share; a position is counted when it differs from the last one.
std::size_t DistinctCount::count() {
  weld_in_memory();
  struct Source {
    const Point3* at = nullptr;  // the next position, in `buffer` or memory_
    const Point3* end = nullptr;
    std::vector<Point3> buffer;
    std::uint64_t next = 0;  // the next position of the file to read into the buffer
    std::size_t left = 0;    // positions of the run still in the file
  };
  std::vector<Source> sources(runs_.size() + 1);
  const std::size_t share = std::max<std::size_t>(merge_positions_ / sources.size(), 1);
  // Refills source `s` from the file; false when the read fails.
  const auto refill = [&](Source& s) {
    const std::size_t n = std::min(share, s.left);
    s.buffer.resize(n);
    errno = 0;
    // The offset fits a long: the runs written are bytes of a file the system made.
    const std::uint64_t offset = s.next * sizeof(Point3);
    const bool failed = reads_left_ == 0;  // fail_after_reads
    if (!failed && reads_left_ != SIZE_MAX) --reads_left_;
    if (failed) errno = EIO;
    if (failed || offset > static_cast<std::uint64_t>(LONG_MAX) ||
        std::fseek(file_.get(), static_cast<long>(offset), SEEK_SET) != 0 ||
        std::fread(s.buffer.data(), sizeof(Point3), n, file_.get()) != n) {
      if (!error_) error_ = reason(errno);
      return false;
    }
    s.at = s.buffer.data();
    s.end = s.at + n;
    s.next += n;
    s.left -= n;
    return true;
  };
  for (std::size_t i = 0; i < runs_.size(); ++i) {
    sources[i].next = runs_[i].first;
    sources[i].left = runs_[i].size;
    if (!refill(sources[i])) return 0;
  }
  sources.back().at = memory_.data();
  sources.back().end = memory_.data() + memory_.size();
  // The heap holds each source that has a position left, the least on top.
  const auto later = [&](std::size_t a, std::size_t b) {
    return less(*sources[b].at, *sources[a].at);
  };
  std::priority_queue<std::size_t, std::vector<std::size_t>, decltype(later)> heap(later);
  for (std::size_t i = 0; i < sources.size(); ++i) {
    if (sources[i].at != sources[i].end) heap.push(i);
  }
  std::size_t distinct = 0;
  Point3 last{};
  while (!heap.empty()) {
    const std::size_t i = heap.top();
    heap.pop();
    Source& s = sources[i];
    if (distinct == 0 || !(*s.at == last)) ++distinct;
    last = *s.at;
    if (++s.at == s.end && s.left > 0 && !refill(s)) return 0;
    if (s.at != s.end) heap.push(i);
  }
  return distinct + nans_;
}

}  // namespace rt
