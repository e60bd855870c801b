// Tests of the harness itself (test.h, test_main.cpp). Cases that must fail are built here
// and run with test::run_case, never registered, so this executable passes exactly when the
// harness reports them as it should: stderr is caught in a file while they run, and checked.
#include <unistd.h>

#include <cstdio>
#include <stdexcept>
#include <string>

#include "harness/test.h"

namespace {

struct Outcome {
  bool passed;
  std::string printed;  // what the case wrote on stderr
};

// Runs `body` as the test Harness.`name` with stderr sent to a temporary file.
Outcome run_captured(const char* name, void (*body)()) {
  std::FILE* file = std::tmpfile();
  REQUIRE(file != nullptr);
  std::fflush(stderr);
  const int saved = ::dup(STDERR_FILENO);
  REQUIRE(saved >= 0);
  ::dup2(::fileno(file), STDERR_FILENO);
  const bool passed = test::run_case({"Harness", name, body});
  std::fflush(stderr);
  ::dup2(saved, STDERR_FILENO);
  ::close(saved);

  std::string printed;
  std::rewind(file);
  for (int c = std::fgetc(file); c != EOF; c = std::fgetc(file)) printed += static_cast<char>(c);
  std::fclose(file);
  return {passed, printed};
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

void loop_with_contexts() {
  TEST_CONTEXT("table " << 7);
  for (int i = 0; i < 3; ++i) {
    TEST_CONTEXT("case " << i);
    CHECK(i != 1);
  }
}

TEST(Harness, FailureInLoopPrintsContextsOutermostFirst) {
  const Outcome o = run_captured("Loop", loop_with_contexts);
  CHECK(!o.passed);
  TEST_CONTEXT("printed " << test::to_text(o.printed));
  CHECK(contains(o.printed, ": failure: table 7: case 1: CHECK(i != 1)\n"));
  CHECK(!contains(o.printed, "case 0"));
  CHECK(!contains(o.printed, "case 2"));
  CHECK(contains(o.printed, "FAILED Harness.Loop\n"));
}

void context_of_a_closed_block() {
  { TEST_CONTEXT("closed"); }
  CHECK_EQ(1, 2);
}

TEST(Harness, ContextEndsWithItsBlock) {
  const Outcome o = run_captured("Closed", context_of_a_closed_block);
  CHECK(!o.passed);
  TEST_CONTEXT("printed " << test::to_text(o.printed));
  CHECK(contains(o.printed, ": failure: CHECK_EQ(1, 2): 1 != 2\n"));
  CHECK(!contains(o.printed, "closed"));
}

void throws_inside_a_context() {
  TEST_CONTEXT("step " << 2);
  throw std::runtime_error("boom");
}

TEST(Harness, EscapedExceptionNamesTestContextAndMessage) {
  const Outcome o = run_captured("Throws", throws_inside_a_context);
  CHECK(!o.passed);
  TEST_CONTEXT("printed " << test::to_text(o.printed));
  CHECK(contains(o.printed, "Harness.Throws: failure: step 2: unexpected exception: boom\n"));
}

void throws_something_else() { throw 42; }

TEST(Harness, UnknownExceptionIsReported) {
  const Outcome o = run_captured("Throws42", throws_something_else);
  CHECK(!o.passed);
  TEST_CONTEXT("printed " << test::to_text(o.printed));
  CHECK(
      contains(o.printed, "Harness.Throws42: failure: unexpected exception: unknown exception\n"));
}

void caught_then_thrown() {
  try {
    TEST_CONTEXT("inner");
    throw std::runtime_error("caught");
  } catch (const std::runtime_error&) {
  }
  TEST_CONTEXT("after");
  throw std::logic_error("late");
}

TEST(Harness, CaughtExceptionLeavesNoStaleContext) {
  const Outcome o = run_captured("Late", caught_then_thrown);
  CHECK(!o.passed);
  TEST_CONTEXT("printed " << test::to_text(o.printed));
  CHECK(contains(o.printed, "Harness.Late: failure: after: unexpected exception: late\n"));
  CHECK(!contains(o.printed, "inner"));
}

void passes() {
  TEST_CONTEXT("quiet");
  CHECK(true);
}

TEST(Harness, PassingCasePrintsNothingAndKeepsTheCallerPassing) {
  const Outcome o = run_captured("Passes", passes);
  CHECK(o.passed);
  CHECK_EQ(o.printed, std::string());
  // The failing cases above ran inside these tests, which still pass: run_case keeps the
  // caller's failure count aside (ctest sees this executable pass).
}

}  // namespace
