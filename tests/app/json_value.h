// A small strict JSON reader (RFC 8259) for the tests: one value, optional whitespace around
// it, nothing else. Strings must be valid UTF-8 with no raw control characters; \u escapes
// (surrogate pairs included) are decoded to UTF-8. Numbers keep their text as well as their
// value. Anything else is an error with its byte offset.
#pragma once

#include <cstdlib>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace json {

struct Value;
struct Member;
using Array = std::vector<Value>;
using Object = std::vector<Member>;  // in the order written

struct Number {
  double value = 0.0;
  std::string text;
};

struct Value {
  std::variant<std::nullptr_t, bool, Number, std::string, Array, Object> v;

  // The value of `key` in an object, or nullptr.
  const Value* member(const std::string& key) const;
};

// A struct rather than std::pair: a pair of an incomplete Value does not compile with clang.
struct Member {
  std::string key;
  Value value;
};

inline const Value* Value::member(const std::string& key) const {
  if (const auto* o = std::get_if<Object>(&v))
    for (const Member& m : *o)
      if (m.key == key) return &m.value;
  return nullptr;
}

class Reader {
 public:
  explicit Reader(std::string_view text) : s_(text) {}

  // The whole text as one value, or nullopt with error() set.
  std::optional<Value> document() {
    space();
    std::optional<Value> v = value(0);
    space();
    if (v && i_ != s_.size()) return fail("text after the value");
    return v;
  }
  const std::string& error() const { return error_; }

