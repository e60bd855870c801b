// The scaled-scene test of issue 5: the snowman (touching spheres, a sphere resting on the
// ground, a cone and cylinders, a point light casting shadows) scaled by 1e-4, 1, 1e4 and
// 1e6, camera and light with it, must render the same ASCII frame byte for byte: no shadow
// acne at any scale (the offset rule scales) and no light leaking through contacts. Also: a
// procedurally generated OBJ mesh of 100k triangles loads and renders.
#include <chrono>
#include <cstdio>
#include <set>
#include <sstream>
#include <string>
#include <variant>

#include "app/default_scene.h"
#include "app/frame.h"
#include "geometry/mesh.h"
#include "harness/test.h"
#include "scene/obj_loader.h"
#include "scene/parser.h"

namespace {

// The snowman (the embedded scenes/snowman.scene, so the test follows the scene), written
// out with every length multiplied by `s`.
// Colours, coefficients, angles and directions are not lengths and stay as they are.
std::string snowman_scaled(double s) {
  const std::set<std::string> lengths{"eye",  "at",   "position", "point", "center", "radius",
                                      "base", "top",  "apex",     "about", "translate",
                                      "window", "distance"};
  std::istringstream lines(rt::kDefaultSceneText);
  std::ostringstream out;
  out.precision(17);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string word;
    bool scaling = false;
    while (words >> word) {
      const bool number = (word[0] >= '0' && word[0] <= '9') || word[0] == '-';
      if (!number) scaling = lengths.count(word) > 0;
      if (number && scaling) {
        out << std::stod(word) * s << ' ';
      } else {
        out << word << ' ';
      }
    }
    out << '\n';
  }
  return out.str();
}

rt::Scene parse(const std::string& text) {
  auto parsed = rt::parse_scene(text, "<scaled>");
  REQUIRE(std::holds_alternative<rt::Scene>(parsed));
  return std::get<rt::Scene>(std::move(parsed));
}

rt::FrameRequest request() {
  rt::FrameRequest r;
  r.render.columns = 80;
  r.render.rows = 24;
  r.render.threads = 1;
  return r;
}

}  // namespace

TEST(Stress, ScaledSnowmanRendersTheSameFrame) {
  const std::string reference = rt::render_frame(parse(snowman_scaled(1.0)), request());
  for (const double s : {1e-4, 1e4, 1e6}) {
    const std::string frame = rt::render_frame(parse(snowman_scaled(s)), request());
    int differing = 0, first = -1;
    for (size_t i = 0; i < frame.size() && i < reference.size(); ++i) {
      if (frame[i] != reference[i] && differing++ == 0) first = static_cast<int>(i);
    }
    std::printf("  scale %g: %d cells differ from scale 1%s\n", s, differing,
                first >= 0 ? (" (first at row " + std::to_string(first / 81) + ", column " +
                              std::to_string(first % 81) + ")").c_str()
                           : "");
    CHECK(frame == reference);
  }
}

// 100k triangles: a 224 x 224 grid of quads (2 triangles each, 100352 in all) bent into a
// wavy height field, written as OBJ text, parsed, built and rendered from above.
TEST(Stress, HundredThousandTriangleMeshLoadsAndRenders) {
  constexpr int kN = 224;
  std::string obj;
  obj.reserve(6'000'000);
  char line[96];
  for (int j = 0; j <= kN; ++j) {
    for (int i = 0; i <= kN; ++i) {
      const double x = -1 + 2.0 * i / kN, z = -1 + 2.0 * j / kN;
      std::snprintf(line, sizeof line, "v %.9g %.9g %.9g\n", x,
                    0.1 * std::sin(6 * x) * std::cos(5 * z), z);
      obj += line;
    }
  }
  for (int j = 0; j < kN; ++j) {
    for (int i = 0; i < kN; ++i) {
      const int a = j * (kN + 1) + i + 1, b = a + 1, c = a + kN + 1, d = c + 1;
      std::snprintf(line, sizeof line, "f %d %d %d\nf %d %d %d\n", a, c, b, b, c, d);
      obj += line;
    }
  }
  const auto start = std::chrono::steady_clock::now();
  auto parsed = rt::parse_obj(obj, "<grid>");
  REQUIRE(std::holds_alternative<rt::MeshData>(parsed));
  const auto mesh = std::make_shared<const rt::Mesh>(std::get<rt::MeshData>(std::move(parsed)));
  const auto loaded = std::chrono::steady_clock::now();
  CHECK_EQ(mesh->triangle_count(), static_cast<std::size_t>(2 * kN * kN));

  rt::Scene scene = parse("camera eye 0 2.5 2.5 at 0 0 0 up 0 1 0 fov 40\n"
                          "light point position 2 4 3\n");
  rt::SceneNode node;
  node.name = "grid";
  node.shape = mesh;
  scene.nodes.push_back(node);
  scene.update();
  const std::string frame = rt::render_frame(scene, request());
  const auto rendered = std::chrono::steady_clock::now();
  using ms = std::chrono::duration<double, std::milli>;
  std::printf("  %zu triangles: parse + BVH %.0f ms, 80x24 render %.0f ms\n",
              mesh->triangle_count(), ms(loaded - start).count(), ms(rendered - loaded).count());
  // Not blank: the grid covers the middle of the frame.
  CHECK(frame.find_first_not_of(" \n") != std::string::npos);
  CHECK_EQ(frame[12 * 81 + 40] == ' ', false);
}
