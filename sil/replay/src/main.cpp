// sftc-replay: recorded CAN logs (candump -L or Vector ASC) against the firmware and the bus.
//   resim   re-run the firmware ECU on a log's sensor traffic, compare its frames with the log's
//   play    canplayer-like playback onto a SocketCAN interface or the loopback transport
//   decode  physical signal values through a DBC, as CSV
//   convert any supported log to candump -L
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>

#include "canlog/can_log.hpp"
#include "canlog/frame_sink.hpp"
#include "canlog/frame_source.hpp"
#include "experiment/experiment.hpp"
#include "experiment/run_options.hpp"
#include "replay/decode.hpp"
#include "replay/play.hpp"
#include "replay/resim.hpp"

using namespace sftc;

namespace {

/// An output written to PATH.partial and renamed over PATH once flushed and closed: the file is
/// whole or not there, and a failed write (a full device) is an error, not a silent success.
/// Devices (/dev/stdout, /dev/full) are written in place: they cannot be renamed over.
class OutputFile {
 public:
  explicit OutputFile(std::string path) : path_(std::move(path)) {
    std::error_code ec;
    in_place_ = std::filesystem::exists(path_, ec) && !std::filesystem::is_regular_file(path_, ec);
    out_.open(in_place_ ? path_ : path_ + ".partial", std::ios::binary | std::ios::trunc);
  }
  ~OutputFile() {
    if (!committed_ && !in_place_) {
      out_.close();
      std::error_code ec;
      std::filesystem::remove(path_ + ".partial", ec);
    }
  }
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  std::ostream& stream() { return out_; }
  bool opened() const { return out_.is_open(); }
  /// Flush, close and rename; false (with the reason in `error`) if any byte was not written.
  bool commit(std::string& error) {
    out_.flush();
    const bool written = out_.good();
    out_.close();
    if (!written || out_.fail()) {
      error = path_ + ": write failed (" + std::strerror(errno) + ")";
      return false;
    }
    committed_ = true;
    if (in_place_) return true;
    std::error_code ec;
    std::filesystem::rename(path_ + ".partial", path_, ec);
    if (ec) error = path_ + ": " + ec.message();
    return !ec;
  }

 private:
  std::string path_;
  std::ofstream out_;
  bool in_place_ = false;
  bool committed_ = false;
};

/// A number in [lo, hi]; unlike CLI::Range, NaN fails (it passes no comparison).
CLI::Validator finite_in(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) {
        double v = 0;
        const bool ok = CLI::detail::lexical_cast(text, v) && v >= lo && v <= hi;
        return ok ? std::string()
                  : "expects a number in [" + CLI::detail::to_string(lo) + ", " +
                        CLI::detail::to_string(hi) + "], got " + text;
      },
      "NUMBER in [" + CLI::detail::to_string(lo) + ", " + CLI::detail::to_string(hi) + "]");
}

constexpr const char* kExit =
    "Exit status: 0 ok, 1 beyond tolerance (resim) / frames refused (play) / frames not decoded "
    "with "
    "--strict (decode), 2 usage or input error (the message names file and line).";

/// A progress line on stderr for long logs, only when stderr is a terminal.
class Progress {
 public:
  explicit Progress(const sil::FrameSource& source) : source_(source), tty_(isatty(2) != 0) {}
  void tick() {
    if (!tty_ || (++frames_ & 0xFFFFU) != 0U) return;
    std::fprintf(stderr, "\r%s: %zu frames, %.1f MB read", source_.name().c_str(), frames_,
                 static_cast<double>(source_.offset()) / 1e6);
    shown_ = true;
  }
  void done() {
    if (shown_) std::fprintf(stderr, "\r\033[K");
  }

 private:
  const sil::FrameSource& source_;
  bool tty_;
  std::size_t frames_ = 0;
  bool shown_ = false;
};

/// What the reader passed over, on stderr (never an error).
void report_skipped(const sil::FrameSource& source, const char* command) {
  const sil::LogStats& s = source.stats();
  if (s.dropcount_lines > 0) {
    std::cerr << "sftc-replay " << command << ": " << source.name() << ": " << s.dropcount_lines
              << " DROPCOUNT lines skipped: the recorder lost " << s.dropped_frames << " frames\n";
  }
  if (s.skipped_events > 0) {
    std::cerr << "sftc-replay " << command << ": " << source.name() << ": " << s.skipped_events
              << " event lines without a frame skipped\n";
  }
  if (s.unknown_objects > 0) {
    std::cerr << "sftc-replay " << command << ": " << source.name() << ": " << s.unknown_objects
              << " BLF objects of other types skipped\n";
  }
}

