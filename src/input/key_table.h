// Which escape sequence means which key, as data.
//
// Terminals report special keys in three shapes (see xterm's ctlseqs, "PC-Style Function
// Keys", and https://invisible-island.net/xterm/xterm-function-keys.html):
//
//   CSI final       ESC [ A           arrows, Home/End, F1-F4, BackTab; by final byte
//   CSI number ~    ESC [ 5 ~         PgUp, Insert, Delete, F5-F12; by the first parameter
//   SS3 final       ESC O A           the same keys in application cursor/keypad mode
//
// Any of them may carry a modifier parameter m, `ESC [ 1 ; 5 A` or `ESC [ 5 ; 3 ~`, where
// m - 1 is a bit field: 1 Shift, 2 Alt, 4 Ctrl, 8 Meta (iTerm2 sends Meta for Alt, so it is
// read as Alt). The other common forms, from the terminals' terminfo entries:
//
//   rxvt            ESC [ a .. d      Shift+arrows;  ESC O a .. d   Ctrl+arrows
//                   ESC [ n $         Shift, ESC [ n ^ Ctrl, ESC [ n @ Ctrl+Shift, on any
//                                     CSI number key (the `~` of the vt220 form replaced)
//   vt220 F13-F20   ESC [ 25 ~ ..     rxvt, PuTTY and the Linux console number Shift+F3..F10
//                                     as F13..F20 (Shift+F1 and F2 send F11 and F12)
//   Linux console   ESC [ [ A .. E    F1-F5;  ESC Tab  back-tab
//   keypad          ESC O p .. y      the digits in application keypad mode; ESC O E,
//                                     ESC [ E, ESC [ G the centre key (keypad 5)
//   Alt prefix      ESC <key>         Alt+key, also before a sequence: ESC ESC [ B Alt+Down
#pragma once

#include <array>
#include <optional>

#include "input/event.h"

