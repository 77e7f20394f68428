#include "report/run_output.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <stdexcept>
#include <tuple>
#include <type_traits>

#include "experiment/controller_config.hpp"
#include "experiment/controller_variant.hpp"

namespace sftc::sil {
namespace {

using Json = nlohmann::ordered_json;

Json metrics_block(const Metrics& m) {
  Json j = Json::object();
  for (const MetricAxis& a : metric_axes()) {
    j[a.name] = {{"rms", (m.*a.member).rms}, {"peak", (m.*a.member).peak}};
  }
  return j;
}

/// A Real parameter as the shortest decimal that reads back to the same Real (7.48f → 7.48).
double as_decimal(double v) {
  if (!std::is_same_v<fw::Real, float>) return v;
  char buf[32];
  for (int digits = 6; digits <= 9; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (static_cast<double>(std::strtof(buf, nullptr)) == v) return std::strtod(buf, nullptr);
  }
  return v;
}

Json optional_number(const std::optional<double>& v) {
  return v ? Json(*v) : Json(nullptr);
}

double ratio(double value, double passive) {
  return value / passive;
}

Json ride_block(const RideResults& r) {
  Json j = Json::object();
  for (const auto& [name, value] : flatten(r)) j[name] = value;
  return j;
}

Json ride_ratios(const RideResults& run, const std::optional<RideResults>& reference) {
  if (!reference) return nullptr;
  Json j = Json::object();
  const auto ref = flatten(*reference);
  const auto own = flatten(run);
  for (std::size_t i = 0; i < own.size(); ++i) {
    if (own[i].first == "duration_s") continue;
    j[own[i].first] = own[i].second / ref[i].second;  // 0/0 and x/0: null (not finite)
  }
  return j;
}

/// The ride criteria (README "Metrics"), the two reference cars' and the ratios to them.
Json ride_json(const RunRecord& r) {
  Json j = Json::object();
  j["criteria"] = ride_block(*r.ride);
  j["conventional"] = r.ride_conventional ? ride_block(*r.ride_conventional) : Json(nullptr);
  j["locked"] = r.ride_locked ? ride_block(*r.ride_locked) : Json(nullptr);
  j["ratio_to_conventional"] = ride_ratios(*r.ride, r.ride_conventional);
  j["ratio_to_locked"] = ride_ratios(*r.ride, r.ride_locked);
  Json counts = Json::array();
  for (const std::int64_t c : r.ride->travel_histogram) counts.push_back(c);
  j["travel_histogram"] = {{"low_m", -kTravelHistogramHalfRange_m},
                           {"high_m", kTravelHistogramHalfRange_m},
                           {"counts", counts}};
  return j;
}

}  // namespace

Json metrics_json(const RunRecord& r) {
  Json j;
  j["scenario"] = r.scenario;
  j["controller"] = r.controller;
  j["seed"] = r.seed ? Json(*r.seed) : Json(nullptr);
  j["tau_s"] = r.tau_s;
  j["period_s"] = r.period_s;
  j["duration_s"] = r.duration_s;
  j["finite"] = r.finite;
  j["metrics"] = metrics_block(r.metrics);
  j["passive"] = metrics_block(r.passive);
  Json ratios = Json::object();
  for (const MetricAxis& a : metric_axes()) {
    ratios[a.name] = ratio((r.metrics.*a.member).rms, (r.passive.*a.member).rms);
  }
  j["ratio_to_passive"] = ratios;
  if (r.recovery) {
    j["recovery_s"] = {{"heave", optional_number(r.recovery->heave)},
                       {"pitch", optional_number(r.recovery->pitch)},
                       {"roll", optional_number(r.recovery->roll)}};
  } else {
    j["recovery_s"] = nullptr;
  }
  Json params = Json::object();
  for (const ControllerParamValue& p : controller_param_values(r.params)) {
    params[p.key] = p.is_flag ? Json(p.value != 0.0) : Json(as_decimal(p.value));
  }
  j["controller_params"] = params;
  if (r.ride) {
    j["controller_label"] = controller_variant_label(r.controller);
    j["ride"] = ride_json(r);
  }
  return j;
}

void write_run_files(const std::string& dir, const RunRecord& record, const Trace* trace,
                     bool binary_trace) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir + ": cannot create the output folder: " + ec.message());
  if (trace != nullptr && binary_trace) {
    write_whole_file((fs::path(dir) / "trace.bin").string(),
                     [&](std::ostream& o) { write_trace_binary(o, *trace); });
  } else if (trace != nullptr) {
    write_whole_file((fs::path(dir) / "trace.csv").string(),
                     [&](std::ostream& o) { write_trace_csv(o, *trace); });
  }
  write_whole_file((fs::path(dir) / "metrics.json").string(),
                   [&](std::ostream& o) { o << metrics_json(record).dump(2) << '\n'; });
}

TraceFileWriter::TraceFileWriter(const std::string& path, bool binary)
    : path_(path),
      binary_(binary),
      ring_(kRingRows),
      buffer_(new char[kBufferBytes]) {  // NOLINT(cppcoreguidelines-owning-memory): not cleared
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(fs::symlink_status(path, ec))) {
    throw std::runtime_error(path + ": cannot write the trace: a folder is there");
  }
  // Renamed at the end onto nothing, not over the last run's file: ext4 flushes a file that
  // replaces another (by rename or truncation) at once, on the run's critical path (10 % of a
  // 10 s run's wall time). A link at the path is replaced, as the bus harness does.
  fs::remove(path, ec);
  file_.emplace(path, WholeFile::Partial::kShared, buffer_.get(), kBufferBytes);
  if (binary_)
    write_trace_binary_header(file_->stream());
  else
    write_trace_csv_header(file_->stream());
  writer_ = std::thread([this] { write_behind(); });
}

