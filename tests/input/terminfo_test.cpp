// Tests of src/input/terminfo.cpp on compiled entries built here byte by byte (both magic
// numbers, with and without the extended section, truncated and corrupted), of
// capability_key, and of the decoder's added sequences.
#include "input/terminfo.h"

#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "harness/test.h"

namespace {

using rt::Key;
using KeyMap = std::map<std::string, std::string>;

const std::string kEsc = "\x1b";

void put_short(std::string& out, int value) {
  out += static_cast<char>(value & 0xff);
  out += static_cast<char>((value >> 8) & 0xff);
}

void pad_even(std::string& out) {
  if (out.size() % 2 != 0) out += '\0';
}

// A compiled entry: `strings` are {index, value} of the standard strings (the others
// absent), `extended` {name, value} of extended strings; one number of each section.
struct Entry {
  int magic = 0432;
  std::vector<std::pair<int, std::string>> strings;
  std::vector<std::pair<std::string, std::string>> extended;
};

std::string compile(const Entry& entry) {
  const std::size_t number_size = entry.magic == 0432 ? 2 : 4;
  const std::string names = "test|a terminal";
  int count = 0;
  for (const auto& [index, value] : entry.strings) count = std::max(count, index + 1);
  std::vector<int> offsets(static_cast<std::size_t>(count), -1);
  std::string table;
  for (const auto& [index, value] : entry.strings) {
    offsets[static_cast<std::size_t>(index)] = static_cast<int>(table.size());
    table += value + '\0';
  }
  std::string out;
  for (const int v : {entry.magic, static_cast<int>(names.size() + 1), 1, 1, count,
                      static_cast<int>(table.size())}) {
    put_short(out, v);
  }
  out += names + '\0';
  out += '\1';  // One boolean.
  pad_even(out);
  out += std::string(number_size, '\x50');  // One number.
  for (const int offset : offsets) put_short(out, offset);
  out += table;
  if (entry.extended.empty()) return out;

  pad_even(out);
  std::string values, ext_names;
  std::vector<int> value_offsets, name_offsets;
  for (const auto& [name, value] : entry.extended) {
    value_offsets.push_back(static_cast<int>(values.size()));
    values += value + '\0';
    name_offsets.push_back(static_cast<int>(ext_names.size()));
    ext_names += name + '\0';
  }
  const int n = static_cast<int>(entry.extended.size());
  for (const int v : {0, 0, n, 2 * n, static_cast<int>(values.size() + ext_names.size())}) {
    put_short(out, v);
  }
  for (const int offset : value_offsets) put_short(out, offset);
  for (const int offset : name_offsets) put_short(out, offset);
  return out + values + ext_names;
}

// Standard string indexes (term.h): kcuu1 87, kf1 66, kcbt 148, kf13 218.
const Entry kSample{0432,
                    {{87, kEsc + "OA"}, {66, kEsc + "OP"}, {148, kEsc + "\t"}, {218, "x"}},
                    {{"kLFT5", kEsc + "[1;5D"}, {"XM", kEsc + "[?1000h"}, {"kUP", "y"}}};

const KeyMap kSampleKeys{{"kcuu1", kEsc + "OA"}, {"kf1", kEsc + "OP"},      {"kcbt", kEsc + "\t"},
                         {"kf13", "x"},          {"kLFT5", kEsc + "[1;5D"}, {"kUP", "y"}};

}  // namespace

TEST(Terminfo, ParsesStandardAndExtendedKeysInBothFormats) {
  for (const int magic : {0432, 01036}) {
    TEST_CONTEXT("magic " + std::to_string(magic));
    Entry entry = kSample;
    entry.magic = magic;
    const auto keys = rt::parse_terminfo_keys(compile(entry));
    REQUIRE(keys.has_value());
    CHECK(*keys == kSampleKeys);
  }
}

