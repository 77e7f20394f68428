// ρ from the actuator model against the body's response (control/actuator_model_fdi.hpp).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "control/actuator_model_fdi.hpp"
#include "control/allocation.hpp"
#include "control/effectiveness_estimator.hpp"

namespace {

using sftc::kNominalVehicle;
using sftc::fw::ActuatorModelFdi;
using sftc::fw::FaultHandling;
using sftc::fw::FdiInputs;
using sftc::fw::Real;
using sftc::fw::Vec4;

constexpr Real kPeriod_s = Real(1e-3);
constexpr int kSubsteps = 100;        // the body integrated at 10 µs (locked-strut mode ≈ 18 Hz)
constexpr double kRun_s = 1.5;        // 30 memories of the estimator
constexpr double kSpoolAmp_m = 4e-4;  // commands of a few tenths of a millimetre
// Separate frequencies per corner, within the spool's bandwidth (1/τ = 30 rad/s).
constexpr double kSpoolHz[4] = {0.7, 1.3, 1.9, 2.9};

/// No road motion: the wheels are fixed.
Eigen::Vector4d still_road(double /*t_s*/) {
  return Eigen::Vector4d::Zero();
}

/// Body on four struts whose lower ends move at `road_mps(t)` (wheels that follow the road):
/// strut velocity = body corner velocity − road velocity. The model's own equations with ρ
/// applied to the spool, integrated in double precision; every period's FdiInputs go to `update`,
/// whose last result is returned.
template <typename Update, typename Road = decltype(&still_road)>
Vec4 run_body(const Vec4& rho, Update update, Road road_mps = &still_road,
              double spool_amp_m = kSpoolAmp_m) {
  const auto& p = kNominalVehicle;
  // Evaluated here: `auto` would keep a lazy cast of a temporary that dies at the semicolon.
  const Eigen::Matrix<double, 3, 4> w = sftc::fw::allocation_matrix(p).cast<double>();
  const Eigen::Vector3d inertia(p.body_mass_kg, p.pitch_inertia_kgm2, p.roll_inertia_kgm2);
  Eigen::Vector3d pose = Eigen::Vector3d::Zero(), rate = Eigen::Vector3d::Zero();
  Eigen::Vector4d pressure = Eigen::Vector4d::Zero(), spool = Eigen::Vector4d::Zero();
  const double h = static_cast<double>(kPeriod_s) / kSubsteps;
  Eigen::Vector4d road_m = Eigen::Vector4d::Zero();
  Vec4 out = Vec4::Ones();
  for (int k = 0; k * static_cast<double>(kPeriod_s) < kRun_s; ++k) {
    const double t = k * static_cast<double>(kPeriod_s);
    Eigen::Vector4d cmd;
    for (int c = 0; c < 4; ++c) cmd[c] = spool_amp_m * std::sin(2 * M_PI * kSpoolHz[c] * t);
    for (int n = 0; n < kSubsteps; ++n) {
      const Eigen::Vector4d v_road = road_mps(t + n * h);
      road_m += h * v_road;
      const Eigen::Vector4d zs = w.transpose() * pose - road_m;  // small angles
      const Eigen::Vector4d vs = w.transpose() * rate - v_road;
      Eigen::Vector4d force;
      for (int c = 0; c < 4; ++c) {
        const auto i = static_cast<std::size_t>(c);
        const double xv = static_cast<double>(rho[c]) * spool[c];
        const double drop = p.supply_pressure_pa - (xv >= 0 ? pressure[c] : -pressure[c]);
        pressure[c] +=
            h * (-p.beta_per_s * pressure[c] - p.alpha_n_per_m5 * p.piston_area_m2 * vs[c] +
                 p.gamma_flow * std::sqrt(std::max(drop, 0.0)) * xv);
        spool[c] += h * (cmd[c] - spool[c]) / p.spool_tau_s;
        force[c] = p.piston_area_m2 * pressure[c] - p.spring_n_per_m[i] * zs[c] -
                   p.damper_ns_per_m[i] * vs[c];
      }
      rate += h * (w * force).cwiseQuotient(inertia);
      pose += h * rate;
    }
    FdiInputs in;
    in.pressure_pa = pressure.cast<Real>();
    in.rate = rate.cast<Real>();
    in.last_spool_cmd_m = cmd.cast<Real>();
    out = update(in);
  }
  return out;
}

Vec4 estimate_after_run(const Vec4& rho) {
  ActuatorModelFdi fdi(FaultHandling{}, kNominalVehicle, kPeriod_s);
  return run_body(rho, [&fdi](const FdiInputs& in) { return fdi.update(in); });
}

}  // namespace

