// The manual page, rayterm(1), written from the tables the program itself runs on: the
// options of --help (app/cli.h), the viewer's controls (app/key_bindings.h), the scene
// keywords (scene/keywords.h), the subcommands (docs/commands.h) and the benchmarks. So the
// page cannot drift from --help: both come from one table. Pure: values in, roff out.
#pragma once

#include <string>

namespace rt {

struct ManualInfo {
  std::string version;  // "0.1.0"
  std::string date;     // "2026-12-17", the page's date
};

std::string manual_page(const ManualInfo& info);

}  // namespace rt
