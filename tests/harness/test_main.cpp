// Runs the registered tests: `--list` prints their names, `--filter TEXT` runs only the tests
// whose "Suite.Name" contains TEXT. Exit code 0 when every test passed.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "harness/test.h"

namespace test {

std::vector<Case>& registry() {
  static std::vector<Case> cases;
  return cases;
}

namespace {
int failures_in_current = 0;
}

void report_failure(const char* file, int line, const std::string& message) {
  ++failures_in_current;
  std::fprintf(stderr, "%s:%d: failure: %s\n", file, line, message.c_str());
}

}  // namespace test

int main(int argc, char** argv) {
  std::string filter;
  bool list = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--list") == 0) {
      list = true;
    } else if (std::strcmp(argv[i], "--filter") == 0 && i + 1 < argc) {
      filter = argv[++i];
    } else {
      std::fprintf(stderr, "usage: %s [--list] [--filter TEXT]\n", argv[0]);
      return 2;
    }
  }
  int passed = 0;
  int failed = 0;
  for (const test::Case& c : test::registry()) {
    const std::string full = std::string(c.suite) + "." + c.name;
    if (!filter.empty() && full.find(filter) == std::string::npos) continue;
    if (list) {
      std::printf("%s\n", full.c_str());
      continue;
    }
    test::failures_in_current = 0;
    try {
      c.body();
    } catch (const test::RequireFailed&) {
      // Already reported.
    } catch (const std::exception& e) {
      test::report_failure(c.suite, 0, std::string("unexpected exception: ") + e.what());
    }
    if (test::failures_in_current == 0) {
      ++passed;
    } else {
      ++failed;
      std::fprintf(stderr, "FAILED %s\n", full.c_str());
    }
  }
  if (!list) std::printf("%d passed, %d failed\n", passed, failed);
  return failed == 0 ? 0 : 1;
}
