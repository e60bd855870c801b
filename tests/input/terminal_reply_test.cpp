// Tests of the replies to the terminal queries in src/input/input_decoder.cpp: a table of
// {bytes, replies, keys} for what each kind of terminal answers, fed at once and byte by
// byte; late replies; garbage; keys typed among the replies; the Alt+P ambiguity.
#include "input/terminal_reply.h"

#include <string>
#include <vector>

#include "harness/test.h"
#include "input/input_decoder.h"

namespace {

using namespace std::chrono_literals;
using rt::Clock;
using rt::ReplyKind;

// ESC, written once by name so the test sources hold no raw control bytes.
const std::string kEsc = "\x1b";
const std::string kCsi = kEsc + "[";
const std::string kDcs = kEsc + "P";
const std::string kSt = kEsc + "\\";

// The replies of the terminals we test against, as they answer the batch rayterm sends:
// CSI 16 t, XTGETTCAP RGB, XTGETTCAP Tc, then CSI c.
const std::string kXtermCell = kCsi + "6;20;10t";        // 10 px wide, 20 high
const std::string kXtermRgb = kDcs + "1+r524742" + kSt;  // RGB: known
const std::string kXtermTc = kDcs + "0+r" + kSt;         // Tc: unknown
const std::string kXtermDa1 = kCsi + "?64;1;2;6;9;15;16;17;18;21;22;28c";
const std::string kKittyCell = kCsi + "6;37;18t";
const std::string kKittyRgb = kDcs + "0+r524742" + kSt;  // names the unknown one
const std::string kKittyTc = kDcs + "1+r5463=" + kSt;    // empty value
const std::string kKittyDa1 = kCsi + "?62;c";
const std::string kTmuxDa1 = kCsi + "?1;2c";  // tmux: the sentinel only

// A reply spelled out: "cell 10x20", "has RGB", "lacks", "da1".
std::string describe(const rt::TerminalReply& r) {
  switch (r.kind) {
    case ReplyKind::CellSize:
      return "cell " + std::to_string(r.cell.width) + "x" + std::to_string(r.cell.height);
    case ReplyKind::Capability:
      return "has " + r.capability;
    case ReplyKind::NoCapability:
      return "lacks";
    case ReplyKind::DeviceAttributes:
      return "da1";
  }
  return "?";
}

struct Decoded {
  std::string replies;  // described, joined by " | "
  std::string keys;     // event names, joined by " | "
};

void append(std::string& text, const std::string& item) {
  if (!text.empty()) text += " | ";
  text += item;
}

void take(rt::InputDecoder& decoder, Decoded& out) {
  for (const rt::TerminalReply& r : decoder.take_replies()) append(out.replies, describe(r));
  for (const rt::Event& e : decoder.take_events()) append(out.keys, rt::event_name(e));
}

const Clock::time_point kT0{};

Decoded at_once(const std::string& bytes) {
  rt::InputDecoder decoder;
  Decoded out;
  decoder.feed(bytes, kT0);
  decoder.timeout(kT0 + 1s);
  take(decoder, out);
  return out;
}

Decoded byte_by_byte(const std::string& bytes) {
  rt::InputDecoder decoder;
  Decoded out;
  for (const char c : bytes) {
    decoder.feed(std::string_view(&c, 1), kT0);
    take(decoder, out);
  }
  decoder.timeout(kT0 + 1s);
  take(decoder, out);
  return out;
}

struct Case {
  const char* what;
  std::string bytes;
  std::string replies;
  std::string keys;
};

// clang-format off
std::vector<Case> cases() {
  return {
      {"xterm-like", kXtermCell + kXtermRgb + kXtermTc + kXtermDa1,
       "cell 10x20 | has RGB | lacks | da1", ""},
      {"kitty-like", kKittyCell + kKittyRgb + kKittyTc + kKittyDa1,
       "cell 18x37 | lacks | has Tc | da1", ""},
      {"tmux-like", kTmuxDa1, "da1", ""},
      {"silent", "", "", ""},
      {"several items in one XTGETTCAP reply", kDcs + "1+r524742=382F382F38;5463" + kSt,
       "has RGB | has Tc", ""},
      {"either case of hex", kDcs + "1+r636F6C6F7273" + kSt + kDcs + "1+r636f6c6f7273" + kSt,
       "has colors | has colors", ""},
      {"a key typed among the replies", kXtermCell + "a" + kXtermRgb + "q" + kTmuxDa1,
       "cell 10x20 | has RGB | da1", "a | q"},
      {"an arrow key after the sentinel", kTmuxDa1 + kCsi + "A", "da1", "Up"},
      // Garbage: no reply, no key, and what follows is read.
      {"cell size of zero", kCsi + "6;0;10t", "", ""},
      {"text-area size (not the cell's)", kCsi + "4;480;640t", "", ""},
      {"too many window parameters", kCsi + "6;20;10;3t", "", ""},
      {"a sub-parameter in a window report", kCsi + "6;2:0;10t", "", ""},
      {"odd hex", kDcs + "1+r52474" + kSt, "", ""},
      {"not hex", kDcs + "1+rZZ" + kSt, "", ""},
      {"DECRQSS reply (not asked)", kDcs + "1$r0m" + kSt, "", ""},
      {"a reply string too long", kDcs + "1+r" + std::string(200, '5') + kSt + "x", "", "x"},
      {"a reply string cut by a control byte", kDcs + "1+r52\r", "", "Enter"},
      {"a reply string cut by a new sequence", kDcs + "1+r52" + kEsc + "[B", "", "Down"},
      {"another private report", kCsi + "?1;2$y", "", ""},
      {"a huge cell size is clamped, not overflowed", kCsi + "6;99999999999;10t",
       "cell 10x1000000", ""},
      // Alt+P stays a key: ESC P is a reply string only before '0' or '1'.
      {"Alt+P then a letter", kDcs + "x", "", "Alt+P | x"},
      {"Alt+P then Escape", kDcs + kEsc, "", "Alt+P | Escape"},
      {"Alt+P alone", kDcs, "", "Alt+P"},
  };
}
// clang-format on

}  // namespace

