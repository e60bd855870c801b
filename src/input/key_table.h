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
// m - 1 is a bit field: 1 Shift, 2 Alt, 4 Ctrl (8 Meta, folded into nothing here).
// The Linux console sends F1-F5 as `ESC [ [ A` .. `ESC [ [ E`.
#pragma once

#include <array>
#include <optional>

#include "input/event.h"

namespace rt {

struct FinalByteKey {
  char final_byte;
  Key key;
};

struct NumberKey {
  int number;
  Key key;
};

// `ESC [ <params> FINAL`.
inline constexpr std::array kCsiFinalKeys{
    FinalByteKey{'A', Key::Up},   FinalByteKey{'B', Key::Down},   FinalByteKey{'C', Key::Right},
    FinalByteKey{'D', Key::Left}, FinalByteKey{'H', Key::Home},   FinalByteKey{'F', Key::End},
    FinalByteKey{'P', Key::F1},   FinalByteKey{'Q', Key::F2},     FinalByteKey{'R', Key::F3},
    FinalByteKey{'S', Key::F4},   FinalByteKey{'Z', Key::BackTab},
};

// `ESC [ NUMBER ; <modifier> ~` (vt220 style).
inline constexpr std::array kCsiTildeKeys{
    NumberKey{1, Key::Home},     NumberKey{2, Key::Insert},  NumberKey{3, Key::Delete},
    NumberKey{4, Key::End},      NumberKey{5, Key::PageUp},  NumberKey{6, Key::PageDown},
    NumberKey{7, Key::Home},     NumberKey{8, Key::End},     NumberKey{11, Key::F1},
    NumberKey{12, Key::F2},      NumberKey{13, Key::F3},     NumberKey{14, Key::F4},
    NumberKey{15, Key::F5},      NumberKey{17, Key::F6},     NumberKey{18, Key::F7},
    NumberKey{19, Key::F8},      NumberKey{20, Key::F9},     NumberKey{21, Key::F10},
    NumberKey{23, Key::F11},     NumberKey{24, Key::F12},
};

// `ESC O <modifier> FINAL`; 'M' is the keypad Enter in application keypad mode.
inline constexpr std::array kSs3FinalKeys{
    FinalByteKey{'A', Key::Up},   FinalByteKey{'B', Key::Down}, FinalByteKey{'C', Key::Right},
    FinalByteKey{'D', Key::Left}, FinalByteKey{'H', Key::Home}, FinalByteKey{'F', Key::End},
    FinalByteKey{'P', Key::F1},   FinalByteKey{'Q', Key::F2},   FinalByteKey{'R', Key::F3},
    FinalByteKey{'S', Key::F4},   FinalByteKey{'M', Key::Enter},
};

// `ESC [ [ FINAL`, the Linux console's F1-F5.
inline constexpr std::array kLinuxConsoleKeys{
    FinalByteKey{'A', Key::F1}, FinalByteKey{'B', Key::F2}, FinalByteKey{'C', Key::F3},
    FinalByteKey{'D', Key::F4}, FinalByteKey{'E', Key::F5},
};

template <std::size_t N>
constexpr std::optional<Key> find_key(const std::array<FinalByteKey, N>& table, char final_byte) {
  for (const FinalByteKey& entry : table) {
    if (entry.final_byte == final_byte) return entry.key;
  }
  return std::nullopt;
}

template <std::size_t N>
constexpr std::optional<Key> find_key(const std::array<NumberKey, N>& table, int number) {
  for (const NumberKey& entry : table) {
    if (entry.number == number) return entry.key;
  }
  return std::nullopt;
}

// The modifiers of a key sequence's parameter m (absent or 1: none): m - 1 is the bit field
// 1 Shift, 2 Alt, 4 Ctrl, which is exactly `Modifiers`; the Meta bit 8 and above are ignored.
constexpr Modifiers modifiers_from_parameter(int m) {
  if (m <= 1) return Modifiers::None;
  return static_cast<Modifiers>((m - 1) & 0b111);
}

static_assert(find_key(kCsiTildeKeys, 24) == Key::F12);
static_assert(find_key(kSs3FinalKeys, 'P') == Key::F1);
static_assert(modifiers_from_parameter(5) == Modifiers::Ctrl);
static_assert(modifiers_from_parameter(8) == (Modifiers::Ctrl | Modifiers::Alt | Modifiers::Shift));

}  // namespace rt
