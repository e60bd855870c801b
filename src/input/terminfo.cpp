// The compiled terminfo format (term(5)), read for its key capabilities.
//
// Every short is little-endian; a file is
//
//   header      6 shorts: magic, names size, booleans, numbers, strings, string table size
//   names       the names size in bytes ("xterm|xterm terminal emulator"), NUL-terminated
//   booleans    one byte each, then a pad byte if needed to reach an even offset
//   numbers     2 bytes each (magic 0432) or 4 bytes each (magic 01036)
//   strings     one short each: the offset of its value in the string table, or negative
//               when absent (-1) or cancelled (-2)
//   table       the NUL-terminated values
//
// then, optionally and at an even offset, the extended capabilities (ncurses' user-defined
// names such as kUP5): a header of 5 shorts (booleans, numbers, strings, table items,
// table size), the booleans, a pad byte, the numbers, one offset per string value, one
// offset per name (booleans', numbers', then strings'), and the table: the values, then the
// names, whose offsets count from the end of the values. Every count, offset and string is
// checked against the file before use.
#include "input/terminfo.h"

#include <array>
#include <cstdint>

#include "input/key_table.h"

namespace rt {

namespace {

constexpr int kMagicLegacy = 0432;  // 16-bit numbers.
constexpr int kMagic32Bit = 01036;  // 32-bit numbers.

// The standard string capabilities that are keys, by their index in the strings section
// (the order of ncurses' Caps file, as in term.h's Strings[]).
struct IndexedName {
  int index;
  std::string_view name;
};
constexpr std::array kStandardKeyCapabilities{
    IndexedName{55, "kbs"},   IndexedName{57, "kclr"},   IndexedName{59, "kdch1"},
    IndexedName{60, "kdl1"},  IndexedName{61, "kcud1"},  IndexedName{62, "krmir"},
    IndexedName{63, "kel"},   IndexedName{64, "ked"},    IndexedName{65, "kf0"},
    IndexedName{66, "kf1"},   IndexedName{67, "kf10"},   IndexedName{68, "kf2"},
    IndexedName{69, "kf3"},   IndexedName{70, "kf4"},    IndexedName{71, "kf5"},
    IndexedName{72, "kf6"},   IndexedName{73, "kf7"},    IndexedName{74, "kf8"},
    IndexedName{75, "kf9"},   IndexedName{76, "khome"},  IndexedName{77, "kich1"},
    IndexedName{78, "kil1"},  IndexedName{79, "kcub1"},  IndexedName{80, "kll"},
    IndexedName{81, "knp"},   IndexedName{82, "kpp"},    IndexedName{83, "kcuf1"},
    IndexedName{84, "kind"},  IndexedName{85, "kri"},    IndexedName{86, "khts"},
    IndexedName{87, "kcuu1"}, IndexedName{139, "ka1"},   IndexedName{140, "ka3"},
    IndexedName{141, "kb2"},  IndexedName{142, "kc1"},   IndexedName{143, "kc3"},
    IndexedName{148, "kcbt"}, IndexedName{158, "kbeg"},  IndexedName{164, "kend"},
    IndexedName{165, "kent"}, IndexedName{167, "kfnd"},  IndexedName{184, "kspd"},
    IndexedName{191, "kDC"},  IndexedName{193, "kslt"},  IndexedName{194, "kEND"},
    IndexedName{197, "kFND"}, IndexedName{199, "kHOM"},  IndexedName{200, "kIC"},
    IndexedName{201, "kLFT"}, IndexedName{204, "kNXT"},  IndexedName{206, "kPRV"},
    IndexedName{210, "kRIT"}, IndexedName{355, "kmous"},
};
// kf11..kf63 are consecutive from this index.
constexpr int kF11Index = 216;
constexpr int kF63Index = kF11Index + 52;

// A bounds-checked view of the file.
class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}

  // The signed little-endian short at `offset`; nullopt past the end.
  std::optional<int> short_at(std::size_t offset) const {
    if (offset > bytes_.size() || bytes_.size() - offset < 2) return std::nullopt;
    const auto low = static_cast<unsigned char>(bytes_[offset]);
    const auto high = static_cast<unsigned char>(bytes_[offset + 1]);
    return static_cast<std::int16_t>(static_cast<std::uint16_t>(low | (high << 8)));
  }

  // The NUL-terminated string at `offset` of the table [table, table + size); nullopt when
  // it leaves the table.
  std::optional<std::string> string_at(std::size_t table, std::size_t size, int offset) const {
    if (offset < 0 || static_cast<std::size_t>(offset) >= size) return std::nullopt;
    const std::string_view region = bytes_.substr(table, size);
    const std::size_t start = static_cast<std::size_t>(offset);
    const std::size_t end = region.find('\0', start);
    if (end == std::string_view::npos) return std::nullopt;
    return std::string(region.substr(start, end - start));
  }