TEST(Terminfo, WithoutExtendedSection) {
  Entry entry = kSample;
  entry.extended.clear();
  const auto keys = rt::parse_terminfo_keys(compile(entry));
  REQUIRE(keys.has_value());
  CHECK_EQ(keys->size(), std::size_t{4});
  CHECK_EQ(keys->at("kcbt"), kEsc + "\t");
}

TEST(Terminfo, RefusesUnknownMagicAndTooLarge) {
  Entry entry = kSample;
  entry.magic = 0433;
  CHECK(!rt::parse_terminfo_keys(compile(entry)).has_value());
  CHECK(!rt::parse_terminfo_keys("").has_value());
  CHECK(!rt::parse_terminfo_keys(std::string(rt::kMaxTerminfoBytes + 1, '\0')).has_value());
}

TEST(Terminfo, EveryTruncationIsRefusedOrKeepsTheStandardKeys) {
  const std::string full = compile(kSample);
  Entry standard_only = kSample;
  standard_only.extended.clear();
  const std::size_t standard_size = compile(standard_only).size();
  for (std::size_t size = 0; size < full.size(); ++size) {
    TEST_CONTEXT("size " + std::to_string(size));
    const auto keys = rt::parse_terminfo_keys(std::string_view(full).substr(0, size));
    if (size < standard_size) {
      CHECK(!keys.has_value());
    } else {
      REQUIRE(keys.has_value());  // A cut extended section is ignored.
      CHECK_EQ(keys->size(), std::size_t{4});
    }
  }
}

TEST(Terminfo, CorruptedBytesNeverCrash) {
  // Every byte set to each of a few hostile values, then seeded random corruption: the
  // parser may refuse or return anything, but never reads outside the buffer (ASan checks).
  const std::string full = compile(kSample);
  for (std::size_t i = 0; i < full.size(); ++i) {
    for (const char value : {'\0', '\x7f', '\x80', '\xff', '\xfe'}) {
      std::string bytes = full;
      bytes[i] = value;
      (void)rt::parse_terminfo_keys(bytes);
    }
  }
  std::mt19937 rng(15u);
  std::uniform_int_distribution<std::size_t> position(0, full.size() - 1);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int round = 0; round < 20'000; ++round) {
    std::string bytes = full;
    for (int k = 0; k < 4; ++k) bytes[position(rng)] = static_cast<char>(byte(rng));
    (void)rt::parse_terminfo_keys(bytes);
  }
  // An unterminated last string is refused.
  Entry entry = kSample;
  entry.extended.clear();
  std::string standard = compile(entry);
  standard.back() = 'z';
  CHECK(!rt::parse_terminfo_keys(standard).has_value());
}

TEST(Terminfo, CapabilityMeanings) {
  using rt::Modifiers;
  const struct {
    const char* capability;
    std::optional<rt::KeyEvent> key;
  } cases[] = {
      {"kcuu1", rt::key_event(Key::Up)},
      {"kcbt", rt::key_event(Key::BackTab)},
      {"kLFT", rt::key_event(Key::Left, Modifiers::Shift)},
      {"kLFT5", rt::key_event(Key::Left, Modifiers::Ctrl)},
      {"kUP3", rt::key_event(Key::Up, Modifiers::Alt)},
      {"kDC8", rt::key_event(Key::Delete, Modifiers::Ctrl | Modifiers::Alt | Modifiers::Shift)},
      {"kNXT", rt::key_event(Key::PageDown, Modifiers::Shift)},
      {"kf1", rt::key_event(Key::F1)},
      {"kf12", rt::key_event(Key::F12)},
      {"kf13", rt::key_event(Key::F1, Modifiers::Shift)},
      {"kf27", rt::key_event(Key::F3, Modifiers::Ctrl)},
      {"kf48", rt::key_event(Key::F12, Modifiers::Ctrl | Modifiers::Shift)},
      {"kf63", rt::key_event(Key::F3, Modifiers::Alt | Modifiers::Shift)},
      {"kf0", std::nullopt},
      {"kf64", std::nullopt},
      {"kf01", std::nullopt},
      {"kUP9", std::nullopt},
      {"kmous", std::nullopt},
      {"ka1", std::nullopt},
  };
  for (const auto& c : cases) {
    TEST_CONTEXT(c.capability);
    CHECK(rt::capability_key(c.capability) == c.key);
  }
}

