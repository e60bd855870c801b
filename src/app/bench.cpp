#include "app/bench.h"

#include <cstdio>

namespace rt {

int run_bench(const std::vector<std::string>& args) {
  if (!args.empty() && args[0] != "--help") {
    std::fprintf(stderr, "rayterm: error: unknown benchmark '%s' (see rayterm bench --help)\n",
                 args[0].c_str());
    return 2;
  }
  std::printf("usage: rayterm bench WHAT\n");
  return args.empty() ? 2 : 0;
}

}  // namespace rt