// Property: with no command and no motion there is no evidence of a fault: ρ stays at its prior 1.
TEST_CASE("Actuator-model estimate stays at one without excitation", "[effectiveness]") {
  ActuatorModelFdi fdi(FaultHandling{}, kNominalVehicle, kPeriod_s);
  Vec4 rho = Vec4::Zero();
  for (int k = 0; k < 1000; ++k) rho = fdi.update(FdiInputs{});
  CHECK(rho == Vec4::Ones());
}

// Property: on a body whose struts obey the model, healthy corners estimate near 1 and a corner
// whose spool receives no input estimates near 0, whichever corner it is (isolation).
TEST_CASE("Actuator-model estimate isolates a dead corner on a body that obeys the model",
          "[effectiveness]") {
  constexpr double kHealthyMin = 0.8;  // the prior and the filter's discretisation pull a little
  constexpr double kDeadMax = 0.2;
  for (int dead = 0; dead < 4; ++dead) {
    Vec4 rho = Vec4::Ones();
    rho[dead] = Real(0);
    const Vec4 est = estimate_after_run(rho);
    INFO("dead corner " << dead << ", estimate " << est.transpose());
    for (int c = 0; c < 4; ++c) {
      if (c == dead) {
        CHECK(static_cast<double>(est[c]) <= kDeadMax);
      } else {
        CHECK(static_cast<double>(est[c]) >= kHealthyMin);
      }
    }
  }
}

// Property: a half-effective actuator is estimated at about one half (ρ is a ratio of flows).
TEST_CASE("Actuator-model estimate measures a half-effective actuator", "[effectiveness]") {
  constexpr double kTolerance = 0.15;
  const Vec4 est = estimate_after_run(Vec4(1, 1, Real(0.5), 1));
  INFO("estimate " << est.transpose());
  CHECK(static_cast<double>(est[2]) == Approx(0.5).margin(kTolerance));
}

// Property: per-corner consistency: with the model source and its gate, a corner the model finds
// dead keeps ρ̂ = 1 while its own tracking residual stays below the gate, and is declared weak
// (ρ̂ < 0.5) once the residual is above it; the healthy corners stay at 1 either way.
TEST_CASE("Model estimate lowers a corner's effectiveness only while that corner fails to track",
          "[effectiveness]") {
  FaultHandling cfg;
  cfg.source = sftc::fw::EffectivenessSource::kActuatorModel;
  constexpr int kDead = 2;  // rr
  Vec4 rho = Vec4::Ones();
  rho[kDead] = Real(0);
  for (const Real residual_mpa : {Real(0.5) * cfg.model_gate_mpa, Real(2) * cfg.model_gate_mpa}) {
    sftc::fw::EffectivenessEstimator est(cfg, kNominalVehicle, kPeriod_s);
    Vec4 residual = Vec4::Zero();
    residual[kDead] = residual_mpa;
    const Vec4 rho_hat =
        run_body(rho, [&](const FdiInputs& in) { return est.update(residual, in, kPeriod_s); });
    const bool above_gate = residual_mpa >= cfg.model_gate_mpa;
    INFO("residual " << residual_mpa << " MPa, rho_hat " << rho_hat.transpose());
    if (above_gate) {
      CHECK(rho_hat[kDead] < Real(0.5));  // declared weak (kCornerWeak)
    } else {
      CHECK(rho_hat[kDead] == Real(1));
    }
    for (int c = 0; c < 4; ++c)
      if (c != kDead) CHECK(rho_hat[c] == Real(1));
  }
}

