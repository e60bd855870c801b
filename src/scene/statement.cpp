// The grammar of a statement: one generic pass over a line's words, driven by its key table.
#include "scene/statement.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <utility>

#include "scene/quote.h"

namespace rt {

const Entry* Statement::find(std::string_view key) const {
  for (const Entry& e : entries) {
    if (e.spec->name == key) return &e;
  }
  return nullptr;
}

Vec3 Statement::vec3(std::string_view key, const Vec3& fallback) const {
  const Entry* e = find(key);
  return e ? Vec3{e->numbers[0], e->numbers[1], e->numbers[2]} : fallback;
}

double Statement::number(std::string_view key, double fallback) const {
  const Entry* e = find(key);
  return e ? e->numbers[0] : fallback;
}

std::string Statement::word(std::string_view key) const {
  const Entry* e = find(key);
  return e ? std::string(e->values[0].text) : std::string();
}

const Token& Statement::where(std::string_view key) const {
  const Entry* e = find(key);
  return e ? e->key : keyword;
}

std::string too_short() {
  return "is too short to normalise (its largest component is below 1e-30)";
}

ParseError Statement::error(const Token& at, const std::string& message) const {
  return {{file, line, at.column}, label + ": " + message};
}

std::string or_list(const std::vector<std::string_view>& words) {
  std::string out;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (i > 0) out += (i + 1 == words.size()) ? " or " : ", ";
    out += words[i];
  }
  return out;
}

namespace {

class StatementReader {
 public:
  StatementReader(std::span<const Token> tokens, const StatementForm& form, Statement& s)
      : tokens_(tokens),
        form_(form),
        s_(s),
        counts_(form.keys.size() + form.shared_keys.size(), 0) {}

  std::optional<ParseError> read() {
    std::size_t i = 0;
    // background: the values follow the keyword directly.
    if (!form_.keys.empty() && form_.keys[0].name.empty()) {
      if (auto e = read_values(form_.keys[0], s_.keyword, i)) return e;
    }
    // material NAME: the first word is the name unless it is one of the keys.
    if (form_.leading_name && i < tokens_.size() && !find_key(tokens_[i].text)) {
      push({find_key("name"), tokens_[i], {tokens_[i]}, {}});
      ++i;
    }
    while (i < tokens_.size()) {
      const Token& key = tokens_[i];
      const KeySpec* k = find_key(key.text);
      if (!k) return s_.error(key, "unknown key " + quoted_word(key.text) + " " + expected_keys());
      const int times = count_of(*k);
      if (times == k->max_times) {
        if (k->max_times == 1) {
          return s_.error(key, "repeated key " + quoted_word(k->name));
        }
        return s_.error(key, quoted_word(k->name) + " may be given at most " +
                                 std::to_string(k->max_times) + " times");
      }
      if (!k->follows.empty() &&
          (s_.entries.empty() || s_.entries.back().spec->name != k->follows)) {
        return s_.error(key, quoted_word(k->name) + " must directly follow the values of a '" +
                                 std::string(k->follows) + "'");
      }
      if (auto e = read_values(*k, key, ++i)) return e;
    }
    return check_required();
  }

 private:
  const KeySpec* find_key(std::string_view word) const {
    for (const KeySpec& k : form_.keys) {
      if (!k.name.empty() && k.name == word) return &k;
    }
    for (const KeySpec& k : form_.shared_keys) {
      if (k.name == word) return &k;
    }
    return nullptr;
  }

  // Each key's count, kept as its entries are pushed: a line may hold many thousands of keys
  // (transforms), and counting them anew for every key was quadratic (65,000 on one line: 4.5 s).
  // (A form has a dozen keys or so: finding the slot is a short walk.)
  std::size_t slot_of(const KeySpec& k) const {
    for (std::size_t j = 0; j < form_.keys.size(); ++j) {
      if (&form_.keys[j] == &k) return j;
    }
    for (std::size_t j = 0; j < form_.shared_keys.size(); ++j) {
      if (&form_.shared_keys[j] == &k) return form_.keys.size() + j;
    }
    assert(false && "a key of the form");
    return 0;
  }
  int count_of(const KeySpec& k) const { return counts_[slot_of(k)]; }
  void push(Entry entry) {
    ++counts_[slot_of(*entry.spec)];
    s_.entries.push_back(std::move(entry));
  }

  std::string expected_keys() const {
    std::vector<std::string_view> names;
    for (const KeySpec& k : form_.keys) {
      if (!k.name.empty()) names.push_back(k.name);
    }
    for (const KeySpec& k : form_.shared_keys) names.push_back(k.name);
    if (names.empty()) return "(" + s_.label + " takes no keys)";
    return "(expected " + or_list(names) + ")";
  }

