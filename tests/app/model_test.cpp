// Model files as `rayterm FILE` opens them: the same triangles from OBJ, STL (both forms)
// and PLY (every form) give the same `trace` answers through the made scene, and a framed
// model's frame is a golden.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <variant>
#include <vector>

#include "../scene/model_bytes.h"
#include "app/frame.h"
#include "app/trace.h"
#include "golden.h"
#include "harness/test.h"
#include "scene/mesh_file.h"
#include "scene/model_file.h"
#include "terminal/ansi.h"

namespace fs = std::filesystem;

namespace {

using model_bytes::put;

// A tetrahedron, wound outward, with coordinates exact in float.
constexpr float kP[4][3] = {{0, 0, 0}, {1.5f, 0, 0}, {0, 1.25f, 0}, {0, 0, 2}};
constexpr int kFaces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};

std::vector<model_bytes::Tri> tris() {
  std::vector<model_bytes::Tri> out;
  for (const auto& f : kFaces) {
    model_bytes::Tri t;
    for (int k = 0; k < 3; ++k) t[k] = {kP[f[k]][0], kP[f[k]][1], kP[f[k]][2]};
    out.push_back(t);
  }
  return out;
}

std::string obj() {
  std::string out;
  for (const auto& p : kP) {
    out += "v " + std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) +
           "\n";
  }
  for (const auto& f : kFaces) {
    out += "f " + std::to_string(f[0] + 1) + " " + std::to_string(f[1] + 1) + " " +
           std::to_string(f[2] + 1) + "\n";
  }
  return out;
}

std::string ply(const std::string& format) {
  std::string out = "ply\nformat " + format +
                    " 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                    "property float z\nelement face 4\nproperty list uchar int vertex_indices\n"
                    "end_header\n";
  const bool big = format == "binary_big_endian";
  for (const auto& p : kP) {
    for (const float x : p) {
      if (format == "ascii") {
        out += std::to_string(x) + " ";
      } else {
        put(out, x, big);
      }
    }
    if (format == "ascii") out += "\n";
  }
  for (const auto& f : kFaces) {
    if (format == "ascii") {
      out += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) +
             "\n";
      continue;
    }
    put(out, std::uint8_t{3}, big);
    for (const int i : f) put(out, std::int32_t{i}, big);
  }
  return out;
}

rt::Scene scene_of(const std::string& bytes, rt::FileFormat format) {
  auto mesh = rt::parse_mesh(bytes, format, "m");
  if (const auto* e = std::get_if<rt::ParseError>(&mesh)) {
    test::report_failure(__FILE__, __LINE__, e->to_string());
    throw test::RequireFailed{};
  }
  return rt::model_scene(std::get<rt::MeshData>(std::move(mesh)), "tetra", {});
}

// Rays from around the model toward points inside it and past its edges.
std::vector<rt::Ray> probe_rays() {
  std::vector<rt::Ray> rays;
  for (const rt::Point3 o : {rt::Point3{3, 2, 4}, rt::Point3{-2, -1, 3}, rt::Point3{1, 4, -3}}) {
    for (const rt::Point3 at : {rt::Point3{0.3, 0.3, 0.3}, rt::Point3{0.75, 0.6, 0.1},
                                rt::Point3{0, 0, 1}, rt::Point3{1.6, 0, 0}}) {
      rays.push_back({o, at - o});
    }
  }
  return rays;
}

}  // namespace

TEST(Models, SameTrianglesSameTraceInEveryFormat) {
  const rt::Scene reference = scene_of(obj(), rt::FileFormat::Obj);
  const struct {
    const char* name;
    std::string bytes;
    rt::FileFormat format;
  } forms[] = {
      {"STL ASCII", model_bytes::ascii_stl("", tris()), rt::FileFormat::Stl},
      {"STL binary", model_bytes::binary_stl("solid header", tris()), rt::FileFormat::Stl},
      {"PLY ascii", ply("ascii"), rt::FileFormat::Ply},
      {"PLY little", ply("binary_little_endian"), rt::FileFormat::Ply},
      {"PLY big", ply("binary_big_endian"), rt::FileFormat::Ply},
  };
  const rt::TraceOptions options{rt::Point3{4, 6, 5}};
  for (const auto& form : forms) {
    const rt::Scene scene = scene_of(form.bytes, form.format);
    for (const rt::Ray& ray : probe_rays()) {
      TEST_CONTEXT(form.name << ", ray toward " << ray.direction.x);
      CHECK_EQ(rt::trace_json(scene, ray, options), rt::trace_json(reference, ray, options));
    }
    CHECK_EQ(scene.camera.eye.x, reference.camera.eye.x);
  }
}