// Property: a corner the model has declared weak stays weak while its residual says it still
// fails to track (the hysteresis below the gate), and is released once its residual is back
// under `residual_healthy` (a weak corner gets too little command for the model to see it back).
TEST_CASE(
    "Model estimate holds a weak corner while it fails to track and releases it once it tracks",
    "[effectiveness]") {
  FaultHandling cfg;
  cfg.source = sftc::fw::EffectivenessSource::kActuatorModel;
  constexpr int kDead = 2;  // rr
  Vec4 rho = Vec4::Ones();
  rho[kDead] = Real(0);  // the body keeps saying dead in both phases
  const auto after = [&](Real second_residual_mpa) {
    sftc::fw::EffectivenessEstimator est(cfg, kNominalVehicle, kPeriod_s);
    Vec4 residual = Vec4::Zero();
    residual[kDead] = Real(2) * cfg.model_gate_mpa;
    const Vec4 declared =
        run_body(rho, [&](const FdiInputs& in) { return est.update(residual, in, kPeriod_s); });
    REQUIRE(declared[kDead] < Real(0.5));
    residual[kDead] = second_residual_mpa;
    return run_body(rho, [&](const FdiInputs& in) { return est.update(residual, in, kPeriod_s); });
  };
  const Real failing_mpa = Real(0.5) * (cfg.residual_healthy_mpa + cfg.model_gate_mpa);
  const Vec4 held = after(failing_mpa);  // under the gate, over residual_healthy
  const Vec4 released = after(Real(0.5) * cfg.residual_healthy_mpa);
  INFO("held " << held.transpose() << ", released " << released.transpose());
  CHECK(held[kDead] < Real(0.5));
  CHECK(released[kDead] == Real(1));
}

// Property: with faults.source = model-led the model may declare a corner weak only while that
// corner's loss of tracking stands out from the other corners' (faults.model_gate_relative): a
// corner the body shows dead is not declared while every corner fails to track alike (a rough
// road), though it loses allocation weight, and is declared once the others track.
TEST_CASE("Model-led estimate declares a corner only while its loss of tracking stands out",
          "[effectiveness]") {
  FaultHandling cfg;
  cfg.source = sftc::fw::EffectivenessSource::kModelLed;
  constexpr int kDead = 2;  // rr
  Vec4 rho = Vec4::Ones();
  rho[kDead] = Real(0);
  Vec4 weight;
  const auto declared = [&](Real others_mpa) {
    sftc::fw::EffectivenessEstimator est(cfg, kNominalVehicle, kPeriod_s);
    Vec4 residual = Vec4::Constant(others_mpa);
    residual[kDead] = Real(2) * cfg.model_gate_mpa;
    weight =
        run_body(rho, [&](const FdiInputs& in) { return est.update(residual, in, kPeriod_s); });
    return Vec4(est.fault_estimate());
  };
  const Vec4 shared = declared(Real(2) * cfg.model_gate_mpa);
  const Vec4 shared_weight = weight;
  const Vec4 alone = declared(Real(0.5) * cfg.model_gate_mpa);
  INFO("shared " << shared.transpose() << " (weight " << shared_weight.transpose() << "), alone "
                 << alone.transpose());
  CHECK(shared[kDead] == Real(1));
  CHECK(shared_weight[kDead] < Real(0.5));
  CHECK(alone[kDead] < Real(0.5));
  cfg.model_gate_relative = Real(0);  // the gate without the comparison declares it either way
  CHECK(declared(Real(2) * cfg.model_gate_mpa)[kDead] < Real(0.5));
}

// Property: corners already declared weak do not count among the others the relative gate
// compares with, so a third corner dying while two declared ones still fail to track is declared.
TEST_CASE("Model-led estimate compares a corner's loss of tracking only with undeclared corners",
          "[effectiveness]") {
  FaultHandling cfg;
  cfg.source = sftc::fw::EffectivenessSource::kModelLed;
  sftc::fw::EffectivenessEstimator est(cfg, kNominalVehicle, kPeriod_s);
  const auto update = [&](const Vec4& residual) {
    return [&est, residual](const FdiInputs& in) { return est.update(residual, in, kPeriod_s); };
  };
  const Real g = cfg.model_gate_mpa;
  run_body(Vec4(0, 0, 1, 1), update(Vec4(3 * g, 3 * g, 0, 0)));
  const Vec4 first = est.fault_estimate();
  REQUIRE(first[0] < Real(0.5));
  REQUIRE(first[1] < Real(0.5));
  run_body(Vec4(0, 0, 1, 0), update(Vec4(3 * g, 3 * g, Real(0.1) * g, 2 * g)));
  const Vec4 then = est.fault_estimate();
  INFO("after the front axle " << first.transpose() << ", then " << then.transpose());
  CHECK(then[3] < Real(0.5));
  CHECK(then[2] == Real(1));
}

