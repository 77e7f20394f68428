// sftc-sil campaign: every controller × built-in scenario (× seeds), in parallel, then report.md.
// Three phases, so that every run finds its references ready:
//   1. nominal, every controller (also each controller's y_nominal for recovery times);
//   2. passive on every other scenario and seed (the RMS ratios' and recovery band's reference);
//   3. the other controllers on every other scenario and seed.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>

#include "commands.hpp"
#include "experiment/controller_variant.hpp"
#include "experiment/experiment.hpp"
#include "report/campaign_report.hpp"
#include "report/run_output.hpp"

#ifndef SFTC_SOURCE_DIR
#define SFTC_SOURCE_DIR "."
#endif

namespace sftc::sil {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct Job {
  std::string controller;
  std::string scenario;
  std::uint64_t seed = 0;  ///< 0: deterministic scenario (folder seed-0)
};

class Progress {
 public:
  explicit Progress(std::size_t total) : total_(total), tty_(isatty(STDERR_FILENO) != 0) {}
  void tick() {
    const std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    const auto step = static_cast<int>(20 * done_ / total_);
    if (tty_ || step != last_step_ || done_ == total_) {
      std::fprintf(stderr, "%s[%zu/%zu] %.1f s elapsed%s", tty_ ? "\r" : "", done_, total_, elapsed,
                   tty_ && done_ < total_ ? "" : "\n");
      last_step_ = step;
    }
  }
  double elapsed_s() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  std::mutex mutex_;
  std::size_t total_, done_ = 0;
  bool tty_;
  int last_step_ = -1;
  Clock::time_point start_ = Clock::now();
};

/// Run `work(i)` for i in [0, n) over `jobs` threads.
template <typename Work>
void parallel_for(std::size_t n, unsigned jobs, Work work) {
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> pool;
  const unsigned threads = std::max(1U, std::min<unsigned>(jobs, static_cast<unsigned>(n)));
  for (unsigned k = 0; k < threads; ++k) {
    pool.emplace_back([&] {
      for (std::size_t i; (i = next++) < n;) work(i);
    });
  }
  for (auto& t : pool) t.join();
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

PlotOutcome run_plots(const std::string& dir) {
  PlotOutcome p;
  const char* env = std::getenv("SFTC_PLOT_SCRIPT");
  const std::string script =
      env != nullptr ? env : std::string(SFTC_SOURCE_DIR) + "/tools/plots/plot_figures.py";
  if (!fs::is_regular_file(script)) {
    p.message = "plot script not found: " + script;
    return p;
  }
  const std::string log = (fs::path(dir) / "plots.log").string();
  const std::string cmd =
      "python3 " + shell_quote(script) + " " + shell_quote(dir) + " --list 2>" + shell_quote(log);
  std::FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) {
    p.message = "could not start: " + cmd;
    return p;
  }
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, pipe) != nullptr) out += buf;
  const int status = pclose(pipe);
  std::size_t pos = 0;
  while (pos < out.size()) {
    const auto end = out.find('\n', pos);
    std::string line = out.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (!line.empty()) p.figures.push_back(line);
    if (end == std::string::npos) break;
    pos = end + 1;
  }
  if (status != 0) {
    const std::string how = WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                                              : "status " + std::to_string(status);
    p.message = "`" + cmd + "` failed (" + how + "); see plots.log";
    p.figures.clear();
    return p;
  }
  p.ok = true;
  return p;
}

}  // namespace

