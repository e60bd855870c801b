#include "scene/quote.h"

namespace rt {
namespace {

// RFC 3629's well-formed UTF-8 sequences, by their first byte: the sequence's length and the
// range of its second byte (every later byte is 80..BF). Ranges left out (80..C1, F5..FF)
// never start a sequence: stray continuation bytes, overlong forms, beyond U+10FFFF.
struct Utf8Lead {
  unsigned char first_lo, first_hi;
  std::size_t length;
  unsigned char second_lo, second_hi;
};
constexpr Utf8Lead kUtf8Leads[] = {
    {0xC2, 0xDF, 2, 0x80, 0xBF}, {0xE0, 0xE0, 3, 0xA0, 0xBF},  // no overlong 3-byte forms
    {0xE1, 0xEC, 3, 0x80, 0xBF}, {0xED, 0xED, 3, 0x80, 0x9F},  // no surrogates U+D800..U+DFFF
    {0xEE, 0xEF, 3, 0x80, 0xBF}, {0xF0, 0xF0, 4, 0x90, 0xBF},  // no overlong 4-byte forms
    {0xF1, 0xF3, 4, 0x80, 0xBF}, {0xF4, 0xF4, 4, 0x80, 0x8F},  // nothing beyond U+10FFFF
};

// The length of the valid UTF-8 sequence that starts at text[i], or 0 when the bytes there
// are not one (including a sequence cut short by the end of `text`).
std::size_t utf8_length(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[i + k]); };
  if (byte(0) < 0x80) return 1;
  for (const Utf8Lead& lead : kUtf8Leads) {
    if (byte(0) < lead.first_lo || byte(0) > lead.first_hi) continue;
    if (text.size() - i < lead.length) return 0;
    if (byte(1) < lead.second_lo || byte(1) > lead.second_hi) return 0;
    for (std::size_t k = 2; k < lead.length; ++k)
      if (byte(k) < 0x80 || byte(k) > 0xBF) return 0;
    return lead.length;
  }
  return 0;
}

void append_hex_escape(std::string& out, unsigned char b) {
  constexpr std::string_view kHex = "0123456789abcdef";
  out += "\\x";
  out += kHex[b >> 4];
  out += kHex[b & 0xF];
}

}  // namespace

std::string escaped(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const unsigned char b = static_cast<unsigned char>(text[i]);
    if (b < 0x80) {
      // ASCII: the printable ones as they are, the controls and the backslash escaped.
      switch (b) {
        case '\0':
          out += "\\0";
          break;
        case '\t':
          out += "\\t";
          break;
        case '\n':
          out += "\\n";
          break;
        case '\r':
          out += "\\r";
          break;
        case '\\':
          out += "\\\\";
          break;
        default:
          if (b < 0x20 || b == 0x7F)
            append_hex_escape(out, b);
          else
            out += static_cast<char>(b);
      }
      ++i;
      continue;
    }
    // U+0080..U+009F are C2 80..C2 9F: valid UTF-8, but C1 controls (C2 9B is CSI).
    const std::size_t n = utf8_length(text, i);
    const bool c1 = n == 2 && b == 0xC2 && static_cast<unsigned char>(text[i + 1]) <= 0x9F;
    if (n == 0 || c1) {
      // One byte at a time, so the bytes after a broken sequence are read afresh.
      const std::size_t bad = n == 0 ? 1 : n;
      for (std::size_t k = 0; k < bad; ++k)
        append_hex_escape(out, static_cast<unsigned char>(text[i + k]));
      i += bad;
      continue;
    }
    out.append(text.substr(i, n));
    i += n;
  }
  return out;
}

std::string quoted_word(std::string_view word, std::size_t max_bytes) {
  if (word.size() <= max_bytes) return "'" + escaped(word) + "'";
  // Cut at a character boundary: drop a valid sequence that would straddle the limit whole.
  std::size_t cut = 0;
  while (cut < max_bytes) {
    const std::size_t n = utf8_length(word, cut);
    const std::size_t step = n == 0 ? 1 : n;
    if (cut + step > max_bytes) break;
    cut += step;
  }
  return "'" + escaped(word.substr(0, cut)) + "...' (" + std::to_string(word.size()) + " bytes)";
}

}  // namespace rt
