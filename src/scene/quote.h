// A word of the user's input, made safe and short for an error message.
//
// An error message quotes the word it is about: `unknown keyword 'spere'`. The word comes
// from a file that may be hostile or broken, so it is shown escaped (no control byte, no
// invalid UTF-8 ever reaches the terminal) and cut to a fixed length (a 1 MiB word gives a
// line of about a hundred bytes, not 1 MB).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace rt {

// The most bytes of a word that quoted_word() shows; a longer word is cut at the last UTF-8
// character boundary at or before this many bytes.
inline constexpr std::size_t kQuotedBytes = 64;
// The same for a file name, which is shown whole up to the longest path Linux opens (PATH_MAX).
inline constexpr std::size_t kQuotedPathBytes = 4096;

// `text` with every byte that is not printable written as an escape, so the result is
// printable ASCII plus valid UTF-8 of printable characters:
//   NUL -> \0, tab -> \t, line feed -> \n, carriage return -> \r, backslash -> \\,
//   other C0 controls, DEL, bytes of invalid UTF-8 and the UTF-8 of C1 controls
//   (U+0080..U+009F, which some terminals obey like ESC [) -> \xNN (lower-case hex).
// Valid UTF-8 of any other character is kept as it is.
std::string escaped(std::string_view text);

// 'WORD' for a message: `escaped(word)` between single quotes. A word longer than
// `max_bytes` shows its first characters, then "..." inside the quotes and its length
// after them: 'abc...' (1048576 bytes).
std::string quoted_word(std::string_view word, std::size_t max_bytes = kQuotedBytes);

}  // namespace rt
