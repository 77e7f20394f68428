#pragma once
// The per-part cost breakdown: Controller::step() rebuilt from the firmware's public parts (same
// order, same inputs), so each part can be timed on its own without instrumenting
// firmware/control/src. The harness checks every period that the shadow's outputs equal the real
// step()'s bit for bit; if controller.cpp changes and they drift apart, the breakdown is reported
// as approximate.
#include <cstdint>

#include "control/adaptive_pid.hpp"
#include "control/allocation.hpp"
#include "control/chassis_smc.hpp"
#include "control/controller.hpp"
#include "control/dead_corner_reference.hpp"
#include "control/effectiveness_estimator.hpp"
#include "control/rate_estimator.hpp"

namespace sftc::target {

/// Instructions per part of one period (filled by ShadowStep::step through `time`).
struct PartCosts {
  std::int32_t reference = 0;   ///< dead-corner follow reference
  std::int32_t smc = 0;         ///< chassis sliding-mode controller
  std::int32_t allocation = 0;  ///< W⁺ (3×3 inverse when a corner is weak), staged fill, clamp
  std::int32_t differentiators = 0;  ///< 8 rate estimators (P_d and P per corner)
  std::int32_t apid = 0;             ///< 4 adaptive PIDs incl. valve inversion
  std::int32_t effectiveness = 0;    ///< ρ̂ estimator
};

class ShadowStep {
 public:
  explicit ShadowStep(const fw::ControllerParams& p);

  /// One period; `time(f)` runs f and returns its instruction count.
  template <typename Timer>
  void step(const fw::SensorSample& y, Timer&& time, PartCosts& cost);

  const fw::Vec4& spool_cmd_m() const { return spool_; }
  const fw::Vec4& pressure_ref_pa() const { return pressure_ref_; }
  const fw::Vec4& effectiveness() const { return rho_; }

 private:
  fw::Vec4 allocate(const fw::Vec3& forces, const fw::Vec4& pressure_pa) const;

  fw::ControllerParams p_;
  fw::Mat34 w_;
  fw::Mat43 w_plus_all_healthy_;
  fw::ChassisSmc smc_;
  PerCorner<fw::AdaptivePid> apid_{};
  PerCorner<fw::RateEstimator> ref_rate_{};
  PerCorner<fw::RateEstimator> meas_rate_{};
  fw::EffectivenessEstimator effectiveness_;
  fw::DeadCornerReference dead_corner_ref_;
  fw::Vec4 rho_ = fw::Vec4::Ones();
  fw::Vec4 spool_ = fw::Vec4::Zero();
  fw::Vec4 pressure_ref_ = fw::Vec4::Zero();
};

template <typename Timer>
void ShadowStep::step(const fw::SensorSample& y, Timer&& time, PartCosts& cost) {
  using fw::Real;
  const Real dt = p_.period_s;
  fw::BodyReference ref{};
  cost.reference = time([&] {
    if (p_.faults.follow_dead_corner) {
      ref = dead_corner_ref_.update(y.pose, y.pressure_pa, rho_, dt);
    }
  });
  fw::Vec3 forces;
  cost.smc = time([&] {
    const Real blend = p_.faults.schedule_smc_gains ? Real(1) - rho_.minCoeff() : Real(0);
    forces = smc_.step(fw::BodyMeasurement{y.pose, y.rate}, y.pressure_pa, ref, dt, blend);
  });
  cost.allocation = time([&] { pressure_ref_ = allocate(forces, y.pressure_pa); });
  const fw::Vec4 ref_mpa = pressure_ref_ / fw::kPaPerMPa;
  const fw::Vec4 meas_mpa = y.pressure_pa / fw::kPaPerMPa;
  PerCorner<fw::CornerSignals> s{};
  cost.differentiators = time([&] {
    for (std::size_t i = 0; i < kCorners; ++i) {
      const auto c = static_cast<Eigen::Index>(i);
      s[i].ref_mpa = ref_mpa[c];
      s[i].meas_mpa = meas_mpa[c];
      s[i].ref_rate_mpa_per_s = ref_rate_[i].update(s[i].ref_mpa, dt);
      s[i].meas_rate_mpa_per_s = meas_rate_[i].update(s[i].meas_mpa, dt);
    }
  });
  cost.apid = time([&] {
    for (std::size_t i = 0; i < kCorners; ++i) {
      spool_[static_cast<Eigen::Index>(i)] =
          apid_[i].step(s[i], dt, true, Real(1) - rho_.minCoeff()).spool_m;
    }
  });
  cost.effectiveness = time([&] {
    if (p_.faults.estimate_effectiveness) rho_ = effectiveness_.update(ref_mpa - meas_mpa, dt);
  });
}

}  // namespace sftc::target