// Property: with faults.source = model-led a healthy corner that fails to track (its residual
// far over the gate, as on a rough road) loses allocation weight but raises no fault, while a dead
// corner the model sees is both lightened and declared weak.
TEST_CASE("Model-led estimate alarms only where the model sees a fault, the residual still weighs",
          "[effectiveness]") {
  FaultHandling cfg;
  cfg.source = sftc::fw::EffectivenessSource::kModelLed;
  constexpr int kDead = 2;         // rr: dead in the body
  constexpr int kNotTracking = 0;  // fr: healthy in the body, its residual high
  Vec4 rho = Vec4::Ones();
  rho[kDead] = Real(0);
  sftc::fw::EffectivenessEstimator est(cfg, kNominalVehicle, kPeriod_s);
  Vec4 residual = Vec4::Zero();
  residual[kDead] = Real(2) * cfg.model_gate_mpa;
  residual[kNotTracking] = Real(2) * cfg.model_gate_mpa;
  const Vec4 weight =
      run_body(rho, [&](const FdiInputs& in) { return est.update(residual, in, kPeriod_s); });
  const Vec4& fault = est.fault_estimate();
  INFO("allocation weight " << weight.transpose() << ", fault estimate " << fault.transpose());
  CHECK(weight[kNotTracking] < Real(0.5));
  CHECK(fault[kNotTracking] == Real(1));
  CHECK(weight[kDead] < Real(0.5));
  CHECK(fault[kDead] < Real(0.5));
  for (const int c : {1, 3}) CHECK(fault[c] == Real(1));
}

// Property: on a healthy car whose estimator has the wrong actuator (the ±20 % of an uncertain
// vehicle: the piston area, oil stiffness and valve gain off by 20 %), a rough road that drives
// the struts far harder than the spools do leaves every corner's estimate above the level that
// declares it weak, with the feasibility weighting; without it the same run drives a corner down.
TEST_CASE(
    "Actuator-model estimate stays healthy while the road moves the struts harder than the spools",
    "[effectiveness]") {
  constexpr double kWeakEstimate = 0.3;  // ρ̂ = 0.5 with the default map (0.15 .. 0.45)
  constexpr double kRoadAmp_mps = 0.3;   // strut speeds of a rough road at the wheel-hop band
  constexpr double kRoadHz[4] = {9.1, 10.3, 11.7, 8.3};
  constexpr double kCommandAmp_m = 1e-3;
  sftc::VehicleParams wrong = kNominalVehicle;
  wrong.piston_area_m2 *= 1.2;
  wrong.alpha_n_per_m5 *= 0.8;
  wrong.gamma_flow *= 1.2;
  const auto road = [&](double t_s) {
    Eigen::Vector4d v;
    for (int c = 0; c < 4; ++c) v[c] = kRoadAmp_mps * std::sin(2 * M_PI * kRoadHz[c] * t_s + c);
    return v;
  };
  const auto lowest_estimate = [&](const FaultHandling& cfg) {
    ActuatorModelFdi fdi(cfg, wrong, kPeriod_s);
    double lowest = 1;
    run_body(
        Vec4::Ones(),
        [&](const FdiInputs& in) {
          const Vec4& rho = fdi.update(in);
          lowest = std::min(lowest, static_cast<double>(rho.minCoeff()));
          return rho;
        },
        road, kCommandAmp_m);
    return lowest;
  };
  FaultHandling unweighted;
  unweighted.model_motion_weight = Real(0);
  const double weighted_min = lowest_estimate(FaultHandling{});
  const double unweighted_min = lowest_estimate(unweighted);
  INFO("lowest estimate: weighted " << weighted_min << ", unweighted " << unweighted_min);
  CHECK(weighted_min >= kWeakEstimate);
  CHECK(unweighted_min < kWeakEstimate);  // the run is hard: the weighting is what holds it
}
