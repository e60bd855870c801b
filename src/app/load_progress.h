// The progress bar of a slow load, on stderr: shown only when stderr is a terminal and the
// load has taken more than kProgressDelay, redrawn a few times a second, erased when done.
//
//   reading bunny.obj [##########..........]  50%  12.3 of 24.6 MB
//   parsing bunny.obj (24.6 MB read)        (also a pipe's, once it is read to its end)
//
// The readers report the bytes read (ReadProgress, scene/source_file.h) from the loading
// thread; a thread of the bar's own draws, so that the bar also moves while a file is parsed
// and nothing calls back. A load that reads several files (a scene and its meshes) shows each
// in turn, under its own name.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

#include "scene/source_file.h"

namespace rt {

inline constexpr std::chrono::milliseconds kProgressDelay{500};
inline constexpr std::chrono::milliseconds kProgressRedraw{100};

// The bar's line for `done` of `total` bytes (total 0: unknown), at most `width` columns.
std::string progress_line(const std::string& name, std::uint64_t done, std::uint64_t total,
                          bool read_all, int width);
// Whether a report (ReadProgress) of `done` of `total` bytes, after one of `before`, says the
// file is read to its end, so that what follows is the parse: all its bytes when its size
// is known; for a pipe (total 0), the report at its end, the only one that adds no byte
// (each chunk read adds some).
bool read_to_end(std::uint64_t before, std::uint64_t done, std::uint64_t total);

class LoadProgress {
 public:
  // Draws to `fd` (when `enabled`) the loading of the file called `name`.
  LoadProgress(std::string name, int fd, bool enabled);
  // The bar of rayterm's loads: on stderr, and only when stderr is a terminal.
  static LoadProgress on_stderr(std::string name);
  ~LoadProgress();  // Stops drawing and erases the bar.
  LoadProgress(const LoadProgress&) = delete;
  LoadProgress& operator=(const LoadProgress&) = delete;

  // What to give the reader; it only stores the figures.
  ReadProgress reporter();
  // What to give a load that reads several files: each file's reporter, the bar renamed
  // after the file (its last path component) and started afresh.
  ProgressFor files();

 private:
  void draw_until_done();
  ReadProgress report_as(std::string name, std::uint64_t file);
  void show(std::string name, std::uint64_t done, std::uint64_t total, bool read_all);

  std::string name_;  // guarded by mutex_
  std::uint64_t shown_file_ = 0;  // the file whose figures the bar shows; loading thread only
  int fd_;
  std::atomic<std::uint64_t> done_{0}, total_{0};
  std::atomic<bool> read_all_{false};
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  bool drawn_ = false;
  std::thread thread_;
};

}  // namespace rt
