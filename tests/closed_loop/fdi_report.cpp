// sftc_fdi_report: measures ρ̂ (issue 11, fault detection and isolation) and the robustness goals
// on seeded uncertain vehicles, in process, with the experiment layer's one metric definition.
//
//   sftc_fdi_report latency      FIRST LAST [source]  per fault scenario: ρ crosses 0.5 → ρ̂ < 0.5
//   sftc_fdi_report false-alarms FIRST LAST [source]  fault-free uncertain vehicles × every road
//   sftc_fdi_report robustness   FIRST LAST [source]  nominal and dead-corner goals vs passive
// source: both (the default here and the product's, faults.source), model, residual.
// Tools: tools/fdi-report.sh runs all three on the report seeds. FDI_GATE_MPA / FDI_GATE_S set
// faults.model_gate / model_gate_filter (the per-corner consistency gate of the model source);
// FDI_SET=faults.model_motion_weight=0 with FDI_MEMORY_S=0.1 is the model before its feasibility
// weighting. FDI_BYPASS=1 runs the controlled car with the bypass valves (`vehicles fault-rl ...`
// per vehicle). Diagnosis: FDI_ORACLE / FDI_ORACLE_ONLY (the drawn vehicle, or one group of it, as
// the controller's model), FDI_NO_BUMP_STOP (the plant without its bump stops), FDI_TRACE=DIR
// (false-alarms: each alarm run's trace.csv as DIR/SCENARIO-SEED.csv). FDI_SCENARIOS=a,b limits
// any mode to those scenarios.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "experiment/controller_config.hpp"
#include "experiment/controller_variant.hpp"
#include "experiment/metrics.hpp"
#include "experiment/simulation.hpp"
#include "experiment/trace.hpp"

using namespace sftc;

