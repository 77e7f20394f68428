#include "replay/resim.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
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

/// Compares the n-th produced with the n-th logged frame of one message, as both arrive: only the
/// frames one side is ahead by are held (at most kMaxLag; a side further ahead is a count mismatch
/// whatever follows, so its surplus is counted, not kept).
class MessageComparison {
 public:
  static constexpr std::size_t kMaxLag = 1U << 16;

  MessageComparison(const protocol::FrameDescriptor& d, const ResimOptions& o, ResimReport& r)
      : d_(d), o_(o), r_(r), first_signal_(r.signals.size()) {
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
  }
  void produced(double t, const hal::CanFrame& f) { add(produced_, n_produced_, t, f); }
  void logged(double t, const hal::CanFrame& f) { add(logged_, n_logged_, t, f); }
  std::size_t produced_count() const { return n_produced_; }
  std::size_t logged_count() const { return n_logged_; }

  void finish() {
    if (n_produced_ == n_logged_) return;
    const double t = first_unmatched_
                         ? *first_unmatched_
                         : (!produced_.empty() ? produced_.front().t_s : logged_.front().t_s);
    std::string what = std::string(d_.name) + ": " + std::to_string(n_logged_) + " in the log, " +
                       std::to_string(n_produced_) + " resimulated";
    if (!r_.count_mismatch.empty()) r_.count_mismatch += "; ";
    r_.count_mismatch += what;
    note_divergence(r_, t, std::string(d_.name) + " frame count");
  }

 private:
  void add(std::deque<Stamped>& side, std::size_t& count, double t, const hal::CanFrame& f) {
    ++count;
    if (side.size() >= kMaxLag) {
      if (!first_unmatched_) first_unmatched_ = side.front().t_s;
      return;
    }
    side.push_back({t, f});
    while (!produced_.empty() && !logged_.empty() && !first_unmatched_) {
      compare(produced_.front().frame, logged_.front().frame, logged_.front().t_s);
      produced_.pop_front();
      logged_.pop_front();
    }
  }

  void compare(const hal::CanFrame& a, const hal::CanFrame& b, double t) {
    const protocol::FrameDescriptor& d = d_;
    ResimReport& r = r_;
    ++r.compared;
    if (same_bytes(a, b)) {
      ++r.identical;
      return;
    }
    if (b.len != d.length_bytes) {
      ++r.length_mismatch;
      note_divergence(r, t,
                      std::string(d.name) + " length " + std::to_string(b.len) + " in the log");
      return;
    }
    std::size_t j = first_signal_;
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
      const auto it = o_.tolerance_abs.find(s.name);
      const bool beyond =
          it != o_.tolerance_abs.end() ? abs > it->second : raw_diff > o_.tolerance_lsb;
      if (beyond && !dev.first_beyond_s) dev.first_beyond_s = t;
    }
  }

  const protocol::FrameDescriptor& d_;
  const ResimOptions& o_;
  ResimReport& r_;
  std::size_t first_signal_;
  std::deque<Stamped> produced_, logged_;
  std::size_t n_produced_ = 0, n_logged_ = 0;
  std::optional<double> first_unmatched_;
};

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

struct Resimulation::State {
  State(const fw::ControllerParams& params, const ResimOptions& o)
      : options(o),
        ecu(params, app::SupervisorConfig{}),
        lockstep(ecu, app::period_us_of(params)),
        cmd(protocol::dbc::kValveCommand, options, report),
        sts(protocol::dbc::kEcuStatus, options, report) {}
  ResimOptions options;
  ResimReport report;
  app::EcuApp ecu;
  app::LockstepEcu lockstep;
  CapturePort port;
  MessageComparison cmd, sts;
  std::optional<std::uint64_t> t0;
  std::uint64_t t1 = 0;
};

Resimulation::Resimulation(const fw::ControllerParams& params, const ResimOptions& options,
                           std::optional<std::uint64_t> t0_ns)
    : s_(std::make_unique<State>(params, options)) {
  s_->t0 = t0_ns;
}
Resimulation::~Resimulation() = default;

void Resimulation::feed(const sil::LoggedFrame& lf) {
  State& s = *s_;
  ResimReport& r = s.report;
  ++r.frames_in_log;
  if (!s.t0) s.t0 = lf.time_ns;
  s.t1 = r.frames_in_log == 1 ? lf.time_ns : std::max(s.t1, lf.time_ns);
  if (!s.options.iface.empty() && lf.iface != s.options.iface) return;
  // In the log's order, which is the order the recorder received the frames in: a recorder's
  // kernel timestamps can step back by some us between frames of one burst (seen on udp, where
  // sorting by them fed a SYNC before its SENSORS), so they only date the frames.
  const hal::CanFrame& f = lf.frame;
  const double t = (static_cast<double>(lf.time_ns) - static_cast<double>(*s.t0)) * 1e-9;
  const std::uint32_t command_id = protocol::dbc::kValveCommand.can_id;
  const std::uint32_t status_id = protocol::dbc::kEcuStatus.can_id;
  const bool ecu_output = !f.extended && (f.id == command_id || f.id == status_id);
  if (ecu_output && !f.error && !f.rtr) {
    if (f.id == command_id) {
      s.cmd.logged(t, f);
    } else {
      s.sts.logged(t, f);
    }
    return;
  }
  if (f.error || f.rtr) {
    ++r.not_delivered;
    return;
  }
  ++r.fed;
  s.port.sent.clear();
  if (!s.lockstep.on_frame(f, s.port)) return;
  ++r.cycles;
  for (const auto& out : s.port.sent) {
    if (out.id == command_id) s.cmd.produced(t, out);
    if (out.id == status_id) s.sts.produced(t, out);
  }
}

