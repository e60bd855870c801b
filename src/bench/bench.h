// `rayterm bench`: the benchmarks. They print figures (ms per frame, rays/s, bytes per
// frame, error against a reference); they never pass or fail. Each WHAT has its own file.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace rt {

// args: what follows `bench` on the command line. Returns the exit status.
int run_bench(const std::vector<std::string>& args);

// The benchmarks' names (the WHAT of `rayterm bench WHAT`) and what each measures, in the
// order of `rayterm bench --help`; the manual page and the completions list them.
struct BenchInfo {
  std::string_view name;
  std::string_view what;
};
std::vector<BenchInfo> benchmarks();

// The benchmarks, each given the arguments after its name.
int bench_frames(const std::vector<std::string>& args);     // bench_frames.cpp: encoders
int bench_intersect(const std::vector<std::string>& args);  // bench_intersect.cpp: shapes
int bench_render(const std::vector<std::string>& args);     // bench_render.cpp: time vs error
int bench_scaling(const std::vector<std::string>& args);    // bench_render.cpp: mesh sizes
int bench_viewer(const std::vector<std::string>& args);     // bench_viewer.cpp: dragging

}  // namespace rt
