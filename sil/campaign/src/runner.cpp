#include "campaign/runner.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>
#include <tuple>

#include "campaign/result_store.hpp"
#include "experiment/controller_variant.hpp"
#include "experiment/experiment.hpp"
#include "experiment/whole_file.hpp"
#include "report/run_output.hpp"

namespace sftc::sil {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// The line on a terminal: runs done, rate, ETA, failing runs; nothing when not a terminal.
class Progress {
 public:
  Progress(std::size_t total, bool enabled)
      : total_(total), tty_(enabled && isatty(STDERR_FILENO) != 0) {}
  void tick(bool failing) {
    const std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    failing_ += failing ? 1 : 0;
    if (!tty_) return;
    const double t = seconds_since(start_);
    if (t - last_ < 0.25 && done_ < total_) return;
    last_ = t;
    const double rate = static_cast<double>(done_) / std::max(t, 1e-9);
    const double eta = static_cast<double>(total_ - done_) / std::max(rate, 1e-9);
    std::fprintf(stderr, "\r[%zu/%zu] %.1f runs/s, ETA %dm%02ds, %zu failing   ", done_, total_,
                 rate, static_cast<int>(eta) / 60, static_cast<int>(eta) % 60, failing_);
    if (done_ == total_) std::fprintf(stderr, "\n");
  }
  void end() {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (tty_ && done_ < total_) std::fprintf(stderr, "\n");
  }

 private:
  std::mutex mutex_;
  std::size_t total_, done_ = 0, failing_ = 0;
  bool tty_;
  double last_ = -1;
  Clock::time_point start_ = Clock::now();
};

/// The nominal reference runs (same controller, fault-free nominal vehicle), least recently used
/// dropped past a few dozen (each holds a whole trace).
class NominalCache {
 public:
  std::shared_ptr<const RunResult> get(const Experiment& e, const RunOptions& o) {
    std::string key = e.controller + "|" + o.scenario + "|" + std::to_string(e.tau_s) + "|" +
                      std::to_string(e.period_s) + "|" + std::to_string(e.scenario.duration_s);
    for (const auto& s : o.sets) key += "|" + s;
    // The seed reaches a fault-free nominal run only through a seeded road or sensor noise.
    if (e.scenario.road_seeded || e.scenario.sensors.enabled()) key += "|" + std::to_string(e.seed);
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      for (auto it = entries_.begin(); it != entries_.end(); ++it) {
        if (it->first == key) {
          entries_.splice(entries_.begin(), entries_, it);
          return it->second;
        }
      }
    }
    auto run = std::make_shared<const RunResult>(run_in_process(nominal_config(e)));
    const std::lock_guard<std::mutex> lock(mutex_);
    entries_.emplace_front(key, run);
    if (entries_.size() > kCapacity) entries_.pop_back();
    return run;
  }

 private:
  static constexpr std::size_t kCapacity = 24;
  std::mutex mutex_;
  std::list<std::pair<std::string, std::shared_ptr<const RunResult>>> entries_;
};

}  // namespace

std::string shard_results_path(const std::string& out_dir, unsigned k, unsigned n) {
  return (fs::path(out_dir) / "results" /
          ("shard-" + std::to_string(k) + "-of-" + std::to_string(n) + ".sqlite"))
      .string();
}

std::vector<std::string> results_files(const std::string& out_dir) {
  std::vector<std::string> files;
  std::error_code ec;
  const fs::path dir = fs::path(out_dir) / "results";
  if (!fs::is_directory(dir, ec)) return files;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() > 7 && name.compare(name.size() - 7, 7, ".sqlite") == 0)
      files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

