#include "bench/bench.h"

#include <cstdio>
#include <string_view>

namespace rt {

namespace {

struct BenchEntry {
  std::string_view name;
  int (*run)(const std::vector<std::string>&);
  std::string_view what;
};

constexpr BenchEntry kBenchmarks[] = {
    {"render", bench_render, "run time against error per sampling preset (the default)"},
    {"frames", bench_frames, "bytes, encode time and error of every colour mode and encoding"},
    {"intersect", bench_intersect, "ns per ray and error, textbook against stable formulas"},
    {"scaling", bench_scaling, "frame time of one view of a mesh at 10k, 100k, 1M triangles"},
    {"viewer", bench_viewer, "ms and bytes per frame while dragging the snowman's hat"},
};

void usage() {
  std::printf("usage: rayterm bench [WHAT] [OPTIONS]\n\n");
  for (const BenchEntry& b : kBenchmarks)
    std::printf("  %-10.*s %.*s\n", static_cast<int>(b.name.size()), b.name.data(),
                static_cast<int>(b.what.size()), b.what.data());
  std::printf("\nrayterm bench WHAT --help for its options.\n");
}

}  // namespace

std::vector<BenchInfo> benchmarks() {
  std::vector<BenchInfo> infos;
  for (const BenchEntry& b : kBenchmarks) infos.push_back({b.name, b.what});
  return infos;
}

int run_bench(const std::vector<std::string>& args) {
  if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
    usage();
    return 0;
  }
  if (args.empty() || args[0].starts_with("-")) return bench_render(args);
  for (const BenchEntry& b : kBenchmarks) {
    if (args[0] == b.name) return b.run(std::vector<std::string>(args.begin() + 1, args.end()));
  }
  // `rayterm bench SCENE…`: the default benchmark on the user's own scenes.
  if (args[0].ends_with(".scene")) return bench_render(args);
  std::fprintf(stderr, "rayterm: error: unknown benchmark '%s' (see rayterm bench --help)\n",
               args[0].c_str());
  return 2;
}

}  // namespace rt