namespace rt {

// A key and the modifiers its sequence implies by itself (rxvt's `ESC [ a` is Shift+Up).
struct FinalByteKey {
  char final_byte;
  Key key;
  Modifiers implied = Modifiers::None;
};

struct NumberKey {
  int number;
  Key key;
  Modifiers implied = Modifiers::None;
};

// A byte that ends a sequence as a printable character would (the keypad's digits).
struct FinalByteChar {
  char final_byte;
  char32_t codepoint;
};

// The finals of both the CSI and the SS3 form: the arrows, Home, End and F1-F4 (xterm sends
// either form of them, by its cursor-key mode).
inline constexpr std::array kCursorFinalKeys{
    FinalByteKey{'A', Key::Up},   FinalByteKey{'B', Key::Down}, FinalByteKey{'C', Key::Right},
    FinalByteKey{'D', Key::Left}, FinalByteKey{'H', Key::Home}, FinalByteKey{'F', Key::End},
    FinalByteKey{'P', Key::F1},   FinalByteKey{'Q', Key::F2},   FinalByteKey{'R', Key::F3},
    FinalByteKey{'S', Key::F4},
};

// One form's table: the shared finals, then its own.
template <std::size_t N, std::size_t M>
constexpr std::array<FinalByteKey, N + M> with_cursor_finals(
    const std::array<FinalByteKey, N>& shared, const std::array<FinalByteKey, M>& own) {
  std::array<FinalByteKey, N + M> table{};
  for (std::size_t i = 0; i < N; ++i) table[i] = shared[i];
  for (std::size_t i = 0; i < M; ++i) table[N + i] = own[i];
  return table;
}

// `ESC [ <params> FINAL`; rxvt's Shift+arrows are the lower-case finals.
inline constexpr std::array kCsiFinalKeys =
    with_cursor_finals(kCursorFinalKeys, std::array{
                                             FinalByteKey{'Z', Key::BackTab},
                                             FinalByteKey{'a', Key::Up, Modifiers::Shift},
                                             FinalByteKey{'b', Key::Down, Modifiers::Shift},
                                             FinalByteKey{'c', Key::Right, Modifiers::Shift},
                                             FinalByteKey{'d', Key::Left, Modifiers::Shift},
                                         });

// `ESC [ FINAL` without parameters only: the keypad's centre key (VTE, the Linux console).
inline constexpr std::array kCsiKeypadChars{
    FinalByteChar{'E', U'5'},
    FinalByteChar{'G', U'5'},
};

// `ESC [ NUMBER ; <modifier> ~` (vt220 style); vt220's F13-F20 are Shift+F3..F10.
inline constexpr std::array kCsiTildeKeys{
    NumberKey{1, Key::Home},
    NumberKey{2, Key::Insert},
    NumberKey{3, Key::Delete},
    NumberKey{4, Key::End},
    NumberKey{5, Key::PageUp},
    NumberKey{6, Key::PageDown},
    NumberKey{7, Key::Home},
    NumberKey{8, Key::End},
    NumberKey{11, Key::F1},
    NumberKey{12, Key::F2},
    NumberKey{13, Key::F3},
    NumberKey{14, Key::F4},
    NumberKey{15, Key::F5},
    NumberKey{17, Key::F6},
    NumberKey{18, Key::F7},
    NumberKey{19, Key::F8},
    NumberKey{20, Key::F9},
    NumberKey{21, Key::F10},
    NumberKey{23, Key::F11},
    NumberKey{24, Key::F12},
    NumberKey{25, Key::F3, Modifiers::Shift},
    NumberKey{26, Key::F4, Modifiers::Shift},
    NumberKey{28, Key::F5, Modifiers::Shift},
    NumberKey{29, Key::F6, Modifiers::Shift},
    NumberKey{31, Key::F7, Modifiers::Shift},
    NumberKey{32, Key::F8, Modifiers::Shift},
    NumberKey{33, Key::F9, Modifiers::Shift},
    NumberKey{34, Key::F10, Modifiers::Shift},
};

// The final byte of `ESC [ NUMBER FINAL` and the modifiers it stands for: vt220's `~`, and
// rxvt's `$` Shift, `^` Ctrl, `@` Ctrl+Shift.
struct NumberFinal {
  char final_byte;
  Modifiers modifiers;
};
inline constexpr std::array kNumberFinals{
    NumberFinal{'~', Modifiers::None},
    NumberFinal{'$', Modifiers::Shift},
    NumberFinal{'^', Modifiers::Ctrl},
    NumberFinal{'@', Modifiers::Ctrl | Modifiers::Shift},
};

// `ESC O <modifier> FINAL`; 'M' is the keypad Enter in application keypad mode, and rxvt's
// Ctrl+arrows are the lower-case finals.
inline constexpr std::array kSs3FinalKeys =
    with_cursor_finals(kCursorFinalKeys, std::array{
                                             FinalByteKey{'M', Key::Enter},
                                             FinalByteKey{'a', Key::Up, Modifiers::Ctrl},
                                             FinalByteKey{'b', Key::Down, Modifiers::Ctrl},
                                             FinalByteKey{'c', Key::Right, Modifiers::Ctrl},
                                             FinalByteKey{'d', Key::Left, Modifiers::Ctrl},
                                         });

// `ESC O FINAL` from the keypad in application keypad mode: what the key would type.
inline constexpr std::array kSs3KeypadChars{
    FinalByteChar{'p', U'0'}, FinalByteChar{'q', U'1'}, FinalByteChar{'r', U'2'},
    FinalByteChar{'s', U'3'}, FinalByteChar{'t', U'4'}, FinalByteChar{'u', U'5'},
    FinalByteChar{'v', U'6'}, FinalByteChar{'w', U'7'}, FinalByteChar{'x', U'8'},
    FinalByteChar{'y', U'9'}, FinalByteChar{'E', U'5'}, FinalByteChar{'k', U'+'},
    FinalByteChar{'m', U'-'}, FinalByteChar{'j', U'*'}, FinalByteChar{'o', U'/'},
    FinalByteChar{'n', U'.'}, FinalByteChar{'l', U','}, FinalByteChar{'X', U'='},
};

// `ESC BYTE` pairs that are keys of their own rather than Alt+BYTE: the Linux console's
// back-tab is ESC Tab.
struct EscapeByteKey {
  char byte;
  Key key;
};
inline constexpr std::array kEscapeByteKeys{
    EscapeByteKey{'\t', Key::BackTab},
};

// `ESC [ [ FINAL`, the Linux console's F1-F5.
inline constexpr std::array kLinuxConsoleKeys{
    FinalByteKey{'A', Key::F1}, FinalByteKey{'B', Key::F2}, FinalByteKey{'C', Key::F3},
    FinalByteKey{'D', Key::F4}, FinalByteKey{'E', Key::F5},
};

// The entry of `table` whose key field (`final_byte`, `number` or `byte`) is `wanted`.
template <typename Entry, std::size_t N, typename Field, typename Value>
constexpr std::optional<Entry> find_entry(const std::array<Entry, N>& table, Field Entry::*field,
                                          Value wanted) {
  for (const Entry& entry : table) {
    if (entry.*field == wanted) return entry;
  }
  return std::nullopt;
}

// The key event of `table`'s entry for `final_byte`, with its implied modifiers and `extra`.
template <std::size_t N>
constexpr std::optional<KeyEvent> find_key(const std::array<FinalByteKey, N>& table,
                                           char final_byte, Modifiers extra = Modifiers::None) {
  const std::optional<FinalByteKey> entry =
      find_entry(table, &FinalByteKey::final_byte, final_byte);
  if (!entry) return std::nullopt;
  return key_event(entry->key, entry->implied | extra);
}

template <std::size_t N>
constexpr std::optional<KeyEvent> find_key(const std::array<NumberKey, N>& table, int number,
                                           Modifiers extra = Modifiers::None) {
  const std::optional<NumberKey> entry = find_entry(table, &NumberKey::number, number);
  if (!entry) return std::nullopt;
  return key_event(entry->key, entry->implied | extra);
}

template <std::size_t N>
constexpr std::optional<KeyEvent> find_char(const std::array<FinalByteChar, N>& table,
                                            char final_byte, Modifiers extra = Modifiers::None) {
  const std::optional<FinalByteChar> entry =
      find_entry(table, &FinalByteChar::final_byte, final_byte);
  if (!entry) return std::nullopt;
  return char_event(entry->codepoint, extra);
}

// The modifiers of a key sequence's parameter m (absent or 1: none): m - 1 is the bit field
// 1 Shift, 2 Alt, 4 Ctrl, which is exactly `Modifiers`, and 8 Meta, which iTerm2 sends for
// Alt and so is read as Alt; bits above are ignored.
constexpr Modifiers modifiers_from_parameter(int m) {
  if (m <= 1) return Modifiers::None;
  constexpr int kMeta = 8;
  const int bits = m - 1;
  const Modifiers meta = (bits & kMeta) != 0 ? Modifiers::Alt : Modifiers::None;
  return static_cast<Modifiers>(bits & 0b111) | meta;
}

static_assert(find_key(kCsiTildeKeys, 24) == key_event(Key::F12));
static_assert(find_key(kCsiTildeKeys, 25) == key_event(Key::F3, Modifiers::Shift));
static_assert(find_key(kCsiFinalKeys, 'S') == key_event(Key::F4));
static_assert(find_key(kCsiFinalKeys, 'Z') == key_event(Key::BackTab));
static_assert(find_key(kSs3FinalKeys, 'P') == key_event(Key::F1));
static_assert(find_key(kSs3FinalKeys, 'a') == key_event(Key::Up, Modifiers::Ctrl));
static_assert(modifiers_from_parameter(5) == Modifiers::Ctrl);
static_assert(modifiers_from_parameter(10) == (Modifiers::Alt | Modifiers::Shift));
static_assert(modifiers_from_parameter(8) == (Modifiers::Ctrl | Modifiers::Alt | Modifiers::Shift));

}  // namespace rt
