// Error messages of the event script, --rays and command-line readers about a bad word: the
// word quoted escaped and cut short (scene/quote.h), never raw, whatever bytes it holds.
#include "scene/bad_words.h"

#include <string>
#include <variant>
#include <vector>

#include "app/cli.h"
#include "app/script.h"
#include "app/trace.h"
#include "harness/test.h"

namespace {

template <class T>
std::string error_of(const std::variant<T, rt::ParseError>& result) {
  const auto* e = std::get_if<rt::ParseError>(&result);
  return e ? e->to_string() : "(no error)";
}

std::string usage_error_of(const std::vector<std::string>& args) {
  const auto result = rt::parse_command_line(args);
  const auto* e = std::get_if<rt::UsageError>(&result);
  return e ? e->message : "(no error)";
}

}  // namespace

TEST(BadWords, ScriptStep) {
  for (const test::BadWord& b : test::bad_words()) {
    if (b.splits) continue;
    TEST_CONTEXT(b.what);
    CHECK_EQ(error_of(rt::parse_event_script("Left\n" + b.word + "\n", "e.ev")),
             "e.ev:2:1: error: unknown key or step " + b.shown);
  }
}

TEST(BadWords, RaysNumber) {
  for (const test::BadWord& b : test::bad_words()) {
    if (b.splits) continue;
    TEST_CONTEXT(b.what);
    CHECK_EQ(error_of(rt::parse_rays("0 0 " + b.word + " 0 0 1\n", "r.rays")),
             "r.rays:1:5: error: " + b.shown + " is not a number");
  }
}

TEST(BadWords, OptionValue) {
  // An argument is one word whatever it holds, a tab included.
  for (const test::BadWord& b : test::bad_words()) {
    TEST_CONTEXT(b.what);
    CHECK_EQ(usage_error_of({"render", "--color", b.word}),
             "'--color': " + b.shown + " is not auto, truecolor, 256, 16 or none");
    CHECK_EQ(usage_error_of({"render", "--size", b.word}),
             "'--size': " + b.shown + " is not COLSxROWS, e.g. 80x24");
  }
}

TEST(BadWords, SecondScene) {
  for (const test::BadWord& b : test::bad_words()) {
    TEST_CONTEXT(b.what);
    CHECK_EQ(usage_error_of({"render", "a.scene", b.word}),
             "unexpected argument " + b.shown + ": one scene at a time");
  }
}
