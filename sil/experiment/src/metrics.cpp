#include "experiment/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sftc::sil {
namespace {

/// The value of each metric axis in a row, in metric_axes() order: z, θ, φ, z̈, θ̈, φ̈.
std::array<double, 6> axis_values(const TraceRow& r) {
  return {r.x[16], r.x[18], r.x[20], r.body_accel[0], r.body_accel[1], r.body_accel[2]};
}

}  // namespace

const std::array<MetricAxis, 6>& metric_axes() {
  static const std::array<MetricAxis, 6> axes{{{"heave", "m", &Metrics::heave},
                                               {"pitch", "rad", &Metrics::pitch},
                                               {"roll", "rad", &Metrics::roll},
                                               {"acc_heave", "m/s^2", &Metrics::acc_heave},
                                               {"acc_pitch", "rad/s^2", &Metrics::acc_pitch},
                                               {"acc_roll", "rad/s^2", &Metrics::acc_roll}}};
  return axes;
}

void MetricsAccumulator::add(const TraceRow& row) {
  const auto v = axis_values(row);
  const auto& axes = metric_axes();
  for (std::size_t i = 0; i < v.size(); ++i) {
    sum_sq_[i] += v[i] * v[i];
    AxisMetric& m = peaks_.*axes[i].member;
    m.peak = std::max(m.peak, std::abs(v[i]));
  }
  ++rows_;
}

Metrics MetricsAccumulator::result() const {
  Metrics m = peaks_;
  for (std::size_t i = 0; i < sum_sq_.size(); ++i) {
    (m.*metric_axes()[i].member).rms =
        rows_ == 0 ? 0.0 : std::sqrt(sum_sq_[i] / static_cast<double>(rows_));
  }
  return m;
}

RecoveryAccumulator::RecoveryAccumulator(const Metrics& passive, double band_fraction) {
  axes_[0].band = band_fraction * passive.heave.peak;
  axes_[1].band = band_fraction * passive.pitch.peak;
  axes_[2].band = band_fraction * passive.roll.peak;
}

void RecoveryAccumulator::add(const TraceRow& run, const TraceRow& nominal) {
  if (rows_ == 0) first_t_s_ = run.t_s;
  const auto y = axis_values(run), y_nominal = axis_values(nominal);
  for (std::size_t i = 0; i < axes_.size(); ++i) {
    Axis& a = axes_[i];
    if (a.outside_last) a.back_in_s = run.t_s;
    a.outside_last = std::abs(y[i] - y_nominal[i]) > a.band;
  }
  ++rows_;
}

Recovery RecoveryAccumulator::result() const {
  // The earliest time after which the run stays in the band: the row after the last one outside,
  // the first row if none was, none if the last row is outside (or there are no rows).
  const auto axis = [&](const Axis& a) -> std::optional<double> {
    if (rows_ == 0 || a.outside_last) return std::nullopt;
    return a.back_in_s ? a.back_in_s : std::optional<double>(first_t_s_);
  };
  return {axis(axes_[0]), axis(axes_[1]), axis(axes_[2])};
}

Metrics compute_metrics(const Trace& trace) {
  MetricsAccumulator m;
  for (const TraceRow& r : trace) m.add(r);
  return m.result();
}

Recovery recovery_times(const Trace& run, const Trace& nominal, const Metrics& passive,
                        double band_fraction) {
  if (run.size() != nominal.size()) {
    throw std::invalid_argument("recovery: run and nominal traces differ in length");
  }
  RecoveryAccumulator r(passive, band_fraction);
  for (std::size_t k = 0; k < run.size(); ++k) r.add(run[k], nominal[k]);
  return r.result();
}

}  // namespace sftc::sil
