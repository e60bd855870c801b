// Text into roff (man(7)) source: the escapes that keep groff and mandoc from reading a
// character as a request or a special sequence.
#pragma once

#include <string>
#include <string_view>

namespace rt {

// Plain text: backslashes escaped, a leading '.' or '\'' guarded, every non-ASCII UTF-8
// character as its \[uXXXX] escape (so the page is ASCII whatever the locale of man).
std::string roff_escape(std::string_view text);

// As roff_escape, and '-' as \- (a minus, not a hyphen): for option names and code.
std::string roff_code(std::string_view text);

// The README's Markdown spans: `code` in bold, the rest as roff_escape.
std::string roff_from_markdown(std::string_view text);

}  // namespace rt
