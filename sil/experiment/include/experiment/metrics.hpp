#pragma once
// The one definition of the scenario metrics (README "Metrics").
#include <array>
#include <optional>

#include "experiment/trace.hpp"

namespace sftc::sil {

struct AxisMetric {
  double rms = 0;   ///< root mean square over every trace row
  double peak = 0;  ///< max |value| over every trace row
};

struct Metrics {
  AxisMetric heave, pitch, roll;              ///< z [m], θ [rad], φ [rad]
  AxisMetric acc_heave, acc_pitch, acc_roll;  ///< z̈ [m/s²], θ̈, φ̈ [rad/s²]
};

/// Earliest time after which |y − y_nominal| stays within 10 % of the passive peak |y| to the end;
/// empty if the last sample is still outside. Per axis heave, pitch, roll.
struct Recovery {
  std::optional<double> heave, pitch, roll;
};

/// The six axes in metrics.json order, with their JSON names and units.
struct MetricAxis {
  const char* name;  ///< "heave", "pitch", "roll", "acc_heave", "acc_pitch", "acc_roll"
  const char* unit;
  AxisMetric Metrics::*member;
};
const std::array<MetricAxis, 6>& metric_axes();

Metrics compute_metrics(const Trace& trace);
Recovery recovery_times(const Trace& run, const Trace& nominal, const Metrics& passive,
                        double band_fraction = 0.10);

}  // namespace sftc::sil