namespace {

constexpr double kTau_s = 1.0 / 30.0;
constexpr double kWeak = 0.5;            // ρ̂ below this declares a corner weak (kCornerWeak)
constexpr double kSettledHealthy = 0.9;  // a corner is healthy with ρ ≥ this ...
constexpr double kHealthyFor_s = 0.5;    // ... for this long before (excludes recovery lag)

/// The oracle modes' uniform loop gain: the APID's initial P, I and D gains times r.
void scale_pid_gains(fw::ApidGains& apid, float r) {
  apid.kp0_per_s *= r;
  apid.ki0_per_s2 *= r;
  apid.kd0 *= r;
}

fw::EffectivenessSource parse_source(const char* s) {
  const std::string v = s == nullptr ? "both" : s;
  if (v == "model" || v == "actuator-model") return fw::EffectivenessSource::kActuatorModel;
  if (v == "residual") return fw::EffectivenessSource::kResidual;
  if (v == "model-led") return fw::EffectivenessSource::kModelLed;
  if (v != "both") {
    std::fprintf(stderr,
                 "sftc_fdi_report: SOURCE must be residual, model (actuator-model), both or "
                 "model-led, not '%s'\n",
                 v.c_str());
    std::exit(2);
  }
  return fw::EffectivenessSource::kBoth;
}

sil::RunConfig config(const std::string& scenario, const std::string& controller,
                      std::uint64_t seed, fw::EffectivenessSource source) {
  sil::RunConfig cfg;
  cfg.scenario = *sil::builtin_scenario(scenario);
  cfg.scenario.uncertain = std::getenv("FDI_NOMINAL") == nullptr;  // seeded uncertain vehicle
  // FDI_NO_BUMP_STOP: the plant without its bump stops (diagnosis: an unmodelled strut force).
  if (std::getenv("FDI_NO_BUMP_STOP") != nullptr) cfg.scenario.plant.bump_stop.enabled = false;
  cfg.controller = *sil::controller_variant(controller, kTau_s);
  cfg.controller.faults.source = source;
  if (const char* v = std::getenv("FDI_FILTER_HZ"))
    cfg.controller.faults.model_filter_hz = std::strtof(v, nullptr);
  if (const char* v = std::getenv("FDI_MEMORY_S"))
    cfg.controller.faults.model_memory_s = std::strtof(v, nullptr);
  if (const char* v = std::getenv("FDI_PRIOR"))
    cfg.controller.faults.model_prior_weight = std::strtof(v, nullptr);
  if (const char* v = std::getenv("FDI_HEALTHY"))
    cfg.controller.faults.model_healthy = std::strtof(v, nullptr);
  if (const char* v = std::getenv("FDI_DEAD"))
    cfg.controller.faults.model_dead = std::strtof(v, nullptr);
  if (const char* v = std::getenv("FDI_GATE_MPA"))
    cfg.controller.faults.model_gate_mpa = std::strtof(v, nullptr);
  if (const char* v = std::getenv("FDI_GATE_S"))
    cfg.controller.faults.model_gate_filter_s = std::strtof(v, nullptr);
  // FDI_OFF: no ρ̂ at all (≡ 1), to separate what ρ̂ costs from what the chassis law does.
  if (std::getenv("FDI_OFF") != nullptr) cfg.controller.faults.estimate_effectiveness = false;
  // FDI_SET="key=value,...": controller parameters of the controlled runs (tuning, diagnosis).
  if (const char* sets = std::getenv("FDI_SET"); sets != nullptr && controller != "passive") {
    for (std::string rest = sets; !rest.empty();) {
      const auto comma = rest.find(',');
      const std::string kv = rest.substr(0, comma);
      rest = comma == std::string::npos ? "" : rest.substr(comma + 1);
      const auto eq = kv.find('=');
      const std::string err =
          eq == std::string::npos
              ? "expected KEY=VALUE"
              : sil::set_controller_param(cfg.controller, kv.substr(0, eq), kv.substr(eq + 1));
      if (!err.empty()) {
        std::fprintf(stderr, "FDI_SET %s: %s\n", kv.c_str(), err.c_str());
        std::exit(2);
      }
    }
  }
  // FDI_BYPASS: the controlled runs on a car with the bypass valves (plant.bypass), the ECU opening
  // a dead corner's bypass; the passive reference stays the locked car (as sftc_dead_corner_sweep).
  if (std::getenv("FDI_BYPASS") != nullptr && controller != "passive") {
    cfg.scenario.plant.bypass.enabled = true;
    cfg.controller.faults.bypass_dead_corner = true;
  }
  cfg.seed = seed;
  // FDI_ORACLE: the controller's model is the drawn vehicle (diagnosis: mismatch or physics?).
  if (std::getenv("FDI_ORACLE") != nullptr && controller != "passive")
    cfg.controller.vehicle = sil::true_vehicle(cfg.scenario, seed, kTau_s);
  // FDI_ORACLE_LOOP=x: the PID gains scaled by the drawn vehicle's pressure-loop plant gain over
  // the nominal one, (αA_p²/(γ√P_s))^x (diagnosis: is a uniform loop gain what the misses need?).
  if (const char* x = std::getenv("FDI_ORACLE_LOOP"); x != nullptr && controller != "passive") {
    const VehicleParams t = sil::true_vehicle(cfg.scenario, seed, kTau_s);
    const auto plant_gain = [](const VehicleParams& v) {
      return v.alpha_n_per_m5 * v.piston_area_m2 * v.piston_area_m2 /
             (v.gamma_flow * std::sqrt(v.supply_pressure_pa));
    };
    const auto r = static_cast<float>(
        std::pow(plant_gain(t) / plant_gain(kNominalVehicle), std::strtod(x, nullptr)));
    scale_pid_gains(cfg.controller.apid, r);
  }
  // FDI_ORACLE_VALVE=x: the same with the valve's gain above its corner, (τ/(γ√P_s))^x.
  if (const char* x = std::getenv("FDI_ORACLE_VALVE"); x != nullptr && controller != "passive") {
    const VehicleParams t = sil::true_vehicle(cfg.scenario, seed, kTau_s);
    VehicleParams n = kNominalVehicle;
    n.spool_tau_s = kTau_s;
    // FDI_ORACLE_VALVE_PART=tau|flow: only the spool lag or only the flow gain of it.
    const char* part = std::getenv("FDI_ORACLE_VALVE_PART");
    const std::string only = part == nullptr ? "" : part;
    const auto valve_gain = [&only](const VehicleParams& v) {
      if (only == "tau") return v.spool_tau_s;
      if (only == "flow") return 1.0 / (v.gamma_flow * std::sqrt(v.supply_pressure_pa));
      return v.spool_tau_s / (v.gamma_flow * std::sqrt(v.supply_pressure_pa));
    };
    auto r = static_cast<float>(std::pow(valve_gain(t) / valve_gain(n), std::strtod(x, nullptr)));
    // FDI_ORACLE_VALVE_SIDE=up|down: only raise (slow valves) or only lower (fast valves) the
    // gains.
    if (const char* side = std::getenv("FDI_ORACLE_VALVE_SIDE")) {
      r = std::string(side) == "up" ? std::max(r, 1.0F) : std::min(r, 1.0F);
    }
    scale_pid_gains(cfg.controller.apid, r);
  }
  // FDI_ORACLE_ONLY=body|strut|actuator|flow|tau: only that group of parameters is the drawn one.
  if (const char* g = std::getenv("FDI_ORACLE_ONLY"); g != nullptr && controller != "passive") {
    const VehicleParams t = sil::true_vehicle(cfg.scenario, seed, kTau_s);
    VehicleParams& v = cfg.controller.vehicle;
    const std::string group = g;
    if (group == "body") {
      v.body_mass_kg = t.body_mass_kg;
      v.roll_inertia_kgm2 = t.roll_inertia_kgm2;
      v.pitch_inertia_kgm2 = t.pitch_inertia_kgm2;
      v.cg_to_front_m = t.cg_to_front_m;
      v.cg_to_rear_m = t.cg_to_rear_m;
      v.cg_to_right_m = t.cg_to_right_m;
      v.cg_to_left_m = t.cg_to_left_m;
    } else if (group == "strut") {
      v.spring_n_per_m = t.spring_n_per_m;
      v.damper_ns_per_m = t.damper_ns_per_m;
    } else if (group == "actuator") {
      v.piston_area_m2 = t.piston_area_m2;
      v.alpha_n_per_m5 = t.alpha_n_per_m5;
      v.beta_per_s = t.beta_per_s;
    } else if (group == "flow") {
      v.supply_pressure_pa = t.supply_pressure_pa;
      v.gamma_flow = t.gamma_flow;
    } else if (group == "tau") {
      v.spool_tau_s = t.spool_tau_s;
    }
  }
  return cfg;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::lround(q * static_cast<double>(v.size() - 1)))];
}

