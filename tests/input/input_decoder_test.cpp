// Tests of src/input/input_decoder.cpp: a {bytes, expected events} table fed at once and
// byte by byte, the Escape timeout, and seeded random bytes.
#include "input/input_decoder.h"

#include <random>
#include <string>
#include <vector>

#include "harness/test.h"

namespace {

using namespace std::chrono_literals;
using rt::Clock;
using rt::Event;
using rt::Key;
using rt::MouseAction;
using rt::MouseButton;

// ESC, written once by name so the test sources hold no raw control bytes.
const std::string kEsc = "\x1b";
const std::string kCsi = kEsc + "[";
const std::string kSs3 = kEsc + "O";

constexpr rt::Modifiers kNone = rt::Modifiers::None;
constexpr rt::Modifiers kShift = rt::Modifiers::Shift;
constexpr rt::Modifiers kAlt = rt::Modifiers::Alt;
constexpr rt::Modifiers kCtrl = rt::Modifiers::Ctrl;

Event key(Key k, rt::Modifiers m = kNone) { return rt::key_event(k, m); }
Event chr(char32_t c, rt::Modifiers m = kNone) { return rt::char_event(c, m); }
Event mouse(MouseAction action, MouseButton button, int col, int row, rt::Modifiers m = kNone) {
  return rt::MouseEvent{button, action, col, row, m};
}

std::string names(const std::vector<Event>& events) {
  std::string text;
  for (const Event& event : events) {
    if (!text.empty()) text += " | ";
    text += rt::event_name(event);
  }
  return text;
}

struct Case {
  std::string bytes;
  std::vector<Event> expected;
};

// clang-format off
std::vector<Case> cases() {
  using A = MouseAction;
  using B = MouseButton;
  return {
      // Printable ASCII and UTF-8.
      {"a", {chr(U'a')}},
      {"aZ ", {chr(U'a'), chr(U'Z'), chr(U' ')}},
      {"\xc3\xa9", {chr(U'\u00e9')}},
      {"\xe2\x82\xac", {chr(U'\u20ac')}},
      {"\xf0\x9f\x98\x80", {chr(U'\U0001F600')}},
      // Invalid UTF-8 is dropped; the byte that cut a character short is decoded afresh.
      {"\x80" "a", {chr(U'a')}},
      {"\xc0\xaf" "a", {chr(U'a')}},
      {"\xe2\x82" "a", {chr(U'a')}},
      {"\xed\xa0\x80" "x", {chr(U'x')}},
      {"\xf5" "x", {chr(U'x')}},
      {"\xc2\x85" "x", {chr(U'x')}},
      {"\xe2" + kCsi + "A", {key(Key::Up)}},
      // Control bytes.
      {"\r", {key(Key::Enter)}},
      {"\n", {key(Key::Enter)}},
      {"\t", {key(Key::Tab)}},
      {"\x7f", {key(Key::Backspace)}},
      {"\b", {key(Key::Backspace)}},
      {"\x01", {chr(U'a', kCtrl)}},
      {"\x03", {chr(U'c', kCtrl)}},
      {"\x1a", {chr(U'z', kCtrl)}},
      {"\x1c", {chr(U'\\', kCtrl)}},
      {std::string(1, '\0'), {chr(U' ', kCtrl)}},
      // Arrows, Home, End in CSI and SS3 forms.
      {kCsi + "A", {key(Key::Up)}},
      {kCsi + "B", {key(Key::Down)}},
      {kCsi + "C", {key(Key::Right)}},
      {kCsi + "D", {key(Key::Left)}},
      {kCsi + "H", {key(Key::Home)}},
      {kCsi + "F", {key(Key::End)}},
      {kSs3 + "A", {key(Key::Up)}},
      {kSs3 + "B", {key(Key::Down)}},
      {kSs3 + "C", {key(Key::Right)}},
      {kSs3 + "D", {key(Key::Left)}},
      {kSs3 + "H", {key(Key::Home)}},
      {kSs3 + "F", {key(Key::End)}},
      {kSs3 + "M", {key(Key::Enter)}},
      // Modifier parameter m: m - 1 = 1 Shift | 2 Alt | 4 Ctrl.
      {kCsi + "1;2D", {key(Key::Left, kShift)}},
      {kCsi + "1;3C", {key(Key::Right, kAlt)}},
      {kCsi + "1;5A", {key(Key::Up, kCtrl)}},
      {kCsi + "1;8B", {key(Key::Down, kCtrl | kAlt | kShift)}},
      {kCsi + "1;5H", {key(Key::Home, kCtrl)}},
      {kCsi + "1;1A", {key(Key::Up)}},
      // CSI number ~.
      {kCsi + "1~", {key(Key::Home)}},
      {kCsi + "7~", {key(Key::Home)}},
      {kCsi + "4~", {key(Key::End)}},
      {kCsi + "8~", {key(Key::End)}},
      {kCsi + "2~", {key(Key::Insert)}},
      {kCsi + "3~", {key(Key::Delete)}},
      {kCsi + "5~", {key(Key::PageUp)}},
      {kCsi + "6~", {key(Key::PageDown)}},
      {kCsi + "3;5~", {key(Key::Delete, kCtrl)}},
      {kCsi + "5;3~", {key(Key::PageUp, kAlt)}},
      // Function keys.
      {kSs3 + "P", {key(Key::F1)}},
      {kSs3 + "Q", {key(Key::F2)}},
      {kSs3 + "R", {key(Key::F3)}},
      {kSs3 + "S", {key(Key::F4)}},
      {kSs3 + "5P", {key(Key::F1, kCtrl)}},
      {kCsi + "1;2P", {key(Key::F1, kShift)}},
      {kCsi + "11~", {key(Key::F1)}},
      {kCsi + "12~", {key(Key::F2)}},
      {kCsi + "13~", {key(Key::F3)}},
      {kCsi + "14~", {key(Key::F4)}},
      {kCsi + "15~", {key(Key::F5)}},
      {kCsi + "17~", {key(Key::F6)}},
      {kCsi + "18~", {key(Key::F7)}},
      {kCsi + "19~", {key(Key::F8)}},
      {kCsi + "20~", {key(Key::F9)}},
      {kCsi + "21~", {key(Key::F10)}},
      {kCsi + "23~", {key(Key::F11)}},
      {kCsi + "24~", {key(Key::F12)}},
      {kCsi + "15;2~", {key(Key::F5, kShift)}},
      {kCsi + "24;5~", {key(Key::F12, kCtrl)}},
      {kCsi + "[A", {key(Key::F1)}},
      {kCsi + "[E", {key(Key::F5)}},
      {kCsi + "Z", {key(Key::BackTab)}},
      // ESC then a key is Alt+key.
      {kEsc + "a", {chr(U'a', kAlt)}},
      {kEsc + "A", {chr(U'A', kAlt)}},
      {kEsc + "\xc3\xa9", {chr(U'\u00e9', kAlt)}},
      {kEsc + "\x7f", {key(Key::Backspace, kAlt)}},
      {kEsc + "\r", {key(Key::Enter, kAlt)}},
      {kEsc + "\x01", {chr(U'a', kCtrl | kAlt)}},
      // ESC before a sequence is Alt (iTerm2); ESC ESC before a plain key is Escape, key.
      {kEsc + kCsi + "A", {key(Key::Up, kAlt)}},
      {kEsc + kCsi + "B", {key(Key::Down, kAlt)}},
      {kEsc + kCsi + "5~", {key(Key::PageUp, kAlt)}},
      {kEsc + kCsi + "1;5C", {key(Key::Right, kCtrl | kAlt)}},
      {kEsc + kSs3 + "D", {key(Key::Left, kAlt)}},
      {kEsc + kCsi + "[B", {key(Key::F2, kAlt)}},
      {kEsc + kEsc + "x", {key(Key::Escape), chr(U'x', kAlt)}},
      {kEsc + kEsc + kCsi + "A", {key(Key::Escape), key(Key::Up, kAlt)}},
      {kEsc + kCsi + "<0;1;1M", {mouse(A::Press, B::Left, 0, 0)}},
      // The Linux console's back-tab is ESC Tab.
      {kEsc + "\t", {key(Key::BackTab)}},
      // The Meta bit 8 of m (iTerm2's Alt) is Alt.
      {kCsi + "1;9H", {key(Key::Home, kAlt)}},
      {kCsi + "1;10A", {key(Key::Up, kAlt | kShift)}},
      {kCsi + "1;14F", {key(Key::End, kCtrl | kAlt | kShift)}},
      // rxvt: Shift+arrows as CSI a-d, Ctrl+arrows as SS3 a-d.
      {kCsi + "a", {key(Key::Up, kShift)}},
      {kCsi + "b", {key(Key::Down, kShift)}},
      {kCsi + "c", {key(Key::Right, kShift)}},
      {kCsi + "d", {key(Key::Left, kShift)}},
      {kSs3 + "a", {key(Key::Up, kCtrl)}},
      {kSs3 + "b", {key(Key::Down, kCtrl)}},
      {kSs3 + "c", {key(Key::Right, kCtrl)}},
      {kSs3 + "d", {key(Key::Left, kCtrl)}},
      // rxvt: the final byte of a number key is its modifiers: $ Shift, ^ Ctrl, @ Ctrl+Shift.
      {kCsi + "2$", {key(Key::Insert, kShift)}},
      {kCsi + "3$", {key(Key::Delete, kShift)}},
      {kCsi + "5$", {key(Key::PageUp, kShift)}},
      {kCsi + "6$", {key(Key::PageDown, kShift)}},
      {kCsi + "7$", {key(Key::Home, kShift)}},
      {kCsi + "8$", {key(Key::End, kShift)}},
      {kCsi + "1$", {key(Key::Home, kShift)}},
      {kCsi + "3^", {key(Key::Delete, kCtrl)}},
      {kCsi + "8^", {key(Key::End, kCtrl)}},
      {kCsi + "6@", {key(Key::PageDown, kCtrl | kShift)}},
      {kCsi + "11^", {key(Key::F1, kCtrl)}},
      {kCsi + "24^", {key(Key::F12, kCtrl)}},
      {kCsi + "23$", {key(Key::F11, kShift)}},
      {kCsi + "24@", {key(Key::F12, kCtrl | kShift)}},
      // vt220 F13-F20 (rxvt, PuTTY, Linux console) are Shift+F3..F10.
      {kCsi + "25~", {key(Key::F3, kShift)}},
      {kCsi + "26~", {key(Key::F4, kShift)}},
      {kCsi + "28~", {key(Key::F5, kShift)}},
      {kCsi + "29~", {key(Key::F6, kShift)}},
      {kCsi + "31~", {key(Key::F7, kShift)}},
      {kCsi + "32~", {key(Key::F8, kShift)}},
      {kCsi + "33~", {key(Key::F9, kShift)}},
      {kCsi + "34~", {key(Key::F10, kShift)}},
      {kCsi + "25^", {key(Key::F3, kCtrl | kShift)}},
      {kCsi + "34^", {key(Key::F10, kCtrl | kShift)}},
      // Konsole's SS3 with a modifier digit on F-keys.
      {kSs3 + "2P", {key(Key::F1, kShift)}},
      {kSs3 + "6S", {key(Key::F4, kCtrl | kShift)}},
      // The keypad in application mode types its characters; the centre key is 5.
      {kSs3 + "p", {chr(U'0')}},
      {kSs3 + "q", {chr(U'1')}},
      {kSs3 + "w", {chr(U'7')}},
      {kSs3 + "y", {chr(U'9')}},
      {kSs3 + "k", {chr(U'+')}},
      {kSs3 + "m", {chr(U'-')}},
      {kSs3 + "j", {chr(U'*')}},
      {kSs3 + "o", {chr(U'/')}},
      {kSs3 + "n", {chr(U'.')}},
      {kSs3 + "l", {chr(U',')}},
      {kSs3 + "X", {chr(U'=')}},
      {kSs3 + "E", {chr(U'5')}},
      {kCsi + "E", {chr(U'5')}},
      {kCsi + "G", {chr(U'5')}},
      {kCsi + "1;5E", {chr(U'5', kCtrl)}},
      // SGR mouse: ESC [ < b ; x ; y M|m, 1-based on the wire, 0-based out.
      {kCsi + "<0;1;1M", {mouse(A::Press, B::Left, 0, 0)}},
      {kCsi + "<0;10;5m", {mouse(A::Release, B::Left, 9, 4)}},
      {kCsi + "<1;2;3M", {mouse(A::Press, B::Middle, 1, 2)}},
      {kCsi + "<2;3;4M", {mouse(A::Press, B::Right, 2, 3)}},
      {kCsi + "<2;3;4m", {mouse(A::Release, B::Right, 2, 3)}},
      {kCsi + "<32;5;6M", {mouse(A::Drag, B::Left, 4, 5)}},
      {kCsi + "<34;5;6M", {mouse(A::Drag, B::Right, 4, 5)}},
      {kCsi + "<35;7;8M", {mouse(A::Move, B::None, 6, 7)}},
      {kCsi + "<64;3;3M", {mouse(A::Press, B::WheelUp, 2, 2)}},
      {kCsi + "<65;3;3M", {mouse(A::Press, B::WheelDown, 2, 2)}},
      {kCsi + "<4;1;1M", {mouse(A::Press, B::Left, 0, 0, kShift)}},
      {kCsi + "<8;1;1M", {mouse(A::Press, B::Left, 0, 0, kAlt)}},
      {kCsi + "<16;1;1M", {mouse(A::Press, B::Left, 0, 0, kCtrl)}},
      {kCsi + "<28;1;1M", {mouse(A::Press, B::Left, 0, 0, kCtrl | kAlt | kShift)}},
      {kCsi + "<80;2;2M", {mouse(A::Press, B::WheelUp, 1, 1, kCtrl)}},
      {kCsi + "<48;4;4M", {mouse(A::Drag, B::Left, 3, 3, kCtrl)}},
      {kCsi + "<0;300;200M", {mouse(A::Press, B::Left, 299, 199)}},
      {kCsi + "<0;1;1M" + kCsi + "<32;2;1M" + kCsi + "<0;2;1m",
       {mouse(A::Press, B::Left, 0, 0), mouse(A::Drag, B::Left, 1, 0),
        mouse(A::Release, B::Left, 1, 0)}},
      // X10 mouse: ESC [ M cb cx cy, each value + 32, coordinates 1-based.
      {kCsi + "M !!", {mouse(A::Press, B::Left, 0, 0)}},
      {kCsi + "M\"%&", {mouse(A::Press, B::Right, 4, 5)}},
      {kCsi + "M#!!", {mouse(A::Release, B::None, 0, 0)}},
      {kCsi + "M@%&", {mouse(A::Drag, B::Left, 4, 5)}},
      {kCsi + "M`++", {mouse(A::Press, B::WheelUp, 10, 10)}},
      {kCsi + "M0!!", {mouse(A::Press, B::Left, 0, 0, kCtrl)}},
      {kCsi + "M \xff\xff", {mouse(A::Press, B::Left, 222, 222)}},
      // Unknown or malformed sequences vanish without disturbing what follows.
      {kCsi + "99~a", {chr(U'a')}},
      {kCsi + "1;5Xa", {chr(U'a')}},
      {kCsi + "?1;2cx", {chr(U'x')}},
      {kCsi + "12;40Rx", {chr(U'x')}},
      {kCsi + "1;2$yx", {chr(U'x')}},
      {kCsi + "?2$yx", {chr(U'x')}},
      {kCsi + "2;5$yx", {chr(U'x')}},
      {kCsi + "9$x", {chr(U'x')}},
      {kCsi + "5;2^x", {chr(U'x')}},
      {kCsi + "2Ex", {chr(U'x')}},
      {kCsi + "<0;1Mx", {chr(U'x')}},
      {kCsi + "<0;0;1Mx", {chr(U'x')}},
      {kCsi + "<0;1;1;1Mx", {chr(U'x')}},
      {kCsi + "<66;1;1Mx", {chr(U'x')}},
      {kCsi + "<64;1;1mx", {chr(U'x')}},
      {kCsi + "<128;1;1Mx", {chr(U'x')}},
      {kCsi + "<3;1;1Mx", {chr(U'x')}},
      {kCsi + "<0;1;\x03", {chr(U'c', kCtrl)}},
      {kCsi + "1" + kCsi + "A", {key(Key::Up)}},
      {kCsi + "1;5\x7f", {key(Key::Backspace)}},
      {kSs3 + "za", {chr(U'a')}},
      {kSs3 + "123Pa", {chr(U'a')}},
      {kCsi + "[Za", {chr(U'a')}},
      {kCsi + "M!!" + kCsi + "B", {key(Key::Down)}},
      {kCsi + "M !" "\x1a", {chr(U'z', kCtrl)}},
      // The 64-byte bound: a sequence of exactly 64 bytes decodes, one byte more is dropped.
      {kCsi + std::string(58, '0') + "1;5A", {key(Key::Up, kCtrl)}},
      {kCsi + std::string(59, '0') + "1;5Az", {chr(U'z')}},
      {kCsi + std::string(1000, '1') + "Az", {chr(U'z')}},
      {kCsi + "<" + std::string(1000, ';') + "Mz", {chr(U'z')}},
      {kCsi + std::string(1000, '1') + kCsi + "<0;1;1M", {mouse(A::Press, B::Left, 0, 0)}},
  };
}
// clang-format on

const Clock::time_point kT0{};

std::vector<Event> decode_at_once(const std::string& bytes) {
  rt::InputDecoder decoder;
  decoder.feed(bytes, kT0);
  CHECK(!decoder.pending());
  return decoder.take_events();
}

std::vector<Event> decode_byte_by_byte(const std::string& bytes) {
  rt::InputDecoder decoder;
  std::vector<Event> events;
  for (const char c : bytes) {
    decoder.feed(std::string_view(&c, 1), kT0);
    while (auto event = decoder.next_event()) events.push_back(*event);
  }
  CHECK(!decoder.pending());
  return events;
}

// Shows control bytes as \xNN so a failing case can be read.
std::string printable(const std::string& bytes) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string text;
  for (const char c : bytes) {
    const auto b = static_cast<unsigned char>(c);
    if (b >= 0x20 && b < 0x7F) {
      text += c;
    } else {
      text += "\\x";
      text += kHex[b >> 4];
      text += kHex[b & 0xF];
    }
  }
  return text;
}

}  // namespace

