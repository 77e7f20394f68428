#include "experiment/scenario.hpp"

namespace sftc::sil {
namespace {
constexpr const char* kNames[] = {"nominal",  "uncertain", "fault-fr",           "fault-fl",
                                  "fault-rr", "fault-rl",  "synchronous-faults", nullptr};
}

const char* const* builtin_scenario_names() {
  return kNames;
}

std::optional<Scenario> builtin_scenario(const std::string& name) {
  Scenario s;
  s.name = name;
  if (name == "nominal") return s;
  if (name == "uncertain") {
    s.uncertain = true;
    return s;
  }
  for (std::size_t i = 0; i < kCorners; ++i) {
    if (name == std::string("fault-") + kCornerNames[i]) {
      // Figs 12-14: one actuator receives zero input for the whole run, on an uncertain model.
      s.faults = plant::FaultSchedule::dead_corner(i);
      s.uncertain = true;
      return s;
    }
  }
  if (name == "synchronous-faults") {
    s.faults = plant::FaultSchedule::synchronous();
    s.uncertain = true;
    return s;
  }
  return std::nullopt;
}

}  // namespace sftc::sil