ResimReport Resimulation::finish() {
  State& s = *s_;
  ResimReport& r = s.report;
  if (s.t0) r.log_span_s = (static_cast<double>(s.t1) - static_cast<double>(*s.t0)) * 1e-9;
  r.logged_commands = s.cmd.logged_count();
  r.produced_commands = s.cmd.produced_count();
  r.logged_status = s.sts.logged_count();
  r.produced_status = s.sts.produced_count();
  s.cmd.finish();
  s.sts.finish();
  r.ecu = s.ecu.counters();
  return r;
}

ResimReport resimulate(const std::vector<sil::LoggedFrame>& log, const fw::ControllerParams& params,
                       const ResimOptions& options) {
  std::optional<std::uint64_t> t0;
  for (const auto& f : log) t0 = t0 ? std::min(*t0, f.time_ns) : f.time_ns;
  Resimulation resim(params, options, t0);
  for (const auto& f : log) resim.feed(f);
  return resim.finish();
}

std::string format_report(const ResimReport& r, const std::string& log_name) {
  std::ostringstream o;
  o << "sftc-replay resim: " << log_name << ": " << r.frames_in_log << " frames over "
    << fmt("%.3f", r.log_span_s) << " s; " << r.fed << " fed to the ECU (" << r.ecu.sensor_frames
    << " SENSORS accepted), " << r.cycles << " cycles; VALVE_CMD " << r.logged_commands
    << " logged / " << r.produced_commands << " resimulated, ECU_STATUS " << r.logged_status
    << " / " << r.produced_status << "\n";
  if (r.not_delivered > 0) {
    o << "  " << r.not_delivered
      << " error/remote frames not fed (a CAN port never delivers them)\n";
  }
  char line[256];
  std::snprintf(line, sizeof line, "  %-22s %14s %10s %16s %14s  %s\n", "signal", "max |dev|",
                "at [s]", "first diverg [s]", "tolerance", "verdict");
  o << line;
  for (const auto& s : r.signals) {
    const std::string at = s.max_abs > 0 ? fmt("%.6f", s.time_of_max_s) : "-";
    const std::string first = s.first_divergence_s ? fmt("%.6f", *s.first_divergence_s) : "-";
    std::snprintf(line, sizeof line, "  %-22s %14.6g %10s %16s %14.6g  %s%s%s\n", s.signal.c_str(),
                  s.max_abs, at.c_str(), first.c_str(), s.tolerance,
                  s.first_beyond_s ? "BEYOND" : "ok", s.unit.empty() ? "" : "  ", s.unit.c_str());
    o << line;
  }
  if (!r.count_mismatch.empty()) o << "  frame counts differ: " << r.count_mismatch << "\n";
  if (r.length_mismatch > 0)
    o << "  " << r.length_mismatch << " logged ECU frames have another length than the DBC's\n";
  if (r.bit_identical()) {
    o << "result: bit-identical (" << r.identical << " of " << r.compared
      << " frames byte-equal)\n";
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
  j["first_divergence_s"] =
      r.first_divergence_s ? nlohmann::json(*r.first_divergence_s) : nlohmann::json();
  j["first_divergence"] = r.first_divergence;
  auto& sig = j["signals"];
  sig = nlohmann::json::array();
  for (const auto& s : r.signals) {
    sig.push_back(
        {{"message", s.message},
         {"signal", s.signal},
         {"unit", s.unit},
         {"max_abs", s.max_abs},
         {"time_of_max_s", s.time_of_max_s},
         {"tolerance", s.tolerance},
         {"first_divergence_s",
          s.first_divergence_s ? nlohmann::json(*s.first_divergence_s) : nlohmann::json()},
         {"first_beyond_s",
          s.first_beyond_s ? nlohmann::json(*s.first_beyond_s) : nlohmann::json()}});
  }
  j["ecu_counters"] = {
      {"sensor_frames", r.ecu.sensor_frames}, {"bad_crc", r.ecu.bad_crc},
      {"bad_counter", r.ecu.bad_counter},     {"out_of_range", r.ecu.out_of_range},
      {"missed_cycles", r.ecu.missed_cycles}, {"commands_sent", r.ecu.commands_sent}};
  return j.dump(2) + "\n";
}

}  // namespace sftc::replay
