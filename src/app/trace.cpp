#include "app/trace.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "app/checked_file.h"
#include "render/phong.h"
#include "render/renderer.h"
#include "scene/token_lines.h"
#include "scene/tokenizer.h"
#include "scene/quote.h"

namespace rt {

std::string json_number(double x) {
  if (!std::isfinite(x)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::string json_vec(const Vec3& v) {
  return "[" + json_number(v.x) + ", " + json_number(v.y) + ", " + json_number(v.z) + "]";
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::variant<std::vector<Ray>, ParseError> parse_rays(std::string_view text,
                                                      const std::string& file) {
  LineBlocks blocks(text);
  return parse_rays(blocks, file);
}

std::variant<std::vector<Ray>, ParseError> parse_rays(LineBlocks& blocks, const std::string& file) {
  std::vector<Ray> rays;
  if (auto e = for_each_ray(blocks, file, [&](const Ray& ray) {
        rays.push_back(ray);
        return true;
      }))
    return *e;
  return rays;
}

std::optional<ParseError> for_each_ray(LineBlocks& blocks, const std::string& file,
                                       const std::function<bool(const Ray&)>& each) {
  // One line at a time, each done with before the next is read.
  TokenLines lines(blocks);
  for (const TokenLine* next = lines.take(); next; lines.release(), next = lines.take()) {
    const TokenLine& line = *next;
    const auto error = [&](const Token& at, const std::string& message) {
      return ParseError{{file, line.number, at.column}, message};
    };
    if (line.tokens.size() != 6) {
      return error(line.tokens.front(), "a ray takes 6 numbers (OX OY OZ DX DY DZ), got " +
                                            std::to_string(line.tokens.size()));
    }
    double v[6];
    for (int k = 0; k < 6; ++k) {
      const Token& token = line.tokens[static_cast<size_t>(k)];
      const ParsedNumber n = parse_number(token.text);
      if (n.status == NumberStatus::NotANumber)
        return error(token, quoted_word(token.text) + " is not a number");
      if (n.status == NumberStatus::NotFinite)
        return error(token, quoted_word(token.text) + " is not a finite number");
      v[k] = n.value;
    }
    if (v[3] == 0.0 && v[4] == 0.0 && v[5] == 0.0)
      return error(line.tokens[3], "the ray's direction is zero");
    if (!each({{v[0], v[1], v[2]}, {v[3], v[4], v[5]}})) return std::nullopt;
  }
  return lines.error();
}

std::optional<ParseError> trace_rays(const Scene& scene, SourceStream& in,
                                     const std::string& file, const TraceOptions& options,
                                     const std::function<bool(std::string_view)>& write) {
  // First the check: the same parser, so the same first error, and no ray kept.
  const auto check = [&](LineBlocks& blocks) {
    return for_each_ray(blocks, file, [](const Ray&) { return true; });
  };
  if (std::optional<ParseError> e = check_then_rewind(in, file, check)) return e;
  // Then the tracing, as the file is read again: the lines handed on a piece at a time.
  std::string out;
  PieceWriter pieces(out, kTraceOutputBytes, write);
  LineBlocks blocks(in);
  auto e = for_each_ray(blocks, file, [&](const Ray& ray) {
    out += trace_json(scene, ray, options);
    out += '\n';
    return pieces.step();
  });
  if (e) return e;
  pieces.flush();
  return std::nullopt;
}

namespace {

// The ray as traced, V' = 2^-e V, and its exponent e: t for V is t' for V' times 2^-e, since
// O + t' V' = O + (t' 2^-e) V.
struct ScaledRay {
  Ray ray;
  int exponent = 0;
};

// A direction whose largest component lies outside [2^-32, 2^33) is traced as its multiple
// by the power of two that brings that component into [1, 2): the shapes' arithmetic (V·V,
// 1/(V·V), ...) overflows for directions below about 1e-154 and above about 1e154, and a
// power of two scales exactly. Every other direction is traced as given, so its t is too.
ScaledRay near_unit(const Ray& ray) {
  const Vec3& d = ray.direction;
  const double largest = std::max({std::fabs(d.x), std::fabs(d.y), std::fabs(d.z)});
  // A zero or non-finite direction is refused when read; largest is in [2^e, 2^(e+1)).
  if (!(largest > 0.0) || !std::isfinite(largest)) return {ray, 0};
  const int e = std::ilogb(largest);
  if (e >= -32 && e <= 32) return {ray, 0};
  const Vec3 scaled{std::ldexp(d.x, -e), std::ldexp(d.y, -e), std::ldexp(d.z, -e)};
  return {{ray.origin, scaled}, e};
}

}  // namespace

std::string trace_json(const Scene& scene, const Ray& given, const TraceOptions& options) {
  const Interval t_range{std::nextafter(kPrimaryTMin, 1.0),
                         std::numeric_limits<double>::infinity()};
  const ScaledRay scaled = near_unit(given);
  const Ray& ray = scaled.ray;
  const std::optional<SceneHit> hit = scene.intersect(ray, t_range);
  if (!hit) return "{\"hit\": false}";
  // t in units of the direction given (null when that overflows: the JSON has no inf).
  const double t = std::ldexp(hit->hit.t, -scaled.exponent);
  std::string out = "{\"hit\": true, \"t\": " + json_number(t) +
                    ", \"object\": " + json_string(scene.hit_name(*hit)) +
                    ", \"point\": " + json_vec(hit->hit.point) +
                    ", \"normal\": " + json_vec(hit->hit.normal);
  // A surface with colours of its own (a mesh's vertex colours): the colour at the point.
  if (hit->color) out += ", \"color\": " + json_vec(*hit->color);
  if (options.light) {
    // As the renderer does: with the light behind the surface (seen from the ray's side)
    // no shadow ray is cast.
    const Vec3 facing = dot(hit->hit.normal, ray.direction) > 0.0 ? -hit->hit.normal
                                                                   : hit->hit.normal;
    if (dot(facing, *options.light - hit->hit.point) <= 0.0)
      return out + ", \"shadow\": {\"behind\": true}}";
    const ShadowRay shadow = make_shadow_ray(ray, *hit, *options.light, false);
    const std::optional<SceneHit> blocker = scene.intersect(shadow.ray, shadow.range);
    out += ", \"shadow\": {\"origin\": " + json_vec(shadow.ray.origin) +
           ", \"blocked\": " + (blocker ? "true" : "false");
    if (blocker) {
      out += ", \"by\": " + json_string(scene.hit_name(*blocker)) +
             ", \"t\": " + json_number(blocker->hit.t);
    }
    out += "}";
  }
  return out + "}";
}

}  // namespace rt
