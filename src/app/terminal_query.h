// Asking the terminal what it is: the start-up batch of queries (input/terminal_reply.h)
// and the wait for its replies. The choice made from them is display_choice.h's.
#pragma once

#include <chrono>
#include <string>

#include "input/input_decoder.h"
#include "input/terminal_reply.h"

namespace rt {

// How long to wait for the replies at most. A terminal on the same machine answers the
// whole batch in about a millisecond, one over ssh within a round trip; DA1 ends the wait
// as soon as it comes, so only a terminal that answers nothing costs all of it.
inline constexpr std::chrono::milliseconds kQueryBudget{150};

// The batch, written at once: the cell size unless TIOCGWINSZ gave it (`ask_cell_size`),
// XTGETTCAP RGB and Tc, and DA1 last as the sentinel.
std::string query_batch(bool ask_cell_size);

// The pixel size TIOCGWINSZ reports for the terminal on `fd`, as a cell size, if any.
std::optional<CellPixels> reported_cell_pixels(int fd);

// Writes the batch to `output_fd`, then reads `input_fd` into `decoder` until the DA1 reply
// comes or `budget` has passed. The terminal must be in raw mode. Replies go into the
// answers (late ones stay in the decoder for the caller); keys typed meanwhile stay in the
// decoder's event queue, in order, for the viewer.
TerminalAnswers query_terminal(int input_fd, int output_fd, InputDecoder& decoder,
                               std::chrono::milliseconds budget = kQueryBudget);

}  // namespace rt
