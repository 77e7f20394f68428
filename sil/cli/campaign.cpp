// sftc-sil campaign: a campaign file or the shorthand flags → a plan of independent runs (each
// with its own references, as `sftc-sil run` does) → this machine's shard of it over threads →
// campaign.sqlite and report.md. `campaign merge` assembles shards; --slurm runs the shards as a
// job array (campaign_slurm.cpp).
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include "campaign/campaign_file.hpp"
#include "campaign/plan.hpp"
#include "campaign/result_store.hpp"
#include "campaign/runner.hpp"
#include "campaign_slurm.hpp"
#include "commands.hpp"
#include "experiment/controller_variant.hpp"
#include "experiment/experiment.hpp"
#include "experiment/whole_file.hpp"
#include "report/campaign_report.hpp"

#ifndef SFTC_SOURCE_DIR
#define SFTC_SOURCE_DIR "."
#endif

namespace sftc::sil {
namespace {

namespace fs = std::filesystem;

std::atomic<bool> g_stop{false};
extern "C" void on_interrupt(int) {
  g_stop.store(true);
  std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C ends at once (still resumable)
  std::signal(SIGTERM, SIG_DFL);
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

/// The shorthand flags as a campaign: every controller × built-in scenario × seeds, as before.
int shorthand_spec(const CampaignOptions& o, CampaignSpec& spec) {
  if (o.seeds && *o.seeds < 1) {
    std::cerr << "error: --seeds expects an integer >= 1\n";
    return 2;
  }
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
  std::vector<std::string> names;
  for (const char* const* n = builtin_scenario_names(); *n != nullptr; ++n) names.emplace_back(*n);
  for (const char* const* n = builtin_road_scenario_names(); *n != nullptr; ++n)
    names.emplace_back(*n);
  const auto road_wanted = [&](const std::string& n) {
    return std::find(o.scenarios.begin(), o.scenarios.end(), n) != o.scenarios.end() ||
           (o.roads && std::find(names.begin(), names.end(), n) != names.end());
  };
  spec.source = "sftc-sil campaign flags";
  spec.tau_s = o.tau_s;
  spec.period_s = o.period_s;
  for (const std::string& n : names) {
    const Scenario sc = *builtin_scenario(n);
    const bool road = is_road_scenario(sc);
    // --roads alone keeps the paper's scenarios; --roads with --scenarios adds the roads to them.
    if (road ? !road_wanted(n) : !wanted(o.scenarios, n, "nominal")) continue;
    CampaignScenario cs;
    cs.ref = n;
    cs.where = "--scenarios " + n;
    for (int s = 1; s <= seeds_for(n); ++s) cs.seeds.push_back(static_cast<std::uint64_t>(s));
    for (const std::string& c : controller_variant_names()) {
      if (!wanted(o.controllers, c, "passive") && !(road && c == kConventional)) continue;
      // The paper's scenarios run the conventional car only when asked for by name.
      const bool named =
          std::find(o.controllers.begin(), o.controllers.end(), c) != o.controllers.end();
      if (!road && c == kConventional && !named) continue;
      cs.controllers.push_back(c);
    }
    spec.scenarios.push_back(cs);
  }
  spec.seeds_text = o.quick   ? "1..3 (--quick)"
                    : o.seeds ? "1.." + std::to_string(*o.seeds)
                              : "1..10, synchronous-faults 1..50";
  const bool any_road =
      std::any_of(spec.scenarios.begin(), spec.scenarios.end(),
                  [](const CampaignScenario& s) { return builtin_scenario(s.ref)->road_seeded; });
  if (any_road && !o.quick && !o.seeds) spec.seeds_text += ", ISO road scenarios 1..3 (road seeds)";
  // The plots read the traces of seed 1 and of the deterministic runs.
  spec.keep_traces = {"*/seed-0", "*/seed-1", "*/seed-0/*", "*/seed-1/*"};
  return 0;
}

/// campaign.sqlite → report.md (and figures); the exit status of a finished campaign. The rows
/// are read from the database one at a time (memory flat in the number of runs).
int report_campaign(const std::vector<std::string>& dirs, const std::string& out, bool plots_on,
                    bool require_plots, const std::string& timing) {
  CampaignInfo info;
  ResultStore store(assemble_campaign(dirs, out, info));
  info.timing = timing;
  PlotOutcome plots;
  if (plots_on) {
    std::fprintf(stderr, "campaign: plotting\n");
    plots = run_plots(out);
    if (!plots.ok) std::cerr << "warning: plots: " << plots.message << "\n";
  } else {
    plots.message = "skipped (--no-plots)";
  }
  const std::string report_path = (fs::path(out) / "report.md").string();
  write_whole_file(
      report_path, [&](std::ostream& os) { write_campaign_report(os, store, info, plots); },
      WholeFile::Partial::kPerWriter);
  std::size_t runs = 0, diverged = 0, failing = 0;
  store.each_run([&](const CampaignRun& r) {
    ++runs;
    diverged += r.finite ? 0U : 1U;
    const auto goals = run_goals(r);
    failing += std::any_of(goals.begin(), goals.end(), [](const GoalCheck& g) { return !g.pass; })
                   ? 1U
                   : 0U;
  });
  std::fprintf(stderr,
               "campaign: %zu of %zu runs, %zu non-finite, %zu missing a goal, %zu without a "
               "result; wrote %s and %s/campaign.sqlite\n",
               runs, info.planned, diverged, failing, info.errors.size(), report_path.c_str(),
               out.c_str());
  if (!info.errors.empty()) return 2;
  if (diverged > 0) return 1;
  if (plots_on && require_plots && !plots.ok) return 3;
  return 0;
}

/// Make `out` hold this plan: a new campaign starts afresh there, a resumed one must be the same.
int prepare_out_dir(const CampaignOptions& o, const Plan& plan) {
  const fs::path out(o.out_dir);
  const fs::path plan_path = out / "plan.json";
  std::error_code ec;
  const bool sharded = o.shard_n > 1;
  if (fs::exists(plan_path, ec)) {
    std::string fingerprint;
    try {
      fingerprint = read_plan_json(plan_path.string()).fingerprint;
    } catch (const std::exception&) {
    }
    const bool same = fingerprint == plan.fingerprint;
    if (!same && (o.resume || sharded)) {
      std::cerr << "error: " << o.out_dir
                << " holds another campaign (its plan.json differs from this one's); give "
                   "another --out, or remove it\n";
      return 2;
    }
    if (!o.resume && !sharded) {
      // Runs of an earlier campaign (other seeds, say) would mix into the report: start afresh.
      for (const char* p : {"runs", "results", "campaign.sqlite", "report.md"}) {
        fs::remove_all(out / p, ec);
        if (ec) {
          std::cerr << "error: " << (out / p).string() << ": cannot clear: " << ec.message()
                    << "\n";
          return 2;
        }
      }
    }
  }
  if (sharded && !o.resume) {
    const std::string own = shard_results_path(o.out_dir, o.shard_k, o.shard_n);
    for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(own + suffix, ec);
  }
  fs::create_directories(out, ec);
  if (ec) {
    std::cerr << "error: " << o.out_dir << ": cannot create: " << ec.message() << "\n";
    return 2;
  }
  write_whole_file(
      plan_path.string(), [&plan](std::ostream& os) { write_plan_json(os, plan); },
      WholeFile::Partial::kPerWriter);
  return 0;
}

}  // namespace

int build_campaign_plan(const CampaignOptions& o, Plan& plan) {
  CampaignSpec spec;
  try {
    if (o.file) {
      spec = load_campaign_file(*o.file);
    } else if (const int rc = shorthand_spec(o, spec); rc != 0) {
      return rc;
    }
    if (o.no_traces) spec.keep_traces.clear();
    plan = make_plan(spec);
  } catch (const CampaignFileError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  if (plan.size() == 0) {
    std::cerr << "error: the campaign has no runs\n";
    return 2;
  }
  return 0;
}

int campaign_command(const CampaignOptions& o) {
  if (o.shard_n < 1 || o.shard_k < 1 || o.shard_k > o.shard_n) {
    std::cerr << "error: --shard expects K/N with 1 <= K <= N\n";
    return 2;
  }
  Plan plan;
  if (const int rc = build_campaign_plan(o, plan); rc != 0) return rc;
  if (o.slurm) return slurm_campaign(o, plan);
  if (const int rc = prepare_out_dir(o, plan); rc != 0) return rc;

  const unsigned jobs = o.jobs != 0 ? o.jobs : std::max(1U, std::thread::hardware_concurrency());
  RunnerOptions ro;
  ro.out_dir = o.out_dir;
  ro.jobs = jobs;
  ro.shard_k = o.shard_k;
  ro.shard_n = o.shard_n;
  ro.stop = &g_stop;
  ro.progress = o.progress;
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  const std::string shard =
      o.shard_n > 1 ? " (shard " + std::to_string(o.shard_k) + "/" + std::to_string(o.shard_n) + ")"
                    : "";
  std::fprintf(stderr, "campaign: %zu runs%s on %u threads -> %s\n", plan.size(), shard.c_str(),
               jobs, o.out_dir.c_str());
  const RunnerOutcome r = run_plan(plan, ro);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  std::fprintf(stderr,
               "campaign: %zu runs in this shard, %zu had results, %zu run now (%zu miss a goal), "
               "%zu errors, %.1f s\n",
               r.in_shard, r.skipped, r.done, r.missing_goal, r.errors.size(), r.elapsed_s);
  if (r.simulation_s > 0) {
    std::fprintf(stderr, "campaign: workers %.2f s, of which simulation %.2f s: overhead %.1f %%\n",
                 r.worker_s, r.simulation_s, 100.0 * (r.worker_s / r.simulation_s - 1.0));
  }
  for (const auto& e : r.errors) std::cerr << "error: " << e << "\n";
  if (r.interrupted) {
    std::fprintf(stderr,
                 "campaign: interrupted with %zu of %zu runs done; add --resume to the same "
                 "command to finish it\n",
                 r.skipped + r.done, r.in_shard);
    return 130;
  }
  if (o.shard_n > 1) {
    std::fprintf(
        stderr, "campaign: shard %u/%u done; assemble with `sftc-sil campaign merge %s --out %s`\n",
        o.shard_k, o.shard_n, o.out_dir.c_str(), o.out_dir.c_str());
    return r.errors.empty() ? 0 : 2;
  }
  // The report reads the database row by row.
  char timing[160];
  std::snprintf(timing, sizeof timing,
                "Timing: %zu runs run now, %zu had results; %u threads, %.1f s.", r.done, r.skipped,
                jobs, r.elapsed_s);
  return report_campaign({o.out_dir}, o.out_dir, o.plots, o.require_plots, timing);
}

int campaign_merge_command(const CampaignMergeOptions& o) {
  return campaign_merge_command_timed(
      o, "Timing: merged from " + std::to_string(o.dirs.size()) + " folder(s).");
}

int campaign_merge_command_timed(const CampaignMergeOptions& o, const std::string& timing) {
  try {
    return report_campaign(o.dirs, o.out_dir, o.plots, o.require_plots, timing);
  } catch (const std::runtime_error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace sftc::sil
