// Input events: what the decoder makes of the bytes a terminal sends.
//
// A key press is a `KeyEvent`: either a named key (arrows, F1-F12, ...) or a printable
// character carried as one Unicode codepoint (`Key::Char`). A mouse report is a `MouseEvent`
// in 0-based cells. `Event` holds either; `event_name` spells one out as text for tests and
// event scripts ("Ctrl+Left", "a", "F5", "mouse press left 3,4").
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

namespace rt {

// The keys a terminal can report. `Char` is any printable character; its codepoint is in
// `KeyEvent::codepoint`. Ctrl+letter arrives as `Char` with the letter and `Modifiers::Ctrl`.
enum class Key : std::uint8_t {
  Char,
  Enter,
  Tab,
  BackTab,
  Backspace,
  Escape,
  Up,
  Down,
  Left,
  Right,
  Home,
  End,
  PageUp,
  PageDown,
  Insert,
  Delete,
  F1,
  F2,
  F3,
  F4,
  F5,
  F6,
  F7,
  F8,
  F9,
  F10,
  F11,
  F12,
};

// A bit set of modifier keys. The values are xterm's key-modifier bit field (the "m - 1" of
// `CSI 1 ; m A`), so that parameter converts by a mask; mouse reports use other bits and are
// converted where they are decoded.
enum class Modifiers : std::uint8_t {
  None = 0,
  Shift = 1,
  Alt = 2,
  Ctrl = 4,
};

constexpr Modifiers operator|(Modifiers a, Modifiers b) {
  return static_cast<Modifiers>(static_cast<std::uint8_t>(a) | static_cast<std::uint8_t>(b));
}
constexpr Modifiers operator&(Modifiers a, Modifiers b) {
  return static_cast<Modifiers>(static_cast<std::uint8_t>(a) & static_cast<std::uint8_t>(b));
}
constexpr Modifiers& operator|=(Modifiers& a, Modifiers b) { return a = a | b; }

// True when every modifier in `wanted` is in `set`.
constexpr bool has(Modifiers set, Modifiers wanted) { return (set & wanted) == wanted; }

struct KeyEvent {
  Key key = Key::Char;
  Modifiers modifiers = Modifiers::None;
  char32_t codepoint = 0;  // The character when key == Key::Char, else 0.

  friend constexpr bool operator==(const KeyEvent&, const KeyEvent&) = default;
};

// A named key, e.g. key_event(Key::Left, Modifiers::Ctrl).
constexpr KeyEvent key_event(Key key, Modifiers modifiers = Modifiers::None) {
  return KeyEvent{key, modifiers, 0};
}

// A printable character, e.g. char_event(U'a', Modifiers::Alt).
constexpr KeyEvent char_event(char32_t codepoint, Modifiers modifiers = Modifiers::None) {
  return KeyEvent{Key::Char, modifiers, codepoint};
}

enum class MouseButton : std::uint8_t { None, Left, Middle, Right, WheelUp, WheelDown };

// Press and Release for buttons; Drag is motion with a button held, Move without one. A wheel
// step is a Press of WheelUp or WheelDown.
enum class MouseAction : std::uint8_t { Press, Release, Drag, Move };

struct MouseEvent {
  MouseButton button = MouseButton::None;
  MouseAction action = MouseAction::Press;
  int col = 0;  // 0-based cell column, 0 at the left edge.
  int row = 0;  // 0-based cell row, 0 at the top edge.
  Modifiers modifiers = Modifiers::None;

  friend constexpr bool operator==(const MouseEvent&, const MouseEvent&) = default;
};

using Event = std::variant<KeyEvent, MouseEvent>;

// The text name of a key without modifiers: "Enter", "F5", "a", "Space" for ' ', "é".
std::string key_name(const KeyEvent& key);

// The text name of an event. Keys: modifiers in the order Ctrl, Alt, Shift, each followed by
// '+', then the key name: "Ctrl+Left", "Alt+x", "F5", "Ctrl+Shift+Up". Mouse:
// "mouse ACTION [MODS+]BUTTON COL,ROW" in 0-based cells: "mouse press left 3,4",
// "mouse drag Ctrl+left 10,2", "mouse press wheelup 0,0", "mouse move none 5,5".
std::string event_name(const Event& event);

// The inverse of event_name for keys: "Ctrl+Left" -> key_event(Key::Left, Ctrl). A single
// UTF-8 character (or "Space") is a Char. Returns nullopt for an unknown name.
std::optional<KeyEvent> parse_key_name(std::string_view name);

// Appends the UTF-8 encoding of `codepoint` to `out` (nothing for an invalid codepoint).
void append_utf8(std::string& out, char32_t codepoint);

}  // namespace rt
