// The asciicast v2 format of asciinema (docs.asciinema.org/manual/asciicast/v2): a recording
// is newline-delimited JSON, a header object on the first line, then one event per line,
// `[TIME, CODE, DATA]`: TIME in seconds since the start, CODE "o" (bytes written to the
// terminal), "i" (bytes typed), "r" (a resize, DATA "COLSxROWS") or "m" (a marker, DATA its
// label). This file is the one place that writes that JSON; it is pure (strings in and out).
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <string_view>

namespace rt {

// A recording's clock: microseconds since its start, printed as seconds with six decimals.
using CastTime = std::chrono::microseconds;

struct CastHeader {
  int width = 80;                      // columns at the start
  int height = 24;                     // rows at the start
  std::optional<long long> timestamp;  // Unix time of the start; none in scripted recordings
  std::string term;                    // env.TERM
  std::optional<std::string> shell;    // env.SHELL
};

enum class CastCode : char { Output = 'o', Input = 'i', Resize = 'r', Marker = 'm' };

// `bytes` as a JSON string, quotes included. Valid UTF-8 is kept as it is; '"' and '\\' are
// escaped, \n \r \t by their short forms and the other control bytes (and DEL) as \u00XX;
// a byte that is not part of valid UTF-8 becomes U+FFFD, so the line is always valid JSON.
std::string json_string(std::string_view bytes);

// "1.033333": whole seconds, a point, six digits.
std::string cast_seconds(CastTime t);

// The header line and one event line, each ended by '\n'.
std::string cast_header_line(const CastHeader& header);
std::string cast_event_line(CastTime t, CastCode code, std::string_view data);

}  // namespace rt
