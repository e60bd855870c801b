// Checks real terminals' key capabilities against the decoder. Reads lines
//
//   TERMINAL <TAB> CAPABILITY <TAB> VALUE      (VALUE escaped as `infocmp -1 -x` prints it)
//
// on stdin (tests/input/terminfo_keys.sh makes them), feeds each VALUE to a decoder with the
// tables alone and, unless built with RAYTERM_TABLES_ONLY, to one given the terminal's own
// compiled entry as read by platform/terminfo_file.h, whose parse it also compares with
// infocmp's. Each capability's meaning is worked out here, independently of the decoder:
//
//   exact     a named key: kcuu1 Up, kLFT5 Ctrl+Left, kf27 Ctrl+F3; the event must be it
//   any       a keypad key or an action (ka1, kp5, kclr, kspd, ...): any one key will do
//   skipped   kmous, the prefix of a mouse report
//
// A VALUE that two capabilities with different meanings share (PuTTY's kri is rxvt's kcuu1)
// is "ambiguous": either meaning is right. Prints the counts and every wrong capability;
// exits 1 if any is wrong.
#include <cstdio>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "input/input_decoder.h"
#ifndef RAYTERM_TABLES_ONLY
#include "input/terminfo.h"
#include "platform/terminfo_file.h"
#endif

namespace {

using rt::Key;
using rt::KeyEvent;
using rt::Modifiers;

struct Line {
  std::string terminal, capability, value;
};

// infocmp's string escapes (terminfo(5), "String Capabilities").
std::string unescape(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '^' && i + 1 < text.size()) {
      const char next = text[++i];
      out += next == '?' ? '\x7f' : static_cast<char>(next & 0x1f);
    } else if (c == '\\' && i + 1 < text.size()) {
      const char next = text[++i];
      if (next == 'E' || next == 'e') {
        out += '\x1b';
      } else if (next >= '0' && next <= '7') {
        int value = 0;
        std::size_t digits = 0;
        for (--i; digits < 3 && i < text.size() && text[i] >= '0' && text[i] <= '7'; ++i) {
          value = value * 8 + (text[i] - '0');
          ++digits;
        }
        --i;
        out += value == 0 ? '\x80' : static_cast<char>(value);  // \0 stands for NUL as 0200.
      } else {
        const std::map<char, char> simple{{'n', '\n'}, {'l', '\n'}, {'r', '\r'}, {'t', '\t'},
                                          {'b', '\b'}, {'f', '\f'}, {'s', ' '}};
        const auto found = simple.find(next);
        out += found != simple.end() ? found->second : next;  // \^ \\ \, \: as themselves
      }
    } else {
      out += c;
    }
  }
  return out;
}

std::string printable(const std::string& bytes) {
  std::string text;
  for (const char c : bytes) {
    const auto b = static_cast<unsigned char>(c);
    if (b == 0x1b) {
      text += "\\E";
    } else if (b < 0x20 || b >= 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", b);
      text += hex;
    } else {
      text += c;
    }
  }
  return text;
}

// Terminals that number Shift+F3..F10 as F13..F20 and go on with rxvt's $ ^ @ forms,
// rather than xterm's twelve function keys to a modifier.
bool vt220_function_keys(const std::string& terminal) {
  return terminal.starts_with("rxvt") || terminal.starts_with("linux") ||
         terminal.starts_with("putty");
}

KeyEvent f_key(int n, Modifiers m) {
  return rt::key_event(static_cast<Key>(static_cast<int>(Key::F1) + n - 1), m);
}

// kfN. xterm: twelve to a group, groups none, Shift, Ctrl, Ctrl+Shift, Alt, Alt+Shift.
// vt220/rxvt: F1-F12, then kf13-kf22 Shift+F3..F12, kf23-kf34 Ctrl+F1..F12, kf35-kf44
// Ctrl+Shift+F3..F12 (Shift+F1 and F2 being F11 and F12).
std::optional<KeyEvent> function_key_meaning(const std::string& terminal, int n) {
  const Modifiers shift = Modifiers::Shift, ctrl = Modifiers::Ctrl, alt = Modifiers::Alt;
  if (n < 1 || n > 63) return std::nullopt;
  if (n <= 12) return f_key(n, Modifiers::None);
  if (vt220_function_keys(terminal)) {
    if (n <= 22) return f_key(n - 10, shift);
    if (n <= 34) return f_key(n - 22, ctrl);
    if (n <= 44) return f_key(n - 32, ctrl | shift);
    return std::nullopt;
  }
  const Modifiers groups[] = {Modifiers::None, shift, ctrl, ctrl | shift, alt, alt | shift};
  return f_key((n - 1) % 12 + 1, groups[(n - 1) / 12]);
}

