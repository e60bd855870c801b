// Replies a terminal sends to rayterm's start-up queries, as the input decoder reads them.
//
// The queries (terminal/ansi.h builds them) and the replies they get:
//
//   CSI 16 t                 the cell's size in pixels     CSI 6 ; height ; width t
//   DCS + q HEX ST           XTGETTCAP: a terminfo         DCS 1 + r HEX[=HEX] ST (known)
//                            capability, named in hex      DCS 0 + r [HEX] ST     (unknown)
//   CSI c                    Primary Device Attributes     CSI ? n ; n ... c
//
// DA1 is sent last: every terminal answers it, and in order, so its reply says that every
// reply to the batch has come (a terminal that does not know a query says nothing to it).
// None of these replies is ever a key.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace rt {

// The size of one cell in pixels, each at least 1.
struct CellPixels {
  int width = 0;
  int height = 0;
  friend constexpr bool operator==(const CellPixels&, const CellPixels&) = default;
};

enum class ReplyKind : std::uint8_t {
  CellSize,          // CSI 6 ; h ; w t: `cell`
  Capability,        // DCS 1 + r: the terminal has `capability` (decoded from hex)
  NoCapability,      // DCS 0 + r: the terminal does not know the capability asked for
  DeviceAttributes,  // CSI ? ... c: the sentinel
};

struct TerminalReply {
  ReplyKind kind = ReplyKind::DeviceAttributes;
  CellPixels cell;         // CellSize only
  std::string capability;  // Capability only: "RGB", "Tc", ...

  friend bool operator==(const TerminalReply&, const TerminalReply&) = default;
};

// What the replies so far say about the terminal. Pure: fed the decoder's replies.
struct TerminalAnswers {
  std::optional<CellPixels> cell;  // the last cell size reported
  bool direct_colour = false;      // XTGETTCAP knows RGB or Tc
  bool complete = false;           // the DA1 sentinel has come

  void add(const TerminalReply& reply) {
    switch (reply.kind) {
      case ReplyKind::CellSize:
        cell = reply.cell;
        break;
      case ReplyKind::Capability:
        if (reply.capability == "RGB" || reply.capability == "Tc") direct_colour = true;
        break;
      case ReplyKind::NoCapability:
        break;
      case ReplyKind::DeviceAttributes:
        complete = true;
        break;
    }
  }
};

}  // namespace rt