int campaign_command(const CampaignOptions& o) {
  if (o.seeds && *o.seeds < 1) {
    std::cerr << "error: --seeds expects an integer >= 1\n";
    return 2;
  }
  const unsigned jobs = o.jobs != 0 ? o.jobs : std::max(1U, std::thread::hardware_concurrency());
  const auto seeds_for = [&](const std::string& scenario) -> int {
    if (o.quick) return 3;
    if (o.seeds) return *o.seeds;
    if (builtin_scenario(scenario)->road_seeded) return 3;  // three road seeds
    return scenario == "synchronous-faults" ? 50 : 10;
  };

  const auto wanted = [](const std::vector<std::string>& subset, const std::string& name,
                         const char* always) {
    return subset.empty() || name == always ||
           std::find(subset.begin(), subset.end(), name) != subset.end();
  };
  for (const std::string& s : o.scenarios) {
    if (!builtin_scenario(s)) {
      std::cerr << "error: --scenarios: unknown scenario '" << s << "'; expected built-in names\n";
      return 2;
    }
  }
  for (const std::string& c : o.controllers) {
    if (!controller_variant(c, o.tau_s)) {
      std::cerr << "error: --controllers: unknown controller '" << c << "'; expected "
                << controller_variant_list() << "\n";
      return 2;
    }
  }

  std::vector<Job> phase1, phase2, phase2b, phase3;
  std::map<std::string, Scenario> scenarios;
  std::vector<std::string> names;
  for (const char* const* n = builtin_scenario_names(); *n != nullptr; ++n) names.emplace_back(*n);
  for (const char* const* n = builtin_road_scenario_names(); *n != nullptr; ++n)
    names.emplace_back(*n);
  const auto road_wanted = [&](const std::string& n) {
    return std::find(o.scenarios.begin(), o.scenarios.end(), n) != o.scenarios.end() ||
           (o.roads && std::find(names.begin(), names.end(), n) != names.end());
  };
  for (const std::string& n : names) {
    const Scenario sc = *builtin_scenario(n);
    const bool road = is_road_scenario(sc);
    if (road ? !road_wanted(n) : !wanted(o.scenarios, n, "nominal")) continue;
    // --roads alone keeps the paper's scenarios; --roads with --scenarios adds the roads to them.
    scenarios[n] = sc;
    std::vector<std::uint64_t> seeds{0};
    if (is_seeded(sc)) {
      seeds.clear();
      for (int s = 1; s <= seeds_for(n); ++s) seeds.push_back(static_cast<std::uint64_t>(s));
    }
    for (const std::string& c : controller_variant_names()) {
      if (!wanted(o.controllers, c, "passive") && !(road && c == kConventional)) continue;
      // The paper's scenarios run the conventional car only when asked for by name.
      const bool named =
          std::find(o.controllers.begin(), o.controllers.end(), c) != o.controllers.end();
      if (!road && c == kConventional && !named) continue;
      for (std::uint64_t s : seeds) {
        // A road scenario's conventional run is a reference too (the ride criteria's ratios).
        auto& phase = sc.name == "nominal"           ? phase1
                      : c == "passive"               ? phase2
                      : (road && c == kConventional) ? phase2b
                                                     : phase3;
        phase.push_back({c, sc.name, s});
      }
    }
  }
  if (scenarios.count("nominal") == 0) {
    std::cerr << "error: the campaign needs the built-in nominal scenario\n";
    return 2;
  }

  // Runs of an earlier campaign (other seeds, say) would mix into the plots: start afresh.
  std::error_code ec;
  fs::remove_all(fs::path(o.out_dir) / "runs", ec);
  if (ec) {
    std::cerr << "error: " << (fs::path(o.out_dir) / "runs").string()
              << ": cannot clear: " << ec.message() << "\n";
    return 2;
  }
  const std::size_t total = phase1.size() + phase2.size() + phase2b.size() + phase3.size();
  std::fprintf(stderr, "campaign: %zu runs on %u threads -> %s\n", total, jobs, o.out_dir.c_str());
  Progress progress(total);
  std::mutex mutex;
  std::vector<RunRecord> records;
  std::vector<std::string> errors;
  std::map<std::string, RunResult> nominal_runs;                     // by controller
  std::map<std::pair<std::string, std::uint64_t>, Metrics> passive;  // by scenario, seed
  using RideMap = std::map<std::pair<std::string, std::uint64_t>, RideResults>;
  RideMap locked_ride, conventional_ride;  // the road scenarios' reference cars
  const auto ride_refs = [&](const Job& j) {
    RideReferences refs;
    const std::lock_guard<std::mutex> lock(mutex);
    if (const auto it = locked_ride.find({j.scenario, j.seed}); it != locked_ride.end())
      refs.locked = it->second;
    if (const auto it = conventional_ride.find({j.scenario, j.seed}); it != conventional_ride.end())
      refs.conventional = it->second;
    return refs;
  };

  const auto experiment = [&](const Job& j) {
    return make_experiment(scenarios.at(j.scenario), j.controller, j.seed == 0 ? 1 : j.seed,
                           o.tau_s, o.period_s, {});
  };
  const auto run_dir = [&](const Job& j) {
    return fs::path(o.out_dir) / "runs" / j.controller / j.scenario /
           ("seed-" + std::to_string(j.seed));
  };
  const auto finish = [&](const Job& j, const Experiment& e, const RunResult& run,
                          const Metrics& pm, const RunResult* nominal) {
    const RunRecord rec = make_record(e, run, pm, nominal, ride_refs(j));
    const fs::path dir = run_dir(j);
    write_run_files(dir.string(), rec, j.seed <= 1 ? &run.trace : nullptr);
    const std::lock_guard<std::mutex> lock(mutex);
    records.push_back(rec);
  };
  const auto guarded = [&](const Job& j, auto&& body) {
    try {
      body();
    } catch (const std::exception& e) {
      const std::lock_guard<std::mutex> lock(mutex);
      errors.push_back(j.controller + "/" + j.scenario + "/seed-" + std::to_string(j.seed) + ": " +
                       e.what());
    }
    progress.tick();
  };

  // Phase 1: nominal traces of every controller; their passive reference is the passive one.
  std::vector<RunResult> phase1_runs(phase1.size());
  parallel_for(phase1.size(), jobs, [&](std::size_t i) {
    guarded(phase1[i], [&] { phase1_runs[i] = run_in_process(run_config(experiment(phase1[i]))); });
  });
  for (std::size_t i = 0; i < phase1.size(); ++i)
    nominal_runs[phase1[i].controller] = std::move(phase1_runs[i]);
  if (nominal_runs.count("passive") != 0 && errors.empty()) {
    const Metrics pm = compute_metrics(nominal_runs.at("passive").trace);
    passive[{"nominal", 0}] = pm;
    for (const Job& j : phase1) {
      try {
        finish(j, experiment(j), nominal_runs.at(j.controller), pm, nullptr);
      } catch (const std::exception& e) {
        errors.push_back(j.controller + "/nominal: " + e.what());
      }
    }
  }
  if (!errors.empty()) {
    for (const auto& e : errors) std::cerr << "error: " << e << "\n";
    return 2;
  }

  // Phase 2: passive everywhere else; 2b: the conventional car on the road scenarios (the two ride
  // references). Phase 3: the controllers.
  const auto run_phase = [&](const std::vector<Job>& phase, bool is_passive) {
    parallel_for(phase.size(), jobs, [&](std::size_t i) {
      const Job& j = phase[i];
      guarded(j, [&] {
        const Experiment e = experiment(j);
        RunResult run = run_in_process(run_config(e));
        Metrics pm;
        if (run.ride) {
          const std::lock_guard<std::mutex> lock(mutex);
          if (is_passive) locked_ride[{j.scenario, j.seed}] = *run.ride;
          if (j.controller == kConventional) conventional_ride[{j.scenario, j.seed}] = *run.ride;
        }
        if (is_passive) {
          pm = compute_metrics(run.trace);
          const std::lock_guard<std::mutex> lock(mutex);
          passive[{j.scenario, j.seed}] = pm;
        } else {
          const std::lock_guard<std::mutex> lock(mutex);
          const auto it = passive.find({j.scenario, j.seed});
          if (it == passive.end()) throw std::runtime_error("its passive reference run failed");
          pm = it->second;
        }
        const auto nom = nominal_runs.find(j.controller);  // needed only with faults
        finish(j, e, run, pm, nom == nominal_runs.end() ? nullptr : &nom->second);
      });
    });
  };
  run_phase(phase2, true);
  run_phase(phase2b, false);
  // The locked car's records learn their conventional reference now that it has run.
  for (RunRecord& rec : records) {
    if (rec.controller != "passive" || !rec.ride) continue;
    const Job j{rec.controller, rec.scenario, rec.seed ? *rec.seed : 0};
    rec.ride_conventional = ride_refs(j).conventional;
    try {
      write_run_files(run_dir(j).string(), rec, nullptr);
    } catch (const std::exception& e) {
      errors.push_back(j.controller + "/" + j.scenario + ": " + e.what());
    }
  }
  run_phase(phase3, false);

  CampaignInfo info;
  info.tau_s = o.tau_s;
  info.period_s = o.period_s;
  info.jobs = jobs;
  info.elapsed_s = progress.elapsed_s();
  info.errors = errors;
  info.seeds = o.quick   ? "1..3 (--quick)"
               : o.seeds ? "1.." + std::to_string(*o.seeds)
                         : "1..10, synchronous-faults 1..50";
  const bool any_road = std::any_of(scenarios.begin(), scenarios.end(),
                                    [](const auto& kv) { return kv.second.road_seeded; });
  if (any_road && !o.quick && !o.seeds) info.seeds += ", ISO road scenarios 1..3 (road seeds)";
  PlotOutcome plots;
  if (o.plots) {
    std::fprintf(stderr, "campaign: plotting\n");
    plots = run_plots(o.out_dir);
    if (!plots.ok) std::cerr << "warning: plots: " << plots.message << "\n";
  } else {
    plots.message = "skipped (--no-plots)";
  }
  const std::string report_path = (fs::path(o.out_dir) / "report.md").string();
  std::ofstream report(report_path);
  report << campaign_report_markdown(records, info, plots);
  report.flush();
  if (!report) {
    std::cerr << "error: " << report_path << ": cannot write\n";
    return 2;
  }
  const auto diverged =
      std::count_if(records.begin(), records.end(), [](const RunRecord& r) { return !r.finite; });
  std::fprintf(stderr, "campaign: %zu runs, %zd non-finite, %zu errors, %.1f s; wrote %s\n",
               records.size(), static_cast<std::ptrdiff_t>(diverged), errors.size(), info.elapsed_s,
               report_path.c_str());
  for (const auto& e : errors) std::cerr << "error: " << e << "\n";
  if (!errors.empty()) return 2;
  if (diverged > 0) return 1;
  if (o.plots && o.require_plots && !plots.ok) return 3;
  return 0;
}

}  // namespace sftc::sil