enum class Kind { Exact, Any, Skipped };

struct Meaning {
  Kind kind = Kind::Skipped;
  KeyEvent key{};
};

Meaning meaning(const std::string& terminal, const std::string& cap) {
  const Modifiers shift = Modifiers::Shift;
  const std::map<std::string, KeyEvent> named{
      {"kcuu1", rt::key_event(Key::Up)},         {"kcud1", rt::key_event(Key::Down)},
      {"kcub1", rt::key_event(Key::Left)},       {"kcuf1", rt::key_event(Key::Right)},
      {"khome", rt::key_event(Key::Home)},       {"kend", rt::key_event(Key::End)},
      {"kpp", rt::key_event(Key::PageUp)},       {"knp", rt::key_event(Key::PageDown)},
      {"kich1", rt::key_event(Key::Insert)},     {"kdch1", rt::key_event(Key::Delete)},
      {"kbs", rt::key_event(Key::Backspace)},    {"kcbt", rt::key_event(Key::BackTab)},
      {"kcbt2", rt::key_event(Key::BackTab)},    {"kent", rt::key_event(Key::Enter)},
      {"kfnd", rt::key_event(Key::Home)},        {"kslt", rt::key_event(Key::End)},
      {"kri", rt::key_event(Key::Up, shift)},    {"kind", rt::key_event(Key::Down, shift)},
      {"kFND", rt::key_event(Key::Home, shift)},
  };
  if (const auto found = named.find(cap); found != named.end()) return {Kind::Exact, found->second};
  const std::map<std::string, Key> stems{
      {"kUP", Key::Up},        {"kDN", Key::Down},    {"kLFT", Key::Left},  {"kRIT", Key::Right},
      {"kHOM", Key::Home},     {"kEND", Key::End},    {"kIC", Key::Insert}, {"kDC", Key::Delete},
      {"kNXT", Key::PageDown}, {"kPRV", Key::PageUp}, {"kFND", Key::Home},
  };
  for (const auto& [stem, key] : stems) {
    if (!cap.starts_with(stem)) continue;
    const std::string rest = cap.substr(stem.size());
    // The suffix is xterm's modifier parameter m: m - 1 = 1 Shift | 2 Alt | 4 Ctrl.
    const int m = rest.empty() ? 2 : rest.size() == 1 ? rest[0] - '0' : 0;
    if (m >= 2 && m <= 8) return {Kind::Exact, rt::key_event(key, static_cast<Modifiers>(m - 1))};
  }
  if (cap.starts_with("kf") && cap.size() > 2 && cap != "kf0") {
    if (const auto key = function_key_meaning(terminal, std::stoi(cap.substr(2)))) {
      return {Kind::Exact, *key};
    }
  }
  if (cap == "kmous") return {Kind::Skipped, {}};
  return {Kind::Any, {}};
}

// The events of `bytes` fed at once, and whether the decoder is left pending.
std::vector<rt::Event> decode(rt::InputDecoder decoder, const std::string& bytes) {
  decoder.feed(bytes, rt::Clock::time_point{});
  std::vector<rt::Event> events = decoder.take_events();
  if (decoder.pending()) events.clear();
  return events;
}

struct Tally {
  int exact = 0, ambiguous = 0, any = 0, wrong = 0;
};