bool split_key_value(const std::string& kv, std::string& key, std::string& value) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == kv.size()) return false;
  key = kv.substr(0, eq);
  value = kv.substr(eq + 1);
  return true;
}

struct ResimCli {
  std::string log;
  sil::RunOptions run;
  std::string controller;
  std::uint64_t seed = 1;
  double duration = 0;
  std::vector<std::string> tolerances;
  double tolerance_lsb = 0;
  std::string iface, json;
  bool quiet = false;
  CLI::Option* o_controller = nullptr;

  void add_to(CLI::App& app) {
    app.add_option("LOG", log, "candump -L or ASC log (- = stdin)")->required();
    run.scenario = "nominal";
    app.add_option("--scenario", run.scenario,
                   "scenario name or TOML file the log was recorded with (its controller and "
                   "gains; default nominal)");
    o_controller = app.add_option(
        "--controller", controller,
        "controller variant (default: the scenario file's, else apid-smc as sftc-ecu)");
    app.add_option("--seed", seed, "accepted as sftc-ecu takes it (the ECU does not use it)");
    app.add_option("--duration", duration, "accepted as sftc-ecu takes it (the log decides)");
    app.add_option("--tau", run.tau_s, "spool time constant [s] (default 1/30)");
    app.add_option("--period", run.period_s, "control period [s] (default 1e-3)");
    app.add_option("--set", run.sets, "controller parameter override key=value (repeatable)")
        ->allow_extra_args(false);
    app.add_option("--tol-lsb", tolerance_lsb,
                   "tolerance of every signal in steps of its DBC resolution (default 0: exact; "
                   "0..1e6)")
        ->check(finite_in(0.0, 1e6));
    app.add_option("--tol", tolerances,
                   "per-signal tolerance SIGNAL=VALUE in physical units (repeatable)")
        ->allow_extra_args(false);
    app.add_option("--iface", iface, "only frames of this log interface (default all)");
    app.add_option("--json", json, "also write the report as JSON to this file");
    app.add_flag("--quiet", quiet, "only the result line");
  }
};

int resim_command(ResimCli& c) {
  if (*c.o_controller) {
    c.run.controller = c.controller;
  } else {
    // sftc-ecu's default, unless the scenario file names its controller.
    try {
      (void)sil::resolve_experiment(c.run);
    } catch (const std::exception&) {
      c.run.controller = "apid-smc";
    }
  }
  sil::Experiment e;
  try {
    e = sil::resolve_experiment(c.run);
  } catch (const std::exception& err) {  // UsageError, ScenarioFileError
    std::cerr << "error: " << err.what() << "\n";
    return 2;
  }
  replay::ResimOptions o;
  o.tolerance_lsb = c.tolerance_lsb;
  o.iface = c.iface;
  for (const auto& t : c.tolerances) {
    std::string key, value;
    char* end = nullptr;
    if (!split_key_value(t, key, value) || (std::strtod(value.c_str(), &end), *end != '\0')) {
      std::cerr << "sftc-replay resim: --tol " << t
                << ": expected SIGNAL=VALUE (e.g. CMD_SpoolFr=1e-5)\n";
      return 2;
    }
    o.tolerance_abs[key] = std::strtod(value.c_str(), nullptr);
  }
  const auto t_start = std::chrono::steady_clock::now();
  std::string error;
  auto source = sil::open_frame_source(c.log, error);
  if (!source) {
    std::cerr << "sftc-replay: " << error << "\n";
    return 2;
  }
  replay::Resimulation resim(e.params, o);
  Progress progress(*source);
  sil::LoggedFrame frame;
  while (source->next(frame)) {
    progress.tick();
    resim.feed(frame);
  }
  progress.done();
  if (!source->error().empty()) {
    std::cerr << "sftc-replay: " << source->error() << "\n";
    return 2;
  }
  report_skipped(*source, "resim");
  const replay::ResimReport r = resim.finish();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  for (const auto& [name, value] : o.tolerance_abs) {
    bool known = false;
    for (const auto& s : r.signals) known = known || s.signal == name;
    if (!known) {
      std::cerr << "sftc-replay resim: --tol " << name
                << ": no such signal in VALVE_CMD or ECU_STATUS\n";
      return 2;
    }
  }
  std::string text = replay::format_report(r, c.log);
  if (c.quiet) text = text.substr(text.rfind("result:"));
  std::cout << text;
  // Real time is the simulated time the cycles stand for (a lockstep log's own span says how
  // fast the recording ran, not how long the drive was).
  const double simulated = static_cast<double>(r.cycles) * e.period_s;
  char speed[200];
  std::snprintf(speed, sizeof speed,
                "speed: %zu cycles = %.3f s of control time (log span %.3f s) in %.4f s (read + "
                "resimulate) = %.0fx "
                "real time\n",
                r.cycles, simulated, r.log_span_s, wall, wall > 0 ? simulated / wall : 0.0);
  std::cout << speed;
  if (!c.json.empty()) {
    OutputFile j(c.json);
    j.stream() << replay::report_json(r, c.log);
    if (std::string why; !j.opened() || !j.commit(why)) {
      std::cerr << "sftc-replay resim: cannot write " << (why.empty() ? c.json : why) << "\n";
      return 2;
    }
  }
  if (r.cycles == 0) {
    std::cerr << "sftc-replay resim: " << c.log
              << ": no SYNC frame the ECU accepted, nothing was resimulated\n";
    return 2;
  }
  return r.beyond_tolerance() ? 1 : 0;
}