TEST(InputDecoder, TableFedAtOnce) {
  for (const Case& c : cases()) {
    const std::vector<Event> events = decode_at_once(c.bytes);
    if (events != c.expected) {
      CHECK_EQ(printable(c.bytes) + " -> " + names(events),
               printable(c.bytes) + " -> " + names(c.expected));
    }
  }
}

TEST(InputDecoder, TableFedByteByByte) {
  for (const Case& c : cases()) {
    const std::vector<Event> events = decode_byte_by_byte(c.bytes);
    if (events != c.expected) {
      CHECK_EQ(printable(c.bytes) + " -> " + names(events),
               printable(c.bytes) + " -> " + names(c.expected));
    }
  }
}

TEST(InputDecoder, TableFedAsOneStream) {
  // Every case after every other, in one feed: no case disturbs the next.
  std::string all;
  std::vector<Event> expected;
  for (const Case& c : cases()) {
    all += c.bytes;
    expected.insert(expected.end(), c.expected.begin(), c.expected.end());
  }
  CHECK_EQ(names(decode_at_once(all)), names(expected));
  CHECK(decode_byte_by_byte(all) == expected);
}

TEST(EscapeTimeout, LoneEscBecomesEscapeOnlyAfterTheTimeout) {
  rt::InputDecoder decoder;
  decoder.feed(kEsc, kT0);
  CHECK(decoder.pending());
  CHECK(decoder.take_events().empty());
  CHECK(decoder.poll_timeout(kT0) == rt::kEscapeTimeout);
  CHECK(decoder.poll_timeout(kT0 + 20ms) == rt::kEscapeTimeout - 20ms);

  decoder.timeout(kT0 + rt::kEscapeTimeout - 1ms);
  CHECK(decoder.take_events().empty());
  CHECK(decoder.pending());

  decoder.timeout(kT0 + rt::kEscapeTimeout);
  CHECK_EQ(names(decoder.take_events()), std::string("Escape"));
  CHECK(!decoder.pending());
  CHECK(!decoder.poll_timeout(kT0 + rt::kEscapeTimeout).has_value());
}