// Checks one capability; returns a description of what went wrong, or "".
std::string check(const rt::InputDecoder& decoder, const Line& line, const Meaning& expected,
                  const std::set<std::string>& ambiguous_meanings, Tally& tally) {
  const std::string bytes = unescape(line.value);
  const std::vector<rt::Event> events = decode(decoder, bytes);
  const KeyEvent* key = events.size() == 1 ? std::get_if<KeyEvent>(&events[0]) : nullptr;
  if (key != nullptr && expected.kind == Kind::Any) {
    ++tally.any;
    return "";
  }
  if (key != nullptr && *key == expected.key) {
    ++tally.exact;
    return "";
  }
  if (key != nullptr && ambiguous_meanings.count(rt::event_name(*key)) != 0) {
    ++tally.ambiguous;
    return "";
  }
  ++tally.wrong;
  std::string got;
  for (const rt::Event& event : events) got += (got.empty() ? "" : " | ") + rt::event_name(event);
  const std::string want = expected.kind == Kind::Any ? "a key" : rt::event_name(expected.key);
  return line.terminal + " " + line.capability + "=" + printable(bytes) + ": got [" + got +
         "], want " + want;
}

}  // namespace

int main() {
  std::vector<Line> lines;
  for (std::string text; std::getline(std::cin, text);) {
    std::istringstream fields(text);
    Line line;
    if (std::getline(fields, line.terminal, '\t') && std::getline(fields, line.capability, '\t') &&
        std::getline(fields, line.value)) {
      lines.push_back(line);
    }
  }
  // The meanings each value has across all terminals.
  std::map<std::string, std::set<std::string>> meanings_of;
  std::set<std::string> terminals;
  for (const Line& line : lines) {
    terminals.insert(line.terminal);
    const Meaning m = meaning(line.terminal, line.capability);
    if (m.kind == Kind::Exact) meanings_of[unescape(line.value)].insert(rt::event_name(m.key));
  }
  const auto ambiguous = [&](const Line& line) {
    const std::set<std::string>& all = meanings_of[unescape(line.value)];
    return all.size() > 1 ? all : std::set<std::string>{};
  };

  Tally tables, with_terminfo;
  int skipped = 0, parse_mismatches = 0;
  std::vector<std::string> wrong;
#ifndef RAYTERM_TABLES_ONLY
  std::map<std::string, std::optional<std::map<std::string, std::string>>> entries;
  for (const std::string& terminal : terminals) {
    const auto file =
        rt::read_terminfo_entry(terminal, rt::terminfo_environment(), rt::kMaxTerminfoBytes);
    entries[terminal] = file ? rt::parse_terminfo_keys(*file) : std::nullopt;
  }
#endif
  for (const Line& line : lines) {
    const Meaning expected = meaning(line.terminal, line.capability);
    if (expected.kind == Kind::Skipped) {
      ++skipped;
      continue;
    }
    const std::string problem = check(rt::InputDecoder{}, line, expected, ambiguous(line), tables);
    if (!problem.empty()) wrong.push_back("tables: " + problem);
#ifndef RAYTERM_TABLES_ONLY
    const auto& entry = entries[line.terminal];
    const std::string bytes = unescape(line.value);
    if (!entry || entry->count(line.capability) == 0 || entry->at(line.capability) != bytes) {
      ++parse_mismatches;
      wrong.push_back("parse: " + line.terminal + " " + line.capability + " differs from infocmp");
    }
    const auto extra = rt::terminfo_key_sequences(entry);
    const std::string with =
        check(rt::InputDecoder(extra), line, expected, ambiguous(line), with_terminfo);
    if (!with.empty()) wrong.push_back("terminfo: " + with);
#endif
  }
  for (const std::string& problem : wrong) std::cout << problem << "\n";
  const std::size_t checked = lines.size() - static_cast<std::size_t>(skipped);
  const auto report = [&](const char* name, const Tally& t) {
    std::cout << name << ": " << (checked - static_cast<std::size_t>(t.wrong)) << " of " << checked
              << " decode right (" << t.exact << " exact, " << t.ambiguous << " ambiguous, "
              << t.any << " keypad or action keys), " << t.wrong << " wrong\n";
  };
  std::cout << terminals.size() << " terminals, " << lines.size() << " key capabilities, "
            << skipped << " skipped (kmous)\n";
  report("tables alone", tables);
#ifndef RAYTERM_TABLES_ONLY
  report("with terminfo", with_terminfo);
  std::cout << "terminfo parse: " << parse_mismatches << " capabilities differ from infocmp\n";
#endif
  return wrong.empty() ? 0 : 1;
}
