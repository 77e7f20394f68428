#pragma once
// The ride criteria of a run, one definition (reference/ride-evaluation.md): comfort (ISO 2631-1
// Wk-weighted RMS and VDV at the CG and at a seat point), road holding (dynamic tyre load), travel
// (strut deflection, bump-stop contacts) and hydraulic power. Streaming: fed once per sample, in
// constant memory. Depends on Eigen, the standard library and plant::CornerSignals only.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "experiment/trace.hpp"
#include "plant/plant.hpp"

namespace sftc::sil {

/// One biquad section in transposed direct form II (double).
struct Biquad {
  double b0 = 1.0, b1 = 0.0, b2 = 0.0, a1 = 0.0, a2 = 0.0;
  double s1 = 0.0, s2 = 0.0;
  double step(double x) {
    const double y = b0 * x + s1;
    s1 = b1 * x - a1 * y + s2;
    s2 = b2 * x - a2 * y;
    return y;
  }
};

/// ISO 2631-1:1997 Wk, Hh·Hl·Ht·Hs (f1 0.4 Hz, f2 100 Hz, Q1 1/√2; f3 = f4 12.5 Hz, Q4 0.63;
/// f5 2.37 Hz, f6 3.35 Hz, Q5 = Q6 0.91), each analog section mapped by the bilinear transform with
/// its own corner/centre frequencies prewarped, so every corner lands at the right frequency at any
/// sample rate above ~4·f2 (at 1 kHz the table values hold to 0.7 %, at 10 kHz to 0.1 %).
class WkFilter {
 public:
  explicit WkFilter(double sample_period_s);
  double step(double acceleration_mps2);
  /// |Wk(j2πf)| of the discrete filter at its sample rate (for checks).
  double discrete_gain(double frequency_hz) const;
  /// |Wk(j2πf)| of the standard's analog definition.
  static double analog_gain(double frequency_hz);

 private:
  double period_s_;
  std::array<Biquad, 4> sections_;
};

struct RideCriteriaOptions {
  double seat_x_m = 0.0;  ///< seat point forward of the CG (a_seat = z̈ + x·θ̈ + y·φ̈, model.md §2)
  double seat_y_m = 0.0;  ///< seat point left of the CG
};

/// What the accumulator needs of one sample. Build it from the plant with ride_sample().
struct RideSample {
  Eigen::Vector3d body_accel{Eigen::Vector3d::Zero()};  ///< z̈ [m/s²], θ̈, φ̈ [rad/s²]
  plant::CornerSignals corners{};
  std::array<std::int64_t, 4> bump_stop_contacts{};  ///< cumulative, as the plant counts them
  double supply_pressure_pa = 0.0;                   ///< P_s (hydraulic power P_s·Σ|Q|)
};

RideSample ride_sample(const plant::Plant& plant);
/// The same with the body's acceleration and the road taken from the plant's trace row of now
/// (trace_row), not evaluated again.
RideSample ride_sample(const plant::Plant& plant, const TraceRow& now);

using PerCornerD = std::array<double, 4>;

/// The travel histogram: z_s − z_u of all four corners pooled, kTravelBins bins of equal width over
/// [−kTravelHistogramHalfRange_m, +kTravelHistogramHalfRange_m]; samples outside count in the end
/// bins.
inline constexpr std::size_t kTravelBins = 60;
inline constexpr double kTravelHistogramHalfRange_m = 0.12;

struct RideResults {
  double duration_s = 0.0;
  double wk_rms_cg_mps2 = 0.0;    ///< a_w at the CG
  double wk_rms_seat_mps2 = 0.0;  ///< a_w at the seat point
  double vdv_cg_m_s175 = 0.0;     ///< VDV = (∫a_w⁴ dt)^¼ [m/s^1.75]
  double vdv_seat_m_s175 = 0.0;
  PerCornerD dtl_rms{};            ///< rms of (F_tyre − F_static)/F_static
  PerCornerD dtl_peak{};           ///< max |(F_tyre − F_static)/F_static|
  PerCornerD lift_off_fraction{};  ///< fraction of time with F_tyre ≤ 0
  PerCornerD travel_rms_m{};       ///< rms of z_s − z_u
  PerCornerD travel_peak_m{};      ///< max |z_s − z_u|
  std::array<std::int64_t, 4> bump_stop_contacts{};
  double power_mean_w = 0.0;  ///< mean of P_s·Σ|Q|
  double power_peak_w = 0.0;
  PerCornerD actuator_force_rms_n{};
  std::array<std::int64_t, kTravelBins> travel_histogram{};  ///< samples per bin, corners pooled
};

/// (name, value) pairs with unit-suffixed names, corners as _fr/_fl/_rr/_rl, then the worst corner
/// of each per-corner quantity (_max; the total of bump-stop contacts): one JSON object.
std::vector<std::pair<std::string, double>> flatten(const RideResults& results);

class RideCriteria {
 public:
  explicit RideCriteria(const RideCriteriaOptions& options = {});
  /// One sample held for dt_s. The Wk filters are designed for the first dt_s; a later different
  /// dt_s throws std::invalid_argument.
  void add(const RideSample& sample, double dt_s);
  RideResults results() const;

 private:
  RideCriteriaOptions options_;
  double dt_s_ = 0.0;
  WkFilter wk_cg_{1e-3};
  WkFilter wk_seat_{1e-3};
  double time_s_ = 0.0;
  double sq_cg_ = 0.0, sq_seat_ = 0.0, quad_cg_ = 0.0, quad_seat_ = 0.0;
  PerCornerD dtl_sq_{}, dtl_peak_{}, unloaded_s_{}, travel_sq_{}, travel_peak_{}, force_sq_{};
  std::array<std::int64_t, 4> contacts_{};
  double energy_j_ = 0.0, power_peak_w_ = 0.0;
  std::array<std::int64_t, kTravelBins> histogram_{};
};

}  // namespace sftc::sil
