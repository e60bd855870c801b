// `rayterm --record FILE.cast`: the interactive session written as an asciicast v2 file while
// it runs. Each event is one line, flushed as soon as it is written, so the file is usable
// up to the last frame even when the session is cut short. The clock starts when the file
// is opened; times are taken from std::chrono::steady_clock.
#pragma once

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <variant>

#include "app/asciicast.h"

namespace rt {

class CastRecorder {
 public:
  // Creates (or truncates) `path` and writes the header; or the error text ("cannot write
  // 'x.cast': No such file or directory") when that fails.
  static std::variant<CastRecorder, std::string> open(const std::string& path,
                                                      const CastHeader& header);

  // One event at the time since the start. False when the file cannot be written (error()
  // then says why); later events are dropped.
  bool record(CastCode code, std::string_view data);
  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }

 private:
  struct Close {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  CastRecorder(std::unique_ptr<std::FILE, Close> file, std::string path);
  bool write_line(const std::string& line);

  std::unique_ptr<std::FILE, Close> file_;
  std::string path_;
  std::chrono::steady_clock::time_point start_;
  std::string error_;
};

}  // namespace rt
