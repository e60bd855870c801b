// Fuzz target: the input decoder, fed the bytes in chunks at advancing times (so sequences
// split across reads and lone-ESC timeouts are reached), with two sequences added as from
// terminfo. Terminal replies (the cell-size report CSI 6;H;W t, DA1's CSI ? 62;22 c, …)
// are among the seeds: they must decode to nothing harmful. Checks: mouse cells are
// 0-based, key names read back as the same key, and once the timeout has passed nothing
// is pending.
#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <variant>

#include "fuzz/fuzz_input.h"
#include "input/input_decoder.h"

namespace {

const std::array<rt::KeySequence, 2> kExtra = {
    rt::KeySequence{"\x1b[99~", rt::key_event(rt::Key::F12, rt::Modifiers::Shift)},
    rt::KeySequence{"\x1bOx", rt::key_event(rt::Key::Home, rt::Modifiers::Ctrl)},
};

void check_event(const rt::Event& event) {
  if (const auto* m = std::get_if<rt::MouseEvent>(&event)) {
    FUZZ_CHECK(m->col >= 0 && m->row >= 0);
    return;
  }
  const rt::KeyEvent& key = std::get<rt::KeyEvent>(event);
  const auto named = rt::parse_key_name(rt::event_name(event));
  FUZZ_CHECK(named.has_value() && *named == key);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::Options input(data, size);
  rt::InputDecoder decoder(kExtra);
  rt::Clock::time_point now{};
  while (!input.empty()) {
    const std::size_t chunk = 1 + static_cast<std::size_t>(input.pick(16));
    now += std::chrono::milliseconds(input.pick(4) * 20);
    decoder.feed(input.take(chunk), now);
    FUZZ_CHECK(decoder.pending() == decoder.poll_timeout(now).has_value());
    for (const rt::Event& e : decoder.take_events()) check_event(e);
  }
  decoder.timeout(now + rt::kEscapeTimeout);
  FUZZ_CHECK(!decoder.pending());
  for (const rt::Event& e : decoder.take_events()) check_event(e);
  return 0;
}