  std::size_t size() const { return bytes_.size(); }

 private:
  std::string_view bytes_;
};

// Reads `count` shorts from `offset` as non-negative counts; nullopt if any is negative.
template <std::size_t N>
std::optional<std::array<std::size_t, N>> read_counts(const Reader& file, std::size_t offset) {
  std::array<std::size_t, N> counts{};
  for (std::size_t i = 0; i < N; ++i) {
    const std::optional<int> value = file.short_at(offset + 2 * i);
    if (!value || *value < 0) return std::nullopt;
    counts[i] = static_cast<std::size_t>(*value);
  }
  return counts;
}

constexpr std::size_t even(std::size_t offset) { return offset + (offset & 1); }

using KeyMap = std::map<std::string, std::string>;

// The name of standard string capability `index` if it is a key.
std::optional<std::string_view> standard_key_name(int index, std::string& scratch) {
  if (index >= kF11Index && index <= kF63Index) {
    scratch = "kf" + std::to_string(index - kF11Index + 11);
    return scratch;
  }
  for (const IndexedName& entry : kStandardKeyCapabilities) {
    if (entry.index == index) return entry.name;
  }
  return std::nullopt;
}

// The standard strings; returns the offset just past the string table, nullopt if malformed.
std::optional<std::size_t> read_standard(const Reader& file, std::size_t number_size,
                                         KeyMap& keys) {
  const auto counts = read_counts<5>(file, 2);
  if (!counts) return std::nullopt;
  const auto [names, booleans, numbers, strings, table_size] = *counts;
  const std::size_t offsets = even(12 + names + booleans) + numbers * number_size;
  const std::size_t table = offsets + 2 * strings;
  if (table > file.size() || file.size() - table < table_size) return std::nullopt;
  std::string scratch;
  for (std::size_t i = 0; i < strings; ++i) {
    const std::optional<std::string_view> name = standard_key_name(static_cast<int>(i), scratch);
    if (!name) continue;
    const int offset = *file.short_at(offsets + 2 * i);
    if (offset < 0) continue;  // Absent or cancelled.
    std::optional<std::string> value = file.string_at(table, table_size, offset);
    if (!value) return std::nullopt;
    keys[std::string(*name)] = std::move(*value);
  }
  return table + table_size;
}

// The extended strings at `start`; false if the section is malformed.
bool read_extended(const Reader& file, std::size_t start, std::size_t number_size, KeyMap& keys) {
  const auto counts = read_counts<5>(file, start);
  if (!counts) return false;
  const auto [booleans, numbers, strings, items, table_size] = *counts;
  const std::size_t names = booleans + numbers + strings;
  if (items != strings + names) return false;
  const std::size_t value_offsets = even(start + 10 + booleans) + numbers * number_size;
  const std::size_t name_offsets = value_offsets + 2 * strings;
  const std::size_t table = name_offsets + 2 * names;
  if (table > file.size() || file.size() - table < table_size) return false;

  // The names follow the last value; find where the values end.
  std::size_t values_end = 0;
  std::vector<std::optional<std::string>> values(strings);
  for (std::size_t i = 0; i < strings; ++i) {
    const int offset = *file.short_at(value_offsets + 2 * i);
    if (offset < 0) continue;
    values[i] = file.string_at(table, table_size, offset);
    if (!values[i]) return false;
    values_end = std::max(values_end, static_cast<std::size_t>(offset) + values[i]->size() + 1);
  }
  for (std::size_t i = 0; i < strings; ++i) {
    if (!values[i]) continue;
    const int offset = *file.short_at(name_offsets + 2 * (booleans + numbers + i));
    const std::optional<std::string> name =
        file.string_at(table + values_end, table_size - values_end, offset);
    if (!name) return false;
    if (name->starts_with('k')) keys[*name] = std::move(*values[i]);
  }
  return true;
}

}  // namespace

std::optional<KeyMap> parse_terminfo_keys(std::string_view bytes) {
  if (bytes.size() > kMaxTerminfoBytes) return std::nullopt;
  const Reader file(bytes);
  const std::optional<int> magic = file.short_at(0);
  if (!magic || (*magic != kMagicLegacy && *magic != kMagic32Bit)) return std::nullopt;
  const std::size_t number_size = *magic == kMagicLegacy ? 2 : 4;

  KeyMap keys;
  const std::optional<std::size_t> end = read_standard(file, number_size, keys);
  if (!end) return std::nullopt;
  const std::size_t extended = even(*end);
  if (extended < bytes.size()) {
    KeyMap extended_keys;
    if (read_extended(file, extended, number_size, extended_keys)) keys.merge(extended_keys);
  }
  return keys;
}

