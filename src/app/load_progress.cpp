#include "app/load_progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <utility>

#include "platform/tty.h"
#include "terminal/ansi.h"

namespace rt {

namespace {

std::string megabytes(std::uint64_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", static_cast<double>(bytes) / 1e6);
  return buf;
}

}  // namespace

std::string progress_line(const std::string& name, std::uint64_t done, std::uint64_t total,
                          bool read_all, int width) {
  std::string line;
  if (read_all || total == 0) {
    line = (read_all ? "parsing " : "reading ") + name + " (" + megabytes(done) + " MB read)";
  } else {
    // done <= total is not certain (a file that grows): the bar stops full.
    constexpr int kBar = 20;
    const std::uint64_t shown = std::min(done, total);
    const int filled = static_cast<int>(shown * kBar / total);
    const int percent = static_cast<int>(shown * 100 / total);
    char figures[64];
    std::snprintf(figures, sizeof figures, "] %3d%%  %s of %s MB", percent, megabytes(done).c_str(),
                  megabytes(total).c_str());
    line = "reading " + name + " [" + std::string(static_cast<std::size_t>(filled), '#') +
           std::string(static_cast<std::size_t>(kBar - filled), '.') + figures;
  }
  if (width > 0 && line.size() > static_cast<std::size_t>(width)) {
    line.resize(static_cast<std::size_t>(width));
  }
  return line;
}

bool read_to_end(std::uint64_t before, std::uint64_t done, std::uint64_t total) {
  return total != 0 ? done >= total : done == before;
}

LoadProgress::LoadProgress(std::string name, int fd, bool enabled)
    : name_(std::move(name)), fd_(fd) {
  if (enabled) thread_ = std::thread([this] { draw_until_done(); });
}

LoadProgress LoadProgress::on_stderr(std::string name) {
  return LoadProgress(std::move(name), STDERR_FILENO, is_terminal(STDERR_FILENO));
}

LoadProgress::~LoadProgress() {
  if (!thread_.joinable()) return;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

ReadProgress LoadProgress::reporter() {
  std::string name;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    name = name_;
  }
  return report_as(std::move(name), shown_file_);
}

ProgressFor LoadProgress::files() {
  return [this](const std::string& path) {
    const std::size_t slash = path.find_last_of('/');
    std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
    ++shown_file_;
    show(name, 0, 0, false);
    return report_as(std::move(name), shown_file_);
  };
}

// Each file keeps its own figures, so that a file read again while another is shown (a
// scene's next chunk, read as its mesh is parsed) takes the bar back under its own name
// rather than giving the other's name its figures or its "parsing".
ReadProgress LoadProgress::report_as(std::string name, std::uint64_t file) {
  return [this, name = std::move(name), file, before = std::uint64_t{0}, read_all = false](
             std::uint64_t done, std::uint64_t total) mutable {
    if (read_to_end(before, done, total)) read_all = true;
    before = done;
    if (file != shown_file_) {
      shown_file_ = file;
      show(name, done, total, read_all);
      return;
    }
    done_.store(done, std::memory_order_relaxed);
    total_.store(total, std::memory_order_relaxed);
    read_all_.store(read_all, std::memory_order_relaxed);
  };
}

// The name and its figures change together: no line shows one file's name with another's.
void LoadProgress::show(std::string name, std::uint64_t done, std::uint64_t total,
                        bool read_all) {
  const std::lock_guard<std::mutex> lock(mutex_);
  name_ = std::move(name);
  done_.store(done, std::memory_order_relaxed);
  total_.store(total, std::memory_order_relaxed);
  read_all_.store(read_all, std::memory_order_relaxed);
}

// Waits out the delay, then redraws the line in place until stopped; erases it at the end.
void LoadProgress::draw_until_done() {
  std::unique_lock<std::mutex> lock(mutex_);
  if (wake_.wait_for(lock, kProgressDelay, [this] { return stop_; })) return;
  do {
    const std::optional<TerminalSize> size = terminal_size(fd_);
    const int width = size ? size->cols - 1 : 79;  // not the last column: no wrap
    const std::string line = progress_line(name_, done_.load(std::memory_order_relaxed),
                                           total_.load(std::memory_order_relaxed),
                                           read_all_.load(std::memory_order_relaxed), width);
    write_all(fd_, "\r" + erase_line() + line);
    drawn_ = true;
  } while (!wake_.wait_for(lock, kProgressRedraw, [this] { return stop_; }));
  if (drawn_) write_all(fd_, "\r" + erase_line());
}

}  // namespace rt