/// Runs where ρ̂ < 0.5 on a corner that has been healthy (ρ ≥ 0.9) for the last 0.5 s.
bool wrong_corner_flagged(const sil::Trace& tr, double record_s) {
  const auto window = static_cast<std::size_t>(kHealthyFor_s / record_s);
  std::array<std::size_t, 4> healthy_run{};
  for (const auto& r : tr) {
    for (std::size_t c = 0; c < 4; ++c) {
      healthy_run[c] = r.rho[c] >= kSettledHealthy ? healthy_run[c] + 1 : 0;
      if (healthy_run[c] > window && r.rho_hat[c] < kWeak) {
        if (std::getenv("FDI_VERBOSE") != nullptr)
          std::printf("  wrong corner %s at t = %.3f s (rho_hat %.2f)\n", kCornerNames[c], r.t_s,
                      r.rho_hat[c]);
        return true;
      }
    }
  }
  return false;
}

int latency(std::uint64_t first, std::uint64_t last, fw::EffectivenessSource source) {
  // The last two columns count from when the road reaches the corner's axle (the rear one a
  // wheelbase later): before that a corner dead from t = 0 has nothing to do and shows nothing.
  std::printf(
      "scenario corner runs detected median_ms p95_ms worst_ms wrong_corner_runs "
      "median_from_axle_ms worst_from_axle_ms\n");
  for (const std::string sc :
       {"fault-fr", "fault-fl", "fault-rr", "fault-rl", "synchronous-faults"}) {
    const char* only = std::getenv("FDI_SCENARIOS");  // a comma-separated subset
    if (only != nullptr && std::string(only).find(sc) == std::string::npos) continue;
    std::array<std::vector<double>, 4> lat, lat_axle;
    std::array<int, 4> runs{}, missed{};
    int wrong = 0;
    for (std::uint64_t s = first; s <= last; ++s) {
      const sil::RunConfig cfg = config(sc, "apid-smc", s, source);
      const sil::RunResult run = sil::run_in_process(cfg);
      const double rear_arrival_s =
          sil::true_vehicle(cfg.scenario, s, kTau_s).wheelbase_m() / cfg.scenario.road.speed_mps;
      if (wrong_corner_flagged(run.trace, cfg.record_period_s)) ++wrong;
      for (std::size_t c = 0; c < 4; ++c) {
        double t_fault = -1, t_detect = -1, t_onset = -1;
        for (const auto& r : run.trace) {
          if (t_onset < 0 && r.rho[c] < 1.0) t_onset = r.t_s;
          if (t_fault < 0 && r.rho[c] <= kWeak) t_fault = r.t_s;
          if (t_onset >= 0 && t_detect < 0 && r.rho_hat[c] < kWeak) t_detect = r.t_s;
          // The fault is over once ρ is back above 0.5: a detection after that is a miss.
          if (t_fault >= 0 && r.rho[c] > kWeak) break;
        }
        if (t_fault < 0) continue;
        ++runs[c];
        if (t_detect < 0) {
          ++missed[c];
          continue;
        }
        lat[c].push_back(1e3 * (t_detect - t_fault));
        const double t_axle = c < 2 ? 0.0 : rear_arrival_s;
        lat_axle[c].push_back(1e3 * (t_detect - std::max(t_fault, t_axle)));
      }
    }
    for (std::size_t c = 0; c < 4; ++c) {
      if (runs[c] == 0) continue;
      std::printf(
          "%s %s %d %d %.0f %.0f %.0f %d %.0f %.0f\n", sc.c_str(), kCornerNames[c], runs[c],
          runs[c] - missed[c], percentile(lat[c], 0.5), percentile(lat[c], 0.95),
          lat[c].empty() ? 0.0 : *std::max_element(lat[c].begin(), lat[c].end()), wrong,
          percentile(lat_axle[c], 0.5),
          lat_axle[c].empty() ? 0.0 : *std::max_element(lat_axle[c].begin(), lat_axle[c].end()));
    }
    std::fflush(stdout);
  }
  return 0;
}

