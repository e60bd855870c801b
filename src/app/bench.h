// `rayterm bench`: the benchmarks, printing figures (never pass/fail).
#pragma once

#include <string>
#include <vector>

namespace rt {

// args: what follows `bench` on the command line. Returns the exit status.
int run_bench(const std::vector<std::string>& args);

}  // namespace rt
