#include "app/cast_recorder.h"

#include <cerrno>
#include <cstring>
#include <utility>

#include "scene/quote.h"

namespace rt {

namespace {

std::string cannot_write(const std::string& path, int error) {
  return "cannot write " + quoted_word(path, kQuotedPathBytes) + ": " + std::strerror(error);
}

}  // namespace

CastRecorder::CastRecorder(std::unique_ptr<std::FILE, Close> file, std::string path)
    : file_(std::move(file)), path_(std::move(path)), start_(std::chrono::steady_clock::now()) {}

std::variant<CastRecorder, std::string> CastRecorder::open(const std::string& path,
                                                           const CastHeader& header) {
  std::unique_ptr<std::FILE, Close> file(std::fopen(path.c_str(), "wb"));
  if (!file) return cannot_write(path, errno);
  CastRecorder recorder(std::move(file), path);
  if (!recorder.write_line(cast_header_line(header))) return recorder.error();
  return recorder;
}

bool CastRecorder::record(CastCode code, std::string_view data) {
  if (!ok()) return false;
  const auto t = std::chrono::duration_cast<CastTime>(std::chrono::steady_clock::now() - start_);
  return write_line(cast_event_line(t, code, data));
}

bool CastRecorder::write_line(const std::string& line) {
  // Flushed per line: a frame is on disk before the next is drawn.
  errno = 0;
  if (std::fwrite(line.data(), 1, line.size(), file_.get()) != line.size() ||
      std::fflush(file_.get()) != 0) {
    error_ = cannot_write(path_, errno != 0 ? errno : EIO);
    return false;
  }
  return true;
}

}  // namespace rt
