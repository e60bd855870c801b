// A reader of .cast files for the tmux tests, built on the tests' strict JSON reader:
//   cast_tool check FILE    exit 0 and print "WIDTHxHEIGHT o=N i=N r=N m=N" when every line
//                           is valid asciicast v2, else the error and exit 1
//   cast_tool output FILE   the data of the "o" events, in order, as raw bytes
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "cast_check.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: cast_tool check|output FILE\n";
    return 2;
  }
  const std::string mode = argv[1];
  std::ifstream in(argv[2], std::ios::binary);
  if (!in) {
    std::cerr << "cast_tool: cannot read " << argv[2] << "\n";
    return 1;
  }
  std::ostringstream text;
  text << in.rdbuf();
  castcheck::Cast cast;
  std::string error;
  if (!castcheck::read(text.str(), cast, error)) {
    std::cerr << argv[2] << ": " << error << "\n";
    return 1;
  }
  if (mode == "output") {
    for (const castcheck::Event& e : cast.events)
      if (e.code == "o") std::cout << e.data;
    return std::cout.flush() ? 0 : 1;
  }
  std::map<std::string, int> counts{{"o", 0}, {"i", 0}, {"r", 0}, {"m", 0}};
  for (const castcheck::Event& e : cast.events) ++counts[e.code];
  std::cout << cast.width << "x" << cast.height << " o=" << counts["o"] << " i=" << counts["i"]
            << " r=" << counts["r"] << " m=" << counts["m"] << "\n";
  return 0;
}