TraceFileWriter::~TraceFileWriter() {
  stop_writer();  // then file_ removes its partial file unless finish() committed it
}

void TraceFileWriter::write_row(const TraceRow& row) {
  if (binary_)
    write_trace_binary_row(file_->stream(), row);
  else
    write_trace_csv_row(file_->stream(), row);
}

void TraceFileWriter::add(const TraceRow& row) {
  const std::size_t n = published_.load(std::memory_order_relaxed);
  if (!writer_.joinable()) {  // finished or stopped: nothing reads the ring any more
    write_row(row);
    published_.store(n + 1, std::memory_order_relaxed);
    written_.store(n + 1, std::memory_order_relaxed);
    return;
  }
  while (n - written_.load(std::memory_order_acquire) >= kRingRows) {  // the writer is behind
    wake_.notify_one();
    std::this_thread::yield();
  }
  ring_[n % kRingRows] = row;
  published_.store(n + 1, std::memory_order_release);
  if ((n + 1) % kWakeEvery == 0) wake_.notify_one();
}

void TraceFileWriter::write_behind() {
  for (;;) {
    const std::size_t ready = published_.load(std::memory_order_acquire);
    for (std::size_t w = written_.load(std::memory_order_relaxed); w < ready; ++w) {
      write_row(ring_[w % kRingRows]);
      written_.store(w + 1, std::memory_order_release);
    }
    std::unique_lock<std::mutex> lock(mutex_);
    if (stopping_ && written_.load() == published_.load(std::memory_order_acquire)) return;
    wake_.wait_for(lock, std::chrono::milliseconds(2), [&] {
      return stopping_ ||
             published_.load(std::memory_order_acquire) >= written_.load() + kWakeEvery;
    });
  }
}

void TraceFileWriter::stop_writer() {
  if (!writer_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_one();
  writer_.join();
}

void TraceFileWriter::finish() {
  stop_writer();  // the writer returns once every published row is written
  file_->commit();
}

namespace {
void print_ride_summary(std::ostream& out, const RunRecord& r) {
  char line[160];
  std::snprintf(line, sizeof line, "%-28s %12s %12s %8s %12s %8s\n", "ride criterion", "value",
                "conventional", "ratio", "locked", "ratio");
  out << line;
  const auto own = flatten(*r.ride);
  const auto conv = r.ride_conventional ? flatten(*r.ride_conventional) : decltype(own){};
  const auto lock = r.ride_locked ? flatten(*r.ride_locked) : decltype(own){};
  for (std::size_t i = 0; i < own.size(); ++i) {
    if (own[i].first == "duration_s") continue;
    const double c = conv.empty() ? std::nan("") : conv[i].second;
    const double l = lock.empty() ? std::nan("") : lock[i].second;
    const auto q = [&](double ref) {
      char b[24];
      const double v = own[i].second / ref;
      if (std::isfinite(v))
        std::snprintf(b, sizeof b, "%8.3f", v);
      else
        std::snprintf(b, sizeof b, "%8s", "-");
      return std::string(b);
    };
    std::snprintf(line, sizeof line, "%-28s %12.4e %12.4e %s %12.4e %s\n", own[i].first.c_str(),
                  own[i].second, c, q(c).c_str(), l, q(l).c_str());
    out << line;
  }
}
}  // namespace

void print_summary(std::ostream& out, const RunRecord& r) {
  char line[160];
  std::snprintf(line, sizeof line,
                "scenario %s, controller %s, seed %s, tau %.6g s, period %.6g s, %.6g s: %s\n",
                r.scenario.c_str(), controller_variant_label(r.controller).c_str(),
                r.seed ? std::to_string(*r.seed).c_str() : "- (deterministic)", r.tau_s, r.period_s,
                r.duration_s,
                r.finite ? "finite" : "NON-FINITE (diverged; metrics up to the divergence)");
  out << line;
  std::snprintf(line, sizeof line, "%-26s %12s %12s %8s\n", "metric", "value",
                r.ride ? "locked" : "passive", "ratio");
  out << line;
  for (const MetricAxis& a : metric_axes()) {
    const AxisMetric& m = r.metrics.*a.member;
    const AxisMetric& p = r.passive.*a.member;
    for (const auto& [what, v, pv] :
         {std::tuple{"rms", m.rms, p.rms}, std::tuple{"peak", m.peak, p.peak}}) {
      const std::string label = std::string(a.name) + " " + what + " [" + a.unit + "]";
      const double q = ratio(v, pv);
      std::snprintf(
          line, sizeof line,
          std::abs(q) < 1e3 ? "%-26s %12.4e %12.4e %8.3f\n" : "%-26s %12.4e %12.4e %8.2e\n",
          label.c_str(), v, pv, q);
      out << line;
    }
  }
  if (r.recovery) {
    const auto fmt = [](const std::optional<double>& v) {
      char b[32];
      if (!v) return std::string("never");
      std::snprintf(b, sizeof b, "%.3f s", *v);
      return std::string(b);
    };
    out << "recovery (|y - y_nominal| <= 10 % of passive peak to the end): heave "
        << fmt(r.recovery->heave) << ", pitch " << fmt(r.recovery->pitch) << ", roll "
        << fmt(r.recovery->roll) << '\n';
  }
  if (r.ride) print_ride_summary(out, r);
}

}  // namespace sftc::sil