TEST(EscapeTimeout, PollTimeoutRoundsUpAndIsZeroWhenDue) {
  rt::InputDecoder decoder;
  CHECK(!decoder.poll_timeout(kT0).has_value());
  decoder.feed("a", kT0);
  CHECK(!decoder.poll_timeout(kT0).has_value());
  decoder.feed(kEsc, kT0);
  CHECK(decoder.poll_timeout(kT0 + 500us) == rt::kEscapeTimeout);
  CHECK(decoder.poll_timeout(kT0 + 10s) == 0ms);
}

TEST(EscapeTimeout, BracketWithinTimeoutIsNotEscape) {
  rt::InputDecoder decoder;
  decoder.feed(kEsc, kT0);
  decoder.feed("[", kT0 + 10ms);
  decoder.feed("A", kT0 + 20ms);
  CHECK_EQ(names(decoder.take_events()), std::string("Up"));
}

TEST(EscapeTimeout, TimerRestartsWithEachByte) {
  rt::InputDecoder decoder;
  decoder.feed(kEsc, kT0);
  decoder.feed("[", kT0 + 40ms);
  decoder.timeout(kT0 + 80ms);  // 40 ms after the last byte: still pending.
  CHECK(decoder.pending());
  CHECK(decoder.take_events().empty());
  decoder.timeout(kT0 + 90ms);
  CHECK_EQ(names(decoder.take_events()), std::string("Alt+["));
}

