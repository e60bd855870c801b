#include "terminal/detect.h"

#include <string_view>

namespace rt {

namespace {
bool ends_with(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}
}  // namespace

ColorMode detect_color_mode(const Environment& env) {
  if (!env.is_tty) return ColorMode::Mono;
  if (env.no_color && !env.no_color->empty()) return ColorMode::Mono;
  const std::string_view term = env.term ? std::string_view(*env.term) : std::string_view();
  if (term == "dumb") return ColorMode::Mono;
  if (env.colorterm && (*env.colorterm == "truecolor" || *env.colorterm == "24bit"))
    return ColorMode::Truecolor;
  if (term.empty()) return ColorMode::Mono;
  if (ends_with(term, "-direct")) return ColorMode::Truecolor;
  if (ends_with(term, "-256color")) return ColorMode::Ansi256;
  return ColorMode::Ansi16;
}

}  // namespace rt
