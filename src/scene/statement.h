// One statement of a line-based format: a keyword line read against a table of the keys it
// takes. The reader knows the grammar (README, "Scene format": a key takes the words up to the
// next key; a name is exactly the next word; flags take none; numbers are finite and within
// ±1e30) and checks each key's count, repeats and value rule; it knows nothing of what the
// statement builds.
#pragma once

#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/bvh.h"
#include "math/vec3.h"
#include "scene/source_location.h"
#include "scene/tokenizer.h"

namespace rt {

// No number in a scene may exceed this in magnitude (nor a scale factor be below its
// inverse): the BVH keeps its boxes as floats inside ±1e30 (Bvh::kMaxCoordinate), and
// transforms beyond it leave the quadrics' products to overflow or underflow.
inline constexpr double kMaxSceneNumber = Bvh::kMaxCoordinate;

enum class Values { Numbers, Word, Flag };

// The check each value of a key must pass.
enum class Rule {
  Any,
  Positive,       // every value > 0, and at least 1e-30 (radius, radii, window, distance)
  NonNegative,    // every value >= 0 (colours, coefficients, intensity)
  NonZero,        // no value is 0, nor below 1e-30 in magnitude (scale factors)
  NonZeroVector,  // a direction, is_direction() (normal, direction, up)
  RotateAxis,     // the first three values are a direction (rotate)
  FieldOfView,    // 0 < value < 180
};

inline constexpr int kUnlimited = std::numeric_limits<int>::max();

struct KeySpec {
  std::string_view name;  // empty: the values directly after the keyword (background)
  Values values = Values::Numbers;
  int count = 0;       // how many numbers
  int alt_count = -1;  // a second allowed count (scale: 1 or 3), or -1
  Rule rule = Rule::Any;
  int min_times = 0;  // 1: required
  int max_times = 1;
  std::string_view follows;  // the key this one must directly follow (about: rotate), or ""
};

constexpr KeySpec number_key(std::string_view name, int count, Rule rule = Rule::Any,
                             int min_times = 0) {
  return {name, Values::Numbers, count, -1, rule, min_times, 1, {}};
}
constexpr KeySpec word_key(std::string_view name, int min_times = 0) {
  return {name, Values::Word, 0, -1, Rule::Any, min_times, 1, {}};
}
constexpr KeySpec flag_key(std::string_view name) {
  return {name, Values::Flag, 0, -1, Rule::Any, 0, 1, {}};
}

// The keys a statement takes: its own, then (for the messages' lists) the ones it shares with
// other keywords, such as the transforms.
struct StatementForm {
  std::span<const KeySpec> keys;
  std::span<const KeySpec> shared_keys;
  bool leading_name = false;  // the first word is the value of `name` unless it is a key
};

// One key as written, with its values.
struct Entry {
  const KeySpec* spec = nullptr;
  Token key;  // the key (for background's values and a material's leading name: the keyword
              // or the name itself)
  std::vector<Token> values;
  std::vector<double> numbers;  // the values read as numbers (Numbers keys)
};

struct Statement {
  std::string file;  // as the user named it
  int line = 0;
  Token keyword;
  std::string label;           // "sphere", "light point": the prefix of this line's messages
  std::vector<Entry> entries;  // in the order written

  const Entry* find(std::string_view key) const;
  bool has(std::string_view key) const { return find(key) != nullptr; }
  Vec3 vec3(std::string_view key, const Vec3& fallback) const;
  double number(std::string_view key, double fallback) const;
  std::string word(std::string_view key) const;
  // Where to point for something about `key`: its key word if written, else the keyword.
  const Token& where(std::string_view key) const;
  // "FILE:LINE:COL: LABEL: MESSAGE", at `at` on this line.
  ParseError error(const Token& at, const std::string& message) const;
};

// Reads `tokens` (the words after the keyword, and after the kind word if any) against `form`
// into `s`, whose file, line, keyword and label the caller has set.
std::optional<ParseError> read_keys(std::span<const Token> tokens, const StatementForm& form,
                                    Statement& s);

// The end of the message for a vector that is not zero but fails is_direction (math/vec3.h):
// "is too short to normalise (…)".
std::string too_short();

// "a, b or c": for the lists of accepted words in messages.
std::string or_list(const std::vector<std::string_view>& words);

}  // namespace rt
