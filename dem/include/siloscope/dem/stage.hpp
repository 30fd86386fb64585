// The stages of a run in the order the protocol runs them, and their names as run files record
// them (/observables/stage_names, /stages). Every program names a stage through this header.
#pragma once

#include <array>
#include <optional>
#include <string_view>

namespace siloscope::dem {

enum class Stage { pour, settle, motion, relax };

inline constexpr std::array<Stage, 4> kStages = {Stage::pour, Stage::settle, Stage::motion,
                                                 Stage::relax};

constexpr std::string_view to_string(Stage stage) {
  switch (stage) {
    case Stage::pour:
      return "pour";
    case Stage::settle:
      return "settle";
    case Stage::motion:
      return "motion";
    case Stage::relax:
      return "relax";
  }
  return "?";
}

// The stage a run file names `name`, or nothing for a name no stage has.
constexpr std::optional<Stage> parse_stage(std::string_view name) {
  for (Stage stage : kStages)
    if (to_string(stage) == name) return stage;
  return std::nullopt;
}

}  // namespace siloscope::dem
