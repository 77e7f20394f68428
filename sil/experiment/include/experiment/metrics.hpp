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

/// The metrics online: fed one trace row at a time, in constant memory. compute_metrics feeds
/// one, so the batch and the online metrics are the same code and the same doubles.
class MetricsAccumulator {
 public:
  void add(const TraceRow& row);
  Metrics result() const;
  std::size_t rows() const { return rows_; }

 private:
  std::array<double, 6> sum_sq_{};  ///< per axis, in metric_axes() order
  Metrics peaks_{};
  std::size_t rows_ = 0;
};

/// The recovery times online: fed the run's and the nominal run's rows pairwise, in order, in
/// constant memory (the band needs the passive peaks, so the passive run comes first).
/// recovery_times feeds one.
class RecoveryAccumulator {
 public:
  explicit RecoveryAccumulator(const Metrics& passive, double band_fraction = 0.10);
  void add(const TraceRow& run, const TraceRow& nominal);
  Recovery result() const;
  std::size_t rows() const { return rows_; }

 private:
  struct Axis {
    double band = 0;
    bool outside_last = false;        ///< the latest row was outside the band
    std::optional<double> back_in_s;  ///< t of the row after the latest one outside
  };
  std::array<Axis, 3> axes_{};  ///< heave, pitch, roll
  double first_t_s_ = 0;
  std::size_t rows_ = 0;
};

Metrics compute_metrics(const Trace& trace);
Recovery recovery_times(const Trace& run, const Trace& nominal, const Metrics& passive,
                        double band_fraction = 0.10);

}  // namespace sftc::sil
