// A terminal's key sequences from its compiled terminfo entry (term(5)), for the keys the
// decoder's tables do not know. Pure: the caller reads the file (platform/terminfo_file.h).
//
//   InputDecoder decoder(terminfo_key_sequences(parse_terminfo_keys(bytes)));
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "input/event.h"
#include "input/input_decoder.h"

namespace rt {

// The largest compiled entry read; ncurses itself refuses entries over 32 KiB.
inline constexpr std::size_t kMaxTerminfoBytes = 32768;

// The key capabilities (names starting with 'k': "kcuu1", "kf13", "kUP5", ...) of a compiled
// terminfo entry, by name, with their bytes. Reads both formats, the legacy one with 16-bit
// numbers (magic 0432) and the one with 32-bit numbers (magic 01036), and the extended
// capabilities section after the standard ones. nullopt when the entry is malformed (an
// unknown magic, a count or offset outside the file, an unterminated string); a malformed
// extended section alone is ignored and the standard capabilities are kept.
std::optional<std::map<std::string, std::string>> parse_terminfo_keys(std::string_view file);

// The key a capability stands for: "kcuu1" Up, "kLFT5" Ctrl+Left, "kf1" F1, "kcbt" BackTab.
// Function keys past F12 follow xterm's numbering, twelve to a modifier: kf13-kf24 are
// Shift+F1..F12, then Ctrl, Ctrl+Shift, Alt, Alt+Shift. nullopt for capabilities that name
// no key of ours (the keypad, kmous, actions such as kclr or kspd).
std::optional<KeyEvent> capability_key(std::string_view capability);

// Every capability of `keys` that names a key, as a sequence for InputDecoder.
std::vector<KeySequence> terminfo_key_sequences(
    const std::optional<std::map<std::string, std::string>>& keys);

}  // namespace rt
