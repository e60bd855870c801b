// `rayterm trace`: one ray in, one JSON object out, every number with 17 significant digits.
//     {"hit": true, "t": …, "object": "snowman/nose", "point": [x, y, z], "normal": [x, y, z]}
// The normal is the outward geometric normal; t is for P(t) = O + t·V with V as given. A mesh
// with vertex colours adds "color": [r, g, b], the colour interpolated at the point. A tiny or
// huge V (largest component outside [2^-32, 2^33)) is traced as V scaled by a power of two to
// near unit length, so it hits what its unit vector hits; t is still for V as given.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "math/ray.h"
#include "scene/line_blocks.h"
#include "scene/scene.h"
#include "scene/source_location.h"

namespace rt {

struct TraceOptions {
  // With a light position, the shadow ray from the hit toward it is cast with the
  // renderer's own offset rule and reported as "shadow": {"origin": …, "blocked": …,
  // "by": …, "t": …}; a light behind the surface casts none: "shadow": {"behind": true}.
  std::optional<Point3> light;
};

std::string trace_json(const Scene& scene, const Ray& ray, const TraceOptions& options);

// `trace --rays FILE`: one ray per line, OX OY OZ DX DY DZ; blank lines and `#` comments
// skipped (the tokenizer of the .scene format). Errors: FILE:LINE:COL of the bad word.
std::variant<std::vector<Ray>, ParseError> parse_rays(std::string_view text,
                                                      const std::string& file);
// The same for a file being read (LineBlocks over a SourceStream), a line at a time; an
// error of the reading comes back as it is.
std::variant<std::vector<Ray>, ParseError> parse_rays(LineBlocks& blocks, const std::string& file);

// "%.17g" of a double (JSON has no inf or nan; those are written as null).
std::string json_number(double x);
// [x, y, z] of json_number, and a string quoted and escaped for JSON.
std::string json_vec(const Vec3& v);
std::string json_string(const std::string& s);

}  // namespace rt
