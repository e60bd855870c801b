#include "app/explain.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "app/trace.h"
#include "geometry/bvh.h"
#include "render/renderer.h"
#include "terminal/glyph_ramp.h"
#include "terminal/rgb8.h"

namespace rt {

namespace {

// The first stratum's centre of the renderer's spp pattern: an nx x ny grid, nx the largest
// divisor of n with nx <= sqrt(n) (render/renderer.h, "Sampling").
void first_stratum(int n, double& ox, double& oy) {
  n = n < 1 ? 1 : n;
  int nx = 1;
  for (int d = 1; d * d <= n; ++d) {
    if (n % d == 0) nx = d;
  }
  ox = 0.5 / nx;
  oy = 0.5 / (n / nx);
}

// Step 2: every primitive in order, its box verdict, its working and the product's answer.
ObjectExplained explain_object(const Scene& scene, const Primitive& p, const Ray& ray,
                               Interval t_range) {
  ObjectExplained o;
  o.name = scene.path_name(p.node);
  o.kind = std::string(p.shape->kind_name());
  o.bounded = p.world_bounds.is_finite();
  o.box_hit = !o.bounded || p.world_bounds.hit(ray, t_range);
  o.transformed = !p.identity;
  if (!o.box_hit) return o;
  const Ray object = object_ray(p, ray);
  o.working = p.shape->working(object, t_range);
  BvhStats own;
  o.hit = p.shape->intersect_counted(object, t_range, &own);
  o.triangles_tested = own.primitives_tested;
  o.nodes_visited = own.nodes_visited;
  return o;
}

// Step 4: each light's terms, from the same function shade() sums, and the shadow's blocker.
std::vector<LightExplained> explain_lights(const Scene& scene, const Explanation& e) {
  std::vector<LightExplained> out;
  ShadeCounters counters;
  const ShadeOptions options{e.request.shadows};
  for (const Light& light : scene.lights) {
    LightExplained l;
    l.kind = light.kind;
    l.terms = light_terms(scene, e.ray, *e.hit, e.frame, light, options, counters);
    if (l.terms.blocked) {
      if (const auto b = scene.intersect(l.terms.shadow.ray, l.terms.shadow.range)) {
        l.blocker = scene.hit_name(*b);
        l.blocker_t = b->hit.t;
      }
    }
    out.push_back(l);
  }
  return out;
}

// Step 5: the glyph of the luminance and the colour the mode shows, as the glyph encoder
// chooses them (terminal/cell_encoder.cpp: the ramp, then the tabulated sRGB quantised).
CellColor explain_color(const Color& linear, ColorMode mode) {
  CellColor c;
  c.linear = linear;
  c.luminance = luminance(linear);
  c.lightness = srgb_encode(c.luminance);
  c.glyph = glyph_for_luminance(c.luminance);
  c.bin = static_cast<int>(kGlyphRamp.find(c.glyph));
  c.srgb = srgb_encode_tabulated(linear);
  c.shown = quantize(c.srgb, mode);
  c.term = term_color(c.shown, mode);
  if (mode == ColorMode::Ansi256 || mode == ColorMode::Ansi16) {
    const Rgb8 rounded = round_to_rgb8(c.srgb);
    const auto lin = [](Rgb8 q) {
      return Color{srgb_decode(q.r / 255.0), srgb_decode(q.g / 255.0), srgb_decode(q.b / 255.0)};
    };
    c.palette_distance =
        std::sqrt(oklab_distance_squared(to_oklab(lin(rounded)), to_oklab(lin(c.shown))));
  }
  return c;
}

}  // namespace

Explanation explain_cell(const Scene& scene, const ExplainRequest& request) {
  Explanation e;
  e.request = request;
  // Step 1: the camera and the window, as `trace --pixel` and the glyph renderer take them.
  const Camera camera(scene.camera);
  RenderSettings settings;
  settings.columns = request.columns;
  settings.rows = request.rows;
  settings.cell_aspect = request.cell_aspect;
  e.window = render_window(camera, settings);
  e.eye = camera.eye();
  e.u = camera.u();
  e.v = camera.v();
  e.w = camera.w();
  e.samples = request.spp < 1 ? 1 : request.spp;
  first_stratum(e.samples, e.ox, e.oy);
  e.window_point = Camera::window_point(e.window, request.col, request.row, e.ox, e.oy);
  e.ray = camera.ray_through(e.window, request.col, request.row, e.ox, e.oy);
  e.t_range = Interval{std::nextafter(kPrimaryTMin, 1.0), std::numeric_limits<double>::infinity()};
  // Step 2: every object; step 3: the scene's own nearest hit.
  for (const Primitive& p : scene.primitives())
    e.objects.push_back(explain_object(scene, p, e.ray, e.t_range));
  e.hit = scene.intersect(e.ray, e.t_range);
  if (!e.hit) {
    e.color = explain_color(scene.background, request.color);
    return e;
  }
  e.hit_name = scene.hit_name(*e.hit);
  e.frame = shade_frame(e.ray, *e.hit);
  e.lights = explain_lights(scene, e);
  // The colour is shade()'s own: the sum of the terms above, in the same order.
  ShadeCounters counters;
  e.color = explain_color(shade(scene, e.ray, *e.hit, ShadeOptions{request.shadows}, counters),
                          request.color);
  return e;
}

// The text: six significant digits for the working (--json has all 17), and the hit to the
// last digit, as `trace --pixel` prints it.
namespace {

std::string num(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

std::string full(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::string vec(const Vec3& v, std::string (*f)(double) = num) {
  return "(" + f(v.x) + ", " + f(v.y) + ", " + f(v.z) + ")";
}

std::string_view light_kind(LightKind k) {
  switch (k) {
    case LightKind::Ambient: return "ambient";
    case LightKind::Point: return "point";
    case LightKind::Directional: return "directional";
  }
  return "point";
}

// ESC written as the text \x1B, so the SGR reads in a terminal and in a diff.
std::string visible(const std::string& bytes) {
  std::string out;
  for (char c : bytes) out += c == '\x1b' ? std::string("\\x1B") : std::string(1, c);
  return out;
}

void text_camera(const Explanation& e, std::string& out) {
  const Window& w = e.window;
  out += "1. The camera and the window\n";
  out += "  O = eye = " + vec(e.eye) + "\n";
  out += "  w = (eye - at) / |eye - at| = " + vec(e.w) + "\n";
  out += "  u = (up x w) / |up x w|     = " + vec(e.u) + "\n";
  out += "  v = w x u                   = " + vec(e.v) + "\n";
  out += "  Wj = " + num(w.width) + ", Hj = " + num(w.height) + ", d = " + num(w.distance) +
         "  (" + std::to_string(w.columns) + "x" + std::to_string(w.rows) + " cells)\n";
  out += "  dx = Wj / W = " + num(w.dx) + ", dy = Hj / H = " + num(w.dy) + "\n";
  out += "  x_j = -Wj/2 + (col + " + num(e.ox) + ") dx = " + num(e.window_point.x) + "\n";
  out += "  y_j =  Hj/2 - (row + " + num(e.oy) + ") dy = " + num(e.window_point.y) + "\n";
  out += "  V (camera) = (x_j, y_j, -d) = " + vec(e.window_point) + "\n";
  out += "  V (world)  = x_j u + y_j v - d w = " + vec(e.ray.direction) + "\n";
  if (e.samples > 1 || e.request.adaptive) {
    out += "  (the cell's first sample of " + std::to_string(e.samples) + "; " +
           std::to_string(e.samples - 1) + " more were taken" +
           (e.request.adaptive ? ", up to " + std::to_string(e.request.adaptive_max) +
                                     " where neighbours differ"
                               : std::string()) +
           ")\n";
  }
}

void text_object(const ObjectExplained& o, size_t index, std::string& out) {
  out += "  [" + std::to_string(index + 1) + "] " + o.name + " (" + o.kind + "): ";
  if (!o.bounded) {
    out += "unbounded, no box: tested\n";
  } else if (!o.box_hit) {
    out += "the ray misses its box: skipped\n";
    return;
  } else {
    out += "the ray meets its box: tested\n";
  }
  if (o.transformed) out += "      (in its own frame: O and V by object_from_world)\n";
  // The equation, one clause (";  " apart) to a line.
  for (size_t at = 0; at != std::string::npos;) {
    const size_t next = o.working.equation.find(";  ", at);
    out += "      " + o.working.equation.substr(at, next - at) + "\n";
    at = next == std::string::npos ? next : next + 3;
  }
  // The terms, as many to a line as fit in 92 columns.
  std::string line;
  for (const WorkingTerm& t : o.working.terms) {
    const std::string item = t.name + " = " + num(t.value);
    if (!line.empty() && line.size() + item.size() + 2 > 86) {
      out += "      " + line + ",\n";
      line.clear();
    }
    line += (line.empty() ? "" : ", ") + item;
  }
  if (!line.empty()) out += "      " + line + "\n";
  if (!o.working.note.empty()) out += "      " + o.working.note + "\n";
  for (const WorkingRoot& r : o.working.roots) {
    out += "      " + r.name + " = " + num(r.t) + ": " +
           (r.accepted ? std::string("accepted") : "rejected, " + r.rejected_because) + "\n";
  }
  if (o.kind == "mesh") {
    out += "      the BVH tested " + std::to_string(o.triangles_tested) + " triangles (" +
           std::to_string(o.nodes_visited) + " nodes)" +
           (o.hit ? ", hit triangle " + std::to_string(o.hit->face) : std::string()) + "\n";
  }
  if (!o.hit) {
    out += "      the product: no hit\n";
    return;
  }
  out += "      the product: t = " + full(o.hit->t);
  for (const WorkingRoot& r : o.working.roots) {
    if (r.accepted && r.t != o.hit->t) out += " (stable form; minus " + r.name + ": " +
                                              num(o.hit->t - r.t) + ")";
  }
  out += "\n";
}

void text_light(const LightExplained& l, size_t index, std::string& out) {
  const LightTerms& t = l.terms;
  out += "  [" + std::to_string(index + 1) + "] " + std::string(light_kind(l.kind));
  if (l.kind == LightKind::Ambient) {
    out += ": ambient = k_a color c I = " + vec(t.ambient) + "\n";
    return;
  }
  out += ": L = " + vec(t.l) + ", N.L = " + num(t.n_dot_l) + "\n";
  if (t.behind) {
    out += "      N.L <= 0: the light is behind the surface, no shadow ray, no term\n";
    return;
  }
  if (t.shadow_cast) {
    out += "      shadow ray from " + vec(t.shadow.ray.origin) + " (P pushed off the surface)\n";
    out += t.blocked ? "        blocked by " + l.blocker.value_or("?") + " at t = " +
                           num(l.blocker_t) + ": no diffuse, no specular\n"
                     : std::string("        not blocked\n");
    if (t.blocked) return;
  } else {
    out += "      no shadow ray (--no-shadows)\n";
  }
  out += "      diffuse = k_d (N.L) color c I = " + vec(t.diffuse) + "\n";
  if (t.r == Vec3{}) {
    out += "      specular: k_s = 0, no term\n";
    return;
  }
  out += "      R = 2 (N.L) N - L = " + vec(t.r) + ", R.E = " + num(t.r_dot_e) + "\n";
  out += "      specular = k_s (R.E)^shininess c I = " + vec(t.specular) + "\n";
}

void text_color(const Explanation& e, std::string& out) {
  const CellColor& c = e.color;
  const int steps = static_cast<int>(kGlyphRamp.size());
  out += "5. The colour\n";
  out += "  linear RGB = " + vec(c.linear) +
         (e.hit ? " (the sum of the terms above)\n" : " (the background)\n");
  out += "  Y = 0.2126 R + 0.7152 G + 0.0722 B = " + num(c.luminance) + "\n";
  out += "  sRGB(Y) = " + num(c.lightness) + ": bin " + std::to_string(c.bin) + " of 0.." +
         std::to_string(steps - 1) + " [" + num(double(c.bin) / steps) + ", " +
         num(double(c.bin + 1) / steps) + ") of the ramp \"" + std::string(kGlyphRamp) +
         "\": glyph '" + std::string(1, c.glyph) + "'\n";
  const ColorMode mode = e.request.color;
  if (mode == ColorMode::Mono) {
    out += "  colour mode none: the glyph alone\n";
    return;
  }
  out += "  sRGB = " + vec(c.srgb) + " -> rgb(" + std::to_string(c.shown.r) + ", " +
         std::to_string(c.shown.g) + ", " + std::to_string(c.shown.b) + ")";
  if (mode != ColorMode::Truecolor) {
    out += ", palette entry " + std::to_string(c.term.index) + " at OKLab distance " +
           num(c.palette_distance);
  }
  out += "\n  SGR " + (c.glyph == ' ' ? std::string("none (a blank cell has no colour)")
                                      : visible(sgr(c.term, std::nullopt))) + "\n";
}

}  // namespace

std::string explain_text(const Explanation& e) {
  std::string out = "rayterm explain " + e.request.scene_label + ": cell (" +
                    std::to_string(e.request.col) + ", " + std::to_string(e.request.row) +
                    ") of " + std::to_string(e.request.columns) + "x" +
                    std::to_string(e.request.rows) + "\n\n";
  text_camera(e, out);
  out += "\n2. The objects, in order (t in (0, inf), boxes first)\n";
  for (size_t i = 0; i < e.objects.size(); ++i) text_object(e.objects[i], i, out);
  out += "\n3. The nearest hit\n";
  if (!e.hit) {
    out += "  none: the ray hits nothing, the cell shows the background\n\n";
    text_color(e, out);
    return out;
  }
  out += "  " + e.hit_name + " at t = " + full(e.hit->hit.t) + "\n";
  out += "  P = O + t V = " + vec(e.hit->hit.point, full) + "\n";
  out += "  N (outward) = " + vec(e.hit->hit.normal, full) + "\n";
  out += "\n4. The lights\n  N (facing the eye) = " + vec(e.frame.n) + ", E = " + vec(e.frame.e) +
         "\n";
  for (size_t i = 0; i < e.lights.size(); ++i) text_light(e.lights[i], i, out);
  out += "\n";
  text_color(e, out);
  return out;
}

// The JSON: the keys of README "Explain", every number by json_number (17 digits).
namespace {

std::string key(const char* name) { return std::string("\"") + name + "\": "; }

std::string json_working(const ObjectExplained& o) {
  std::string eq = "{" + key("text") + json_string(o.working.equation);
  for (const WorkingTerm& t : o.working.terms)
    eq += ", " + json_string(t.name) + ": " + json_number(t.value);
  eq += "}";
  std::string names, roots, accepted, why;
  for (const WorkingRoot& r : o.working.roots) {
    const char* sep = names.empty() ? "" : ", ";
    names += sep + json_string(r.name);
    roots += sep + json_number(r.t);
    accepted += sep + std::string(r.accepted ? "true" : "false");
    why += sep + (r.accepted ? std::string("null") : json_string(r.rejected_because));
  }
  return key("equation") + eq + ", " + key("note") +
         (o.working.note.empty() ? "null" : json_string(o.working.note)) + ", " +
         key("root_names") + "[" + names + "], " + key("roots") + "[" + roots + "], " +
         key("accepted") + "[" + accepted + "], " + key("rejected_because") + "[" + why + "]";
}

std::string json_object(const ObjectExplained& o) {
  std::string out = "{" + key("name") + json_string(o.name) + ", " + key("kind") +
                    json_string(o.kind) + ", " + key("bounded") + (o.bounded ? "true" : "false") +
                    ", " + key("box_hit") + (o.box_hit ? "true" : "false");
  if (o.box_hit) {
    out += ", " + json_working(o) + ", " + key("product_t") +
           (o.hit ? json_number(o.hit->t) : "null");
    if (o.kind == "mesh") {
      out += ", " + key("triangles_tested") + std::to_string(o.triangles_tested) + ", " +
             key("nodes_visited") + std::to_string(o.nodes_visited) + ", " + key("face") +
             (o.hit ? std::to_string(o.hit->face) : "null");
    }
  }
  return out + "}";
}

std::string json_light(const LightExplained& l) {
  const LightTerms& t = l.terms;
  const bool ambient = l.kind == LightKind::Ambient;
  std::string out = "{" + key("kind") + json_string(std::string(light_kind(l.kind))) + ", " +
                    key("L") + (ambient ? "null" : json_vec(t.l)) + ", " + key("n_dot_l") +
                    (ambient ? "null" : json_number(t.n_dot_l)) + ", " + key("R") +
                    (t.r == Vec3{} ? "null" : json_vec(t.r)) + ", " + key("r_dot_e") +
                    (t.r == Vec3{} ? "null" : json_number(t.r_dot_e)) + ", " + key("ambient") +
                    json_vec(t.ambient) + ", " + key("diffuse") + json_vec(t.diffuse) + ", " +
                    key("specular") + json_vec(t.specular) + ", " + key("shadow");
  if (ambient || (!t.behind && !t.shadow_cast)) return out + "null}";
  if (t.behind) return out + "{" + key("behind") + "true}}";
  out += "{" + key("origin") + json_vec(t.shadow.ray.origin) + ", " + key("blocked") +
         (t.blocked ? "true" : "false");
  if (l.blocker)
    out += ", " + key("by") + json_string(*l.blocker) + ", " + key("t") + json_number(l.blocker_t);
  return out + "}}";
}

std::string json_color(const Explanation& e) {
  const CellColor& c = e.color;
  std::string out = "{" + key("linear") + json_vec(c.linear) + ", " + key("luminance") +
                    json_number(c.luminance) + ", " + key("lightness") + json_number(c.lightness) +
                    ", " + key("bin") + std::to_string(c.bin) + ", " + key("srgb") +
                    json_vec(c.srgb) + ", " + key("mode") +
                    json_string(std::string(to_string(e.request.color)));
  if (e.request.color == ColorMode::Mono) return out + "}";
  out += ", " + key("rgb8") + "[" + std::to_string(c.shown.r) + ", " + std::to_string(c.shown.g) +
         ", " + std::to_string(c.shown.b) + "]";
  if (e.request.color != ColorMode::Truecolor) {
    out += ", " + key("palette_index") + std::to_string(c.term.index) + ", " +
           key("palette_distance") + json_number(c.palette_distance);
  }
  const std::string sgr_text = c.glyph == ' ' ? "" : visible(sgr(c.term, std::nullopt));
  return out + ", " + key("sgr") + json_string(sgr_text) + "}";
}

}  // namespace

std::string explain_json(const Explanation& e) {
  const Window& w = e.window;
  std::string out = "{" + key("cell") + "[" + std::to_string(e.request.col) + ", " +
                    std::to_string(e.request.row) + "], " + key("size") + "[" +
                    std::to_string(e.request.columns) + ", " + std::to_string(e.request.rows) +
                    "], " + key("samples") + std::to_string(e.samples) + ", ";
  out += key("camera") + "{" + key("eye") + json_vec(e.eye) + ", " + key("u") + json_vec(e.u) +
         ", " + key("v") + json_vec(e.v) + ", " + key("w") + json_vec(e.w) + "}, ";
  out += key("window") + "{" + key("Wj") + json_number(w.width) + ", " + key("Hj") +
         json_number(w.height) + ", " + key("d") + json_number(w.distance) + ", " + key("dx") +
         json_number(w.dx) + ", " + key("dy") + json_number(w.dy) + ", " + key("x") +
         json_number(e.window_point.x) + ", " + key("y") + json_number(e.window_point.y) + "}, ";
  out += key("ray") + "{" + key("origin") + json_vec(e.ray.origin) + ", " + key("direction") +
         json_vec(e.ray.direction) + ", " + key("camera_direction") + json_vec(e.window_point) +
         "}, " + key("objects") + "[";
  for (size_t i = 0; i < e.objects.size(); ++i) out += (i ? ", " : "") + json_object(e.objects[i]);
  out += "], " + key("hit");
  if (e.hit) {
    out += "{" + key("t") + json_number(e.hit->hit.t) + ", " + key("object") +
           json_string(e.hit_name) + ", " + key("point") + json_vec(e.hit->hit.point) + ", " +
           key("normal") + json_vec(e.hit->hit.normal) + "}";
  } else {
    out += "null";
  }
  out += ", " + key("lights") + "[";
  for (size_t i = 0; i < e.lights.size(); ++i) out += (i ? ", " : "") + json_light(e.lights[i]);
  return out + "], " + key("color") + json_color(e) + ", " + key("glyph") +
         json_string(std::string(1, e.color.glyph)) + "}";
}

}  // namespace rt
