// Tests of src/platform/terminfo_file.cpp: the search order, both directory layouts, and
// reading from a directory made here.
#include "platform/terminfo_file.h"

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "harness/test.h"

TEST(TerminfoFile, SearchOrderAndLayouts) {
  const rt::TerminfoEnvironment env{"/ti", "/home/u", "/a::/b"};
  const std::vector<std::string> expected{
      "/ti/x/xterm",
      "/ti/78/xterm",
      "/home/u/.terminfo/x/xterm",
      "/home/u/.terminfo/78/xterm",
      "/a/x/xterm",
      "/a/78/xterm",
      "/etc/terminfo/x/xterm",
      "/etc/terminfo/78/xterm",
      "/lib/terminfo/x/xterm",
      "/lib/terminfo/78/xterm",
      "/usr/share/terminfo/x/xterm",
      "/usr/share/terminfo/78/xterm",
      "/b/x/xterm",
      "/b/78/xterm",
  };
  const std::vector<std::string> paths = rt::terminfo_paths("xterm", env);
  REQUIRE(paths.size() >= expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) CHECK_EQ(paths[i], expected[i]);
}

TEST(TerminfoFile, UnsafeNamesFindNothing) {
  const rt::TerminfoEnvironment env{};
  CHECK(rt::terminfo_paths("", env).empty());
  CHECK(rt::terminfo_paths("../../etc/passwd", env).empty());
  CHECK(rt::terminfo_paths(".hidden", env).empty());
  const std::vector<std::string> paths = rt::terminfo_paths("linux", env);
  REQUIRE(!paths.empty());
  CHECK_EQ(paths.front(), std::string("/etc/terminfo/l/linux"));
}

TEST(TerminfoFile, ReadsTheFirstFileFoundAndRefusesLargeOnes) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "rayterm_terminfo_file_test";
  fs::remove_all(dir);
  fs::create_directories(dir / "first" / "78");
  fs::create_directories(dir / "second" / "x");
  std::ofstream(dir / "first" / "78" / "xterm") << "hex layout";
  std::ofstream(dir / "second" / "x" / "xterm") << "letter layout";
  fs::create_directories(dir / "first" / "d" / "dir");  // A directory is not an entry.
  const rt::TerminfoEnvironment env{(dir / "first").string(), std::nullopt,
                                    (dir / "second").string()};
  CHECK(rt::read_terminfo_entry("xterm", env, 100) == std::optional<std::string>("hex layout"));
  // Too large in the first directory: the next one's (smaller) file is not small enough
  // either, so nothing.
  CHECK(!rt::read_terminfo_entry("xterm", env, 5).has_value());
  CHECK(!rt::read_terminfo_entry("dir", env, 100).has_value());
  CHECK(!rt::read_terminfo_entry("no-such-terminal", env, 100).has_value());
  fs::remove_all(dir);
}