TEST(TerminalReply, TableFedAtOnce) {
  for (const Case& c : cases()) {
    TEST_CONTEXT(c.what);
    const Decoded d = at_once(c.bytes);
    CHECK_EQ(d.replies, c.replies);
    CHECK_EQ(d.keys, c.keys);
  }
}

TEST(TerminalReply, TableFedByteByByte) {
  // Replies split across reads, down to one byte per read, reassemble.
  for (const Case& c : cases()) {
    TEST_CONTEXT(c.what);
    const Decoded d = byte_by_byte(c.bytes);
    CHECK_EQ(d.replies, c.replies);
    CHECK_EQ(d.keys, c.keys);
  }
}

TEST(TerminalReply, LateRepliesAreRepliesNotKeys) {
  // Long after the query window: a cell size is still a reply, and so is a late DA1.
  rt::InputDecoder decoder;
  decoder.feed("a", kT0);
  decoder.feed(kXtermCell, kT0 + 5s);
  decoder.feed(kXtermDa1, kT0 + 6s);
  decoder.timeout(kT0 + 7s);
  Decoded d;
  take(decoder, d);
  CHECK_EQ(d.replies, "cell 10x20 | da1");
  CHECK_EQ(d.keys, "a");
}

TEST(TerminalReply, ReplySplitAcrossReadsWithinTheTimeout) {
  rt::InputDecoder decoder;
  decoder.feed(kCsi + "6;2", kT0);
  decoder.feed("0;1", kT0 + 20ms);
  decoder.feed("0t" + kDcs + "1+r52", kT0 + 40ms);
  decoder.feed("4742" + kEsc, kT0 + 60ms);
  decoder.feed("\\", kT0 + 80ms);
  decoder.timeout(kT0 + 1s);
  Decoded d;
  take(decoder, d);
  CHECK_EQ(d.replies, "cell 10x20 | has RGB");
  CHECK_EQ(d.keys, "");
}

TEST(TerminalReply, ReplyCutShortByTheTimeoutIsDropped) {
  // Half a reply, then nothing for longer than the Escape timeout: dropped, and the next
  // bytes are read afresh.
  rt::InputDecoder decoder;
  decoder.feed(kDcs + "1+r5247", kT0);
  decoder.feed("q", kT0 + 100ms);
  Decoded d;
  take(decoder, d);
  CHECK_EQ(d.replies, "");
  CHECK_EQ(d.keys, "q");
}

TEST(TerminalAnswers, CollectWhatTheRepliesSay) {
  const auto answers = [](const std::string& bytes) {
    rt::InputDecoder decoder;
    decoder.feed(bytes, kT0);
    rt::TerminalAnswers a;
    for (const rt::TerminalReply& r : decoder.take_replies()) a.add(r);
    return a;
  };
  const rt::TerminalAnswers xterm = answers(kXtermCell + kXtermRgb + kXtermTc + kXtermDa1);
  CHECK(xterm.cell == (rt::CellPixels{10, 20}));
  CHECK(xterm.direct_colour);
  CHECK(xterm.complete);
  const rt::TerminalAnswers tmux = answers(kTmuxDa1);
  CHECK(!tmux.cell);
  CHECK(!tmux.direct_colour);
  CHECK(tmux.complete);
  const rt::TerminalAnswers silent = answers("");
  CHECK(!silent.complete);
  // A capability other than RGB or Tc says nothing about colour.
  CHECK(!answers(kDcs + "1+r636f6c6f7273" + kSt).direct_colour);  // "colors"
}
