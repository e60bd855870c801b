#include "app/display_choice.h"

#include <cmath>

namespace rt {

std::string_view source_name(SettingSource source) {
  switch (source) {
    case SettingSource::Option: return "option";
    case SettingSource::Environment: return "environment";
    case SettingSource::Terminal: return "terminal";
    case SettingSource::Default: return "default";
  }
  return "default";
}

std::optional<double> aspect_of_cell(CellPixels cell) {
  if (cell.width <= 0 || cell.height <= 0) return std::nullopt;
  const double aspect = static_cast<double>(cell.height) / static_cast<double>(cell.width);
  if (!(aspect >= kMinCellAspect && aspect <= kMaxCellAspect)) return std::nullopt;
  return aspect;
}

namespace {

// True when the environment rules colour out whatever the terminal says (detect.h's rules
// 1-3), so that NO_COLOR still wins over a truecolor reply.
bool colour_ruled_out(const Environment& e) {
  return !e.is_tty || (e.no_color && !e.no_color->empty()) || e.term == "dumb";
}

}  // namespace

DisplayChoice choose_display(const DisplayInputs& inputs) {
  DisplayChoice choice;
  // Step 1: the cell aspect.
  if (inputs.cell_aspect) {
    choice.cell_aspect = *inputs.cell_aspect;
    choice.aspect_source = SettingSource::Option;
  } else if (const std::optional<double> reported =
                 inputs.answers.cell ? aspect_of_cell(*inputs.answers.cell) : std::nullopt) {
    choice.cell_aspect = *reported;
    choice.aspect_source = SettingSource::Terminal;
  }
  // Step 2: the colour mode.
  if (inputs.color) {
    choice.color = *inputs.color;
    choice.color_source = SettingSource::Option;
    return choice;
  }
  choice.color = detect_color_mode(inputs.environment);
  if (choice.color != ColorMode::Truecolor && !colour_ruled_out(inputs.environment) &&
      inputs.answers.direct_colour) {
    choice.color = ColorMode::Truecolor;
    choice.color_source = SettingSource::Terminal;
  }
  return choice;
}

}  // namespace rt
