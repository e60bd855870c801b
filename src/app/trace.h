// `rayterm trace`: one ray in, one JSON object out, every number with 17 significant digits.
//     {"hit": true, "t": …, "object": "snowman/nose", "point": [x, y, z], "normal": [x, y, z]}
// The normal is the outward geometric normal; t is for P(t) = O + t·V with V as given. A mesh
// with vertex colours adds "color": [r, g, b], the colour interpolated at the point. A tiny or
// huge V (largest component outside [2^-32, 2^33)) is traced as V scaled by a power of two to
// near unit length, so it hits what its unit vector hits; t is still for V as given.
#pragma once

#include <cstddef>
#include <functional>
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
// The same, each ray handed to `each` as it is read and none stored; the first error stops
// the reading and comes back, and so does `each` returning false (then nullopt).
std::optional<ParseError> for_each_ray(LineBlocks& blocks, const std::string& file,
                                       const std::function<bool(const Ray&)>& each);

// How much traced output `trace_rays` gathers before it hands it on.
inline constexpr std::size_t kTraceOutputBytes = std::size_t{64} << 10;  // 64 KiB

// `trace --rays FILE` over the file being read, in bounded memory: every line is checked
// first, storing nothing and writing nothing, so that a bad file gives its error alone; then
// the file is read again (a pipe's bytes kept by SourceStream::tee, memory then a temporary
// file) and each ray traced as it is read, one JSON line each, handed to `write` in pieces of
// about kTraceOutputBytes. `write` returns false to stop (it could not write). The error of
// the check or of the reading comes back; nullopt otherwise.
std::optional<ParseError> trace_rays(const Scene& scene, SourceStream& in,
                                     const std::string& file, const TraceOptions& options,
                                     const std::function<bool(std::string_view)>& write);

// "%.17g" of a double (JSON has no inf or nan; those are written as null).
std::string json_number(double x);
// [x, y, z] of json_number, and a string quoted and escaped for JSON.
std::string json_vec(const Vec3& v);
std::string json_string(const std::string& s);

}  // namespace rt