int false_alarms(std::uint64_t first, std::uint64_t last, fw::EffectivenessSource source) {
  std::vector<std::string> roads{"uncertain"};
  for (const char* const* n = sil::builtin_road_scenario_names(); *n != nullptr; ++n)
    roads.emplace_back(*n);
  if (const char* only = std::getenv("FDI_SCENARIOS")) {  // a comma-separated subset
    roads.clear();
    for (std::string rest = only; !rest.empty();) {
      const auto comma = rest.find(',');
      roads.push_back(rest.substr(0, comma));
      rest = comma == std::string::npos ? "" : rest.substr(comma + 1);
    }
  }
  std::printf("scenario runs runs_with_alarm min_rho_hat worst_seed diverged\n");
  int total_alarms = 0;
  for (const std::string& sc : roads) {
    int alarms = 0, diverged = 0;
    double min_rho = 1.0;
    std::uint64_t worst = 0;
    for (std::uint64_t s = first; s <= last; ++s) {
      const sil::RunResult run = sil::run_in_process(config(sc, "apid-smc", s, source));
      if (!run.finite) ++diverged;
      double m = 1.0;
      for (const auto& r : run.trace)
        for (double v : r.rho_hat) m = std::min(m, v);
      if (m < kWeak) ++alarms;
      if (const char* dir = std::getenv("FDI_TRACE"); dir != nullptr && m < kWeak) {
        // FDI_TRACE=DIR: the trace of every alarm run as DIR/SCENARIO-SEED.csv (diagnosis).
        std::ofstream out(std::string(dir) + "/" + sc + "-" + std::to_string(s) + ".csv");
        sil::write_trace_csv(out, run.trace);
      }
      if (m < min_rho) {
        min_rho = m;
        worst = s;
      }
    }
    total_alarms += alarms;
    std::printf("%s %llu %d %.3f %llu %d\n", sc.c_str(),
                static_cast<unsigned long long>(last) - first + 1, alarms, min_rho,
                static_cast<unsigned long long>(worst), diverged);
    std::fflush(stdout);
  }
  std::printf("total_runs_with_alarm %d\n", total_alarms);
  return 0;
}

