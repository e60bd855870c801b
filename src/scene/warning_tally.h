// Warnings of one kind from one file, listed up to a cap and counted past it, so that an
// accepted file of a million faulty lines gives a screen of warnings, not a million lines
// (and never holds them all).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "scene/source_location.h"

namespace rt {

// Warnings of one kind listed per file; past them one line says how many more there are.
inline constexpr std::size_t kMaxWarningsOfAKind = 100;

class WarningTally {
 public:
  // Whether a warning at `where` is listed; past the cap it is only counted.
  bool list(const SourceLocation& where) {
    ++count_;
    if (count_ == kMaxWarningsOfAKind + 1) first_unlisted_ = where;
    return count_ <= kMaxWarningsOfAKind;
  }
  // One line for those not listed, at the first of them: "and K more `what`, not listed".
  void finish(std::vector<ParseError>& out, std::string_view what) const {
    if (count_ <= kMaxWarningsOfAKind) return;
    out.push_back({first_unlisted_, "and " + std::to_string(count_ - kMaxWarningsOfAKind) +
                                        " more " + std::string(what) + " (from here on, not "
                                        "listed: at most " +
                                        std::to_string(kMaxWarningsOfAKind) + " of a kind)"});
  }

 private:
  std::size_t count_ = 0;
  SourceLocation first_unlisted_;
};

}  // namespace rt
