// Terminal input bytes -> key and mouse events. Pure: no I/O, time is passed in.
//
// Usage, from a poll loop:
//
//   InputDecoder decoder;
//   poll(..., decoder.poll_timeout(now))      // wake in time for a pending lone ESC
//   decoder.feed(bytes_read, now);            // or decoder.timeout(now) when poll timed out
//   for (const Event& e : decoder.take_events()) handle(e);
//
// The decoder reads one byte at a time through a small state machine, so a sequence split
// across reads reassembles, and its memory is bounded: it keeps at most kMaxSequenceBytes of
// one pending sequence (a longer one is skipped to its end and dropped) plus the events not
// yet taken. Unknown or malformed sequences are dropped; an ESC always starts afresh, so
// whatever garbage came before, a complete valid sequence after it is decoded.
//
// A lone ESC is ambiguous: the Escape key, or the start of a sequence. It stays pending
// until kEscapeTimeout has passed without more bytes, then becomes Escape. The same rule
// turns a pending "ESC [" into Alt+[ and "ESC O" into Alt+O; any other unfinished sequence
// is dropped on the timeout. An ESC before a sequence is Alt (ESC ESC [ B is Alt+Down);
// ESC ESC followed by anything else is Escape, then that.
//
// Replies to the terminal queries (terminal_reply.h) are decoded too, never as keys: they go
// to their own queue, take_replies(), whenever they come (a late one as well). "ESC P" opens
// a reply string only when a '0' or '1' follows, as in every XTGETTCAP reply; otherwise it is
// Alt+P, and a lone "ESC P" becomes Alt+P on the timeout.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "input/event.h"
#include "input/terminal_reply.h"

namespace rt {

using Clock = std::chrono::steady_clock;

// How long a pending ESC waits for the rest of a sequence before it is the Escape key.
inline constexpr std::chrono::milliseconds kEscapeTimeout{50};

// The longest escape sequence kept; a longer one is discarded.
inline constexpr std::size_t kMaxSequenceBytes = 64;

// A sequence the tables do not know and the key it stands for, e.g. from terminfo.
struct KeySequence {
  std::string bytes;
  KeyEvent event;

  friend bool operator==(const KeySequence&, const KeySequence&) = default;
};

class InputDecoder {
 public:
  InputDecoder() = default;
  explicit InputDecoder(std::span<const KeySequence> extra) { add_sequences(extra); }

  // Adds sequences to decode besides the tables': only those that begin with ESC, fit in
  // kMaxSequenceBytes and that the tables do not already decode as one key, so that a
  // table's meaning always wins. Returns how many were added.
  std::size_t add_sequences(std::span<const KeySequence> extra);

  // Decodes `bytes`, received at `now`, appending events to the queue. A pending sequence
  // older than kEscapeTimeout at `now` is resolved first (see timeout).
  void feed(std::string_view bytes, Clock::time_point now);

  // Resolves a pending sequence if kEscapeTimeout has passed since its last byte: a lone ESC
  // becomes Escape, "ESC [" Alt+[, "ESC O" Alt+O; anything else unfinished is dropped.
  void timeout(Clock::time_point now);

  // How long from `now` until timeout() would resolve the pending sequence, rounded up to
  // whole milliseconds (zero if already due); nullopt when nothing is pending.
  std::optional<std::chrono::milliseconds> poll_timeout(Clock::time_point now) const;

  // True while bytes of an unfinished sequence are held.
  bool pending() const { return state_ != State::Ground || !candidate_.empty(); }

  // The decoded events, oldest first, removed from the queue.
  std::vector<Event> take_events();

  // The oldest decoded event, removed from the queue; nullopt when the queue is empty.
  std::optional<Event> next_event();

  // The decoded replies to terminal queries, oldest first, removed from their queue.
  std::vector<TerminalReply> take_replies();

 private:
  enum class State : std::uint8_t {
    Ground,        // between sequences
    Escape,        // after ESC
    Csi,           // after ESC [, collecting parameter and intermediate bytes
    LinuxConsole,  // after ESC [ [
    Ss3,           // after ESC O, collecting a modifier digit
    X10Mouse,      // after ESC [ M, collecting three coordinate bytes
    Utf8,          // inside a multi-byte UTF-8 character
    Dcs,           // after ESC P, collecting a reply string
    DcsEscape,     // after an ESC inside a reply string: its end is ESC backslash
  };

  void decode(unsigned char byte);
  void dispatch(unsigned char byte);
  void match_extra(unsigned char byte);
  void release(std::string_view held);
  void ground(unsigned char byte, Modifiers extra);
  void escape(unsigned char byte);
  void csi(unsigned char byte);
  void linux_console(unsigned char byte);
  void ss3(unsigned char byte);
  void x10_mouse(unsigned char byte);
  void utf8(unsigned char byte);
  void dcs(unsigned char byte);
  void dcs_escape(unsigned char byte);
  void finish_dcs();
  bool finish_window_report(const std::uint8_t* bytes, std::size_t size);

  void finish_csi(unsigned char final_byte);
  bool csi_is_one_number() const;
  void finish_sgr_mouse(bool released);
  void start_utf8(unsigned char lead, Modifiers extra);
  void emit(Event event) { events_.push_back(event); }
  void emit_key(std::optional<KeyEvent> key);  // With Alt after an ESC prefix; none: nothing.
  void reset();

  State state_ = State::Ground;
  Clock::time_point last_byte_{};  // When the pending sequence last grew.

  // The parameter and intermediate bytes of the pending CSI or SS3 sequence (or the X10
  // mouse bytes); `overflow` once it outgrew kMaxSequenceBytes and is being skipped.
  std::uint8_t sequence_[kMaxSequenceBytes] = {};
  std::size_t sequence_size_ = 0;
  bool overflow_ = false;
  bool alt_prefix_ = false;  // An ESC came before the pending sequence's ESC.

  // The pending UTF-8 character.
  char32_t codepoint_ = 0;
  int continuation_left_ = 0;
  unsigned char utf8_min_ = 0x80, utf8_max_ = 0xBF;  // Allowed range of the next byte.
  Modifiers utf8_modifiers_ = Modifiers::None;

  std::deque<Event> events_;
  std::deque<TerminalReply> replies_;

  // The added sequences, and the bytes read so far that may begin one of them; these reach
  // the state machine only once they cannot.
  std::vector<KeySequence> extra_;
  std::string candidate_;
};

}  // namespace rt
