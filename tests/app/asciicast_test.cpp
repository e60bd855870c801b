// The asciicast v2 writer: the JSON escaper (a table of hard cases, and a seeded round trip
// through a strict JSON reader), the time format, the header and event lines.
#include "app/asciicast.h"

#include <random>
#include <string>
#include <variant>

#include "harness/test.h"
#include "json_value.h"

namespace {

struct EscapeCase {
  std::string bytes;
  std::string json;
};

// ESC, the C0 controls and DEL as \u00XX (\n \r \t short); quotes and backslashes escaped;
// valid UTF-8 kept; every byte outside valid UTF-8 one U+FFFD.
const EscapeCase kEscapes[] = {
    {"", R"("")"},
    {"plain text", R"("plain text")"},
    {"\x1b[?1049h", R"("\u001b[?1049h")"},
    {"a\r\nb\tc", R"("a\r\nb\tc")"},
    {std::string("\0\x01\x1f\x7f", 4), R"("\u0000\u0001\u001f\u007f")"},
    {"\"q\" \\ /", R"("\"q\" \\ /")"},
    {"\xe2\x96\x80\xf0\x9f\xac\x80", "\"\xe2\x96\x80\xf0\x9f\xac\x80\""},  // ▀ and a sextant
    {"\xc3\xa9", "\"\xc3\xa9\""},                                          // é
    {"\xff", R"("\ufffd")"},
    {"\xc0\xaf", R"("\ufffd\ufffd")"},                      // an overlong '/'
    {"\xed\xa0\x80", R"("\ufffd\ufffd\ufffd")"},            // a surrogate, U+D800
    {"\xe2\x96", R"("\ufffd\ufffd")"},                      // a sequence cut short
    {"\xf4\x90\x80\x80", R"("\ufffd\ufffd\ufffd\ufffd")"},  // above U+10FFFF
};

// What json_string should decode back to: the bytes, each invalid one as U+FFFD.
std::string decoded_reference(const std::string& bytes) {
  const std::string escaped = rt::json_string(bytes);
  std::string out;
  const std::optional<json::Value> v = json::parse(escaped);
  if (v) out = std::get<std::string>(v->v);
  return out;
}

}  // namespace

TEST(Asciicast, EscapesTable) {
  for (const EscapeCase& c : kEscapes) {
    TEST_CONTEXT("bytes " << test::to_text(c.bytes));
    CHECK_EQ(rt::json_string(c.bytes), c.json);
    std::string error;
    CHECK(json::parse(c.json, &error).has_value());
  }
}

// Random bytes (seeded), biased toward UTF-8 lead and continuation bytes: the escaped text
// is always valid JSON, and valid UTF-8 comes back unchanged.
TEST(Asciicast, EscapeRoundTrip) {
  std::mt19937 rng(16);
  std::uniform_int_distribution<int> len(0, 12), pick(0, 3), any(0, 255), cont(0x80, 0xBF);
  for (int n = 0; n < 4000; ++n) {
    std::string bytes;
    for (int k = len(rng); k > 0; --k)
      bytes += static_cast<char>(pick(rng) == 0 ? cont(rng) : any(rng));
    TEST_CONTEXT("bytes " << test::to_text(bytes));
    std::string error;
    const std::optional<json::Value> v = json::parse(rt::json_string(bytes), &error);
    REQUIRE(v.has_value());
    // Without a replacement the bytes were valid UTF-8, and come back unchanged.
    const std::string escaped = rt::json_string(bytes);
    if (escaped.find("\\ufffd") == std::string::npos) CHECK_EQ(std::get<std::string>(v->v), bytes);
  }
  // Valid UTF-8 of every length comes back byte for byte.
  const std::string text = "a\xc3\xa9\xe2\x96\x80\xf0\x9f\xac\x80\x1b[0m";
  CHECK_EQ(decoded_reference(text), text);
}

TEST(Asciicast, SecondsAndLines) {
  CHECK_EQ(rt::cast_seconds(rt::CastTime(0)), std::string("0.000000"));
  CHECK_EQ(rt::cast_seconds(rt::CastTime(33333)), std::string("0.033333"));
  CHECK_EQ(rt::cast_seconds(rt::CastTime(12500000)), std::string("12.500000"));
  rt::CastHeader h{100, 30, 1700000000LL, "xterm-256color", "/bin/bash"};
  CHECK_EQ(rt::cast_header_line(h),
           std::string("{\"version\": 2, \"width\": 100, \"height\": 30, \"timestamp\": "
                       "1700000000, \"env\": {\"TERM\": \"xterm-256color\", \"SHELL\": "
                       "\"/bin/bash\"}}\n"));
  CHECK_EQ(rt::cast_header_line({80, 24, std::nullopt, "xterm-256color", std::nullopt}),
           std::string("{\"version\": 2, \"width\": 80, \"height\": 24, \"env\": {\"TERM\": "
                       "\"xterm-256color\"}}\n"));
  CHECK_EQ(rt::cast_event_line(rt::CastTime(1500000), rt::CastCode::Resize, "90x30"),
           std::string("[1.500000, \"r\", \"90x30\"]\n"));
  CHECK_EQ(rt::cast_event_line(rt::CastTime(0), rt::CastCode::Output, "\x1b[H"),
           std::string("[0.000000, \"o\", \"\\u001b[H\"]\n"));
}
