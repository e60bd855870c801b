#include <cstdio>

#include "app/bench.h"

namespace rt {

int bench_render(const std::vector<std::string>&) {
  std::fprintf(stderr, "rayterm: bench render is being written (issue 6)\n");
  return 1;
}

int bench_scaling(const std::vector<std::string>&) {
  std::fprintf(stderr, "rayterm: bench scaling is being written (issue 6)\n");
  return 1;
}

}  // namespace rt