 private:
  std::nullopt_t fail(const std::string& what) {
    if (error_.empty()) error_ = "at byte " + std::to_string(i_) + ": " + what;
    return std::nullopt;
  }
  void space() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r'))
      ++i_;
  }
  bool eat(char c) {
    if (i_ < s_.size() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  bool word(std::string_view w) {
    if (s_.substr(i_, w.size()) != w) return false;
    i_ += w.size();
    return true;
  }

  std::optional<Value> value(int depth) {
    if (depth > 64) return fail("nested too deeply");
    if (i_ >= s_.size()) return fail("a value expected");
    const char c = s_[i_];
    if (c == '{') return object(depth);
    if (c == '[') return array(depth);
    if (c == '"') {
      std::optional<std::string> str = string();
      if (!str) return std::nullopt;
      return Value{std::move(*str)};
    }
    if (word("true")) return Value{true};
    if (word("false")) return Value{false};
    if (word("null")) return Value{nullptr};
    return number();
  }

  std::optional<Value> array(int depth) {
    ++i_;
    Array items;
    space();
    if (eat(']')) return Value{std::move(items)};
    for (;;) {
      space();
      std::optional<Value> v = value(depth + 1);
      if (!v) return std::nullopt;
      items.push_back(std::move(*v));
      space();
      if (eat(']')) return Value{std::move(items)};
      if (!eat(',')) return fail("',' or ']' expected");
    }
  }

  std::optional<Value> object(int depth) {
    ++i_;
    Object members;
    space();
    if (eat('}')) return Value{std::move(members)};
    for (;;) {
      space();
      if (i_ >= s_.size() || s_[i_] != '"') return fail("a key expected");
      std::optional<std::string> key = string();
      if (!key) return std::nullopt;
      space();
      if (!eat(':')) return fail("':' expected");
      space();
      std::optional<Value> v = value(depth + 1);
      if (!v) return std::nullopt;
      members.push_back(Member{std::move(*key), std::move(*v)});
      space();
      if (eat('}')) return Value{std::move(members)};
      if (!eat(',')) return fail("',' or '}' expected");
    }
  }

  // number = [ minus ] int [ frac ] [ exp ]; int = zero / ( digit1-9 *DIGIT )
  std::optional<Value> number() {
    const size_t start = i_;
    const auto digits = [&] {
      const size_t from = i_;
      while (i_ < s_.size() && s_[i_] >= '0' && s_[i_] <= '9') ++i_;
      return i_ - from;
    };
    eat('-');
    if (eat('0')) {
    } else if (digits() == 0) {
      return fail("a value expected");
    }
    if (eat('.') && digits() == 0) return fail("digits expected after '.'");
    if (i_ < s_.size() && (s_[i_] == 'e' || s_[i_] == 'E')) {
      ++i_;
      if (!eat('+')) eat('-');
      if (digits() == 0) return fail("digits expected in the exponent");
    }
    Number n{0.0, std::string(s_.substr(start, i_ - start))};
    n.value = std::strtod(n.text.c_str(), nullptr);
    return Value{std::move(n)};
  }

  static void append_utf8(std::string& out, unsigned cp) {
    if (cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      out += static_cast<char>(0xC0 | (cp >> 6));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += static_cast<char>(0xE0 | (cp >> 12));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (cp >> 18));
      out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }

  std::optional<unsigned> hex4() {
    if (i_ + 4 > s_.size()) return fail("four hex digits expected");
    unsigned v = 0;
    for (int k = 0; k < 4; ++k) {
      const char c = s_[i_++];
      const int d = c >= '0' && c <= '9'   ? c - '0'
                    : c >= 'a' && c <= 'f' ? c - 'a' + 10
                    : c >= 'A' && c <= 'F' ? c - 'A' + 10
                                           : -1;
      if (d < 0) return fail("a hex digit expected");
      v = v * 16 + static_cast<unsigned>(d);
    }
    return v;
  }

  // \uXXXX, a surrogate pair taken whole.
  std::optional<unsigned> escaped_code_point() {
    std::optional<unsigned> cp = hex4();
    if (!cp) return std::nullopt;
    if (*cp >= 0xDC00 && *cp <= 0xDFFF) return fail("a lone low surrogate");
    if (*cp < 0xD800 || *cp > 0xDBFF) return cp;
    if (!word("\\u")) return fail("a high surrogate without its pair");
    std::optional<unsigned> low = hex4();
    if (!low) return std::nullopt;
    if (*low < 0xDC00 || *low > 0xDFFF) return fail("a high surrogate without its pair");
    return 0x10000 + ((*cp - 0xD800) << 10) + (*low - 0xDC00);
  }

  // A raw UTF-8 sequence of 2 to 4 bytes, checked (no overlong forms, no surrogates).
  bool raw_utf8(std::string& out) {
    const auto b = [&](size_t k) { return static_cast<unsigned char>(s_[i_ + k]); };
    const unsigned char b0 = b(0);
    size_t n = b0 >= 0xC2 && b0 <= 0xDF   ? 2
               : b0 >= 0xE0 && b0 <= 0xEF ? 3
               : b0 >= 0xF0 && b0 <= 0xF4 ? 4
                                          : 0;
    if (n == 0 || i_ + n > s_.size()) return false;
    const unsigned char lo = b0 == 0xE0 ? 0xA0 : b0 == 0xF0 ? 0x90 : 0x80;
    const unsigned char hi = b0 == 0xED ? 0x9F : b0 == 0xF4 ? 0x8F : 0xBF;
    if (b(1) < lo || b(1) > hi) return false;
    for (size_t k = 2; k < n; ++k)
      if (b(k) < 0x80 || b(k) > 0xBF) return false;
    out.append(s_.substr(i_, n));
    i_ += n;
    return true;
  }

  std::optional<std::string> string() {
    ++i_;  // the opening quote
    std::string out;
    for (;;) {
      if (i_ >= s_.size()) return fail("an unterminated string");
      const unsigned char c = static_cast<unsigned char>(s_[i_]);
      if (c == '"') {
        ++i_;
        return out;
      }
      if (c < 0x20) return fail("a raw control character in a string");
      if (c >= 0x80) {
        if (!raw_utf8(out)) return fail("invalid UTF-8 in a string");
        continue;
      }
      ++i_;
      if (c != '\\') {
        out += static_cast<char>(c);
        continue;
      }
      if (i_ >= s_.size()) return fail("an unterminated escape");
      const char e = s_[i_++];
      static const std::map<char, char> kShort = {{'"', '"'},  {'\\', '\\'}, {'/', '/'},
                                                  {'b', '\b'}, {'f', '\f'},  {'n', '\n'},
                                                  {'r', '\r'}, {'t', '\t'}};
      if (const auto it = kShort.find(e); it != kShort.end()) {
        out += it->second;
      } else if (e == 'u') {
        const std::optional<unsigned> cp = escaped_code_point();
        if (!cp) return std::nullopt;
        append_utf8(out, *cp);
      } else {
        return fail("an unknown escape");
      }
    }
  }

  std::string_view s_;
  size_t i_ = 0;
  std::string error_;
};

inline std::optional<Value> parse(std::string_view text, std::string* error = nullptr) {
  Reader r(text);
  std::optional<Value> v = r.document();
  if (!v && error) *error = r.error();
  return v;
}

}  // namespace json