TEST(EscapeTimeout, LateBytesFollowTheEscapeKey) {
  // The rest arrives after the timeout, so the ESC was a key and "[A" is typed text.
  rt::InputDecoder decoder;
  decoder.feed(kEsc, kT0);
  decoder.feed("[A", kT0 + 80ms);
  CHECK_EQ(names(decoder.take_events()), std::string("Escape | [ | A"));
}

TEST(EscapeTimeout, PendingSs3BecomesAltO) {
  rt::InputDecoder decoder;
  decoder.feed(kSs3, kT0);
  decoder.timeout(kT0 + rt::kEscapeTimeout);
  CHECK_EQ(names(decoder.take_events()), std::string("Alt+O"));
}

TEST(EscapeTimeout, UnfinishedSequenceIsDroppedOnTimeout) {
  rt::InputDecoder decoder;
  decoder.feed(kCsi + "1;5", kT0);
  decoder.timeout(kT0 + rt::kEscapeTimeout);
  CHECK(decoder.take_events().empty());
  CHECK(!decoder.pending());
  decoder.feed("A", kT0 + 1s);
  CHECK_EQ(names(decoder.take_events()), std::string("A"));
}

TEST(EscapeTimeout, EscEscGivesTwoEscapesOnTimeout) {
  // ESC ESC may still be Alt before a sequence, so both wait for the timeout.
  rt::InputDecoder decoder;
  decoder.feed(kEsc + kEsc, kT0);
  CHECK(decoder.take_events().empty());
  CHECK(decoder.pending());
  decoder.timeout(kT0 + rt::kEscapeTimeout);
  CHECK_EQ(names(decoder.take_events()), std::string("Escape | Escape"));
}