int robustness(std::uint64_t first, std::uint64_t last, fw::EffectivenessSource source) {
  std::printf(
      "scenario runs pass worst_heave worst_pitch worst_roll worst_acc_z worst_acc_theta "
      "worst_acc_phi diverged\n");
  for (const std::string sc : {"uncertain", "fault-fr", "fault-fl", "fault-rr", "fault-rl"}) {
    const char* only = std::getenv("FDI_SCENARIOS");
    if (only != nullptr && std::string(only).find(sc) == std::string::npos) continue;
    const bool dead = sc != "uncertain";
    int pass = 0, diverged = 0;
    std::array<double, 6> worst{};
    for (std::uint64_t s = first; s <= last; ++s) {
      const auto m =
          sil::compute_metrics(sil::run_in_process(config(sc, "apid-smc", s, source)).trace);
      const sil::RunResult prun = sil::run_in_process(config(sc, "passive", s, source));
      const auto p = sil::compute_metrics(prun.trace);
      const std::array<double, 6> r{
          m.heave.rms / p.heave.rms,         m.pitch.rms / p.pitch.rms,
          m.roll.rms / p.roll.rms,           m.acc_heave.rms / p.acc_heave.rms,
          m.acc_pitch.rms / p.acc_pitch.rms, m.acc_roll.rms / p.acc_roll.rms};
      bool ok = true;
      for (std::size_t a = 0; a < 6; ++a) {
        // Nominal goals: displacement ≤ 0.2, acceleration ≤ 0.5; dead corner: heave ≤ 0.5, rest
        // ≤ 1.
        const double limit = dead ? (a == 0 ? 0.5 : 1.0) : (a < 3 ? 0.2 : 0.5);
        if (!(r[a] <= limit)) ok = false;
        worst[a] = std::max(worst[a], r[a]);
      }
      if (!std::isfinite(r[0])) ++diverged;
      if (ok) ++pass;
    }
    std::printf("%s %llu %d %.3f %.3f %.3f %.3f %.3f %.3f %d\n", sc.c_str(),
                static_cast<unsigned long long>(last) - first + 1, pass, worst[0], worst[1],
                worst[2], worst[3], worst[4], worst[5], diverged);
    std::fflush(stdout);
  }
  return 0;
}

