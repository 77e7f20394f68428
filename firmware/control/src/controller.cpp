#include "control/controller.hpp"

#include <algorithm>

#include "control/allocation.hpp"

namespace sftc::fw {
namespace {

bool all_finite(const SensorSample& y) {
  return y.pressure_pa.allFinite() && y.pose.allFinite() && y.rate.allFinite();
}

}  // namespace

Controller::Controller(const ControllerParams& params)
    : params_(params),
      w_(allocation_matrix(params.vehicle)),
      w_plus_all_healthy_(weighted_right_inverse(w_, Vec4::Ones()) /
                          to_real(params.vehicle.piston_area_m2)),
      smc_(params.smc, params.smc_fault, params.vehicle, params.passive_filter_s,
           params.passive_observer_hz),
      ride_(params.ride, params.vehicle, params.period_s),
      effectiveness_(params.faults, params.vehicle, params.period_s),
      dead_corner_ref_(params.faults, params.vehicle) {
  const ValveModel valve{to_real(params.vehicle.supply_pressure_pa) / kPaPerMPa,
                         to_real(params.vehicle.gamma_flow),
                         params.guards.saturate_spool ? params.guards.spool_limit_m : Real(0)};
  for (std::size_t i = 0; i < kCorners; ++i) {
    apid_[i] = AdaptivePid(params.apid, params.guards, valve);
    pressure_smc_[i] = PressureSmc(params.pressure_smc, valve);
    ref_rate_[i] = RateEstimator(params.derivative_source, params.differentiator);
    meas_rate_[i] = RateEstimator(params.derivative_source, params.differentiator);
  }
}

void Controller::reset() {
  smc_.reset();
  ride_.reset();
  effectiveness_.reset();
  dead_corner_ref_.reset();
  bypass_ = BypassLatch{};
  for (std::size_t i = 0; i < kCorners; ++i) {
    apid_[i].reset();
    ref_rate_[i].reset();
    meas_rate_[i].reset();
  }
  out_ = ControlOutput{};
}

BodyReference Controller::body_reference(const SensorSample& y) {
  if (!params_.faults.follow_dead_corner) return BodyReference{};  // level body (model.md §4.1)
  // A bypassed corner is a conventional one, not rigid: nothing to follow.
  Vec4 rigid_rho = out_.allocation_rho;
  for (std::size_t i = 0; i < kCorners; ++i) {
    if (out_.bypass_open[i]) rigid_rho[static_cast<Eigen::Index>(i)] = Real(1);
  }
  return dead_corner_ref_.update(y.pose, y.pressure_pa, rigid_rho, params_.period_s);
}

Vec4 Controller::pressure_reference_pa(const Vec3& forces, const Vec4& pressure_pa,
                                       const Vec4& corner_extra_pa) {
  const Real area = to_real(params_.vehicle.piston_area_m2);
  Vec4 q = Vec4::Ones();
  Vec3 demand = forces;
  if (params_.faults.reallocate) {
    // A weak corner's force is whatever its locked strut transmits: count it as given and share the
    // rest among the corners in proportion to their effectiveness.
    // A bypassed corner gives no actuator force, only its measured passive (bypass) force.
    Vec4 rho = out_.allocation_rho;
    for (std::size_t i = 0; i < kCorners; ++i) {
      if (out_.bypass_open[i]) rho[static_cast<Eigen::Index>(i)] = Real(0);
    }
    const Vec4 weakness = Vec4::Ones() - rho;
    demand -= w_ * (area * weakness.cwiseProduct(pressure_pa));
    q = rho.cwiseMax(params_.faults.q_min);
  }
  // The 3x3 inverse only when some corner is weak; healthy, W⁺ is a constant.
  const Mat43 w_plus = (q.array() == Real(1)).all() ? w_plus_all_healthy_
                                                    : Mat43(weighted_right_inverse(w_, q) / area);
  if (!params_.guards.clamp_pressure_ref) return w_plus * demand + corner_extra_pa;
  const Real limit =
      params_.guards.pressure_ref_fraction * to_real(params_.vehicle.supply_pressure_pa);
  if (!params_.guards.prioritize_tilt) {
    return (w_plus * demand + corner_extra_pa).cwiseMax(-limit).cwiseMin(limit);
  }
  // The staged fill can overshoot the limit by an ulp of rounding; the clamp is a promise.
  return (prioritized_allocation(w_plus, demand, limit, params_.guards.tilt_share) +
          corner_extra_pa)
      .cwiseMax(-limit)
      .cwiseMin(limit);
}

const ControlOutput& Controller::step(const SensorSample& y, std::uint64_t now_us, bool adapt) {
  out_.time_us = now_us;
  out_.flags = 0;
  if (params_.kind == ControllerKind::kPassive) {
    out_.spool_cmd_m.setZero();
    return out_;
  }
  if (params_.guards.reject_non_finite && !all_finite(y)) {
    // A corrupt sample cannot be trusted for one period or for the loop memories built from it;
    // a corner declared dead stays so (the bypass latch is not a loop memory).
    const BypassLatch bypass = bypass_;
    reset();
    bypass_ = bypass;
    out_.time_us = now_us;
    out_.flags = kInputRejected;
    out_.bypass_open = bypass_.open();
    return out_;
  }
  const Real dt = params_.period_s;
  // How far the weakest corner has fallen (last step's ρ̂): blends both the chassis SMC's and the
  // APID's gains toward their fault sets.
  const Real fault_blend = Real(1) - out_.allocation_rho.minCoeff();
  if (params_.ride.enabled) {
    // README "Ride control": the ride law replaces the chassis SMC (no body reference to hold).
    const RideDemand d = ride_.step(y.pose, y.rate, y.pressure_pa, out_.spool_cmd_m);
    out_.body_ref.setZero();
    out_.pressure_ref_pa = pressure_reference_pa(
        d.body_force, y.pressure_pa, d.wheel_force_n / to_real(params_.vehicle.piston_area_m2));
  } else {
    const BodyReference ref = body_reference(y);
    const Vec3 forces = smc_.step(BodyMeasurement{y.pose, y.rate}, y.pressure_pa, ref, dt,
                                  params_.faults.schedule_smc_gains ? fault_blend : Real(0));
    out_.body_ref = ref.pose;
    out_.pressure_ref_pa = pressure_reference_pa(forces, y.pressure_pa, Vec4::Zero());
  }

  const Vec4 load_flow_mpa_per_s = params_.ride.enabled
                                       ? Vec4(params_.ride.load_flow_feedforward *
                                              ride_.load_flow_pa_per_s(y.pressure_pa) / kPaPerMPa)
                                       : Vec4::Zero();
  const Vec4 ref_mpa = out_.pressure_ref_pa / kPaPerMPa;
  const Vec4 meas_mpa = y.pressure_pa / kPaPerMPa;
  const Vec4 last_spool_cmd_m = out_.spool_cmd_m;  // what the actuators ran on since last step
  for (std::size_t i = 0; i < kCorners; ++i) {
    const auto c = static_cast<Eigen::Index>(i);
    CornerSignals s;
    s.ref_mpa = ref_mpa[c];
    s.meas_mpa = meas_mpa[c];
    s.ref_rate_mpa_per_s = ref_rate_[i].update(s.ref_mpa, dt);
    s.meas_rate_mpa_per_s = meas_rate_[i].update(s.meas_mpa, dt);
    s.load_flow_mpa_per_s = load_flow_mpa_per_s[c];
    const SpoolCommand cmd = params_.kind == ControllerKind::kApidSmc
                                 ? apid_[i].step(s, dt, adapt, fault_blend)
                                 : pressure_smc_[i].step(s);
    out_.spool_cmd_m[c] = out_.bypass_open[i] ? Real(0) : cmd.spool_m;
    if (cmd.saturated && !out_.bypass_open[i]) out_.flags |= kSpoolSaturated;
  }
  if (params_.faults.estimate_effectiveness) {
    const FdiInputs fdi{y.pressure_pa, y.rate, last_spool_cmd_m};
    out_.allocation_rho = effectiveness_.update(ref_mpa - meas_mpa, fdi, dt);
    out_.effectiveness = effectiveness_.fault_estimate();
  }
  if (params_.faults.bypass_dead_corner) {
    out_.bypass_open = bypass_.update(out_.effectiveness, params_.faults, dt);
  }
  if (params_.guards.reject_non_finite &&
      !(out_.spool_cmd_m.allFinite() && out_.pressure_ref_pa.allFinite())) {
    // A finite but extreme sample (e.g. ±FLT_MAX from a corrupt frame) can still overflow inside
    // the laws; never command from it, and drop the memories it reached.
    reset();
    out_.time_us = now_us;
    out_.flags = kInputRejected;
    return out_;
  }
  if (out_.effectiveness.minCoeff() < kWeakBelow) out_.flags |= kCornerWeak;
  return out_;
}

}  // namespace sftc::fw