int convert_command(const std::string& in_path, const std::string& out_path,
                    const std::string& format, const std::vector<std::string>& maps) {
  std::map<std::string, std::string> rename;  // --map: a log's channel "1" -> interface "can0"
  for (const auto& m : maps) {
    std::string key, value;
    if (!split_key_value(m, key, value)) {
      std::cerr << "sftc-replay convert: --map " << m
                << ": expected CHANNEL=IFACE (e.g. 1=can0, or vcan0=2)\n";
      return 2;
    }
    rename[key] = value;
  }
  std::string error;
  auto source = sil::open_frame_source(in_path, error);
  if (!source) {
    std::cerr << "sftc-replay: " << error << "\n";
    return 2;
  }
  sil::LogFormat to = sil::format_for_path(out_path);
  if (format == "candump") to = sil::LogFormat::kCandump;
  if (format == "asc") to = sil::LogFormat::kAsc;
  if (format == "blf") to = sil::LogFormat::kBlf;
  auto sink = sil::open_frame_sink(out_path, to, error);
  if (!sink) {
    std::cerr << "sftc-replay convert: " << error << "\n";
    return 2;
  }
  Progress progress(*source);
  sil::LoggedFrame f;
  bool first = true;
  while (source->next(f)) {
    progress.tick();
    if (first) {  // the header (ASC date, TRC start) is read by the time the first frame is
      first = false;
      sink->set_start_date(source->stats().start_date);
    }
    if (!rename.empty()) {
      const auto it = rename.find(f.iface);
      if (it != rename.end()) f.iface = it->second;
    }
    if (!sink->write(f)) {
      std::cerr << "sftc-replay convert: " << out_path << ": " << sink->error() << "\n";
      return 2;
    }
  }
  progress.done();
  if (!source->error().empty()) {
    std::cerr << "sftc-replay: " << source->error() << "\n";
    return 2;
  }
  if (first) sink->set_start_date(source->stats().start_date);
  if (!sink->finish()) {
    std::cerr << "sftc-replay convert: " << out_path << ": " << sink->error() << "\n";
    return 2;
  }
  report_skipped(*source, "convert");
  return 0;
}

int info_command(const std::string& path) {
  std::string error;
  auto source = sil::open_frame_source(path, error);
  if (!source) {
    std::cerr << "sftc-replay: " << error << "\n";
    return 2;
  }
  std::size_t frames = 0, classic = 0, fd = 0, remote = 0, errors = 0;
  std::uint64_t first = 0, last = 0;
  std::map<std::string, std::size_t> ifaces;
  std::string last_iface;
  std::size_t* last_count = nullptr;
  sil::LoggedFrame f;
  Progress progress(*source);
  while (source->next(f)) {
    progress.tick();
    if (frames++ == 0) first = f.time_ns;
    last = f.time_ns;
    if (f.frame.error) {
      ++errors;
    } else if (f.frame.rtr) {
      ++remote;
    } else if (f.frame.fd) {
      ++fd;
    } else {
      ++classic;
    }
    if (last_count != nullptr && f.iface == last_iface) {  // the usual case: one map lookup less
      ++*last_count;
    } else if (ifaces.size() < 64 || ifaces.count(f.iface) != 0) {
      last_count = &++ifaces[f.iface];
      last_iface = f.iface;
    }
  }
  progress.done();
  if (!source->error().empty()) {
    std::cerr << "sftc-replay: " << source->error() << "\n";
    return 2;
  }
  std::printf(
      "%s: %s, %zu frames (%zu classic data, %zu CAN FD, %zu remote, %zu error) over %.6f s\n",
      path.c_str(), sil::format_name(source->format()), frames, classic, fd, remote, errors,
      static_cast<double>(last - std::min(first, last)) * 1e-9);
  std::string list;
  for (const auto& [name, n] : ifaces)
    list += (list.empty() ? "" : ", ") + name + " " + std::to_string(n);
  std::printf("  interfaces/channels: %s\n", list.c_str());
  if (!source->stats().start_date.empty())
    std::printf("  start: %s\n", source->stats().start_date.c_str());
  report_skipped(*source, "info");
  return 0;
}

}  // namespace

