// Small model files built in the tests: binary STL and PLY in either byte order, so that no
// binary file is kept in the tree and every byte is visible in the test that uses it.
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace model_bytes {

using Corner = std::array<float, 3>;
using Tri = std::array<Corner, 3>;

// Appends a value's bytes in little (or big) endian order.
template <class T>
void put(std::string& out, T value, bool big = false) {
  unsigned char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  const bool swap = big == (std::endian::native == std::endian::little);
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    out += static_cast<char>(raw[swap ? sizeof(T) - 1 - i : i]);
  }
}

// A binary STL: the 80-byte header (padded with spaces), the count, then the records.
inline std::string binary_stl(const std::string& header, const std::vector<Tri>& tris) {
  std::string out = header;
  out.resize(80, ' ');
  put(out, static_cast<std::uint32_t>(tris.size()));
  for (const Tri& t : tris) {
    for (int i = 0; i < 3; ++i) put(out, 0.0f);
    for (const Corner& c : t)
      for (float x : c) put(out, x);
    out += std::string(2, '\0');
  }
  return out;
}

inline std::string ascii_stl(const std::string& name, const std::vector<Tri>& tris) {
  std::string out = "solid " + name + "\n";
  for (const Tri& t : tris) {
    out += "  facet normal 0 0 0\n    outer loop\n";
    for (const Corner& c : t) {
      out += "      vertex " + std::to_string(c[0]) + " " + std::to_string(c[1]) + " " +
             std::to_string(c[2]) + "\n";
    }
    out += "    endloop\n  endfacet\n";
  }
  return out + "endsolid " + name + "\n";
}

}  // namespace model_bytes