TEST(Terminfo, DecoderAddsOnlyUnknownSequences) {
  const std::vector<rt::KeySequence> extra{
      {kEsc + "[1;5D", rt::key_event(Key::Up)},  // Known to the tables: the tables win.
      {kEsc + "[99z", rt::key_event(Key::F7)},
      {kEsc + "[99zz", rt::key_event(Key::F8)},  // Longer, sharing a prefix.
      {kEsc + "Xq", rt::key_event(Key::F9)},
      {"q", rt::key_event(Key::F10)},          // Not an escape sequence: refused.
      {kEsc + "Xq", rt::key_event(Key::F11)},  // A repeat: the first one wins.
  };
  rt::InputDecoder decoder;
  CHECK_EQ(decoder.add_sequences(extra), std::size_t{3});
  const rt::Clock::time_point t0{};
  const auto decode = [&](const std::string& bytes) {
    rt::InputDecoder at_once = decoder;
    at_once.feed(bytes, t0);
    at_once.timeout(t0 + rt::kEscapeTimeout);
    rt::InputDecoder byte_by_byte = decoder;
    for (const char c : bytes) byte_by_byte.feed(std::string_view(&c, 1), t0);
    byte_by_byte.timeout(t0 + rt::kEscapeTimeout);
    const std::vector<rt::Event> events = at_once.take_events();
    CHECK(events == byte_by_byte.take_events());
    std::string text;
    for (const rt::Event& e : events) text += (text.empty() ? "" : " | ") + rt::event_name(e);
    return text;
  };
  CHECK_EQ(decode(kEsc + "[1;5D"), std::string("Ctrl+Left"));
  CHECK_EQ(decode(kEsc + "Xq"), std::string("F9"));
  CHECK_EQ(decode(kEsc + "[99zz"), std::string("F8"));
  CHECK_EQ(decode(kEsc + "[99z"), std::string("F7"));  // Resolved by the timeout.
  CHECK_EQ(decode(kEsc + "[99za"), std::string("F7 | a"));
  CHECK_EQ(decode(kEsc + "[99" + kEsc + "Xq"), std::string("F9"));
  CHECK_EQ(decode(kEsc + "[A" + kEsc + "Xq" + "x"), std::string("Up | F9 | x"));
  CHECK_EQ(decode(kEsc + "X" + kEsc + "[B"), std::string("Alt+X | Down"));
  CHECK_EQ(decode(kEsc), std::string("Escape"));
  CHECK_EQ(decode("q"), std::string("q"));
}

TEST(Terminfo, DecoderWithAddedSequencesSurvivesRandomBytes) {
  const std::vector<rt::KeySequence> extra{{kEsc + "[99z", rt::key_event(Key::F7)},
                                           {kEsc + "[99zz", rt::key_event(Key::F8)},
                                           {kEsc + kEsc + "X", rt::key_event(Key::F9)}};
  std::mt19937 rng(11u);
  std::uniform_int_distribution<int> pick(0, 7);
  const std::string alphabet = "\x1b[9zXa;~";
  const rt::Clock::time_point t0{};
  for (int round = 0; round < 500; ++round) {
    std::string bytes;
    for (int i = 0; i < 200; ++i) bytes += alphabet[static_cast<std::size_t>(pick(rng))];
    rt::InputDecoder at_once(extra);
    at_once.feed(bytes, t0);
    at_once.timeout(t0 + rt::kEscapeTimeout);
    rt::InputDecoder one_by_one(extra);
    for (const char c : bytes) one_by_one.feed(std::string_view(&c, 1), t0);
    one_by_one.timeout(t0 + rt::kEscapeTimeout);
    CHECK(!at_once.pending());
    CHECK(at_once.take_events() == one_by_one.take_events());
  }
}
