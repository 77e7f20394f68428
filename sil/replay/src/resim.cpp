#include "replay/resim.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/lockstep_ecu.hpp"
#include "protocol/signal.hpp"
#include "protocol/suspension_dbc.hpp"

namespace sftc::replay {
namespace {

/// The port EcuApp::run_cycle sends to: keeps every frame, receives nothing.
class CapturePort final : public hal::CanPort {
 public:
  hal::ErrorCode send(const hal::CanFrame& frame) override {
    if (!hal::frame_is_valid(frame)) return hal::ErrorCode::kInvalidFrame;
    sent.push_back(frame);
    ++counters_.tx;
    return hal::ErrorCode::kOk;
  }
  hal::ErrorCode receive(hal::CanFrame& /*frame*/) override { return hal::ErrorCode::kEmpty; }
  hal::BusState state() const override { return hal::BusState::kErrorActive; }
  const hal::CanCounters& counters() const override { return counters_; }

  std::vector<hal::CanFrame> sent;

 private:
  hal::CanCounters counters_;
};

struct Stamped {
  double t_s;  ///< since the log's first frame
  hal::CanFrame frame;
};

bool is_crc(const protocol::SignalDescriptor& s) {
  const std::string name = s.name;
  return name.size() >= 4 && name.compare(name.size() - 4, 4, "_Crc") == 0;
}

bool same_bytes(const hal::CanFrame& a, const hal::CanFrame& b) {
  if (a.len != b.len || a.fd != b.fd || a.brs != b.brs || a.extended != b.extended) return false;
  for (std::uint8_t i = 0; i < a.len; ++i) {
    if (a.data[i] != b.data[i]) return false;
  }
  return true;
}

void note_divergence(ResimReport& r, double t, const std::string& what) {
  if (!r.first_divergence_s || t < *r.first_divergence_s) {
    r.first_divergence_s = t;
    r.first_divergence = what;
  }
}

/// Compares the n-th produced with the n-th logged frame of one message.
void compare(const protocol::FrameDescriptor& d, const std::vector<Stamped>& produced,
             const std::vector<Stamped>& logged, const ResimOptions& o, ResimReport& r) {
  const std::size_t first_signal = r.signals.size();
  for (std::size_t i = 0; i < d.signal_count; ++i) {
    const auto& s = d.signals[i];
    if (is_crc(s)) continue;
    SignalDeviation dev;
    dev.message = d.name;
    dev.signal = s.name;
    dev.unit = s.unit;
    dev.scale = s.scale;
    const auto it = o.tolerance_abs.find(s.name);
    dev.tolerance = it != o.tolerance_abs.end() ? it->second : o.tolerance_lsb * s.scale;
    r.signals.push_back(dev);
  }
  const std::size_t n = std::min(produced.size(), logged.size());
  for (std::size_t k = 0; k < n; ++k) {
    const hal::CanFrame& a = produced[k].frame;
    const hal::CanFrame& b = logged[k].frame;
    const double t = logged[k].t_s;
    ++r.compared;
    if (same_bytes(a, b)) {
      ++r.identical;
      continue;
    }
    if (b.len != d.length_bytes) {
      ++r.length_mismatch;
      note_divergence(r, t, std::string(d.name) + " length " + std::to_string(b.len) + " in the log");
      continue;
    }
    std::size_t j = first_signal;
    for (std::size_t i = 0; i < d.signal_count; ++i) {
      const auto& s = d.signals[i];
      if (is_crc(s)) continue;
      SignalDeviation& dev = r.signals[j++];
      const std::int64_t ra = protocol::read_raw(s, a.data.data(), a.len);
      const std::int64_t rb = protocol::read_raw(s, b.data.data(), b.len);
      if (ra == rb) continue;
      const double raw_diff = std::fabs(static_cast<double>(ra) - static_cast<double>(rb));
      const double abs = raw_diff * s.scale;
      if (!dev.first_divergence_s) dev.first_divergence_s = t;
      note_divergence(r, t, dev.signal);
      if (abs > dev.max_abs) {
        dev.max_abs = abs;
        dev.time_of_max_s = t;
      }
      const auto it = o.tolerance_abs.find(s.name);
      const bool beyond = it != o.tolerance_abs.end() ? abs > it->second : raw_diff > o.tolerance_lsb;
      if (beyond && !dev.first_beyond_s) dev.first_beyond_s = t;
    }
  }
  if (produced.size() != logged.size()) {
    const double t = produced.size() > logged.size() ? produced[n].t_s : logged[n].t_s;
    std::string what = std::string(d.name) + ": " + std::to_string(logged.size()) + " in the log, " +
                       std::to_string(produced.size()) + " resimulated";
    if (!r.count_mismatch.empty()) r.count_mismatch += "; ";
    r.count_mismatch += what;
    note_divergence(r, t, std::string(d.name) + " frame count");
  }
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

}  // namespace

bool ResimReport::beyond_tolerance() const {
  if (!count_mismatch.empty() || length_mismatch > 0) return true;
  for (const auto& s : signals) {
    if (s.first_beyond_s) return true;
  }
  return false;
}

ResimReport resimulate(const std::vector<sil::LoggedFrame>& log, const fw::ControllerParams& params,
                       const ResimOptions& options) {
  ResimReport r;
  r.frames_in_log = log.size();
  if (log.empty()) return r;
  std::uint64_t t0 = log.front().time_ns;
  for (const auto& f : log) t0 = std::min(t0, f.time_ns);
  const auto since_start = [t0](std::uint64_t t) {
    return (static_cast<double>(t) - static_cast<double>(t0)) * 1e-9;
  };
  std::uint64_t t1 = t0;
  for (const auto& f : log) t1 = std::max(t1, f.time_ns);
  r.log_span_s = since_start(t1);

  const std::uint32_t command_id = protocol::dbc::kValveCommand.can_id;
  const std::uint32_t status_id = protocol::dbc::kEcuStatus.can_id;

  app::EcuApp ecu(params, app::SupervisorConfig{});
  app::LockstepEcu lockstep(ecu, app::period_us_of(params));
  CapturePort port;
  std::vector<Stamped> produced_cmd, produced_sts, logged_cmd, logged_sts;
  for (auto* v : {&produced_cmd, &logged_cmd}) v->reserve(log.size() / 3 + 1);
  for (auto* v : {&produced_sts, &logged_sts}) v->reserve(log.size() / 30 + 1);
  // In the log's order, which is the order the recorder received the frames in: a recorder's
  // kernel timestamps can step back by some us between frames of one burst (seen on udp, where
  // sorting by them fed a SYNC before its SENSORS), so they only date the frames.
  for (const sil::LoggedFrame& lf : log) {
    if (!options.iface.empty() && lf.iface != options.iface) continue;
    const hal::CanFrame& f = lf.frame;
    const double t = since_start(lf.time_ns);
    const bool ecu_output = !f.extended && (f.id == command_id || f.id == status_id);
    if (ecu_output && !f.error && !f.rtr) {
      (f.id == command_id ? logged_cmd : logged_sts).push_back({t, f});
      continue;
    }
    if (f.error || f.rtr) {
      ++r.not_delivered;
      continue;
    }
    ++r.fed;
    port.sent.clear();
    if (!lockstep.on_frame(f, port)) continue;
    ++r.cycles;
    for (const auto& out : port.sent) {
      if (out.id == command_id) produced_cmd.push_back({t, out});
      if (out.id == status_id) produced_sts.push_back({t, out});
    }
  }
  r.logged_commands = logged_cmd.size();
  r.produced_commands = produced_cmd.size();
  r.logged_status = logged_sts.size();
  r.produced_status = produced_sts.size();
  compare(protocol::dbc::kValveCommand, produced_cmd, logged_cmd, options, r);
  compare(protocol::dbc::kEcuStatus, produced_sts, logged_sts, options, r);
  r.ecu = ecu.counters();
  return r;
}

std::string format_report(const ResimReport& r, const std::string& log_name) {
  std::ostringstream o;
  o << "sftc-replay resim: " << log_name << ": " << r.frames_in_log << " frames over " << fmt("%.3f", r.log_span_s)
    << " s; " << r.fed << " fed to the ECU (" << r.ecu.sensor_frames << " SENSORS accepted), " << r.cycles
    << " cycles; VALVE_CMD " << r.logged_commands << " logged / " << r.produced_commands
    << " resimulated, ECU_STATUS " << r.logged_status << " / " << r.produced_status << "\n";
  if (r.not_delivered > 0) {
    o << "  " << r.not_delivered << " error/remote frames not fed (a CAN port never delivers them)\n";
  }
  char line[256];
  std::snprintf(line, sizeof line, "  %-22s %14s %10s %16s %14s  %s\n", "signal", "max |dev|", "at [s]",
                "first diverg [s]", "tolerance", "verdict");
  o << line;
  for (const auto& s : r.signals) {
    const std::string at = s.max_abs > 0 ? fmt("%.6f", s.time_of_max_s) : "-";
    const std::string first = s.first_divergence_s ? fmt("%.6f", *s.first_divergence_s) : "-";
    std::snprintf(line, sizeof line, "  %-22s %14.6g %10s %16s %14.6g  %s%s%s\n", s.signal.c_str(), s.max_abs, at.c_str(),
                  first.c_str(), s.tolerance, s.first_beyond_s ? "BEYOND" : "ok", s.unit.empty() ? "" : "  ",
                  s.unit.c_str());
    o << line;
  }
  if (!r.count_mismatch.empty()) o << "  frame counts differ: " << r.count_mismatch << "\n";
  if (r.length_mismatch > 0) o << "  " << r.length_mismatch << " logged ECU frames have another length than the DBC's\n";
  if (r.bit_identical()) {
    o << "result: bit-identical (" << r.identical << " of " << r.compared << " frames byte-equal)\n";
  } else {
    o << "result: " << (r.beyond_tolerance() ? "BEYOND TOLERANCE" : "within tolerance") << "; "
      << r.identical << " of " << r.compared << " frames byte-equal; first divergence at "
      << fmt("%.6f", r.first_divergence_s.value_or(0)) << " s (" << r.first_divergence << ")\n";
  }
  return o.str();
}

std::string report_json(const ResimReport& r, const std::string& log_name) {
  nlohmann::json j;
  j["log"] = log_name;
  j["frames_in_log"] = r.frames_in_log;
  j["log_span_s"] = r.log_span_s;
  j["fed"] = r.fed;
  j["not_delivered"] = r.not_delivered;
  j["cycles"] = r.cycles;
  j["valve_cmd"] = {{"logged", r.logged_commands}, {"resimulated", r.produced_commands}};
  j["ecu_status"] = {{"logged", r.logged_status}, {"resimulated", r.produced_status}};
  j["frames_compared"] = r.compared;
  j["frames_identical"] = r.identical;
  j["bit_identical"] = r.bit_identical();
  j["beyond_tolerance"] = r.beyond_tolerance();
  j["count_mismatch"] = r.count_mismatch;
  j["length_mismatch"] = r.length_mismatch;
  j["first_divergence_s"] = r.first_divergence_s ? nlohmann::json(*r.first_divergence_s) : nlohmann::json();
  j["first_divergence"] = r.first_divergence;
  auto& sig = j["signals"];
  sig = nlohmann::json::array();
  for (const auto& s : r.signals) {
    sig.push_back({{"message", s.message},
                   {"signal", s.signal},
                   {"unit", s.unit},
                   {"max_abs", s.max_abs},
                   {"time_of_max_s", s.time_of_max_s},
                   {"tolerance", s.tolerance},
                   {"first_divergence_s", s.first_divergence_s ? nlohmann::json(*s.first_divergence_s) : nlohmann::json()},
                   {"first_beyond_s", s.first_beyond_s ? nlohmann::json(*s.first_beyond_s) : nlohmann::json()}});
  }
  j["ecu_counters"] = {{"sensor_frames", r.ecu.sensor_frames}, {"bad_crc", r.ecu.bad_crc},
                       {"bad_counter", r.ecu.bad_counter},     {"out_of_range", r.ecu.out_of_range},
                       {"missed_cycles", r.ecu.missed_cycles}, {"commands_sent", r.ecu.commands_sent}};
  return j.dump(2) + "\n";
}

}  // namespace sftc::replay
