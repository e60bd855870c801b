#include <cstdio>

#include "app/bench.h"

namespace rt {

int bench_intersect(const std::vector<std::string>&) {
  std::fprintf(stderr, "rayterm: bench intersect is being written (issue 5)\n");
  return 1;
}

}  // namespace rt
