#include "app/terminal_query.h"

#include "platform/tty.h"
#include "terminal/ansi.h"

namespace rt {

std::string query_batch(bool ask_cell_size) {
  std::string batch = ask_cell_size ? query_cell_size() : std::string();
  batch += query_capability("RGB");
  batch += query_capability("Tc");
  return batch + query_device_attributes();
}

std::optional<CellPixels> reported_cell_pixels(int fd) {
  const std::optional<CellPixelSize> size = cell_pixel_size(fd);
  if (!size) return std::nullopt;
  return CellPixels{size->width, size->height};
}

TerminalAnswers query_terminal(int input_fd, int output_fd, InputDecoder& decoder,
                               std::chrono::milliseconds budget) {
  TerminalAnswers answers;
  answers.cell = reported_cell_pixels(output_fd);
  if (!write_all(output_fd, query_batch(!answers.cell))) return answers;
  // Read until the sentinel, or the budget is spent (a signal only shortens one wait).
  const Clock::time_point deadline = Clock::now() + budget;
  while (!answers.complete) {
    const Clock::time_point now = Clock::now();
    if (now >= deadline) break;
    const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - now);
    const WaitResult r = wait_for_input(input_fd, left);
    if (r == WaitResult::Error) break;
    if (r != WaitResult::Input) continue;
    const std::optional<std::string> bytes = read_input(input_fd);
    if (!bytes) break;
    decoder.feed(*bytes, Clock::now());
    for (const TerminalReply& reply : decoder.take_replies()) answers.add(reply);
  }
  return answers;
}

}  // namespace rt
