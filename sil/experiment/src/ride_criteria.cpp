#include "experiment/ride_criteria.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>

namespace sftc::sil {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kQ1 = 0.70710678118654752440;  // 1/√2: Butterworth band limits
constexpr double kF1_hz = 0.4, kF2_hz = 100.0, kF3_hz = 12.5, kF4_hz = 12.5, kQ4 = 0.63;
constexpr double kF5_hz = 2.37, kF6_hz = 3.35, kQ5 = 0.91, kQ6 = 0.91;

/// Analog (b2 s² + b1 s + b0)/(a2 s² + a1 s + a0).
struct AnalogSection {
  double b2, b1, b0, a2, a1, a0;
};

/// The four sections of Wk with every angular frequency passed through `omega` (identity for the
/// analog definition, the bilinear prewarp for the discrete one).
template <typename Omega>
std::array<AnalogSection, 4> wk_sections(Omega omega) {
  const double w1 = omega(kF1_hz), w2 = omega(kF2_hz), w3 = omega(kF3_hz), w4 = omega(kF4_hz);
  const double w5 = omega(kF5_hz), w6 = omega(kF6_hz);
  return {{
      {1.0, 0.0, 0.0, 1.0, w1 / kQ1, w1 * w1},                       // Hh high-pass
      {0.0, 0.0, w2 * w2, 1.0, w2 / kQ1, w2 * w2},                   // Hl low-pass
      {0.0, 1.0 / w3, 1.0, 1.0 / (w4 * w4), 1.0 / (kQ4 * w4), 1.0},  // Ht transition
      {1.0, w5 / kQ5, w5 * w5, 1.0, w6 / kQ6, w6 * w6},              // Hs upward step
  }};
}

std::complex<double> evaluate(const AnalogSection& s, std::complex<double> p) {
  return (s.b2 * p * p + s.b1 * p + s.b0) / (s.a2 * p * p + s.a1 * p + s.a0);
}

Biquad bilinear(const AnalogSection& s, double k) {
  const double k2 = k * k;
  const double a0 = s.a2 * k2 + s.a1 * k + s.a0;
  Biquad q;
  q.b0 = (s.b2 * k2 + s.b1 * k + s.b0) / a0;
  q.b1 = 2.0 * (s.b0 - s.b2 * k2) / a0;
  q.b2 = (s.b2 * k2 - s.b1 * k + s.b0) / a0;
  q.a1 = 2.0 * (s.a0 - s.a2 * k2) / a0;
  q.a2 = (s.a2 * k2 - s.a1 * k + s.a0) / a0;
  return q;
}

}  // namespace

WkFilter::WkFilter(double sample_period_s) : period_s_(sample_period_s) {
  if (!(sample_period_s > 0.0 && 1.0 / sample_period_s > 2.5 * kF2_hz)) {
    throw std::invalid_argument("Wk filter: the sample rate must exceed 250 Hz");
  }
  const double k = 2.0 / sample_period_s;
  const auto prewarp = [&](double f_hz) { return k * std::tan(kPi * f_hz * sample_period_s); };
  const auto analog = wk_sections(prewarp);
  for (std::size_t i = 0; i < sections_.size(); ++i) sections_[i] = bilinear(analog[i], k);
}

double WkFilter::step(double acceleration_mps2) {
  double y = acceleration_mps2;
  for (Biquad& s : sections_) y = s.step(y);
  return y;
}

double WkFilter::discrete_gain(double frequency_hz) const {
  const std::complex<double> zi = std::polar(1.0, -2.0 * kPi * frequency_hz * period_s_);
  std::complex<double> h{1.0, 0.0};
  for (const Biquad& s : sections_) {
    h *= (s.b0 + s.b1 * zi + s.b2 * zi * zi) / (1.0 + s.a1 * zi + s.a2 * zi * zi);
  }
  return std::abs(h);
}

double WkFilter::analog_gain(double frequency_hz) {
  const std::complex<double> p{0.0, 2.0 * kPi * frequency_hz};
  std::complex<double> h{1.0, 0.0};
  for (const AnalogSection& s : wk_sections([](double f_hz) { return 2.0 * kPi * f_hz; })) {
    h *= evaluate(s, p);
  }
  return std::abs(h);
}

RideSample ride_sample(const plant::Plant& plant) {
  RideSample s;
  s.body_accel = plant.body_acceleration();
  s.corners = plant.corner_signals();
  s.bump_stop_contacts = plant.bump_stop_contacts();
  s.supply_pressure_pa = plant.vehicle().supply_pressure_pa;
  return s;
}

RideSample ride_sample(const plant::Plant& plant, const TraceRow& now) {
  RideSample s;
  s.body_accel = Eigen::Vector3d(now.body_accel[0], now.body_accel[1], now.body_accel[2]);
  s.corners = plant.corner_signals(
      Eigen::Vector4d(now.road_m[0], now.road_m[1], now.road_m[2], now.road_m[3]));
  s.bump_stop_contacts = plant.bump_stop_contacts();
  s.supply_pressure_pa = plant.vehicle().supply_pressure_pa;
  return s;
}

RideCriteria::RideCriteria(const RideCriteriaOptions& options) : options_(options) {}

