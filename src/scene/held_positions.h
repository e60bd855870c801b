// The positions a mesh that stands in keeps to fold its triangles (keywords.cpp, StandInFold):
// every one of them, to the bit, in bounded memory. The first ones stay in memory; past a
// threshold they go to an anonymous temporary file (std::tmpfile, as SourceStream spills a
// pipe), a page at a time, and are read back through a small cache of pages: the faces of a
// mesh name positions near one another, so a scan in file order reads each page about once.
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

// How HeldPositions holds them: the first ones in memory, at least `memory_positions` and as
// many more as the `room` reset() is given, the rest in the temporary file in pages of
// `page_positions`, read back into a direct-mapped cache of `cached_pages` pages. Tests make
// them small (ReadTuning), to reach the file with small meshes.
struct PositionSpill {
  std::size_t memory_positions = std::size_t{1} << 20;  // 24 MiB at least
  std::size_t page_positions = 256;                       // 6 KiB a page
  std::size_t cached_pages = 512;                         // 3 MiB of pages
  std::size_t* filed = nullptr;  // tests: told how many positions the file holds, as it grows
  // The runs a `smooth on` stand-in counts its distinct positions by (DistinctCount), at least.
  std::size_t distinct_run_positions = std::size_t{1} << 20;  // 24 MiB
  std::size_t* distinct_runs = nullptr;  // tests: counts each run written to its file
  // Tests: how many reads of DistinctCount's file succeed; the next fails, as a disk would.
  std::size_t distinct_reads = SIZE_MAX;
  // Tests: how many page reads of HeldPositions' file succeed; the next fails, as a disk would.
  std::size_t held_reads = SIZE_MAX;
};

class HeldPositions {
 public:
  // Empty, and held by `spill`, with `room_bytes` more that the positions may take in memory
  // (what the scene's store budget has left); with `may_spill` false (no temporary file may be
  // made), all in memory, as a std::vector would hold them. Also when the system makes no
  // temporary file, or a write to it fails: from then on the positions stay in memory.
  void reset(const PositionSpill& spill, bool may_spill, std::uint64_t room_bytes = 0);
  // How many positions stay in memory before the file is used.
  std::size_t memory_positions() const { return memory_positions_; }
  // Room for the first `count` positions that stay in memory, so that growing never holds a
  // block of positions and its copy at once.
  void reserve(std::size_t count);
  // Whether reset() was called: a reader keeps its positions here.
  bool active() const { return active_; }
  void push_back(const Point3& p);
  std::size_t size() const { return size_; }
  // Position i < size(), as it was pushed. When the temporary file cannot be read back (a
  // fault of the system), a zero position, and error() says why: from then on its reader
  // stops (SourceStream::read fails) and the fold folds no more.
  Point3 operator[](std::size_t i) const;
  const std::optional<std::string>& error() const { return error_; }
  // How many positions are in the temporary file (tests).
  std::size_t in_file() const { return pages_ * spill_.page_positions; }

 private:
  struct Closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  void write_page();
  const Point3* read_page(std::size_t page) const;

  PositionSpill spill_;
  bool active_ = false;
  bool may_spill_ = false;
  std::size_t memory_positions_ = 0;  // [0, memory_positions_) in head_
  std::size_t size_ = 0;
  // [0, head_.size()) in memory; then pages_ pages in file_; then tail_, the page being filled
  // (or, once the file failed, every position after the pages).
  std::vector<Point3> head_;
  std::unique_ptr<std::FILE, Closer> file_;
  bool writing_ = false;  // the pages still go to file_
  std::size_t pages_ = 0;
  std::vector<Point3> tail_;
  // The cache: slot page % cached_pages holds page cached_page_[slot] (npos: none).
  mutable std::vector<Point3> cache_;
  mutable std::vector<std::size_t> cached_page_;
  mutable bool reading_ = false;  // the file was last read (a write must seek first)
  mutable std::optional<std::string> error_;
  mutable std::size_t reads_left_ = SIZE_MAX;  // PositionSpill::held_reads
};

}  // namespace rt
