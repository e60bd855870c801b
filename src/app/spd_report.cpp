#include "app/spd_report.h"

#include <cstdio>

namespace rt {

namespace {

std::string fixed(double x, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  return buf;
}

// Millions of rays (eye and shadow) per second of casting.
double mrays_per_second(const SpdReport& r) {
  const double rays = static_cast<double>(r.counts.eye_rays + r.counts.shadow_rays);
  return r.cast.count() > 0 ? rays / (r.cast.count() * 1e3) : 0.0;
}

}  // namespace

std::string spd_report_text(const SpdReport& r) {
  const SpdCounts& c = r.counts;
  const auto row = [](const char* name, const std::string& value) {
    std::string line = name;
    line.resize(22, ' ');
    return line + value + "\n";
  };
  return row("scene", r.scene) + row("primitives", std::to_string(r.primitives)) +
         row("eye rays", std::to_string(c.eye_rays)) +
         row("eye-ray hits", std::to_string(c.eye_ray_hits)) +
         row("coverage", fixed(100.0 * c.coverage(), 2) + "%") +
         row("shadow rays", std::to_string(c.shadow_rays)) +
         row("shadow rays blocked", std::to_string(c.shadow_rays_blocked)) +
         row("parse ms", fixed(r.parse.count(), 1)) + row("build ms", fixed(r.build.count(), 1)) +
         row("cast ms", fixed(r.cast.count(), 1)) + row("Mrays/s", fixed(mrays_per_second(r), 2));
}

std::string spd_report_json(const SpdReport& r) {
  const SpdCounts& c = r.counts;
  std::string scene;
  for (const char ch : r.scene) {
    if (ch == '"' || ch == '\\') scene += '\\';
    if (static_cast<unsigned char>(ch) >= 0x20) scene += ch;
  }
  return "{\"scene\": \"" + scene + "\", \"primitives\": " + std::to_string(r.primitives) +
         ", \"eye_rays\": " + std::to_string(c.eye_rays) +
         ", \"eye_ray_hits\": " + std::to_string(c.eye_ray_hits) +
         ", \"coverage\": " + fixed(c.coverage(), 6) +
         ", \"shadow_rays\": " + std::to_string(c.shadow_rays) +
         ", \"shadow_rays_blocked\": " + std::to_string(c.shadow_rays_blocked) +
         ", \"ms\": {\"parse\": " + fixed(r.parse.count(), 3) +
         ", \"build\": " + fixed(r.build.count(), 3) + ", \"cast\": " + fixed(r.cast.count(), 3) +
         "}}\n";
}

}  // namespace rt