namespace {

// What a key capability means.
struct CapabilityKey {
  std::string_view name;
  Key key;
  Modifiers modifiers = Modifiers::None;
};
constexpr Modifiers kShift = Modifiers::Shift;
constexpr std::array kCapabilityKeys{
    CapabilityKey{"kcuu1", Key::Up},          CapabilityKey{"kcud1", Key::Down},
    CapabilityKey{"kcub1", Key::Left},        CapabilityKey{"kcuf1", Key::Right},
    CapabilityKey{"khome", Key::Home},        CapabilityKey{"kend", Key::End},
    CapabilityKey{"kpp", Key::PageUp},        CapabilityKey{"knp", Key::PageDown},
    CapabilityKey{"kich1", Key::Insert},      CapabilityKey{"kdch1", Key::Delete},
    CapabilityKey{"kbs", Key::Backspace},     CapabilityKey{"kcbt", Key::BackTab},
    CapabilityKey{"kent", Key::Enter},        CapabilityKey{"kfnd", Key::Home},
    CapabilityKey{"kslt", Key::End},          CapabilityKey{"kri", Key::Up, kShift},
    CapabilityKey{"kind", Key::Down, kShift}, CapabilityKey{"kFND", Key::Home, kShift},
};

// The stems of the shifted keys (kLFT) and of ncurses' modified keys (kLFT5: the digit is
// xterm's modifier parameter m, 2 Shift .. 8 Ctrl+Alt+Shift).
struct Stem {
  std::string_view stem;
  Key key;
};
constexpr std::array kModifiedStems{
    Stem{"kUP", Key::Up},      Stem{"kDN", Key::Down},   Stem{"kLFT", Key::Left},
    Stem{"kRIT", Key::Right},  Stem{"kHOM", Key::Home},  Stem{"kEND", Key::End},
    Stem{"kIC", Key::Insert},  Stem{"kDC", Key::Delete}, Stem{"kNXT", Key::PageDown},
    Stem{"kPRV", Key::PageUp},
};

// kfN, N = 1..63: F((N - 1) % 12 + 1) with the modifiers of group (N - 1) / 12.
std::optional<KeyEvent> function_key(std::string_view digits) {
  constexpr int kKeysPerGroup = 12;
  constexpr std::array kGroups{Modifiers::None, Modifiers::Shift,
                               Modifiers::Ctrl, Modifiers::Ctrl | Modifiers::Shift,
                               Modifiers::Alt,  Modifiers::Alt | Modifiers::Shift};
  if (digits.empty() || digits.size() > 2 || digits[0] == '0') return std::nullopt;
  int n = 0;
  for (const char c : digits) {
    if (c < '0' || c > '9') return std::nullopt;
    n = n * 10 + (c - '0');
  }
  constexpr int kLast = 63;  // terminfo's last function key.
  if (n > kLast) return std::nullopt;
  const int group = (n - 1) / kKeysPerGroup;
  const auto key = static_cast<Key>(static_cast<int>(Key::F1) + (n - 1) % kKeysPerGroup);
  return key_event(key, kGroups[static_cast<std::size_t>(group)]);
}

}  // namespace

std::optional<KeyEvent> capability_key(std::string_view capability) {
  for (const CapabilityKey& entry : kCapabilityKeys) {
    if (entry.name == capability) return key_event(entry.key, entry.modifiers);
  }
  for (const Stem& entry : kModifiedStems) {
    if (!capability.starts_with(entry.stem)) continue;
    const std::string_view rest = capability.substr(entry.stem.size());
    if (rest.empty()) return key_event(entry.key, Modifiers::Shift);
    if (rest.size() == 1 && rest[0] >= '2' && rest[0] <= '8') {
      return key_event(entry.key, modifiers_from_parameter(rest[0] - '0'));
    }
  }
  if (capability.starts_with("kf")) return function_key(capability.substr(2));
  return std::nullopt;
}

std::vector<KeySequence> terminfo_key_sequences(const std::optional<KeyMap>& keys) {
  std::vector<KeySequence> sequences;
  if (!keys) return sequences;
  for (const auto& [capability, bytes] : *keys) {
    if (const std::optional<KeyEvent> key = capability_key(capability)) {
      sequences.push_back(KeySequence{bytes, *key});
    }
  }
  return sequences;
}

}  // namespace rt
