// Runs the registered tests: `--list` prints their names, `--filter TEXT` runs only the tests
// whose "Suite.Name" contains TEXT. Exit code 0 when every test passed. Each run gets a
// temporary folder of its own (TMPDIR, removed at the end), so that the files tests write
// under fixed names never meet those of another run at the same time.
#include <stdlib.h>  // mkdtemp, setenv (POSIX)

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "harness/test.h"

namespace test {

std::vector<Case>& registry() {
  static std::vector<Case> cases;
  return cases;
}

namespace {

int failures_in_current = 0;

// This thread's active contexts, outermost first.
thread_local std::vector<std::string> contexts;
// The contexts that were active where the last exception was thrown, saved by the innermost
// Context it unwound, since they are gone by the time the runner catches it. Any context
// entered or left normally afterwards means that exception was caught, and forgets them.
thread_local std::vector<std::string> contexts_at_throw;
thread_local bool saved_at_throw = false;

void forget_throw() {
  contexts_at_throw.clear();
  saved_at_throw = false;
}

// "outer: inner: " for the contexts, or "" when there are none.
std::string context_prefix(const std::vector<std::string>& stack) {
  std::string out;
  for (const std::string& c : stack) out += c + ": ";
  return out;
}

}  // namespace

Context::Context(const ContextText& text) : uncaught_(std::uncaught_exceptions()) {
  forget_throw();
  contexts.push_back(text.str());
}

Context::~Context() {
  if (std::uncaught_exceptions() <= uncaught_) {
    forget_throw();
  } else if (!saved_at_throw) {
    contexts_at_throw = contexts;
    saved_at_throw = true;
  }
  contexts.pop_back();
}

void report_failure(const char* file, int line, const std::string& message) {
  ++failures_in_current;
  std::fprintf(stderr, "%s:%d: failure: %s%s\n", file, line, context_prefix(contexts).c_str(),
               message.c_str());
}

namespace {

// A test's exception that is not REQUIRE's: its name, where it was thrown, and what.
void report_exception(const std::string& test_name, const std::string& what) {
  ++failures_in_current;
  std::fprintf(stderr, "%s: failure: %sunexpected exception: %s\n", test_name.c_str(),
               context_prefix(contexts_at_throw).c_str(), what.c_str());
}

}  // namespace

bool run_case(const Case& c) {
  const std::string full = std::string(c.suite) + "." + c.name;
  // A test of the harness runs cases from inside its own: keep its count aside.
  const int outer_failures = std::exchange(failures_in_current, 0);
  forget_throw();
  try {
    c.body();
  } catch (const RequireFailed&) {
    // Already reported.
  } catch (const std::exception& e) {
    report_exception(full, e.what());
  } catch (...) {
    report_exception(full, "unknown exception");
  }
  const bool passed = failures_in_current == 0;
  if (!passed) std::fprintf(stderr, "FAILED %s\n", full.c_str());
  failures_in_current = outer_failures;
  return passed;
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
  // A folder of this run's own inside the usual temporary one.
  const char* parent = std::getenv("TMPDIR");
  std::string pattern = std::string(parent && *parent ? parent : "/tmp") + "/rayterm-test-XXXXXX";
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const bool own_folder = mkdtemp(name.data()) != nullptr;
  if (own_folder) setenv("TMPDIR", name.data(), 1);
  int passed = 0;
  int failed = 0;
  for (const test::Case& c : test::registry()) {
    const std::string full = std::string(c.suite) + "." + c.name;
    if (!filter.empty() && full.find(filter) == std::string::npos) continue;
    if (list) {
      std::printf("%s\n", full.c_str());
    } else if (test::run_case(c)) {
      ++passed;
    } else {
      ++failed;
    }
  }
  if (!list) std::printf("%d passed, %d failed\n", passed, failed);
  std::error_code ignored;
  if (own_folder) std::filesystem::remove_all(name.data(), ignored);
  return failed == 0 ? 0 : 1;
}