RunnerOutcome run_plan(const Plan& plan, const RunnerOptions& o) {
  const auto t0 = Clock::now();
  RunnerOutcome out;
  fs::create_directories(fs::path(o.out_dir) / "results");
  // What is done already, by any shard of any earlier attempt.
  std::set<std::string> done;
  const std::string own = shard_results_path(o.out_dir, o.shard_k, o.shard_n);
  const std::string same_n = "-of-" + std::to_string(o.shard_n) + ".sqlite";
  for (const std::string& f : results_files(o.out_dir)) {
    // Another shard of the same count holds other cells only (and may be running right now, on
    // another node): only the files of earlier attempts with another shard count are read.
    if (f == own || (f.size() > same_n.size() &&
                     f.compare(f.size() - same_n.size(), same_n.size(), same_n) == 0))
      continue;
    ResultStore other(f);
    const std::set<std::string> ids = other.ids();
    done.insert(ids.begin(), ids.end());
  }
  ResultStore store(own, true);
  const std::set<std::string> own_ids = store.ids();
  done.insert(own_ids.begin(), own_ids.end());

  std::vector<std::size_t> cells;
  for (std::size_t c = 0; c < plan.cell_count(); ++c) {
    if (!in_shard(c, o.shard_k, o.shard_n)) continue;
    std::size_t todo = 0;
    const auto [first, count] = plan.cell(c);
    for (std::size_t i = first; i < first + count; ++i) {
      ++out.in_shard;
      if (done.count(plan.run(i).id) != 0)
        ++out.skipped;
      else
        ++todo;
    }
    if (todo > 0) cells.push_back(c);
  }
  const std::size_t total = out.in_shard - out.skipped;
  Progress progress(total, o.progress);
  NominalCache nominal_cache;
  std::mutex mutex;
  std::atomic<std::size_t> next{0};
  const auto stopped = [&] { return o.stop != nullptr && o.stop->load(); };
  const auto error = [&](const std::string& id, const std::string& what) {
    const std::lock_guard<std::mutex> lock(mutex);
    out.errors.push_back(id + ": " + what);
  };

  double simulation_s = 0, worker_s = 0;
  const auto add_simulation_time = [&](Clock::time_point t) {
    const double dt = seconds_since(t);
    const std::lock_guard<std::mutex> lock(mutex);
    simulation_s += dt;
  };
  // `worker_road`: the worker's road samples, refilled cell after cell in the same memory.
  const auto do_cell = [&](std::size_t c, std::shared_ptr<plant::RoadSamples>& worker_road) {
    std::vector<std::size_t> todo;
    std::vector<PlannedRun> planned;  // todo's runs
    std::vector<Experiment> exps;
    const auto [first, count] = plan.cell(c);
    for (std::size_t i = first; i < first + count; ++i) {
      PlannedRun pr = plan.run(i);
      if (done.count(pr.id) != 0) continue;
      try {
        exps.push_back(resolve_experiment(pr.options));
        todo.push_back(i);
        planned.push_back(std::move(pr));
      } catch (const std::exception& e) {
        error(pr.id, e.what());
        progress.tick(true);
      }
    }
    if (todo.empty()) return;
    const Experiment& e0 = exps.front();
    const bool road = is_road_scenario(e0.scenario);
    const bool faults = e0.scenario.faults.any_fault();
    // The cell's runs drive one vehicle over one road: its heights are evaluated once for all.
    std::shared_ptr<plant::RoadSamples> road_samples;
    // Without faults (no recovery to compare with the nominal run's trace) and with no trace to
    // keep, the cell's runs stream their rows: none holds its trace.
    const bool stream = !faults && std::none_of(planned.begin(), planned.end(),
                                                [](const PlannedRun& p) { return p.keep_trace; });
    // What the cell simulates, in this order: its references (passive; conventional on a
    // road), then each run that is neither. They go two at a time, side by side
    // (run_in_process_side_by_side: the same bits, more runs a second on a core); a pair whose
    // set-up fails goes one at a time, so that each run reports its own error.
    struct Simulated {
      RunResult result;
      FaultedCorners faulted;
    };
    Simulated passive, conventional;
    const auto reference_of = [&](std::size_t k) -> const Simulated* {
      if (exps[k].controller == "passive") return &passive;
      if (road && exps[k].controller == kConventional) return &conventional;
      return nullptr;
    };
    struct Job {
      RunConfig config;
      Simulated* out;
      std::size_t k;  ///< todo's index; kReference for a reference
    };
    constexpr std::size_t kReference = static_cast<std::size_t>(-1);
    std::vector<Simulated> own_runs(todo.size());  // emptied once recorded
    std::vector<Job> jobs;
    try {
      {  // part of the simulation time: the road's heights, once for the cell
        const auto t = Clock::now();
        if (!worker_road || worker_road.use_count() != 1)
          worker_road = std::make_shared<plant::RoadSamples>();
        sample_road(passive_config(e0), *worker_road);
        road_samples = worker_road;
        add_simulation_time(t);
      }
      jobs.push_back({passive_config(e0), &passive, kReference});
      if (road) jobs.push_back({conventional_config(e0), &conventional, kReference});
    } catch (const std::exception& e) {
      for (const PlannedRun& pr : planned) {
        error(pr.id, std::string("reference run: ") + e.what());
        progress.tick(true);
      }
      return;
    }
    enum class Own : std::uint8_t { kPending, kSimulated, kFailed };
    std::vector<Own> state(todo.size(), Own::kPending);
    for (std::size_t k = 0; k < todo.size(); ++k) {
      if (reference_of(k) != nullptr) continue;
      try {
        jobs.push_back({run_config(exps[k]), &own_runs[k], k});
      } catch (const std::exception& e) {
        error(planned[k].id, e.what());
        state[k] = Own::kFailed;
      }
    }
    for (Job& job : jobs) {
      job.config.road_samples = road_samples;
      FaultedCorners& faulted = job.out->faulted;
      if (stream) job.config.on_row = [&faulted](const TraceRow& row) { faulted.add(row); };
    }
    const auto simulate = [&](const Job& job) {
      const auto t = Clock::now();
      job.out->result = run_in_process(job.config);
      add_simulation_time(t);
      job.out->faulted.add(job.out->result.trace);  // empty when streamed
    };
    const auto simulate_pair = [&](const Job& a, const Job& b) {
      const auto t = Clock::now();
      std::tie(a.out->result, b.out->result) = run_in_process_side_by_side(a.config, b.config);
      add_simulation_time(t);
      a.out->faulted.add(a.out->result.trace);
      b.out->faulted.add(b.out->result.trace);
    };
    const Metrics& passive_metrics = passive.result.metrics;
    const auto record = [&](std::size_t k, const Simulated& sim) {
      const PlannedRun& pr = planned[k];
      const Experiment& e = exps[k];
      bool failing = true;
      try {
        const RunResult& run = sim.result;
        std::shared_ptr<const RunResult> nominal;
        if (faults) nominal = nominal_cache.get(e, pr.options);
        const RunRecord rec = make_record(e, run, passive_metrics, nominal.get(),
                                          {passive.result.ride, conventional.result.ride});
        const fs::path dir = fs::path(o.out_dir) / "runs" / pr.id;
        fs::create_directories(dir);
        if (pr.keep_trace) {
          write_whole_file((dir / "trace.csv").string(),
                           [&run](std::ostream& file) { write_trace_csv(file, run.trace); },
                           WholeFile::Partial::kPerWriter);
        }
        const std::string json = metrics_json(rec).dump(2) + "\n";
        write_whole_file((dir / "metrics.json").string(),
                         [&json](std::ostream& file) { file << json; },
                         WholeFile::Partial::kPerWriter);
        const CampaignRun row =
            campaign_run(rec, sim.faulted.count(), pr.id, pr.point, pr.reproduce);
        failing = false;
        for (const GoalCheck& g : run_goals(row)) failing = failing || !g.pass;
        store.insert(row, todo[k]);  // the run counts as done from here
        const std::lock_guard<std::mutex> lock(mutex);
        ++out.done;
        out.missing_goal += failing ? 1 : 0;
      } catch (const std::exception& err) {
        error(pr.id, err.what());
      }
      progress.tick(failing);
    };
    std::size_t next_record = 0;  // todo's runs are recorded in plan order
    for (std::size_t j = 0; j < jobs.size(); j += 2) {
      if (stopped()) return;
      const std::size_t n = std::min<std::size_t>(2, jobs.size() - j);
      std::array<bool, 2> ok{false, false};
      std::array<std::string, 2> why;
      try {
        if (n == 2)
          simulate_pair(jobs[j], jobs[j + 1]);
        else
          simulate(jobs[j]);
        ok = {true, n == 2};
      } catch (const std::exception& e) {
        why[0] = e.what();
      }
      if (n == 2 && !ok[0]) {
        for (std::size_t i = 0; i < 2; ++i) {
          *jobs[j + i].out = {};
          try {
            simulate(jobs[j + i]);
            ok[i] = true;
          } catch (const std::exception& e) {
            why[i] = e.what();
          }
        }
      }
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t k = jobs[j + i].k;
        if (k != kReference) {
          state[k] = ok[i] ? Own::kSimulated : Own::kFailed;
          if (!ok[i]) error(planned[k].id, why[i]);
        } else if (!ok[i]) {
          for (const PlannedRun& pr : planned) {
            error(pr.id, "reference run: " + why[i]);
            progress.tick(true);
          }
          return;
        }
      }
      // The references are the first jobs: from here on they are simulated.
      for (; next_record < todo.size(); ++next_record) {
        const std::size_t k = next_record;
        if (const Simulated* ref = reference_of(k)) {
          record(k, *ref);
        } else if (state[k] == Own::kSimulated) {
          record(k, own_runs[k]);
          own_runs[k] = {};
        } else if (state[k] == Own::kFailed) {
          progress.tick(true);
        } else {
          break;
        }
      }
    }
  };

  std::vector<std::thread> pool;
  const unsigned threads = std::max(
      1U,
      std::min<unsigned>(o.jobs, static_cast<unsigned>(std::max<std::size_t>(cells.size(), 1))));
  for (unsigned t = 0; t < threads; ++t) {
    pool.emplace_back([&] {
      const auto started = Clock::now();
      std::shared_ptr<plant::RoadSamples> worker_road;
      for (std::size_t i; !stopped() && (i = next++) < cells.size();)
        do_cell(cells[i], worker_road);
      const double dt = seconds_since(started);
      const std::lock_guard<std::mutex> lock(mutex);
      worker_s += dt;
    });
  }
  for (auto& t : pool) t.join();
  progress.end();
  out.interrupted = stopped() && out.skipped + out.done < out.in_shard;
  out.elapsed_s = seconds_since(t0);
  out.simulation_s = simulation_s;
  out.worker_s = worker_s;
  return out;
}

