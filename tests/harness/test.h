// rayterm's tiny test harness: TEST, CHECK, CHECK_EQ, CHECK_NEAR, REQUIRE, TEST_CONTEXT.
//
// Each test executable links test_main.cpp, which runs every registered test (or those whose
// "Suite.Name" contains the --filter text) and lists them with --list. A failed CHECK records
// the failure and goes on; a failed REQUIRE also ends the current test. An exception that
// escapes a test fails it, reported with the test's name and the exception's message.
//
// TEST_CONTEXT("case " << c.name) names what the enclosing block is checking (a loop's case,
// a scale): until the block ends, every failure prints it, after the failure's file:line and
// after any outer contexts:
//
//     tests/geometry/hit_case.h:60: failure: CHECK_CASES at cone_test.cpp:88: case "apex": ...
#pragma once

#include <cmath>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace test {

struct Case {
  const char* suite;
  const char* name;
  std::function<void()> body;
};

std::vector<Case>& registry();

struct Registrar {
  Registrar(const char* suite, const char* name, std::function<void()> body) {
    registry().push_back({suite, name, std::move(body)});
  }
};

// Thrown by REQUIRE to leave the current test.
struct RequireFailed {};

// Records a failure of the current test and prints it, with the active contexts.
void report_failure(const char* file, int line, const std::string& message);

// Runs one test, prints its failures and "FAILED Suite.Name" on stderr, and returns whether
// it passed. The runner calls it for each registered test; the harness's own test calls it
// from inside a test, on cases it does not register, which leaves the caller's count alone.
bool run_case(const Case& c);

// The text of a TEST_CONTEXT, built with << as on a stream (doubles to 17 digits).
class ContextText {
 public:
  ContextText() { out_.precision(17); }
  template <typename T>
  ContextText& operator<<(const T& value) {
    out_ << value;
    return *this;
  }
  std::string str() const { return out_.str(); }

 private:
  std::ostringstream out_;
};

// One entry on this thread's stack of contexts, pushed by the constructor and popped by the
// destructor, so a context lasts exactly as long as the block that declares it.
class Context {
 public:
  explicit Context(const ContextText& text);
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

 private:
  int uncaught_ = 0;  // std::uncaught_exceptions() on entry: tells unwinding from a normal exit
};

template <typename T>
std::string to_text(const T& value) {
  std::ostringstream out;
  out.precision(17);
  if constexpr (requires { out << value; }) {
    out << value;
  } else {
    out << "<unprintable>";
  }
  return out.str();
}

inline std::string to_text(const std::string& value) { return "\"" + value + "\""; }
inline std::string to_text(const char* value) { return "\"" + std::string(value) + "\""; }

}  // namespace test

#define RT_CONCAT2(a, b) a##b
#define RT_CONCAT(a, b) RT_CONCAT2(a, b)

#define TEST(suite, name)                                                            \
  static void RT_CONCAT(test_body_, RT_CONCAT(suite, RT_CONCAT(_, name)))();         \
  static const ::test::Registrar RT_CONCAT(test_reg_, RT_CONCAT(suite, RT_CONCAT(_, name))){ \
      #suite, #name, &RT_CONCAT(test_body_, RT_CONCAT(suite, RT_CONCAT(_, name)))};  \
  static void RT_CONCAT(test_body_, RT_CONCAT(suite, RT_CONCAT(_, name)))()

#define TEST_CONTEXT(message) \
  const ::test::Context RT_CONCAT(test_context_, __LINE__) { ::test::ContextText{} << message }

#define CHECK(cond)                                                 \
  do {                                                              \
    if (!(cond)) ::test::report_failure(__FILE__, __LINE__, "CHECK(" #cond ")"); \
  } while (0)

#define REQUIRE(cond)                                                 \
  do {                                                                \
    if (!(cond)) {                                                    \
      ::test::report_failure(__FILE__, __LINE__, "REQUIRE(" #cond ")"); \
      throw ::test::RequireFailed{};                                  \
    }                                                                 \
  } while (0)

#define CHECK_EQ(a, b)                                                                    \
  do {                                                                                    \
    const auto& rt_a_ = (a);                                                              \
    const auto& rt_b_ = (b);                                                              \
    if (!(rt_a_ == rt_b_))                                                                \
      ::test::report_failure(__FILE__, __LINE__,                                          \
                             "CHECK_EQ(" #a ", " #b "): " + ::test::to_text(rt_a_) +      \
                                 " != " + ::test::to_text(rt_b_));                        \
  } while (0)

#define CHECK_NEAR(a, b, tol)                                                             \
  do {                                                                                    \
    const double rt_a_ = static_cast<double>(a);                                          \
    const double rt_b_ = static_cast<double>(b);                                          \
    const double rt_tol_ = static_cast<double>(tol);                                      \
    if (!(std::fabs(rt_a_ - rt_b_) <= rt_tol_))                                           \
      ::test::report_failure(__FILE__, __LINE__,                                          \
                             "CHECK_NEAR(" #a ", " #b ", " #tol "): " +                   \
                                 ::test::to_text(rt_a_) + " vs " + ::test::to_text(rt_b_)); \
  } while (0)
