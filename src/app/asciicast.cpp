#include "app/asciicast.h"

#include <cstdio>

namespace rt {

namespace {

// The length of the valid UTF-8 sequence at the start of `s` (RFC 3629: no overlong forms,
// no surrogates, nothing above U+10FFFF), or 0 when it is not one.
size_t utf8_length(std::string_view s) {
  const auto byte = [&](size_t i) { return static_cast<unsigned char>(s[i]); };
  const unsigned char b0 = byte(0);
  size_t n = 0;
  unsigned char lo = 0x80, hi = 0xBF;  // the allowed range of the second byte
  if (b0 >= 0xC2 && b0 <= 0xDF) {
    n = 2;
  } else if (b0 >= 0xE0 && b0 <= 0xEF) {
    n = 3;
    if (b0 == 0xE0) lo = 0xA0;  // overlong below U+0800
    if (b0 == 0xED) hi = 0x9F;  // the surrogates U+D800..DFFF
  } else if (b0 >= 0xF0 && b0 <= 0xF4) {
    n = 4;
    if (b0 == 0xF0) lo = 0x90;  // overlong below U+10000
    if (b0 == 0xF4) hi = 0x8F;  // above U+10FFFF
  } else {
    return 0;
  }
  if (s.size() < n || byte(1) < lo || byte(1) > hi) return 0;
  for (size_t i = 2; i < n; ++i)
    if (byte(i) < 0x80 || byte(i) > 0xBF) return 0;
  return n;
}

}  // namespace

std::string json_string(std::string_view bytes) {
  std::string out = "\"";
  out.reserve(bytes.size() + 2);
  size_t i = 0;
  while (i < bytes.size()) {
    const unsigned char c = static_cast<unsigned char>(bytes[i]);
    if (c >= 0x80) {
      // Valid UTF-8 passes through; any other byte is replaced, one for one.
      const size_t n = utf8_length(bytes.substr(i));
      out += n == 0 ? std::string("\\ufffd") : std::string(bytes.substr(i, n));
      i += n == 0 ? 1 : n;
      continue;
    }
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7F) {
      char code[8];
      std::snprintf(code, sizeof code, "\\u%04x", c);
      out += code;
    } else {
      out += static_cast<char>(c);
    }
    ++i;
  }
  return out + "\"";
}

std::string cast_seconds(CastTime t) {
  const long long us = t.count() < 0 ? 0 : t.count();
  char text[32];
  std::snprintf(text, sizeof text, "%lld.%06lld", us / 1000000, us % 1000000);
  return text;
}

std::string cast_header_line(const CastHeader& h) {
  std::string line = "{\"version\": 2, \"width\": " + std::to_string(h.width) +
                     ", \"height\": " + std::to_string(h.height);
  if (h.timestamp) line += ", \"timestamp\": " + std::to_string(*h.timestamp);
  line += ", \"env\": {\"TERM\": " + json_string(h.term);
  if (h.shell) line += ", \"SHELL\": " + json_string(*h.shell);
  return line + "}}\n";
}

std::string cast_event_line(CastTime t, CastCode code, std::string_view data) {
  return "[" + cast_seconds(t) + ", \"" + static_cast<char>(code) + "\", " + json_string(data) +
         "]\n";
}

}  // namespace rt
