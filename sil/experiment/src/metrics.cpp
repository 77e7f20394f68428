#include "experiment/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sftc::sil {
namespace {

template <typename Get>
AxisMetric axis(const Trace& trace, Get get) {
  AxisMetric m;
  double sum_sq = 0;
  for (const TraceRow& r : trace) {
    const double v = get(r);
    sum_sq += v * v;
    m.peak = std::max(m.peak, std::abs(v));
  }
  m.rms = trace.empty() ? 0.0 : std::sqrt(sum_sq / static_cast<double>(trace.size()));
  return m;
}

template <typename Get>
std::optional<double> recovery(const Trace& run, const Trace& nominal, double band, Get get) {
  if (run.size() != nominal.size()) {
    throw std::invalid_argument("recovery: run and nominal traces differ in length");
  }
  for (std::size_t k = run.size(); k-- > 0;) {
    if (std::abs(get(run[k]) - get(nominal[k])) > band) {
      if (k + 1 == run.size()) return std::nullopt;
      return run[k + 1].t_s;
    }
  }
  return run.empty() ? std::nullopt : std::optional<double>(run.front().t_s);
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

Metrics compute_metrics(const Trace& trace) {
  Metrics m;
  m.heave = axis(trace, [](const TraceRow& r) { return r.x[16]; });
  m.pitch = axis(trace, [](const TraceRow& r) { return r.x[18]; });
  m.roll = axis(trace, [](const TraceRow& r) { return r.x[20]; });
  m.acc_heave = axis(trace, [](const TraceRow& r) { return r.body_accel[0]; });
  m.acc_pitch = axis(trace, [](const TraceRow& r) { return r.body_accel[1]; });
  m.acc_roll = axis(trace, [](const TraceRow& r) { return r.body_accel[2]; });
  return m;
}

Recovery recovery_times(const Trace& run, const Trace& nominal, const Metrics& passive,
                        double band_fraction) {
  Recovery r;
  r.heave = recovery(run, nominal, band_fraction * passive.heave.peak,
                     [](const TraceRow& row) { return row.x[16]; });
  r.pitch = recovery(run, nominal, band_fraction * passive.pitch.peak,
                     [](const TraceRow& row) { return row.x[18]; });
  r.roll = recovery(run, nominal, band_fraction * passive.roll.peak,
                    [](const TraceRow& row) { return row.x[20]; });
  return r;
}

}  // namespace sftc::sil
