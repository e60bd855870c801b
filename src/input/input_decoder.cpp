// The input decoder: a byte-at-a-time state machine (see input_decoder.h for the contract).
//
// Byte classes follow ECMA-48: inside CSI, 0x30-0x3F are parameter bytes, 0x20-0x2F
// intermediate bytes and 0x40-0x7E the final byte. A byte that cannot belong to the current
// sequence (a C0 control such as ESC, DEL, or a byte >= 0x80) abandons it and is then decoded
// afresh, which is what keeps garbage from swallowing the valid input after it.
#include "input/input_decoder.h"

#include <algorithm>
#include <array>
#include <span>

#include "input/key_table.h"

namespace rt {

namespace {

constexpr unsigned char kEsc = 0x1B;
constexpr unsigned char kDel = 0x7F;

constexpr bool is_parameter_byte(unsigned char b) { return b >= 0x30 && b <= 0x3F; }
constexpr bool is_intermediate_byte(unsigned char b) { return b >= 0x20 && b <= 0x2F; }
constexpr bool is_final_byte(unsigned char b) { return b >= 0x40 && b <= 0x7E; }

// The bytes of a CSI sequence other than its parameters and final: ESC and '['.
constexpr std::size_t kCsiFraming = 3;

// The numeric parameters of a sequence, "1;5" -> {1, 5}; an empty parameter is 0 (default).
struct Parameters {
  static constexpr std::size_t kMax = 8;
  std::array<int, kMax> value{};
  std::size_t count = 0;
};

// Parses "digits;digits;..." ; nullopt for any other byte or too many parameters.
std::optional<Parameters> parse_parameters(std::span<const std::uint8_t> bytes) {
  // Larger numbers mean nothing to us; clamping keeps the arithmetic from overflowing.
  constexpr int kClamp = 1'000'000;
  Parameters parameters;
  if (bytes.empty()) return parameters;
  parameters.count = 1;
  for (const std::uint8_t b : bytes) {
    if (b == ';') {
      if (parameters.count == Parameters::kMax) return std::nullopt;
      ++parameters.count;
    } else if (b >= '0' && b <= '9') {
      int& v = parameters.value[parameters.count - 1];
      v = v >= kClamp ? kClamp : v * 10 + (b - '0');
    } else {
      return std::nullopt;
    }
  }
  return parameters;
}

// The xterm mouse button byte, shared by the SGR (1006) and X10 (1000) encodings:
//
//   bits 0-1   button: 0 left, 1 middle, 2 right, 3 none (X10: release of some button)
//   +4         Shift
//   +8         Alt (xterm calls it Meta)
//   +16        Ctrl
//   +32        motion: drag with the button held, or move with none (mode 1003)
//   +64        wheel: button 0 up, 1 down (2 and 3 are horizontal; not reported)
//   +128       extra buttons 8-11 (not reported)
//
// `x`, `y` are the terminal's 1-based cell coordinates. SGR tells release by its final
// byte 'm' (`released`); X10 by button 3 (`x10`).
std::optional<MouseEvent> decode_mouse(int b, int x, int y, bool released, bool x10) {
  if (x < 1 || y < 1 || b < 0 || (b & 128) != 0) return std::nullopt;
  const int button = b & 0b11;
  const bool motion = (b & 32) != 0;
  const bool wheel = (b & 64) != 0;

  MouseEvent event;
  if ((b & 4) != 0) event.modifiers |= Modifiers::Shift;
  if ((b & 8) != 0) event.modifiers |= Modifiers::Alt;
  if ((b & 16) != 0) event.modifiers |= Modifiers::Ctrl;

  // The terminal counts cells from 1 at the top-left; our cells count from 0.
  event.col = x - 1;
  event.row = y - 1;

  if (wheel) {
    if (button > 1 || released) return std::nullopt;
    event.button = button == 0 ? MouseButton::WheelUp : MouseButton::WheelDown;
    event.action = MouseAction::Press;
    return event;
  }
  constexpr std::array kButtons{MouseButton::Left, MouseButton::Middle, MouseButton::Right,
                                MouseButton::None};
  event.button = kButtons[static_cast<std::size_t>(button)];
  if (motion) {
    event.action = button == 3 ? MouseAction::Move : MouseAction::Drag;
  } else if (released || (x10 && button == 3)) {
    event.action = MouseAction::Release;
  } else if (button == 3) {
    return std::nullopt;  // An SGR press of no button means nothing.
  } else {
    event.action = MouseAction::Press;
  }
  return event;
}

// What `bytes` begins of the added sequences: the one it equals, and whether a longer one
// starts with it.
struct ExtraMatch {
  const KeySequence* exact = nullptr;
  bool longer = false;
};

ExtraMatch match(const std::vector<KeySequence>& extra, std::string_view bytes) {
  ExtraMatch found;
  for (const KeySequence& sequence : extra) {
    if (sequence.bytes == bytes) {
      found.exact = &sequence;
    } else if (sequence.bytes.starts_with(bytes)) {
      found.longer = true;
    }
  }
  return found;
}

}  // namespace

std::size_t InputDecoder::add_sequences(std::span<const KeySequence> extra) {
  std::size_t added = 0;
  for (const KeySequence& sequence : extra) {
    const std::string_view bytes = sequence.bytes;
    if (bytes.size() < 2 || bytes.size() > kMaxSequenceBytes) continue;
    if (static_cast<unsigned char>(bytes[0]) != kEsc) continue;
    if (match(extra_, bytes).exact != nullptr) continue;  // The first one given wins.
    // Skip what the tables alone read as one key, ending at the last byte.
    InputDecoder tables;
    tables.feed(bytes.substr(0, bytes.size() - 1), Clock::time_point{});
    const bool held = tables.pending() && tables.take_events().empty();
    tables.feed(bytes.substr(bytes.size() - 1), Clock::time_point{});
    const std::vector<Event> events = tables.take_events();
    if (held && !tables.pending() && events.size() == 1 &&
        std::holds_alternative<KeyEvent>(events[0])) {
      continue;
    }
    extra_.push_back(sequence);
    ++added;
  }
  return added;
}

void InputDecoder::feed(std::string_view bytes, Clock::time_point now) {
  timeout(now);
  for (const char c : bytes) decode(static_cast<unsigned char>(c));
  if (!bytes.empty() && pending()) last_byte_ = now;
}

void InputDecoder::timeout(Clock::time_point now) {
  if (!pending() || now - last_byte_ < kEscapeTimeout) return;
  // Nothing longer came in time: held bytes are an added sequence if they equal one, else
  // the tables' bytes (which may hold a new candidate, so until none is left).
  while (!candidate_.empty()) {
    std::string held = std::move(candidate_);
    candidate_.clear();
    if (const KeySequence* exact = match(extra_, held).exact) {
      emit(exact->event);
    } else {
      release(held);
    }
  }
  if (!pending()) return;
  // Nothing followed in time: the prefix typed so far was a key of its own.
  const bool bare = sequence_size_ == 0 && !overflow_;
  if (alt_prefix_) emit(key_event(Key::Escape));  // ESC ESC ...: the first ESC was a key.
  if (state_ == State::Escape) {
    emit(key_event(Key::Escape));
  } else if (state_ == State::Csi && bare) {
    emit(char_event(U'[', Modifiers::Alt));
  } else if (state_ == State::Ss3 && bare) {
    emit(char_event(U'O', Modifiers::Alt));
  } else if (state_ == State::Dcs && bare) {
    emit(char_event(U'P', Modifiers::Alt));
  }
  reset();
}

std::optional<std::chrono::milliseconds> InputDecoder::poll_timeout(Clock::time_point now) const {
  if (!pending()) return std::nullopt;
  const Clock::time_point deadline = last_byte_ + kEscapeTimeout;
  if (now >= deadline) return std::chrono::milliseconds{0};
  return std::chrono::ceil<std::chrono::milliseconds>(deadline - now);
}

std::vector<Event> InputDecoder::take_events() {
  std::vector<Event> events(events_.begin(), events_.end());
  events_.clear();
  return events;
}

std::vector<TerminalReply> InputDecoder::take_replies() {
  std::vector<TerminalReply> replies(replies_.begin(), replies_.end());
  replies_.clear();
  return replies;
}

std::optional<Event> InputDecoder::next_event() {
  if (events_.empty()) return std::nullopt;
  Event event = events_.front();
  events_.pop_front();
  return event;
}

void InputDecoder::reset() {
  state_ = State::Ground;
  sequence_size_ = 0;
  overflow_ = false;
  alt_prefix_ = false;
  continuation_left_ = 0;
}

void InputDecoder::decode(unsigned char byte) {
  // Added sequences begin with ESC, which always starts a sequence afresh, so they are
  // looked for only between the tables' sequences.
  if (extra_.empty() || (state_ != State::Ground && candidate_.empty())) {
    dispatch(byte);
  } else {
    match_extra(byte);
  }
}

void InputDecoder::match_extra(unsigned char byte) {
  if (candidate_.empty() && byte != kEsc) {
    dispatch(byte);
    return;
  }
  candidate_ += static_cast<char>(byte);
  const ExtraMatch found = match(extra_, candidate_);
  if (found.longer) return;  // Wait for more (or the timeout).
  if (found.exact != nullptr) {
    emit(found.exact->event);
    candidate_.clear();
    return;
  }
  // Not an added sequence. If it was one before this byte (a longer one was possible),
  // that one is the key and the byte starts afresh; otherwise the tables read the bytes.
  std::string held = std::move(candidate_);
  candidate_.clear();
  held.pop_back();
  if (const KeySequence* before = match(extra_, held).exact) {
    emit(before->event);
    decode(byte);
  } else {
    held += static_cast<char>(byte);
    release(held);
  }
}

// Gives the first held byte (the ESC) to the tables' state machine and decodes the rest
// afresh, so an ESC among them may begin an added sequence again.
void InputDecoder::release(std::string_view held) {
  dispatch(static_cast<unsigned char>(held[0]));
  for (const char c : held.substr(1)) decode(static_cast<unsigned char>(c));
}

void InputDecoder::dispatch(unsigned char byte) {
  switch (state_) {
    case State::Ground: ground(byte, Modifiers::None); return;
    case State::Escape: escape(byte); return;
    case State::Csi: csi(byte); return;
    case State::LinuxConsole: linux_console(byte); return;
    case State::Ss3: ss3(byte); return;
    case State::X10Mouse: x10_mouse(byte); return;
    case State::Utf8: utf8(byte); return;
    case State::Dcs: dcs(byte); return;
    case State::DcsEscape: dcs_escape(byte); return;
  }
}

// A byte outside any sequence; `extra` is Alt when an ESC came just before it.
void InputDecoder::ground(unsigned char byte, Modifiers extra) {
  if (byte == kEsc) {
    state_ = State::Escape;
  } else if (byte == '\r' || byte == '\n') {
    emit(key_event(Key::Enter, extra));
  } else if (byte == '\t') {
    emit(key_event(Key::Tab, extra));
  } else if (byte == kDel || byte == '\b') {
    emit(key_event(Key::Backspace, extra));
  } else if (byte == 0x00) {
    emit(char_event(U' ', Modifiers::Ctrl | extra));  // Ctrl+Space (and Ctrl+@).
  } else if (byte < 0x20) {
    // C0 controls are Ctrl+key: 0x01-0x1A Ctrl+a..z, 0x1C-0x1F Ctrl+\ ] ^ _ (byte + 0x40;
    // the letters are given in lower case).
    const char32_t key = byte <= 0x1A ? U'a' + (byte - 1) : char32_t{byte} + 0x40;
    emit(char_event(key, Modifiers::Ctrl | extra));
  } else if (byte < 0x80) {
    emit(char_event(byte, extra));
  } else {
    start_utf8(byte, extra);
  }
}

void InputDecoder::escape(unsigned char byte) {
  if (byte == '[') {
    state_ = State::Csi;
  } else if (byte == 'O') {
    state_ = State::Ss3;
  } else if (byte == 'P') {
    state_ = State::Dcs;  // A reply string, or Alt+P: the next byte tells.
  } else if (byte == kEsc) {
    // ESC ESC: Alt before a sequence (ESC ESC [ B is Alt+Down), or the Escape key followed
    // by a pending ESC; which one, the next byte tells. A third ESC makes the first a key.
    if (alt_prefix_) emit(key_event(Key::Escape));
    alt_prefix_ = true;
  } else {
    const bool doubled = alt_prefix_;
    reset();
    if (doubled) emit(key_event(Key::Escape));  // ESC ESC key: the first ESC was the key.
    const std::optional<EscapeByteKey> own =
        find_entry(kEscapeByteKeys, &EscapeByteKey::byte, static_cast<char>(byte));
    if (own) {
      emit(key_event(own->key));
    } else {
      ground(byte, Modifiers::Alt);  // ESC then a key is Alt+key.
    }
  }
}

// True while the pending CSI holds one number and nothing else, as in rxvt's `ESC [ 2 $`.
bool InputDecoder::csi_is_one_number() const {
  if (sequence_size_ == 0 || overflow_) return false;
  for (std::size_t i = 0; i < sequence_size_; ++i) {
    if (sequence_[i] < '0' || sequence_[i] > '9') return false;
  }
  return true;
}

void InputDecoder::emit_key(std::optional<KeyEvent> key) {
  if (!key) return;
  if (alt_prefix_) key->modifiers |= Modifiers::Alt;
  emit(*key);
}

void InputDecoder::csi(unsigned char byte) {
  if (byte == '$' && csi_is_one_number()) {
    finish_csi(byte);  // rxvt ends a shifted key with '$', an intermediate byte elsewhere.
    reset();
  } else if (is_parameter_byte(byte) || is_intermediate_byte(byte)) {
    if (sequence_size_ + kCsiFraming < kMaxSequenceBytes) {
      sequence_[sequence_size_++] = byte;
    } else {
      overflow_ = true;  // Too long to be ours: skip to its final byte, then drop it.
    }
  } else if (is_final_byte(byte)) {
    if (sequence_size_ == 0 && byte == 'M') {
      state_ = State::X10Mouse;  // ESC [ M, then three bytes.
    } else if (sequence_size_ == 0 && byte == '[') {
      state_ = State::LinuxConsole;
    } else {
      if (!overflow_) finish_csi(byte);
      reset();
    }
  } else {
    reset();
    decode(byte);
  }
}

void InputDecoder::finish_csi(unsigned char final_byte) {
  const std::span<const std::uint8_t> bytes(sequence_, sequence_size_);
  if (!bytes.empty() && bytes[0] == '<') {
    if (final_byte == 'M' || final_byte == 'm') finish_sgr_mouse(final_byte == 'm');
    return;
  }
  // CSI ? ... c: the Primary Device Attributes, our queries' sentinel. Other private
  // reports (CSI ? ...) are no keys either.
  if (!bytes.empty() && bytes[0] == '?') {
    if (final_byte == 'c') replies_.push_back(TerminalReply{ReplyKind::DeviceAttributes, {}, {}});
    return;
  }
  if (final_byte == 't' && finish_window_report(sequence_, sequence_size_)) return;
  const std::optional<Parameters> parameters = parse_parameters(bytes);
  if (!parameters || parameters->count > 2) return;
  const int first = parameters->value[0];
  const Modifiers modifiers = modifiers_from_parameter(parameters->value[1]);
  const char final_char = static_cast<char>(final_byte);

  // ESC [ n ~ (vt220), or rxvt's ESC [ n $, ^, @, whose final carries the modifiers instead.
  if (const std::optional<NumberFinal> number_final =
          find_entry(kNumberFinals, &NumberFinal::final_byte, final_char)) {
    if (number_final->modifiers != Modifiers::None && parameters->count != 1) return;
    emit_key(find_key(kCsiTildeKeys, first, modifiers | number_final->modifiers));
    return;
  }
  // ESC [ A, or ESC [ 1 ; m A with modifiers. Another first parameter is some other report
  // (ESC [ row ; col R is a cursor position, not F3).
  if (first > 1) return;
  if (std::optional<KeyEvent> key = find_key(kCsiFinalKeys, final_char, modifiers)) {
    emit_key(key);
  } else {
    emit_key(find_char(kCsiKeypadChars, final_char, modifiers));
  }
}

// A window report, CSI n ; ... t: "6 ; height ; width" is the cell size in pixels; any
// other is not ours. True when the sequence was one (and so is no key).
bool InputDecoder::finish_window_report(const std::uint8_t* bytes, std::size_t size) {
  const std::optional<Parameters> parameters =
      parse_parameters(std::span<const std::uint8_t>(bytes, size));
  if (!parameters || parameters->count < 3) return false;
  const int height = parameters->value[1];
  const int width = parameters->value[2];
  if (parameters->count == 3 && parameters->value[0] == 6 && height > 0 && width > 0) {
    replies_.push_back(TerminalReply{ReplyKind::CellSize, CellPixels{width, height}, {}});
  }
  return true;
}

// SGR mouse: ESC [ < b ; x ; y M for press and motion, ... m for release.
void InputDecoder::finish_sgr_mouse(bool released) {
  const std::span<const std::uint8_t> bytes(sequence_ + 1, sequence_size_ - 1);
  const std::optional<Parameters> parameters = parse_parameters(bytes);
  if (!parameters || parameters->count != 3) return;
  const int b = parameters->value[0];
  const int x = parameters->value[1];
  const int y = parameters->value[2];
  if (const std::optional<MouseEvent> mouse = decode_mouse(b, x, y, released, false)) {
    emit(*mouse);
  }
}

void InputDecoder::linux_console(unsigned char byte) {
  if (is_final_byte(byte)) {
    emit_key(find_key(kLinuxConsoleKeys, static_cast<char>(byte)));
    reset();
  } else {
    reset();
    if (byte < 0x20 || byte >= kDel) decode(byte);
  }
}

// SS3: ESC O FINAL, or ESC O m FINAL with a modifier digit (older xterm, Konsole).
void InputDecoder::ss3(unsigned char byte) {
  constexpr std::size_t kMaxDigits = 2;
  if (byte >= '0' && byte <= '9') {
    if (sequence_size_ < kMaxDigits) {
      sequence_[sequence_size_++] = byte;
    } else {
      overflow_ = true;
    }
  } else if (is_final_byte(byte)) {
    const std::optional<Parameters> parameters =
        parse_parameters(std::span<const std::uint8_t>(sequence_, sequence_size_));
    if (!overflow_ && parameters) {
      const char final_char = static_cast<char>(byte);
      const Modifiers modifiers = modifiers_from_parameter(parameters->value[0]);
      std::optional<KeyEvent> key = find_key(kSs3FinalKeys, final_char, modifiers);
      emit_key(key ? key : find_char(kSs3KeypadChars, final_char, modifiers));
    }
    reset();
  } else {
    reset();
    if (byte < 0x20 || byte >= kDel) decode(byte);
  }
}

// X10 mouse: ESC [ M cb cx cy, each byte the value + 32 (so printable), coordinates 1-based.
void InputDecoder::x10_mouse(unsigned char byte) {
  constexpr int kOffset = 32;
  if (byte < kOffset) {  // Not a coordinate byte: the report was cut short.
    reset();
    decode(byte);
    return;
  }
  sequence_[sequence_size_++] = byte;
  if (sequence_size_ < 3) return;
  const int b = sequence_[0] - kOffset;
  const int x = sequence_[1] - kOffset;
  const int y = sequence_[2] - kOffset;
  reset();
  if (const std::optional<MouseEvent> mouse = decode_mouse(b, x, y, false, true)) emit(*mouse);
}

// UTF-8 (RFC 3629): the lead byte gives the length and the allowed range of the next byte,
// which rules out overlong forms, surrogates and values past U+10FFFF.
void InputDecoder::start_utf8(unsigned char lead, Modifiers extra) {
  utf8_min_ = 0x80;
  utf8_max_ = 0xBF;
  if (lead >= 0xC2 && lead <= 0xDF) {
    continuation_left_ = 1;
    codepoint_ = lead & 0x1Fu;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    continuation_left_ = 2;
    codepoint_ = lead & 0x0Fu;
    if (lead == 0xE0) utf8_min_ = 0xA0;
    if (lead == 0xED) utf8_max_ = 0x9F;
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    continuation_left_ = 3;
    codepoint_ = lead & 0x07u;
    if (lead == 0xF0) utf8_min_ = 0x90;
    if (lead == 0xF4) utf8_max_ = 0x8F;
  } else {
    return;  // A stray continuation byte or an impossible lead byte: dropped.
  }
  utf8_modifiers_ = extra;
  state_ = State::Utf8;
}

void InputDecoder::utf8(unsigned char byte) {
  if (byte < utf8_min_ || byte > utf8_max_) {
    reset();  // The character was cut short; the byte may begin something else.
    decode(byte);
    return;
  }
  codepoint_ = (codepoint_ << 6) | (byte & 0x3Fu);
  utf8_min_ = 0x80;
  utf8_max_ = 0xBF;
  if (--continuation_left_ > 0) return;
  reset();
  // U+0080-U+009F are the C1 controls, not printable characters.
  if (codepoint_ >= 0xA0) emit(char_event(codepoint_, utf8_modifiers_));
}

// A reply string, ESC P ... ESC backslash. Its first byte must be a digit of a reply; a
// control byte or one >= 0x80 cuts it short, and is then decoded afresh.
void InputDecoder::dcs(unsigned char byte) {
  if (sequence_size_ == 0 && !overflow_ && byte != '0' && byte != '1') {
    emit_key(char_event(U'P', Modifiers::Alt));  // Not a reply: ESC P was Alt+P.
    reset();
    decode(byte);
  } else if (byte == kEsc) {
    state_ = State::DcsEscape;
  } else if (byte < 0x20 || byte >= kDel) {
    reset();
    decode(byte);
  } else if (sequence_size_ < kMaxSequenceBytes) {
    sequence_[sequence_size_++] = byte;
  } else {
    overflow_ = true;  // Too long to be ours: skip to its end, then drop it.
  }
}

void InputDecoder::dcs_escape(unsigned char byte) {
  if (byte == '\\') {
    if (!overflow_) finish_dcs();
    reset();
    return;
  }
  // The ESC began something else: the string is dropped and the ESC starts afresh.
  reset();
  state_ = State::Escape;
  dispatch(byte);
}

namespace {

// "524742" -> "RGB": two hex digits per byte; nullopt for anything else.
std::optional<std::string> decode_hex(std::string_view hex) {
  const auto nibble = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  if (hex.empty() || hex.size() % 2 != 0) return std::nullopt;
  std::string text;
  for (std::size_t i = 0; i < hex.size(); i += 2) {
    const int high = nibble(hex[i]), low = nibble(hex[i + 1]);
    if (high < 0 || low < 0) return std::nullopt;
    text += static_cast<char>(high * 16 + low);
  }
  return text;
}

}  // namespace

// XTGETTCAP's reply: "1+r" then NAME[=VALUE] items split by ';', all in hex, for known
// capabilities; "0+r" (a name may follow) for an unknown one. Other strings (DECRQSS's
// "1$r...") are not ours and are dropped.
void InputDecoder::finish_dcs() {
  const std::string text(sequence_, sequence_ + sequence_size_);
  if (text.size() < 3 || text.compare(1, 2, "+r") != 0) return;
  if (text[0] == '0') {
    replies_.push_back(TerminalReply{ReplyKind::NoCapability, {}, {}});
    return;
  }
  std::string_view items = std::string_view(text).substr(3);
  while (!items.empty()) {
    const std::size_t end = std::min(items.find(';'), items.size());
    const std::string_view item = items.substr(0, end);
    if (std::optional<std::string> name = decode_hex(item.substr(0, item.find('=')))) {
      replies_.push_back(TerminalReply{ReplyKind::Capability, {}, std::move(*name)});
    }
    items.remove_prefix(std::min(end + 1, items.size()));
  }
}

}  // namespace rt
