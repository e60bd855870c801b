// Reading an asciicast v2 file back, strictly, for the tests: the header and every event
// line must parse as JSON (json_value.h) with the types the format gives them, and times
// must never decrease. Shared by asciicast_test.cpp and the cast_tool of the tmux tests.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "json_value.h"

namespace castcheck {

struct Event {
  double time = 0.0;
  std::string time_text;  // as written
  std::string code;       // "o", "i", "r", "m"
  std::string data;       // decoded
};

struct Cast {
  json::Value header;
  long long width = 0, height = 0;
  std::vector<Event> events;
};

// The file read back, or an error: "line N: what is wrong".
inline bool read(std::string_view text, Cast& cast, std::string& error) {
  size_t line_no = 0;
  while (!text.empty()) {
    ++line_no;
    const size_t end = text.find('\n');
    if (end == std::string_view::npos) {
      error = "line " + std::to_string(line_no) + ": not ended by a newline";
      return false;
    }
    const std::string_view line = text.substr(0, end);
    text.remove_prefix(end + 1);
    const auto fail = [&](const std::string& what) {
      error = "line " + std::to_string(line_no) + ": " + what;
      return false;
    };
    std::string why;
    std::optional<json::Value> v = json::parse(line, &why);
    if (!v) return fail(why);
    if (line_no == 1) {
      const json::Value* version = v->member("version");
      const json::Value* w = v->member("width");
      const json::Value* h = v->member("height");
      if (!version || !w || !h) return fail("the header lacks version, width or height");
      const auto* vn = std::get_if<json::Number>(&version->v);
      const auto* wn = std::get_if<json::Number>(&w->v);
      const auto* hn = std::get_if<json::Number>(&h->v);
      if (!vn || vn->text != "2") return fail("the version is not 2");
      if (!wn || !hn || wn->value < 1 || hn->value < 1) return fail("a bad width or height");
      cast.width = static_cast<long long>(wn->value);
      cast.height = static_cast<long long>(hn->value);
      cast.header = std::move(*v);
      continue;
    }
    const auto* a = std::get_if<json::Array>(&v->v);
    if (!a || a->size() != 3) return fail("an event is not an array of three");
    const auto* t = std::get_if<json::Number>(&(*a)[0].v);
    const auto* code = std::get_if<std::string>(&(*a)[1].v);
    const auto* data = std::get_if<std::string>(&(*a)[2].v);
    if (!t || !code || !data) return fail("an event is not [time, code, data]");
    if (*code != "o" && *code != "i" && *code != "r" && *code != "m")
      return fail("an unknown event code '" + *code + "'");
    if (!cast.events.empty() && t->value < cast.events.back().time)
      return fail("the time goes back");
    cast.events.push_back({t->value, t->text, *code, *data});
  }
  if (line_no == 0) {
    error = "an empty file";
    return false;
  }
  return true;
}

}  // namespace castcheck