// The framing keeps the bounding sphere inside the vertical field of view.
TEST(Models, FramingHoldsTheBoundingSphere) {
  for (const rt::UpAxis up : {rt::UpAxis::Y, rt::UpAxis::Z}) {
    rt::ModelOptions options;
    options.up = up;
    auto mesh = rt::parse_mesh(obj(), rt::FileFormat::Obj, "m");
    const rt::Scene scene = rt::model_scene(std::get<rt::MeshData>(mesh), "m", options);
    const rt::CameraSpec& c = scene.camera;
    CHECK(c.up == (up == rt::UpAxis::Z ? rt::Vec3{0, 0, 1} : rt::Vec3{0, 1, 0}));
    const double distance = rt::length(c.eye - c.at);
    for (const auto& p : kP) {
      const double r = rt::length(rt::Point3{p[0], p[1], p[2]} - c.at);
      CHECK(r / distance < std::sin(0.5 * c.fov_degrees * 3.14159265358979 / 180));
    }
    CHECK(c.eye.y > c.at.y || up == rt::UpAxis::Z);  // seen from above
    CHECK(c.eye.z > c.at.z);
  }
}

TEST(Models, UnknownContentNamesTheFormats) {
  const fs::path file = fs::temp_directory_path() / "rayterm-model-test.dat";
  std::ofstream(file) << "hello there\n";
  auto result = rt::load_scene_or_model(file.string(), {}, nullptr);
  REQUIRE(std::holds_alternative<rt::ParseError>(result));
  CHECK_EQ(std::get<rt::ParseError>(result).message,
           std::string("cannot tell what kind of file this is: rayterm opens a .scene, .obj, "
                       ".stl, .ply or .nff file"));
  fs::remove(file);
}

// A framed model on the ground plane, as `rayterm render scenes/models/torus.obj --ground`.
TEST(Models, FramedTorusGolden) {
  rt::ModelOptions options;
  options.ground = true;
  auto loaded = rt::load_scene_or_model(std::string(RAYTERM_SCENES_DIR) + "/models/torus.obj",
                                        options, nullptr);
  REQUIRE(std::holds_alternative<rt::Scene>(loaded));
  rt::FrameRequest request;
  request.render.columns = 80;
  request.render.rows = 24;
  const std::string frame = rt::render_frame(std::get<rt::Scene>(loaded), request);
  CHECK_GOLDEN(fs::path(RAYTERM_GOLDEN_DIR) / "model-torus-ground.txt", frame);
}

// tests/scene/data/: the hand-written models of the OBJ and NFF tests.
std::string test_data(const char* name) {
  return (fs::path(RAYTERM_SCENES_DIR) / ".." / "tests" / "scene" / "data" / name).string();
}

namespace {

// A ray down onto the triangle with red, green and blue corners at (0,0), (3,0), (0,3): at
// (1, 1) the barycentric weights are 1/3 each, at (2, 0.5) they are 1/2, 2/3 and 1/6.
void check_vertex_colours(const char* scene) {
  auto loaded = rt::load_scene_or_model(test_data(scene), {}, nullptr);
  REQUIRE(std::holds_alternative<rt::Scene>(loaded));
  const rt::Scene& s = std::get<rt::Scene>(loaded);
  struct Case {
    rt::Point3 at;
    rt::Color expected;
  };
  const Case cases[] = {{{1, 1, 5}, {1.0 / 3, 1.0 / 3, 1.0 / 3}},
                        {{2, 0.5, 5}, {1.0 / 6, 2.0 / 3, 1.0 / 6}},
                        {{0, 0, 5}, {1, 0, 0}}};
  for (const Case& c : cases) {
    const auto hit = s.intersect({c.at, {0, 0, -1}}, rt::Interval::positive());
    REQUIRE(hit && hit->color);
    for (int i = 0; i < 3; ++i) CHECK_NEAR((*hit->color)[i], c.expected[i], 1e-12);
  }
  // trace reports it.
  const std::string side = rt::trace_json(s, {{2, 0.5, 5}, {0, 0, -1}}, {});
  CHECK(side.find("\"color\": [0.1666666666666666") != std::string::npos);
}

}  // namespace

