// How many distinct positions a `smooth on` mesh that stands in has, counted in bounded memory:
// the number weld_vertices (mesh_file.h) leaves, without the positions held whole. They come in
// runs of a fixed size; each full run is sorted, its repeats dropped, and written to an
// anonymous temporary file (std::tmpfile, as HeldPositions spills); count() merges the runs,
// one buffer each, and counts each position once.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "math/vec3.h"

namespace rt {

// The weld rule of weld_vertices (mesh_file.h), for counting: each position made +0.0 where it
// was -0.0, those with a NaN (equal to no other, a payload changing nothing) taken out, the
// rest sorted (lexicographic in x, y, z) and made distinct; subnormals and infinities are
// positions as any other. Returns how many held a NaN: the distinct positions are
// `positions.size()` after it, plus that.
std::size_t weld_in_place(std::vector<Point3>& positions);
// Whether `p` holds a NaN: weld_in_place's positions equal to no other.
inline bool has_nan(const Point3& p) { return p != p; }

class DistinctCount {
 public:
  // What count()'s buffers hold together, whatever the number of runs (16 MiB): each run
  // gets its share, one position at least. With runs of 2^20 positions or more and at most
  // kMaxSceneVertices (96M) positions in all, a run's share is 7,000 positions or more.
  static constexpr std::size_t kMergePositions = (std::size_t{16} << 20) / sizeof(Point3);

  // Empty: runs of at least `run_positions` (at least 1) and as many more as `room_bytes`
  // holds, merged through buffers of `merge_positions` (tests make it small); with
  // `may_spill` false (no temporary file may be made), all in memory, counted by
  // weld_in_place. Also when the system makes no temporary file, or a write
  // to it fails: from then on the positions stay in memory, welded each time they double.
  void reset(std::size_t run_positions, bool may_spill, std::uint64_t room_bytes = 0,
             std::size_t merge_positions = kMergePositions);
  // Whether reset() was called: a reader feeds its positions here.
  bool active() const { return active_; }
  // One position, welded (weld_in_place) with its run; one with a NaN counts once each time it
  // comes, and is kept out of the runs.
  void add(const Point3& p);
  // How many positions were added (tests, and what a reader let go).
  std::size_t added() const { return added_; }
  // The distinct positions added so far. When the temporary file cannot be read back (a
  // fault of the system), 0, and error() says why.
  std::size_t count();
  const std::optional<std::string>& error() const { return error_; }
  // How many runs wait in the temporary file (tests).
  std::size_t runs_in_file() const { return runs_.size(); }
  // Tests: `*told` counts each run written to the file from now on.
  void tell_runs(std::size_t* told) { told_ = told; }
  // Tests: the next `reads` reads of the file succeed, and the one after fails (EIO), as a
  // read of a file the system lost would.
  void fail_after_reads(std::size_t reads) { reads_left_ = reads; }

 private:
  struct Closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  // A run in the file: `size` positions from position `first` of the file.
  struct Run {
    std::uint64_t first = 0;
    std::size_t size = 0;
  };
  void write_run();
  void weld_in_memory();

  bool active_ = false;
  bool may_spill_ = false;
  std::size_t run_positions_ = 1;
  std::size_t merge_positions_ = kMergePositions;
  std::size_t added_ = 0;
  std::size_t nans_ = 0;  // positions with a NaN, each distinct
  // The positions not in the file: memory_[0, welded_) welded (once the file failed or none
  // may be made), then those added since, as added.
  std::vector<Point3> memory_;
  std::size_t welded_ = 0;
  std::unique_ptr<std::FILE, Closer> file_;
  std::uint64_t filed_ = 0;  // positions in the file
  std::vector<Run> runs_;
  std::optional<std::string> error_;
  std::size_t* told_ = nullptr;
  std::size_t reads_left_ = SIZE_MAX;  // fail_after_reads
};

}  // namespace rt