/// Per vehicle: the six ratios to passive and the drawn parameters relative to nominal, one line
/// each, to correlate failures with the vehicle (issue 11's robustness diagnosis).
int vehicles(const std::string& sc, std::uint64_t first, std::uint64_t last,
             fw::EffectivenessSource source) {
  VehicleParams n = kNominalVehicle;
  n.spool_tau_s = kTau_s;
  std::printf(
      "seed pass heave pitch roll acc_z acc_theta acc_phi saturated weak_corners | "
      "M Ixx Iyy a b c d mu0..3 ks0..3 cs0..3 "
      "Ap Ps alpha beta gamma tau (ratio to nominal) | roll_rms passive_roll_rms "
      "acc_roll_rms passive_acc_roll_rms [mrad, rad/s^2]\n");
  for (std::uint64_t s = first; s <= last; ++s) {
    const sil::RunConfig cfg = config(sc, "apid-smc", s, source);
    const sil::RunResult run = sil::run_in_process(cfg);
    const auto m = sil::compute_metrics(run.trace);
    // Share of samples with some spool at its limit: a pressure-loop limit cycle shows here.
    std::size_t saturated = 0;
    for (const auto& row : run.trace)
      for (double u : row.spool_cmd_m)
        if (std::abs(u) >= 0.999 * static_cast<double>(cfg.controller.guards.spool_limit_m)) {
          ++saturated;
          break;
        }
    const auto p =
        sil::compute_metrics(sil::run_in_process(config(sc, "passive", s, source)).trace);
    const std::array<double, 6> r{
        m.heave.rms / p.heave.rms,         m.pitch.rms / p.pitch.rms,
        m.roll.rms / p.roll.rms,           m.acc_heave.rms / p.acc_heave.rms,
        m.acc_pitch.rms / p.acc_pitch.rms, m.acc_roll.rms / p.acc_roll.rms};
    const bool dead = sc != "uncertain";
    bool ok = true;
    for (std::size_t a = 0; a < 6; ++a) {
      const double limit = dead ? (a == 0 ? 0.5 : 1.0) : (a < 3 ? 0.2 : 0.5);
      if (!(r[a] <= limit)) ok = false;
    }
    // The corners (fr fl rr rl) ρ̂ ever declared weak, < 0.5: with FDI_BYPASS, the bypasses opened.
    std::string weak = "----";
    for (const auto& row : run.trace)
      for (std::size_t c = 0; c < 4; ++c)
        if (row.rho_hat[c] < kWeak) weak[c] = 'x';
    const VehicleParams v = sil::true_vehicle(cfg.scenario, s, kTau_s);
    std::printf("%llu %d %.3f %.3f %.3f %.3f %.3f %.3f %.3f %s |",
                static_cast<unsigned long long>(s), ok ? 1 : 0, r[0], r[1], r[2], r[3], r[4], r[5],
                static_cast<double>(saturated) / static_cast<double>(run.trace.size()),
                weak.c_str());
    for (const double x :
         {v.body_mass_kg / n.body_mass_kg, v.roll_inertia_kgm2 / n.roll_inertia_kgm2,
          v.pitch_inertia_kgm2 / n.pitch_inertia_kgm2, v.cg_to_front_m / n.cg_to_front_m,
          v.cg_to_rear_m / n.cg_to_rear_m, v.cg_to_right_m / n.cg_to_right_m,
          v.cg_to_left_m / n.cg_to_left_m})
      std::printf(" %.3f", x);
    for (std::size_t c = 0; c < 4; ++c)
      std::printf(" %.3f", v.unsprung_mass_kg[c] / n.unsprung_mass_kg[c]);
    for (std::size_t c = 0; c < 4; ++c)
      std::printf(" %.3f", v.spring_n_per_m[c] / n.spring_n_per_m[c]);
    for (std::size_t c = 0; c < 4; ++c)
      std::printf(" %.3f", v.damper_ns_per_m[c] / n.damper_ns_per_m[c]);
    for (const double x :
         {v.piston_area_m2 / n.piston_area_m2, v.supply_pressure_pa / n.supply_pressure_pa,
          v.alpha_n_per_m5 / n.alpha_n_per_m5, v.beta_per_s / n.beta_per_s,
          v.gamma_flow / n.gamma_flow, v.spool_tau_s / n.spool_tau_s})
      std::printf(" %.3f", x);
    // The absolute RMS behind the roll ratios: a small passive reference shows here.
    std::printf(" | %.4f %.4f %.4f %.4f\n", 1e3 * m.roll.rms, 1e3 * p.roll.rms, m.acc_roll.rms,
                p.acc_roll.rms);
    std::fflush(stdout);
  }
  return 0;
}