std::string assemble_campaign(const std::vector<std::string>& dirs, const std::string& out,
                              CampaignInfo& info) {
  if (dirs.empty()) throw std::runtime_error("merge: no campaign folders given");
  Plan plan;
  std::vector<std::string> files;
  const auto no_runs = [](const PlannedRun&) {};
  for (std::size_t d = 0; d < dirs.size(); ++d) {
    const Plan p = read_plan_json((fs::path(dirs[d]) / "plan.json").string(), no_runs);
    if (d == 0)
      plan = p;
    else if (p.fingerprint != plan.fingerprint)
      throw std::runtime_error("merge: " + dirs[d] + " holds another campaign than " + dirs[0] +
                               " (plan " + p.fingerprint + " vs " + plan.fingerprint + ")");
    for (const std::string& f : results_files(dirs[d])) files.push_back(f);
  }
  fs::create_directories(out);
  const fs::path out_path = fs::weakly_canonical(out);
  for (const std::string& d : dirs) {
    // A shard's runs/ (metrics.json, kept traces) into the merged folder.
    if (fs::weakly_canonical(d) == out_path) continue;
    const fs::path runs = fs::path(d) / "runs";
    std::error_code ec;
    if (fs::is_directory(runs, ec))
      fs::copy(runs, out_path / "runs",
               fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  }
  if (fs::weakly_canonical(dirs[0]) != out_path) {
    std::ifstream in((fs::path(dirs[0]) / "plan.json").string(), std::ios::binary);
    write_whole_file((out_path / "plan.json").string(), [&in](std::ostream& o) { o << in.rdbuf(); },
                     WholeFile::Partial::kPerWriter);
  }
  std::string db = (out_path / "campaign.sqlite").string();
  merge_results(files, db);
  info = CampaignInfo{};
  info.tau_s = plan.tau_s;
  info.period_s = plan.period_s;
  info.seeds = plan.seeds_text;
  info.source = plan.source;
  ResultStore store(db);
  read_plan_json((fs::path(dirs[0]) / "plan.json").string(), [&](const PlannedRun& p) {
    ++info.planned;
    if (!store.has(p.id))
      info.errors.push_back(p.id + ": no result (reproduce: `" + p.reproduce + "`)");
  });
  return db;
}

}  // namespace sftc::sil
