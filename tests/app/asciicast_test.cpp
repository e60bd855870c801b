// The asciicast v2 writer: the JSON escaper (a table of hard cases, and a seeded round trip
// through a strict JSON reader), the time format, the header and event lines; and the
// recording of an event script: a golden, every line valid, times on the 1/30 s grid, the
// same bytes on any thread count. Regenerate the golden with RAYTERM_UPDATE_GOLDEN=1.
#include "app/asciicast.h"

#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <variant>

#include "app/default_scene.h"
#include "app/script_cast.h"
#include "cast_check.h"
#include "golden.h"
#include "harness/test.h"
#include "json_value.h"
#include "platform/tty.h"
#include "scene/parser.h"

namespace fs = std::filesystem;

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

rt::Scene snowman() {
  auto scene = rt::parse_scene(rt::kDefaultSceneText, rt::kDefaultSceneName);
  REQUIRE(std::holds_alternative<rt::Scene>(scene));
  return std::get<rt::Scene>(std::move(scene));
}

// The tour of the golden: orbit by a key and by a drag, pick the body, select its group and
// turn it, the help, quit.
const char kTour[] = "Left\ndrag 4 5 12 5 4\nclick 20 7\ng\nx\n?\nq\n";

std::string tour_cast(int threads, int step_frames) {
  auto steps = rt::parse_event_script(kTour, "tour.events");
  REQUIRE(std::holds_alternative<std::vector<rt::ScriptStep>>(steps));
  rt::ViewerSettings settings;  // plain glyphs: a readable golden
  settings.columns = 40;
  settings.rows = 12;
  settings.sampling.threads = threads;
  rt::ScriptCastOptions options;
  options.step_frames = step_frames;
  options.enter = rt::tty::session_enter_sequence();
  options.leave = rt::tty::session_leave_sequence();
  return rt::script_cast(snowman(), settings, std::get<std::vector<rt::ScriptStep>>(steps),
                         options);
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
  // Frame n of the grid is n/30 s to the nearest microsecond.
  CHECK_EQ(rt::cast_frame_time(1).count(), 33333);
  CHECK_EQ(rt::cast_frame_time(2).count(), 66667);
  CHECK_EQ(rt::cast_frame_time(30).count(), 1000000);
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

TEST(Asciicast, ScriptGolden) {
  CHECK_GOLDEN(fs::path(RAYTERM_GOLDEN_DIR) / "script-tour.cast", tour_cast(1, 15));
}

// Every line parses; the header gives the size and the fixed TERM; every time is on the
// grid and none goes back; the session's set-up opens the recording and its restore ends it.
TEST(Asciicast, ScriptLinesAreValid) {
  const std::string text = tour_cast(2, 15);
  castcheck::Cast cast;
  std::string error;
  REQUIRE(castcheck::read(text, cast, error));
  CHECK_EQ(cast.width, 40LL);
  CHECK_EQ(cast.height, 12LL);
  const json::Value* env = cast.header.member("env");
  REQUIRE(env != nullptr && env->member("TERM") != nullptr);
  CHECK_EQ(std::get<std::string>(env->member("TERM")->v), std::string("xterm-256color"));
  CHECK(cast.header.member("timestamp") == nullptr);
  REQUIRE(cast.events.size() > 4);
  for (const castcheck::Event& e : cast.events) {
    TEST_CONTEXT("time " << e.time_text);
    const double frames = e.time * rt::kCastFramesPerSecond;
    CHECK(std::fabs(frames - std::round(frames)) < 1e-4);
    CHECK(e.code != "i");  // a script types nothing
  }
  CHECK_EQ(cast.events.front().data, rt::tty::session_enter_sequence());
  CHECK_EQ(cast.events.back().data, rt::tty::session_leave_sequence());
  // The seven steps are marked, the last one ("q") leaving at once.
  int markers = 0;
  for (const castcheck::Event& e : cast.events) markers += e.code == "m";
  CHECK_EQ(markers, 7);
  CHECK_EQ(cast.events[cast.events.size() - 2].data, std::string("7: q"));
  CHECK_EQ(cast.events.back().time_text, cast.events[cast.events.size() - 2].time_text);
}

// The drag's four motions are four frames, one grid step apart, the first at the step's
// marker; each marker comes step_frames after the event before it.
TEST(Asciicast, ScriptTimeline) {
  castcheck::Cast cast;
  std::string error;
  REQUIRE(castcheck::read(tour_cast(1, 6), cast, error));
  std::vector<long> frames;  // the grid index of each output event after the marker "2: drag"
  bool in_drag = false;
  long marker = -1, last = 0;
  for (const castcheck::Event& e : cast.events) {
    const long f = std::lround(e.time * rt::kCastFramesPerSecond);
    if (e.code == "m") {
      CHECK_EQ(f, last + 6);
      if (e.data == "7: q") break;  // the quit leaves at its own marker
      in_drag = e.data.rfind("2: ", 0) == 0;
      if (in_drag) marker = f;
    } else if (in_drag && e.code == "o") {
      frames.push_back(f);
    }
    last = f;
  }
  REQUIRE(frames.size() == 4u);
  for (size_t k = 0; k < frames.size(); ++k) CHECK_EQ(frames[k], marker + long(k));
  CHECK_EQ(cast.events[1].time_text, std::string("0.000000"));  // the first frame
}

TEST(Asciicast, ScriptSameOnEveryThreadCount) {
  const std::string one = tour_cast(1, 15);
  CHECK(tour_cast(3, 15) == one);
  CHECK(tour_cast(8, 15) == one);
}
