#include "plant/plant.hpp"

#include <cmath>
#include <complex>
#include <stdexcept>
#include <utility>

#include "plant/small_angle.hpp"

namespace sftc::plant {
namespace {
/// One kind of state (z_u, ż_u, P or x_v) of the four corners: x's layout is corner-major.
using Strided = Eigen::Map<const Eigen::Array4d, 0, Eigen::InnerStride<4>>;

/// The valve's pressure-drop root per corner, √max(P_s − sgn(x_v)·P, 0) (model.md §3), or with
/// reverse flow sgn(drop)·√|drop|. Inlined into derivative() (3 % of a step when called).
[[gnu::always_inline]] inline Eigen::Array4d valve_flow_term(double supply_pa, bool reverse_flow,
                                                             const Eigen::Array4d& pressure_pa,
                                                             const Eigen::Array4d& spool_m) {
  const auto sign = [](const Eigen::Array4d& v) {
    return Eigen::Array4d((v > 0.0).cast<double>() - (v < 0.0).cast<double>());
  };
  const Eigen::Array4d drop = supply_pa - sign(spool_m) * pressure_pa;
  if (reverse_flow) return sign(drop) * drop.abs().sqrt();
  return (drop < 0.0).select(Eigen::Array4d::Zero(), drop).sqrt();
}

/// The ETDRK4 weights of a linear part z = λh (λ ≤ 0) over a step h, by the mean of their
/// closed forms on a circle of radius 1 around z (Kassam & Trefethen 2005): the closed forms
/// cancel catastrophically near z = 0, the contour mean does not.
template <typename Weights>
Weights exponential_weights(double z, double h) {
  constexpr int kPoints = 64;
  constexpr double kPi = 3.14159265358979323846;
  std::complex<double> q, f1, f2, f3;
  for (int k = 0; k < kPoints; ++k) {
    const std::complex<double> r =
        z + std::exp(std::complex<double>(0.0, kPi * (k + 0.5) / kPoints));
    const std::complex<double> e = std::exp(r);
    const std::complex<double> r3 = r * r * r;
    q += (std::exp(0.5 * r) - 1.0) / r;
    f1 += (-4.0 - r + e * (4.0 - 3.0 * r + r * r)) / r3;
    f2 += (2.0 + r + e * (r - 2.0)) / r3;
    f3 += (-4.0 - 3.0 * r - r * r + e * (4.0 - r)) / r3;
  }
  // The points come in conjugate pairs (upper half-circle mirrored): the mean is real.
  Weights w;
  w.e = std::exp(z);
  w.e_half = std::exp(0.5 * z);
  w.q = h * q.real() / kPoints;
  w.f1 = h * f1.real() / kPoints;
  w.f2 = h * f2.real() / kPoints;
  w.f3 = h * f3.real() / kPoints;
  return w;
}

double bump_stop_force_n(const BumpStopOptions& stop, double deflection_m) {
  const double excess = std::abs(deflection_m) - stop.travel_limit_m;
  return excess > 0.0 ? std::copysign(stop.stiffness_n_per_m * excess, deflection_m) : 0.0;
}
}  // namespace

Plant::Plant(const VehicleParams& vehicle, const RoadOptions& road, const PlantOptions& options)
    : vehicle_(vehicle), road_(road), options_(options) {
  init();
}

Plant::Plant(const VehicleParams& vehicle, std::shared_ptr<RoadSamples> road,
             const PlantOptions& options)
    : vehicle_(vehicle), road_(road->road()), options_(options), samples_(std::move(road)) {
  if (samples_->step_s() != options_.step_s) {
    throw std::invalid_argument("plant: the road was sampled at another step than the plant's");
  }
  init();
}

void Plant::init() {
  const VehicleParams& p = vehicle_;
  // The products α·A_p and α·G_b as derivative() evaluated them left to right (bit-identical).
  alpha_area_ = p.alpha_n_per_m5 * p.piston_area_m2;
  alpha_bypass_ = p.alpha_n_per_m5 * options_.bypass.conductance_m3_per_s_pa;
  // model.md's states are deviations from the static equilibrium.
  for (int i = 0; i < 4; ++i) {
    const auto c = static_cast<std::size_t>(i);
    static_load_n_[i] = p.static_tyre_load_n(c);
    corner_.lever_x_m[i] = p.lever_x_m(c);
    corner_.lever_y_m[i] = p.lever_y_m(c);
    corner_.spring_n_per_m[i] = p.spring_n_per_m[c];
    corner_.damper_ns_per_m[i] = p.damper_ns_per_m[c];
    corner_.tyre_n_per_m[i] = p.tyre_n_per_m[c];
    corner_.unsprung_mass_kg[i] = p.unsprung_mass_kg[c];
  }
  if (options_.bypass.enabled) {
    const double z = -p.alpha_n_per_m5 * options_.bypass.conductance_m3_per_s_pa * options_.step_s;
    bypass_weights_ = exponential_weights<ExponentialWeights>(z, options_.step_s);
  }
}

double Plant::strut_deflection_m(const State& x, int corner) const {
  const auto c = static_cast<std::size_t>(corner);
  const double zs = x[ix::kHeave] + vehicle_.lever_x_m(c) * small_angle_sin(x[ix::kPitch]) +
                    vehicle_.lever_y_m(c) * small_angle_sin(x[ix::kRoll]);
  return zs - x[ix::wheel_height(corner)];
}

State Plant::derivative(const State& x, const Eigen::Vector4d& u, const Eigen::Vector4d& zr) const {
  // The four corners side by side (Eigen arrays: two SSE2 registers of two corners each): each
  // lane does the scalar operations in the scalar order, correctly rounded as the scalar ones
  // (the target builds with -ffp-contract=off: no fused multiply-add), and the body's sums run
  // over the corners in order, so ẋ is the same bits as one corner at a time.
  using A4 = Eigen::Array4d;
  const VehicleParams& p = vehicle_;
  const double sin_pitch = small_angle_sin(x[ix::kPitch]);
  const double cos_pitch = small_angle_cos(x[ix::kPitch]);
  const double sin_roll = small_angle_sin(x[ix::kRoll]);
  const double cos_roll = small_angle_cos(x[ix::kRoll]);
  const A4 zu = Strided(x.data() + ix::wheel_height(0));
  const A4 vu = Strided(x.data() + ix::wheel_velocity(0));
  const A4 pressure = Strided(x.data() + ix::pressure(0));
  const A4 xv = Strided(x.data() + ix::spool(0));
  const A4 zs = x[ix::kHeave] + corner_.lever_x_m * sin_pitch + corner_.lever_y_m * sin_roll;
  const A4 vs = x[ix::kHeaveRate] + corner_.lever_x_m * cos_pitch * x[ix::kPitchRate] +
                corner_.lever_y_m * cos_roll * x[ix::kRollRate];
  A4 suspension = corner_.spring_n_per_m * (zs - zu) + corner_.damper_ns_per_m * (vs - vu);
  if (options_.bump_stop.enabled) {
    for (int i = 0; i < 4; ++i)
      suspension[i] += bump_stop_force_n(options_.bump_stop, zs[i] - zu[i]);
  }
  // Dynamic tyre force, k_u·(z_u − z_r); with lift-off it cannot exceed the static load.
  A4 tyre = corner_.tyre_n_per_m * (zu - zr.array());
  if (options_.tyre_lift_off) {
    const A4 static_load = static_load_n_.array();
    tyre = (static_load < tyre).select(static_load, tyre);
  }
  A4 wheel_acc, pressure_rate, spool_rate, body_force;
  if (options_.actuators_removed) {
    wheel_acc = (suspension - tyre) / corner_.unsprung_mass_kg;
    pressure_rate.setZero();
    spool_rate.setZero();
    body_force = -suspension;
  } else {
    const A4 actuator = p.piston_area_m2 * pressure;
    wheel_acc = (suspension - actuator - tyre) / corner_.unsprung_mass_kg;
    pressure_rate = -p.beta_per_s * pressure - alpha_area_ * (vs - vu) +
                    p.gamma_flow *
                        valve_flow_term(p.supply_pressure_pa, options_.reverse_flow, pressure, xv) *
                        xv;
    if (options_.bypass.enabled) {
      for (int i = 0; i < 4; ++i) {
        if (bypass_open_[static_cast<std::size_t>(i)])
          pressure_rate[i] -= alpha_bypass_ * pressure[i];
      }
    }
    spool_rate = (u.array() - xv) / p.spool_tau_s;
    body_force = actuator - suspension;
  }
  State dx;
  double force_sum = 0.0, pitch_moment = 0.0, roll_moment = 0.0;
  for (int i = 0; i < 4; ++i) {
    dx[ix::wheel_height(i)] = vu[i];
    dx[ix::wheel_velocity(i)] = wheel_acc[i];
    dx[ix::pressure(i)] = pressure_rate[i];
    dx[ix::spool(i)] = spool_rate[i];
    force_sum += body_force[i];
    pitch_moment += corner_.lever_x_m[i] * body_force[i];
    roll_moment += corner_.lever_y_m[i] * body_force[i];
  }
  dx[ix::kHeave] = x[ix::kHeaveRate];
  dx[ix::kHeaveRate] = force_sum / p.body_mass_kg;
  dx[ix::kPitch] = x[ix::kPitchRate];
  dx[ix::kPitchRate] = cos_pitch * pitch_moment / p.pitch_inertia_kgm2;
  dx[ix::kRoll] = x[ix::kRollRate];
  dx[ix::kRollRate] = cos_roll * roll_moment / p.roll_inertia_kgm2;
  return dx;
}

Plant::StageRoads Plant::stage_roads() {
  const double h = options_.step_s;
  const double t = time_s();
  StageRoads r;
  // The road at this step's start is the last step's end (saves a third of the road sines).
  r.start_m = cached_road_step_ == steps_ ? cached_road_ : road_.heights(t);
  if (!samples_ || !samples_->get(steps_, r.half_m, r.end_m)) {
    r.half_m = road_.heights(t + 0.5 * h);
    r.end_m = road_.heights(t + h);
    if (samples_) samples_->put(steps_, r.half_m, r.end_m);
  }
  return r;
}

void Plant::end_step(const Eigen::Vector4d& u, const StageRoads& r) {
  cached_road_ = r.end_m;
  cached_road_step_ = steps_ + 1;
  cached_road_t_s_ = time_s() + options_.step_s;
  last_u_ = u;
  ++steps_;
  if (options_.bump_stop.enabled) count_bump_stop_contacts();
}

template <std::size_t N>
void Plant::step_lanes(const std::array<Plant*, N>& plants,
                       const std::array<const Eigen::Vector4d*, N>& u) {
  std::array<StageRoads, N> r;
  for (std::size_t i = 0; i < N; ++i) r[i] = plants[i]->stage_roads();
  // Stage by stage over the plants: each plant's RK4 is a chain of dependent operations, and
  // the CPU overlaps independent chains. Each plant does its own operations in its own order.
  std::array<State, N> k1, k2, k3, k4;
  for (std::size_t i = 0; i < N; ++i) {
    const Plant& p = *plants[i];
    k1[i] = p.derivative(p.x_, *u[i], r[i].start_m);
  }
  for (std::size_t i = 0; i < N; ++i) {
    const Plant& p = *plants[i];
    k2[i] = p.derivative(p.x_ + 0.5 * p.options_.step_s * k1[i], *u[i], r[i].half_m);
  }
  for (std::size_t i = 0; i < N; ++i) {
    const Plant& p = *plants[i];
    k3[i] = p.derivative(p.x_ + 0.5 * p.options_.step_s * k2[i], *u[i], r[i].half_m);
  }
  for (std::size_t i = 0; i < N; ++i) {
    const Plant& p = *plants[i];
    k4[i] = p.derivative(p.x_ + p.options_.step_s * k3[i], *u[i], r[i].end_m);
  }
  for (std::size_t i = 0; i < N; ++i) {
    Plant& p = *plants[i];
    p.x_ += (p.options_.step_s / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    p.end_step(*u[i], r[i]);
  }
}

void Plant::step(const Eigen::Vector4d& u) {
  if (bypass_leaking()) {
    const StageRoads r = stage_roads();
    x_ = step_with_open_bypass(u, r.start_m, r.half_m, r.end_m);
    end_step(u, r);
  } else {
    step_lanes<1>({this}, {&u});
  }
}

void step_side_by_side(Plant& a, const Eigen::Vector4d& u_a, Plant& b, const Eigen::Vector4d& u_b) {
  if (a.bypass_leaking() || b.bypass_leaking()) {
    a.step(u_a);
    b.step(u_b);
  } else {
    Plant::step_lanes<2>({&a, &b}, {&u_a, &u_b});
  }
}

bool Plant::bypass_leaking() const {
  if (!options_.bypass.enabled || options_.actuators_removed) return false;
  for (bool open : bypass_open_)
    if (open) return true;
  return false;
}

State Plant::step_with_open_bypass(const Eigen::Vector4d& u, const Eigen::Vector4d& r0,
                                   const Eigen::Vector4d& r_half, const Eigen::Vector4d& r1) const {
  // Per state: the linear part L (−α·G_b on an open corner's pressure, 0 elsewhere) and its
  // weights; where L = 0 they are RK4's (e = 1, q = h/2, f1 = f2 = f3 = h/6).
  const double h = options_.step_s;
  const ExponentialWeights& b = bypass_weights_;
  State lin = State::Zero(), e = State::Ones(), e_half = State::Ones();
  State q = State::Constant(0.5 * h), f1 = State::Constant(h / 6.0);
  State f2 = State::Constant(h / 6.0), f3 = State::Constant(h / 6.0);
  for (int i = 0; i < 4; ++i) {
    if (!bypass_open_[static_cast<std::size_t>(i)]) continue;
    const int j = ix::pressure(i);
    lin[j] = -vehicle_.alpha_n_per_m5 * options_.bypass.conductance_m3_per_s_pa;
    e[j] = b.e;
    e_half[j] = b.e_half;
    q[j] = b.q;
    f1[j] = b.f1;
    f2[j] = b.f2;
    f3[j] = b.f3;
  }
  // N(x) = ẋ − L·x: everything but the leak, which the weights integrate exactly.
  const auto rest = [&](const State& x, const Eigen::Vector4d& road) {
    return State(derivative(x, u, road) - lin.cwiseProduct(x));
  };
  const State n1 = rest(x_, r0);
  const State a = e_half.cwiseProduct(x_) + q.cwiseProduct(n1);
  const State n2 = rest(a, r_half);
  const State bb = e_half.cwiseProduct(x_) + q.cwiseProduct(n2);
  const State n3 = rest(bb, r_half);
  const State c = e_half.cwiseProduct(a) + q.cwiseProduct(2.0 * n3 - n1);
  const State n4 = rest(c, r1);
  return e.cwiseProduct(x_) + f1.cwiseProduct(n1) + 2.0 * f2.cwiseProduct(n2 + n3) +
         f3.cwiseProduct(n4);
}

void Plant::count_bump_stop_contacts() {
  for (int i = 0; i < 4; ++i) {
    const auto c = static_cast<std::size_t>(i);
    const bool touching = std::abs(strut_deflection_m(x_, i)) > options_.bump_stop.travel_limit_m;
    if (touching && !in_contact_[c]) ++contacts_[c];
    in_contact_[c] = touching;
  }
}

CornerSignals Plant::corner_signals(const Eigen::Vector4d& zr) const {
  const VehicleParams& p = vehicle_;
  const Eigen::Array4d pressure = Strided(x_.data() + ix::pressure(0));
  const Eigen::Array4d xv = Strided(x_.data() + ix::spool(0));
  const Eigen::Array4d flow =
      valve_flow_term(p.supply_pressure_pa, options_.reverse_flow, pressure, xv);
  CornerSignals s;
  for (int i = 0; i < 4; ++i) {
    const auto c = static_cast<std::size_t>(i);
    const double zu = x_[ix::wheel_height(i)];
    double tyre = static_load_n_[i] + p.tyre_n_per_m[c] * (zr[i] - zu);
    if (options_.tyre_lift_off) tyre = std::max(tyre, 0.0);
    s.tyre_force_n[i] = tyre;
    s.deflection_m[i] = strut_deflection_m(x_, i);
    const bool removed = options_.actuators_removed;
    s.actuator_force_n[i] = removed ? 0.0 : p.piston_area_m2 * pressure[i];
    s.valve_flow_m3ps[i] = removed ? 0.0 : p.gamma_flow / p.alpha_n_per_m5 * flow[i] * xv[i];
  }
  s.static_tyre_load_n = static_load_n_;
  return s;
}

Outputs Plant::outputs() const {
  Outputs y;
  y << x_[ix::pressure(0)], x_[ix::pressure(1)], x_[ix::pressure(2)], x_[ix::pressure(3)],
      x_[ix::kHeave], x_[ix::kHeaveRate], x_[ix::kPitch], x_[ix::kPitchRate], x_[ix::kRoll],
      x_[ix::kRollRate];
  return y;
}

Eigen::Vector3d Plant::body_acceleration() const {
  return body_acceleration(road_now_m());
}

Eigen::Vector3d Plant::body_acceleration(const Eigen::Vector4d& road_now_m) const {
  const State dx = derivative(x_, last_u_, road_now_m);
  return {dx[ix::kHeaveRate], dx[ix::kPitchRate], dx[ix::kRollRate]};
}

}  // namespace sftc::plant
