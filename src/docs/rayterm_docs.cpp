// rayterm-docs: writes the manual page and the shell completions at build time, from the
// tables the program runs on. Not installed.
//
//   rayterm-docs man VERSION DATE OUT | bash OUT | zsh OUT
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "docs/completion.h"
#include "docs/manual.h"

namespace {

int usage() {
  std::fprintf(stderr, "usage: rayterm-docs man VERSION DATE OUT | bash OUT | zsh OUT\n");
  return 2;
}

int write(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (out) return 0;
  std::fprintf(stderr, "rayterm-docs: error: cannot write '%s'\n", path.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.size() == 4 && args[0] == "man")
    return write(args[3], rt::manual_page({args[1], args[2]}));
  if (args.size() == 2 && args[0] == "bash") return write(args[1], rt::bash_completion());
  if (args.size() == 2 && args[0] == "zsh") return write(args[1], rt::zsh_completion());
  return usage();
}
