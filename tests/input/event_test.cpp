// Tests of src/input/event.cpp: event names, and key names read back.
#include "input/event.h"

#include <string>
#include <vector>

#include "harness/test.h"

namespace {

using rt::Key;
using rt::Modifiers;

struct NameCase {
  rt::Event event;
  std::string name;
};

std::vector<NameCase> name_cases() {
  using A = rt::MouseAction;
  using B = rt::MouseButton;
  return {
      {rt::char_event(U'a'), "a"},
      {rt::char_event(U'A'), "A"},
      {rt::char_event(U' '), "Space"},
      {rt::char_event(U'+', Modifiers::Ctrl), "Ctrl++"},
      {rt::char_event(U'\u00e9', Modifiers::Alt), "Alt+\xc3\xa9"},
      {rt::char_event(U'c', Modifiers::Ctrl), "Ctrl+c"},
      {rt::key_event(Key::Left, Modifiers::Ctrl), "Ctrl+Left"},
      {rt::key_event(Key::Up, Modifiers::Shift | Modifiers::Ctrl), "Ctrl+Shift+Up"},
      {rt::key_event(Key::F5), "F5"},
      {rt::key_event(Key::Escape), "Escape"},
      {rt::key_event(Key::PageDown, Modifiers::Alt), "Alt+PageDown"},
      {rt::MouseEvent{B::Left, A::Press, 3, 4, Modifiers::None}, "mouse press left 3,4"},
      {rt::MouseEvent{B::Left, A::Drag, 10, 2, Modifiers::Ctrl}, "mouse drag Ctrl+left 10,2"},
      {rt::MouseEvent{B::WheelUp, A::Press, 0, 0, Modifiers::None}, "mouse press wheelup 0,0"},
      {rt::MouseEvent{B::None, A::Move, 5, 5, Modifiers::None}, "mouse move none 5,5"},
      {rt::MouseEvent{B::Right, A::Release, 1, 2, Modifiers::None}, "mouse release right 1,2"},
  };
}

}  // namespace

TEST(EventName, Table) {
  for (const NameCase& c : name_cases()) CHECK_EQ(rt::event_name(c.event), c.name);
}

TEST(ParseKeyName, EveryKeyWithEveryModifierSetRoundTrips) {
  for (int k = static_cast<int>(Key::Enter); k <= static_cast<int>(Key::F12); ++k) {
    for (int m = 0; m < 8; ++m) {
      const rt::KeyEvent key = rt::key_event(static_cast<Key>(k), static_cast<Modifiers>(m));
      const std::string name = rt::event_name(key);
      const std::optional<rt::KeyEvent> back = rt::parse_key_name(name);
      REQUIRE(back.has_value());
      CHECK_EQ(rt::event_name(*back), name);
      CHECK(*back == key);
    }
  }
}

TEST(ParseKeyName, Characters) {
  CHECK(rt::parse_key_name("a") == rt::char_event(U'a'));
  CHECK(rt::parse_key_name("Space") == rt::char_event(U' '));
  CHECK(rt::parse_key_name("+") == rt::char_event(U'+'));
  CHECK(rt::parse_key_name("Ctrl++") == rt::char_event(U'+', Modifiers::Ctrl));
  CHECK(rt::parse_key_name("Ctrl+Alt+x") ==
        rt::char_event(U'x', Modifiers::Ctrl | Modifiers::Alt));
  CHECK(rt::parse_key_name("\xe2\x82\xac") == rt::char_event(U'\u20ac'));
}

TEST(ParseKeyName, UnknownNames) {
  CHECK(!rt::parse_key_name("").has_value());
  CHECK(!rt::parse_key_name("Ctrl+").has_value());
  CHECK(!rt::parse_key_name("F13").has_value());
  CHECK(!rt::parse_key_name("ab").has_value());
  CHECK(!rt::parse_key_name("Hyper+a").has_value());
  CHECK(!rt::parse_key_name("\xc3").has_value());
  CHECK(!rt::parse_key_name("\xc0\xaf").has_value());
}