namespace {
int run(int argc, char** argv) {
  CLI::App app{
      "sftc-replay: resimulate, play and decode recorded CAN logs (candump -L or Vector ASC)"};
  app.require_subcommand(1);
  app.footer(kExit);

  ResimCli resim;
  auto* r =
      app.add_subcommand("resim",
                         "re-run the firmware ECU on the log's SENSORS/SYNC frames and compare its "
                         "VALVE_CMD/ECU_STATUS with the logged ones");
  resim.add_to(*r);

  std::string play_log;
  replay::PlayOptions play;
  std::vector<std::string> maps, ids, exclude_ids;
  double skip_gaps = -1;
  auto* p = app.add_subcommand(
      "play", "play a log onto a bus, scheduled on absolute time from its first frame");
  p->add_option("LOG", play_log, "candump -L or ASC log (- = stdin)")->required();
  p->add_option("--bus", play.bus,
                "vcan0 (a SocketCAN interface) or udp:PORT: where every frame goes, unless --map "
                "sends its interface elsewhere");
  p->add_option(
       "--map", maps,
       "LOGIFACE=BUS: frames of this log interface go to BUS (repeatable, like canplayer's "
       "vcan0=can0); with --map and no --bus only mapped interfaces play")
      ->allow_extra_args(false);
  p->add_option("--speed", play.speed,
                "playback speed factor (default 1; 2 = twice as fast; 1e-3..1e3)")
      ->check(finite_in(1e-3, 1e3));  // nor so slow that 1/speed overflows
  p->add_option("--loop", play.loops, "play the log N times (default 1; 0 = until interrupted)");
  p->add_option("--loop-gap", play.loop_gap_s, "log-time pause between loops [s] (default 0)")
      ->check(CLI::NonNegativeNumber);
  p->add_option("--skip-gaps", skip_gaps, "cut every gap between frames longer than S seconds to S")
      ->check(CLI::NonNegativeNumber);
  p->add_option("--id", ids,
                "only these ids: hex list, ID:MASK entries allowed (e.g. 100,040 or 100:7F0)")
      ->allow_extra_args(false);
  p->add_option("--exclude-id", exclude_ids, "not these ids (same form)")->allow_extra_args(false);
  double spin_us = 300;
  p->add_option("--spin-us", spin_us,
                "wake this many us before each frame and busy-wait the rest (default 300: "
                "hides the scheduler's wake-up latency at a CPU cost; 0 = sleep only)")
      ->check(CLI::NonNegativeNumber);
  bool no_realtime = false;
  p->add_flag(
      "--no-realtime", no_realtime,
      "stay a normal thread (default: SCHED_FIFO priority 50 with locked memory when permitted, "
      "said once when not)");

  std::string decode_log, dbc_path = std::string(SFTC_SOURCE_DIR) + "/sil/protocol/suspension.dbc",
                          format = "wide", decode_out;
  bool absolute = false, strict = false, choices = false;
  auto* d = app.add_subcommand(
      "decode", "physical signal values through the DBC, as CSV (like cantools decode)");
  d->add_option("LOG", decode_log, "candump -L or ASC log (- = stdin)")->required();
  d->add_option("--dbc", dbc_path, "DBC file (default sil/protocol/suspension.dbc)");
  d->add_option("--format", format,
                "wide: t + a column per signal (default); long: t,id,message,signal,value")
      ->check(CLI::IsMember({"wide", "long"}));
  d->add_option("--out", decode_out, "CSV file (default stdout)");
  d->add_flag("--choices", choices,
              "a value's VAL_ name instead of the number where the DBC gives one (as cantools "
              "decode)");
  d->add_flag("--absolute-time", absolute,
              "t as in the log instead of seconds since its first frame");
  d->add_flag("--strict", strict, "exit 1 if any frame could not be decoded");

  std::string convert_in, convert_out, convert_format;
  auto* cv =
      app.add_subcommand("convert",
                         "read a log (candump -L, ASC, BLF or TRC, gzip or not) and write it as "
                         "candump -L, ASC or BLF, keeping timestamps, channels and FD flags");
  cv->add_option("IN", convert_in, "input log (- = stdin)")->required();
  cv->add_option("OUT", convert_out,
                 "output log (- = stdout); the format from its name: .blf, .asc, else candump")
      ->required();
  cv->add_option("--to", convert_format, "output format regardless of the name")
      ->check(CLI::IsMember({"candump", "asc", "blf"}));
  std::vector<std::string> convert_maps;
  cv->add_option("--map", convert_maps,
                 "CHANNEL=IFACE, repeatable: rename a log's channel or interface (ASC/BLF/TRC "
                 "channel 1=can0 for candump; can0=1 for ASC/BLF)");

  std::string info_log;
  auto* in = app.add_subcommand(
      "info",
      "read a whole log and say what it holds: format, frames by kind, time span, "
      "lines or objects skipped");
  in->add_option("LOG", info_log, "log (- = stdin)")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  if (*r) return resim_command(resim);

  if (*p) {
    for (const auto& m : maps) {
      std::string key, value;
      if (!split_key_value(m, key, value)) {
        std::cerr << "sftc-replay play: --map " << m
                  << ": expected LOGIFACE=BUS (e.g. vcan0=udp:47310)\n";
        return 2;
      }
      play.map[key] = value;
    }
    if (play.bus.empty() && play.map.empty()) {
      std::cerr << "sftc-replay play: give --bus or at least one --map\n";
      return 2;
    }
    for (const auto& [list, target] :
         {std::pair{&ids, &play.filter.include}, {&exclude_ids, &play.filter.exclude}}) {
      for (const auto& text : *list) {
        if (const std::string what = replay::parse_id_list(text, *target); !what.empty()) {
          std::cerr << "sftc-replay play: " << what << "\n";
          return 2;
        }
      }
    }
    if (skip_gaps >= 0) play.skip_gaps_s = skip_gaps;
    play.spin_s = spin_us * 1e-6;
    play.realtime = !no_realtime;
    if (play_log == "-" && play.loops != 1) {
      std::cerr << "sftc-replay play: --loop needs a log file (standard input cannot be read "
                   "again)\n";
      return 2;
    }
    return replay::play_stream(
        [&](std::string& error) { return sil::open_frame_source(play_log, error); }, play);
  }

  if (*d) {
    sil::Dbc dbc;
    if (const std::string what = sil::read_dbc_file(dbc_path, dbc); !what.empty()) {
      std::cerr << "sftc-replay decode: " << what << "\n";
      return 2;
    }
    for (const auto& w : dbc.warnings) std::cerr << "sftc-replay decode: warning: " << w << "\n";
    std::string error;
    auto source = sil::open_frame_source(decode_log, error);
    if (!source) {
      std::cerr << "sftc-replay: " << error << "\n";
      return 2;
    }
    replay::DecodeOptions o;
    o.format = format == "long" ? replay::CsvFormat::kLong : replay::CsvFormat::kWide;
    o.absolute_time = absolute;
    o.choices = choices;
    std::optional<OutputFile> file;
    if (!decode_out.empty()) {
      file.emplace(decode_out);
      if (!file->opened()) {
        std::cerr << "sftc-replay decode: cannot write " << decode_out << "\n";
        return 2;
      }
    }
    const auto stats = replay::decode_source(*source, dbc, o, file ? file->stream() : std::cout);
    if (!source->error().empty()) {
      std::cerr << "sftc-replay: " << source->error() << "\n";
      return 2;
    }
    std::string why;
    if (file ? !file->commit(why) : !std::cout.flush()) {
      std::cerr << "sftc-replay decode: cannot write "
                << (file ? why : std::string("standard output")) << "\n";
      return 2;
    }
    report_skipped(*source, "decode");
    const std::string skipped = replay::describe_skipped(stats);
    std::cerr << "sftc-replay decode: " << stats.decoded << " frames decoded"
              << (skipped.empty() ? "" : "; not decoded: ") << skipped << "\n";
    return strict && !skipped.empty() ? 1 : 0;
  }

  if (*in) return info_command(info_log);
  return convert_command(convert_in, convert_out, convert_format, convert_maps);
}
}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {  // the command-line layer: nothing escapes main
    std::cerr << "sftc-replay: " << e.what() << "\n";
    return 1;
  }
}