/// One run's body pose, controlled and passive, with the pressures and their references, per
/// recorded sample (diagnosis).
int pose(const std::string& sc, std::uint64_t seed, fw::EffectivenessSource source) {
  const sil::RunResult run = sil::run_in_process(config(sc, "apid-smc", seed, source));
  const sil::RunResult pas = sil::run_in_process(config(sc, "passive", seed, source));
  for (std::size_t k = 0; k < run.trace.size() && k < pas.trace.size(); ++k) {
    const auto& r = run.trace[k];
    std::printf("%.4f %.6g %.6g %.6g %.6g %.6g %.6g", r.t_s, r.x[16], r.x[18], r.x[20],
                pas.trace[k].x[16], pas.trace[k].x[18], pas.trace[k].x[20]);
    for (std::size_t c = 0; c < 4; ++c)
      std::printf(" %.4g %.4g %.4g", r.x[4 * c + 2] / 1e6, r.pressure_ref_pa[c] / 1e6,
                  r.spool_cmd_m[c] * 1e3);
    std::printf("\n");
  }
  return 0;
}

/// One run's ρ and ρ̂ every 10 ms with the pressures and strut deflections (diagnosis).
int trace(const std::string& sc, std::uint64_t seed, fw::EffectivenessSource source) {
  const sil::RunResult run = sil::run_in_process(config(sc, "apid-smc", seed, source));
  std::size_t k = 0;
  for (const auto& r : run.trace) {
    if (k++ % 10 != 0) continue;
    std::printf("%.2f", r.t_s);
    for (std::size_t c = 0; c < 4; ++c) std::printf(" %.2f/%.2f", r.rho[c], r.rho_hat[c]);
    for (std::size_t c = 0; c < 4; ++c) std::printf(" P%.1f", r.x[4 * c + 2] / 1e6);
    for (std::size_t c = 0; c < 4; ++c) {
      const double lx = kNominalVehicle.lever_x_m(c), ly = kNominalVehicle.lever_y_m(c);
      const double zs = r.x[16] + lx * std::sin(r.x[18]) + ly * std::sin(r.x[20]);
      std::printf(" d%.0f", 1e3 * (zs - r.x[4 * c]));
    }
    std::printf("\n");
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr,
                 "usage: %s latency|false-alarms|robustness FIRST LAST [both|model|residual]\n",
                 argv[0]);
    return 2;
  }
  const std::string what = argv[1];
  const auto first = std::strtoull(argv[2], nullptr, 10);
  const auto last = std::strtoull(argv[3], nullptr, 10);
  if (what == "vehicles") {  // vehicles SCENARIO FIRST LAST [source]
    if (argc < 5) return 2;
    return vehicles(argv[2], std::strtoull(argv[3], nullptr, 10),
                    std::strtoull(argv[4], nullptr, 10),
                    parse_source(argc > 5 ? argv[5] : nullptr));
  }
  const fw::EffectivenessSource source = parse_source(argc > 4 ? argv[4] : nullptr);
  if (what == "latency") return latency(first, last, source);
  if (what == "false-alarms") return false_alarms(first, last, source);
  if (what == "trace") return trace(argv[2], last, source);
  if (what == "pose") return pose(argv[2], last, source);
  if (what == "robustness") return robustness(first, last, source);
  std::fprintf(stderr, "unknown report '%s'\n", what.c_str());
  return 2;
}
