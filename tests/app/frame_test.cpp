// Tests of src/app/frame.cpp: the PPM of an image.
#include "app/frame.h"

#include <limits>
#include <string>
#include <vector>

#include "harness/test.h"
#include "terminal/rgb8.h"

namespace {

// encode_ppm converts a run of equal colours once: every pixel must still be to_rgb8 of its
// own colour, through runs, zeros of either sign, NaN, and values out of 0..1.
TEST(Ppm, EveryPixelIsItsOwnColour) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<rt::Color> colours = {{0.0, 0.0, 0.0},
                                          {0.0, 0.0, 0.0},
                                          {-0.0, 0.0, -0.0},
                                          {0.2, 0.5, 0.7},
                                          {0.2, 0.5, 0.7},
                                          {0.2, 0.5, 0.1},
                                          {nan, 0.5, 0.7},
                                          {nan, 0.5, 0.7},
                                          {0.2, 0.5, 0.7},
                                          {1.5, -2.0, 1.0},
                                          {0.0, 0.0, 0.0},
                                          {1e-300, 0.0031308, 0.9999999}};
  rt::Image image(static_cast<int>(colours.size()), 2);
  for (int y = 0; y < 2; ++y) {
    for (int x = 0; x < image.width; ++x) image.at(x, y) = colours[static_cast<size_t>(x)];
  }
  const std::string ppm = rt::encode_ppm(image);
  const std::string header = "P6\n12 2\n255\n";
  REQUIRE(ppm.size() == header.size() + 3 * colours.size() * 2);
  CHECK(ppm.compare(0, header.size(), header) == 0);
  for (size_t i = 0; i < image.color.size(); ++i) {
    TEST_CONTEXT("pixel " << i);
    const rt::Rgb8 want = rt::to_rgb8(image.color[i]);
    const size_t at = header.size() + 3 * i;
    CHECK_EQ(static_cast<unsigned char>(ppm[at]), want.r);
    CHECK_EQ(static_cast<unsigned char>(ppm[at + 1]), want.g);
    CHECK_EQ(static_cast<unsigned char>(ppm[at + 2]), want.b);
  }
}

}  // namespace