// The same triangle from OBJ (`v x y z r g b`) and from PLY (uchar red green blue).
TEST(Models, VertexColoursInterpolatedAtTheHit) {
  for (const char* scene : {"colors.scene", "colors-ply.scene"}) {
    TEST_CONTEXT(scene);
    check_vertex_colours(scene);
  }
}

// An NFF file on a mesh line: its spheres and polygon as a group, moved by the line, with
// the file's materials; its view, light and background ignored with one warning.
TEST(Models, NffOnAMeshLineIsAGroup) {
  std::vector<rt::ParseError> warnings;
  auto loaded = rt::load_scene_or_model(test_data("nff.scene"), {}, &warnings);
  REQUIRE(std::holds_alternative<rt::Scene>(loaded));
  const rt::Scene& s = std::get<rt::Scene>(loaded);
  // The sphere at (2, 0, 0) is at (2, 1, 0): hit at z = 1 from z = 5.
  const std::string right = rt::trace_json(s, {{2, 1, 5}, {0, 0, -1}}, {});
  CHECK(right.find("\"t\": 4, \"object\": \"pair/sphere2\"") != std::string::npos);
  const std::string back = rt::trace_json(s, {{0, 1, 5}, {0, 0, -1}}, {});
  CHECK(back.find("\"t\": 8, \"object\": \"pair/polygons\"") != std::string::npos);
  REQUIRE(warnings.size() == 1);
  CHECK_EQ(warnings[0].to_string(),
           test_data("two.nff") +
               ":2:1: error: an NFF file on a mesh line brings only its shapes: its view, "
               "lights and background are ignored");
  REQUIRE(s.find("pair/sphere1") >= 0);
  const rt::SceneNode& red = s.nodes[static_cast<std::size_t>(s.find("pair/sphere1"))];
  CHECK(s.materials[static_cast<std::size_t>(red.material)].color == (rt::Color{1, 0, 0}));
}

// Every text format: a UTF-8 byte-order mark is skipped, UTF-16 and UTF-32 ones are named.
TEST(Models, ByteOrderMarks) {
  CHECK(std::holds_alternative<rt::Scene>(
      rt::load_scene_or_model(test_data("bom8.scene"), {}, nullptr)));
  CHECK(std::holds_alternative<rt::Scene>(
      rt::load_scene_or_model(test_data("bom8.obj"), {}, nullptr)));
  const std::pair<const char*, const char*> refused[] = {
      {"bom16le.obj", "UTF-16 (little-endian)"},
      {"bom16be.scene", "UTF-16 (big-endian)"},
      {"bom32le.nff", "UTF-32 (little-endian)"},
      {"bom32be.stl", "UTF-32 (big-endian)"},
  };
  for (const auto& [file, encoding] : refused) {
    auto loaded = rt::load_scene_or_model(test_data(file), {}, nullptr);
    REQUIRE(std::holds_alternative<rt::ParseError>(loaded));
    CHECK_EQ(std::get<rt::ParseError>(loaded).to_string(),
             test_data(file) + ":1:1: error: the file is in " + encoding +
                 " (by its byte-order mark): rayterm reads UTF-8 text; convert it, e.g. with "
                 "iconv -t UTF-8");
  }
}

// `rayterm render scenes/models/cube.obj --color truecolor`: its faces in cube.mtl's colours.
TEST(Models, CubeWithItsMaterialsGolden) {
  std::vector<rt::ParseError> warnings;
  auto loaded = rt::load_scene_or_model(std::string(RAYTERM_SCENES_DIR) + "/models/cube.obj", {},
                                        &warnings);
  REQUIRE(std::holds_alternative<rt::Scene>(loaded));
  CHECK(warnings.empty());
  rt::FrameRequest request;
  request.render.columns = 60;
  request.render.rows = 20;
  request.color = rt::ColorMode::Truecolor;
  const std::string frame = rt::render_frame(std::get<rt::Scene>(loaded), request);
  CHECK_GOLDEN(fs::path(RAYTERM_GOLDEN_DIR) / "model-cube-mtl.txt", rt::show_escapes(frame));
}
