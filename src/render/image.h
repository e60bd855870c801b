// Image: what the renderer produces, one entry per sample (a cell, or part of a cell when
// the cell encoding takes several samples), row-major with the top row first.
#pragma once

#include <cassert>
#include <vector>

#include "math/vec3.h"

namespace rt {

struct Image {
  int width = 0;   // samples per row
  int height = 0;  // rows of samples
  std::vector<Color> color;  // linear RGB
  std::vector<int> node;     // the scene node seen by the sample, -1 for the background

  Image() = default;
  Image(int w, int h)
      : width(w), height(h), color(static_cast<size_t>(w) * h), node(color.size(), -1) {}

  size_t index(int x, int y) const {
    assert(x >= 0 && x < width && y >= 0 && y < height);
    return static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x);
  }
  Color& at(int x, int y) { return color[index(x, y)]; }
  const Color& at(int x, int y) const { return color[index(x, y)]; }
};

}  // namespace rt