TEST(EscapeTimeout, EscEscBracketGivesEscapeThenAltBracket) {
  rt::InputDecoder decoder;
  decoder.feed(kEsc + kEsc + "[", kT0);
  decoder.timeout(kT0 + rt::kEscapeTimeout);
  CHECK_EQ(names(decoder.take_events()), std::string("Escape | Alt+["));
}

// Random bytes, biased towards the bytes sequences are made of, in random-sized chunks at a
// simulated clock. The decoder must neither crash nor hang, every event must be well formed,
// and a complete sequence after any garbage must still come out.
TEST(InputDecoder, SeededRandomBytesNeverLoseAValidSequence) {
  constexpr std::size_t kTotalBytes = 4'000'000;
  constexpr std::string_view kAlphabet = "\x1b[<O;0123456789Mm~ABCDPZ[\x7f\r";
  std::mt19937 rng(20240601u);
  std::uniform_int_distribution<int> chunk_size(1, 48);
  std::uniform_int_distribution<int> any_byte(0, 255);
  std::uniform_int_distribution<std::size_t> alphabet(0, kAlphabet.size() - 1);
  std::uniform_int_distribution<int> coin(0, 1);
  std::uniform_int_distribution<int> pause_ms(0, 30);

  const std::string press = kCsi + "<0;12;7M";
  const Event expected_press = mouse(MouseAction::Press, MouseButton::Left, 11, 6);

  rt::InputDecoder decoder;
  Clock::time_point now = kT0;
  std::size_t fed = 0;
  std::size_t events_seen = 0;
  std::size_t probes = 0;
  std::string chunk;
  while (fed < kTotalBytes) {
    chunk.clear();
    const int size = chunk_size(rng);
    for (int i = 0; i < size; ++i) {
      chunk += coin(rng) != 0 ? kAlphabet[alphabet(rng)] : static_cast<char>(any_byte(rng));
    }
    fed += chunk.size();
    now += std::chrono::milliseconds(pause_ms(rng));
    decoder.feed(chunk, now);
    if (coin(rng) != 0) decoder.timeout(now + std::chrono::milliseconds(pause_ms(rng)));

    for (const Event& event : decoder.take_events()) {
      ++events_seen;
      if (const auto* m = std::get_if<rt::MouseEvent>(&event)) {
        REQUIRE(m->col >= 0 && m->row >= 0);
      } else {
        const auto& k = std::get<rt::KeyEvent>(event);
        REQUIRE(k.key <= Key::F12);
        REQUIRE((k.key == Key::Char) == (k.codepoint != 0));
      }
    }

    // Every so often, a complete press right after the garbage must come out last.
    if (fed / 20'000 != (fed - chunk.size()) / 20'000) {
      ++probes;
      decoder.feed(press, now);
      const std::vector<Event> events = decoder.take_events();
      REQUIRE(!events.empty());
      CHECK(events.back() == expected_press);
      CHECK(!decoder.pending());
    }
  }
  CHECK(probes >= 150);
  CHECK(events_seen > 100'000);
}

TEST(InputDecoder, RandomBytesFedAtOnceOrByteByByteAgree) {
  std::mt19937 rng(7u);
  std::uniform_int_distribution<int> any_byte(0, 255);
  for (int round = 0; round < 200; ++round) {
    std::string bytes;
    for (int i = 0; i < 300; ++i) bytes += static_cast<char>(any_byte(rng));
    rt::InputDecoder at_once;
    at_once.feed(bytes, kT0);
    at_once.timeout(kT0 + rt::kEscapeTimeout);
    rt::InputDecoder one_by_one;
    for (const char c : bytes) one_by_one.feed(std::string_view(&c, 1), kT0);
    one_by_one.timeout(kT0 + rt::kEscapeTimeout);
    CHECK(at_once.take_events() == one_by_one.take_events());
  }
}
