#include <cstdio>

#include "app/bench.h"

namespace rt {

int bench_frames(const std::vector<std::string>&) {
  std::fprintf(stderr, "rayterm: bench frames is being written (issue 3)\n");
  return 1;
}

}  // namespace rt