  // The values of key `k` starting at tokens_[i]; advances i past them.
  std::optional<ParseError> read_values(const KeySpec& k, const Token& key, std::size_t& i) {
    const std::string shown = quoted_word(k.name.empty() ? s_.label : k.name);
    Entry entry{&k, key, {}, {}};
    if (k.values == Values::Word) {
      // A name is exactly the next word, whatever it is.
      if (i >= tokens_.size()) return s_.error(key, shown + " takes 1 word, got 0");
      entry.values.push_back(tokens_[i++]);
      push(std::move(entry));
      return std::nullopt;
    }
    // Numbers and flags: every word up to the next key of this line.
    while (i < tokens_.size() && !find_key(tokens_[i].text)) entry.values.push_back(tokens_[i++]);
    const int got = static_cast<int>(entry.values.size());
    const int want = k.values == Values::Flag ? 0 : k.count;
    if (got != want && got != k.alt_count) {
      return count_error(k, key, entry.values, shown);
    }
    for (const Token& t : entry.values) {
      const ParsedNumber n = parse_number(t.text);
      if (n.status == NumberStatus::NotANumber) {
        return s_.error(t, quoted_word(t.text) + " is not a number");
      }
      if (n.status == NumberStatus::NotFinite) {
        return s_.error(t, quoted_word(t.text) + " is not a finite number");
      }
      if (std::fabs(n.value) > kMaxSceneNumber) {
        return s_.error(
            t, quoted_word(t.text) + " is beyond ±1e30, the largest number a scene may use");
      }
      entry.numbers.push_back(n.value);
    }
    if (auto e = check_rule(k, entry, shown)) return e;
    push(std::move(entry));
    return std::nullopt;
  }

  // A key given the wrong number of values.
  ParseError count_error(const KeySpec& k, const Token& key, const std::vector<Token>& values,
                         const std::string& shown) const {
    const int got = static_cast<int>(values.size());
    const int want = k.values == Values::Flag ? 0 : k.count;
    // Too many values, one of them a word: more likely a misspelt key than a bad number.
    if (got > std::max(want, k.alt_count)) {
      for (const Token& t : values) {
        if (parse_number(t.text).status == NumberStatus::NotANumber) {
          return s_.error(t, "unknown key " + quoted_word(t.text) + " " + expected_keys());
        }
      }
    }
    std::string takes;
    if (k.values == Values::Flag) {
      takes = "takes no values";
    } else if (k.alt_count >= 0) {
      takes =
          "takes " + std::to_string(k.count) + " or " + std::to_string(k.alt_count) + " numbers";
    } else {
      takes = "takes " + std::to_string(want) + (want == 1 ? " number" : " numbers");
    }
    return s_.error(key, shown + " " + takes + ", got " + std::to_string(got));
  }

  std::optional<ParseError> check_rule(const KeySpec& k, const Entry& e,
                                       const std::string& shown) const {
    const std::vector<double>& n = e.numbers;
    for (std::size_t j = 0; j < n.size(); ++j) {
      const std::string value(e.values[j].text);
      switch (k.rule) {
        case Rule::Positive:
          if (!(n[j] > 0)) return s_.error(e.values[j], shown + " must be positive, got " + value);
          // Squared (a radius) or inverted (a window), a smaller length underflows.
          if (n[j] < kMinDirectionComponent) {
            return s_.error(e.values[j],
                            shown + " " + value + " is below 1e-30, the smallest allowed");
          }
          break;
        case Rule::NonNegative:
          if (n[j] < 0) {
            return s_.error(e.values[j], shown + " must not be negative, got " + value);
          }
          break;
        case Rule::NonZero:
          if (n[j] == 0) return s_.error(e.values[j], shown + " must not be zero");
          // 1/factor is the object-space ray's scale: beyond 1e30 its products underflow.
          if (std::fabs(n[j]) < 1.0 / kMaxSceneNumber) {
            return s_.error(e.values[j],
                            shown + " factor " + value + " is below 1e-30, the smallest allowed");
          }
          break;
        case Rule::FieldOfView:
          if (!(n[j] > 0 && n[j] < 180)) {
            return s_.error(e.values[j],
                            shown + " must be between 0 and 180 degrees (exclusive), got " + value);
          }
          break;
        default:
          break;
      }
    }
    if (k.rule != Rule::NonZeroVector && k.rule != Rule::RotateAxis) return std::nullopt;
    const std::string what = shown + (k.rule == Rule::RotateAxis ? " axis" : "");
    if (n[0] == 0 && n[1] == 0 && n[2] == 0) {
      const std::string usage = k.rule == Rule::RotateAxis ? " (rotate AX AY AZ DEG)" : "";
      return s_.error(e.key, what + " must not be the zero vector" + usage);
    }
    if (!is_direction({n[0], n[1], n[2]})) return s_.error(e.key, what + " " + too_short());
    return std::nullopt;
  }

  std::optional<ParseError> check_required() const {
    for (const KeySpec& k : form_.keys) {
      const int times = count_of(k);
      if (times >= k.min_times) continue;
      if (k.name.empty()) continue;  // positional values are always read
      if (k.min_times == 1) {
        return s_.error(s_.keyword, "missing key " + quoted_word(k.name));
      }
      return s_.error(s_.keyword, quoted_word(k.name) + " must be given " +
                                      std::to_string(k.min_times) + " times, got " +
                                      std::to_string(times));
    }
    return std::nullopt;
  }

  std::span<const Token> tokens_;
  const StatementForm& form_;
  Statement& s_;
  std::vector<int> counts_;  // per key of form_.keys, then of form_.shared_keys
};

}  // namespace

std::optional<ParseError> read_keys(std::span<const Token> tokens, const StatementForm& form,
                                    Statement& s) {
  return StatementReader(tokens, form, s).read();
}

}  // namespace rt