void RideCriteria::add(const RideSample& s, double dt_s) {
  if (dt_s_ == 0.0) {
    dt_s_ = dt_s;
    wk_cg_ = WkFilter(dt_s);
    wk_seat_ = WkFilter(dt_s);
  } else if (std::abs(dt_s - dt_s_) > 1e-9 * dt_s_) {
    throw std::invalid_argument("ride criteria: the sample period must stay constant");
  }
  const Eigen::Vector3d& a = s.body_accel;
  const double seat = a[0] + options_.seat_x_m * a[1] + options_.seat_y_m * a[2];
  const double cg_w = wk_cg_.step(a[0]);
  const double seat_w = wk_seat_.step(seat);
  sq_cg_ += cg_w * cg_w * dt_s;
  sq_seat_ += seat_w * seat_w * dt_s;
  quad_cg_ += cg_w * cg_w * cg_w * cg_w * dt_s;
  quad_seat_ += seat_w * seat_w * seat_w * seat_w * dt_s;
  const plant::CornerSignals& c = s.corners;
  double power_w = 0.0;
  for (std::size_t i = 0; i < 4; ++i) {
    const auto e = static_cast<Eigen::Index>(i);
    const double dtl = (c.tyre_force_n[e] - c.static_tyre_load_n[e]) / c.static_tyre_load_n[e];
    dtl_sq_[i] += dtl * dtl * dt_s;
    dtl_peak_[i] = std::max(dtl_peak_[i], std::abs(dtl));
    if (c.tyre_force_n[e] <= 0.0) unloaded_s_[i] += dt_s;
    travel_sq_[i] += c.deflection_m[e] * c.deflection_m[e] * dt_s;
    travel_peak_[i] = std::max(travel_peak_[i], std::abs(c.deflection_m[e]));
    const double bin = std::floor((c.deflection_m[e] + kTravelHistogramHalfRange_m) /
                                  (2.0 * kTravelHistogramHalfRange_m) * kTravelBins);
    const double last = static_cast<double>(kTravelBins - 1);
    if (std::isfinite(bin)) ++histogram_[static_cast<std::size_t>(std::clamp(bin, 0.0, last))];
    force_sq_[i] += c.actuator_force_n[e] * c.actuator_force_n[e] * dt_s;
    power_w += s.supply_pressure_pa * std::abs(c.valve_flow_m3ps[e]);
  }
  contacts_ = s.bump_stop_contacts;
  energy_j_ += power_w * dt_s;
  power_peak_w_ = std::max(power_peak_w_, power_w);
  time_s_ += dt_s;
}

RideResults RideCriteria::results() const {
  RideResults r;
  r.duration_s = time_s_;
  r.travel_histogram = histogram_;
  if (time_s_ <= 0.0) return r;
  const auto rms = [&](double sq) { return std::sqrt(sq / time_s_); };
  r.wk_rms_cg_mps2 = rms(sq_cg_);
  r.wk_rms_seat_mps2 = rms(sq_seat_);
  r.vdv_cg_m_s175 = std::pow(quad_cg_, 0.25);
  r.vdv_seat_m_s175 = std::pow(quad_seat_, 0.25);
  for (std::size_t i = 0; i < 4; ++i) {
    r.dtl_rms[i] = rms(dtl_sq_[i]);
    r.dtl_peak[i] = dtl_peak_[i];
    r.lift_off_fraction[i] = unloaded_s_[i] / time_s_;
    r.travel_rms_m[i] = rms(travel_sq_[i]);
    r.travel_peak_m[i] = travel_peak_[i];
    r.actuator_force_rms_n[i] = rms(force_sq_[i]);
  }
  r.bump_stop_contacts = contacts_;
  r.travel_histogram = histogram_;
  r.power_mean_w = energy_j_ / time_s_;
  r.power_peak_w = power_peak_w_;
  return r;
}

std::vector<std::pair<std::string, double>> flatten(const RideResults& r) {
  static constexpr std::array<const char*, 4> kCorner{"fr", "fl", "rr", "rl"};
  std::vector<std::pair<std::string, double>> out{{"duration_s", r.duration_s},
                                                  {"wk_rms_cg_mps2", r.wk_rms_cg_mps2},
                                                  {"wk_rms_seat_mps2", r.wk_rms_seat_mps2},
                                                  {"vdv_cg_m_s175", r.vdv_cg_m_s175},
                                                  {"vdv_seat_m_s175", r.vdv_seat_m_s175},
                                                  {"power_mean_w", r.power_mean_w},
                                                  {"power_peak_w", r.power_peak_w}};
  const auto per_corner = [&](const std::string& name, const PerCornerD& v) {
    for (std::size_t i = 0; i < 4; ++i) out.emplace_back(name + "_" + kCorner[i], v[i]);
  };
  per_corner("dtl_rms", r.dtl_rms);
  per_corner("dtl_peak", r.dtl_peak);
  per_corner("lift_off_fraction", r.lift_off_fraction);
  per_corner("travel_rms_m", r.travel_rms_m);
  per_corner("travel_peak_m", r.travel_peak_m);
  PerCornerD contacts{};
  for (std::size_t i = 0; i < 4; ++i) contacts[i] = static_cast<double>(r.bump_stop_contacts[i]);
  per_corner("bump_stop_contacts", contacts);
  per_corner("actuator_force_rms_n", r.actuator_force_rms_n);
  // The worst corner (the sum for contacts): the one-number columns of the reports.
  const auto worst = [](const PerCornerD& v) { return *std::max_element(v.begin(), v.end()); };
  double contacts_total = 0.0;
  for (double c : contacts) contacts_total += c;
  out.insert(out.end(), {{"dtl_rms_max", worst(r.dtl_rms)},
                         {"dtl_peak_max", worst(r.dtl_peak)},
                         {"lift_off_fraction_max", worst(r.lift_off_fraction)},
                         {"travel_rms_max_m", worst(r.travel_rms_m)},
                         {"travel_peak_max_m", worst(r.travel_peak_m)},
                         {"bump_stop_contacts_total", contacts_total},
                         {"actuator_force_rms_max_n", worst(r.actuator_force_rms_n)}});
  return out;
}

}  // namespace sftc::sil
