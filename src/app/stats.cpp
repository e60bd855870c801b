#include "app/stats.h"

#include <cstdio>

#include "scene/keywords.h"

namespace rt {

namespace {

void add_count(std::string& out, const char* name, std::uint64_t value) {
  out += "\"";
  out += name;
  out += "\": " + std::to_string(value) + ", ";
}

void add_number(std::string& out, const char* name, double value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "\"%s\": %.3f, ", name, value);
  out += buf;
}

}  // namespace

FrameTimes split_times(FrameTimes::Millis parse_and_build, std::chrono::nanoseconds build,
                       FrameTimes::Millis render_and_encode, std::chrono::nanoseconds render) {
  FrameTimes t;
  t.build = build;
  t.render = render;
  t.parse = parse_and_build > t.build ? parse_and_build - t.build : FrameTimes::Millis(0);
  t.encode = render_and_encode > t.render ? render_and_encode - t.render : FrameTimes::Millis(0);
  return t;
}

std::string stats_json(const RenderStats& stats, const FrameTimes& times, long long cells) {
  TraceCounters trace = stats.primary_trace;
  trace += stats.shading.shadow_trace;
  std::string out = "{";
  add_count(out, "rays.primary", stats.primary_rays);
  add_count(out, "rays.shadow", stats.shading.shadow_rays);
  out += "\"tests\": {";
  // One count per shape row of the keyword table, in the table's order.
  const auto kinds = shape_kinds();
  for (std::size_t k = 0; k < kinds.size(); ++k) {
    out += "\"" + std::string(kinds[k]) + "\": " + std::to_string(trace.tests[k]) + ", ";
  }
  out += "\"mesh/triangle\": " + std::to_string(trace.mesh_triangles) + "}, ";
  add_count(out, "bvh.nodes_visited", trace.nodes_visited);
  add_number(out, "samples.per_cell_mean",
             cells > 0 ? static_cast<double>(stats.primary_rays) / static_cast<double>(cells)
                       : 0.0);
  add_count(out, "samples.refined_points", stats.refined_points);
  add_count(out, "specular.terms", stats.shading.specular_terms);
  add_count(out, "skipped.box", trace.box_rejections);
  add_count(out, "skipped.shadow_backfacing", stats.shading.skipped_backfacing);
  add_count(out, "skipped.shadow_no_lights", stats.shading.skipped_no_lights);
  add_count(out, "skipped.specular_zero", stats.shading.skipped_specular);
  add_number(out, "ms.parse", times.parse.count());
  add_number(out, "ms.build", times.build.count());
  add_number(out, "ms.render", times.render.count());
  add_number(out, "ms.encode", times.encode.count());
  out += "\"threads\": " + std::to_string(stats.threads) + "}";
  return out;
}

}  // namespace rt
