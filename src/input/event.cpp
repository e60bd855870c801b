// Names of events as text, and back, for tests and event scripts.
#include "input/event.h"

#include <array>
#include <utility>

namespace rt {

namespace {

struct KeyName {
  Key key;
  std::string_view name;
};

constexpr std::array kKeyNames{
    KeyName{Key::Enter, "Enter"},       KeyName{Key::Tab, "Tab"},
    KeyName{Key::BackTab, "BackTab"},   KeyName{Key::Backspace, "Backspace"},
    KeyName{Key::Escape, "Escape"},     KeyName{Key::Up, "Up"},
    KeyName{Key::Down, "Down"},         KeyName{Key::Left, "Left"},
    KeyName{Key::Right, "Right"},       KeyName{Key::Home, "Home"},
    KeyName{Key::End, "End"},           KeyName{Key::PageUp, "PageUp"},
    KeyName{Key::PageDown, "PageDown"}, KeyName{Key::Insert, "Insert"},
    KeyName{Key::Delete, "Delete"},     KeyName{Key::F1, "F1"},
    KeyName{Key::F2, "F2"},             KeyName{Key::F3, "F3"},
    KeyName{Key::F4, "F4"},             KeyName{Key::F5, "F5"},
    KeyName{Key::F6, "F6"},             KeyName{Key::F7, "F7"},
    KeyName{Key::F8, "F8"},             KeyName{Key::F9, "F9"},
    KeyName{Key::F10, "F10"},           KeyName{Key::F11, "F11"},
    KeyName{Key::F12, "F12"},
};

// Modifier prefixes, in the order they are written.
constexpr std::array kModifierNames{
    std::pair{Modifiers::Ctrl, std::string_view{"Ctrl+"}},
    std::pair{Modifiers::Alt, std::string_view{"Alt+"}},
    std::pair{Modifiers::Shift, std::string_view{"Shift+"}},
};

constexpr std::string_view kSpaceName = "Space";

std::string modifier_prefix(Modifiers modifiers) {
  std::string prefix;
  for (const auto& [modifier, name] : kModifierNames) {
    if (has(modifiers, modifier)) prefix += name;
  }
  return prefix;
}

std::string_view button_name(MouseButton button) {
  switch (button) {
    case MouseButton::None: return "none";
    case MouseButton::Left: return "left";
    case MouseButton::Middle: return "middle";
    case MouseButton::Right: return "right";
    case MouseButton::WheelUp: return "wheelup";
    case MouseButton::WheelDown: return "wheeldown";
  }
  return "?";
}

std::string_view action_name(MouseAction action) {
  switch (action) {
    case MouseAction::Press: return "press";
    case MouseAction::Release: return "release";
    case MouseAction::Drag: return "drag";
    case MouseAction::Move: return "move";
  }
  return "?";
}

// Decodes `text` if it is exactly one well-formed UTF-8 character.
std::optional<char32_t> single_codepoint(std::string_view text) {
  if (text.empty()) return std::nullopt;
  const auto lead = static_cast<unsigned char>(text[0]);
  std::size_t length = 0;
  char32_t codepoint = 0;
  if (lead < 0x80) {
    length = 1;
    codepoint = lead;
  } else if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2;
    codepoint = lead & 0x1Fu;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3;
    codepoint = lead & 0x0Fu;
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4;
    codepoint = lead & 0x07u;
  } else {
    return std::nullopt;
  }
  if (text.size() != length) return std::nullopt;
  for (std::size_t i = 1; i < length; ++i) {
    const auto byte = static_cast<unsigned char>(text[i]);
    if ((byte & 0xC0u) != 0x80u) return std::nullopt;
    codepoint = (codepoint << 6) | (byte & 0x3Fu);
  }
  // Reject overlong forms, surrogates and values past U+10FFFF, as the encoder would.
  std::string again;
  append_utf8(again, codepoint);
  if (again != text) return std::nullopt;
  return codepoint;
}

}  // namespace

void append_utf8(std::string& out, char32_t codepoint) {
  const auto c = static_cast<std::uint32_t>(codepoint);
  if (c < 0x80) {
    out += static_cast<char>(c);
  } else if (c < 0x800) {
    out += static_cast<char>(0xC0 | (c >> 6));
    out += static_cast<char>(0x80 | (c & 0x3F));
  } else if (c < 0x10000) {
    if (c >= 0xD800 && c <= 0xDFFF) return;  // Surrogates are not characters.
    out += static_cast<char>(0xE0 | (c >> 12));
    out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (c & 0x3F));
  } else if (c <= 0x10FFFF) {
    out += static_cast<char>(0xF0 | (c >> 18));
    out += static_cast<char>(0x80 | ((c >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (c & 0x3F));
  }
}

std::string key_name(const KeyEvent& key) {
  if (key.key == Key::Char) {
    if (key.codepoint == U' ') return std::string(kSpaceName);
    std::string name;
    append_utf8(name, key.codepoint);
    return name;
  }
  for (const KeyName& entry : kKeyNames) {
    if (entry.key == key.key) return std::string(entry.name);
  }
  return "?";
}

std::string event_name(const Event& event) {
  if (const auto* key = std::get_if<KeyEvent>(&event)) {
    return modifier_prefix(key->modifiers) + key_name(*key);
  }
  const auto& mouse = std::get<MouseEvent>(event);
  std::string name = "mouse ";
  name += action_name(mouse.action);
  name += ' ';
  name += modifier_prefix(mouse.modifiers);
  name += button_name(mouse.button);
  name += ' ';
  name += std::to_string(mouse.col);
  name += ',';
  name += std::to_string(mouse.row);
  return name;
}

std::optional<KeyEvent> parse_key_name(std::string_view name) {
  // Strip modifier prefixes; what is left after the last one is the key ("Ctrl++" is Ctrl
  // and '+').
  Modifiers modifiers = Modifiers::None;
  for (bool stripped = true; stripped;) {
    stripped = false;
    for (const auto& [modifier, prefix] : kModifierNames) {
      if (name.size() > prefix.size() && name.starts_with(prefix)) {
        modifiers |= modifier;
        name.remove_prefix(prefix.size());
        stripped = true;
      }
    }
  }
  for (const KeyName& entry : kKeyNames) {
    if (entry.name == name) return key_event(entry.key, modifiers);
  }
  if (name == kSpaceName) return char_event(U' ', modifiers);
  if (const auto codepoint = single_codepoint(name)) {
    if (*codepoint >= 0x20 && *codepoint != 0x7F) return char_event(*codepoint, modifiers);
  }
  return std::nullopt;
}

}  // namespace rt
