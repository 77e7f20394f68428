// sftc-sil campaign --slurm: one sbatch job array, one array task per shard; each task loops over
// its shard's runs with --resume (a re-submit finishes what is missing), writes its exit status
// beside its log, and the submitting command waits for the array with an srun step that depends
// on it (not sbatch --wait's slow polling), then merges and reports.
#include "campaign_slurm.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "campaign/runner.hpp"
#include "experiment/whole_file.hpp"

namespace sftc::sil {
namespace {

namespace fs = std::filesystem;

std::string sh(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// Run a shell command, return its stdout and exit status.
int capture(const std::string& cmd, std::string& out) {
  out.clear();
  std::FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return -1;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p) != nullptr) out += buf;
  const int status = pclose(p);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

std::string self_exe() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("sftc-sil") : p.string();
}

/// The campaign's own arguments (what every task repeats), without the Slurm and shard options.
std::vector<std::string> campaign_args(const CampaignOptions& o) {
  std::vector<std::string> a;
  char buf[40];
  if (o.file) {
    // As given: the tasks start in this folder (--chdir), and the plan (its source, its
    // scenario paths) must be the very one this command made.
    a.push_back(*o.file);
    return a;
  }
  if (o.quick) a.emplace_back("--quick");
  if (o.seeds) a.insert(a.end(), {"--seeds", std::to_string(*o.seeds)});
  if (o.roads) a.emplace_back("--roads");
  std::string list;
  for (const auto& s : o.scenarios) list += (list.empty() ? "" : ",") + s;
  if (!list.empty()) a.insert(a.end(), {"--scenarios", list});
  list.clear();
  for (const auto& c : o.controllers) list += (list.empty() ? "" : ",") + c;
  if (!list.empty()) a.insert(a.end(), {"--controllers", list});
  std::snprintf(buf, sizeof buf, "%.17g", o.tau_s);
  a.insert(a.end(), {"--tau", buf});
  std::snprintf(buf, sizeof buf, "%.17g", o.period_s);
  a.insert(a.end(), {"--period", buf});
  return a;
}

}  // namespace

int slurm_campaign(const CampaignOptions& o, const Plan& plan) {
  const fs::path out = fs::absolute(o.out_dir).lexically_normal();
  const fs::path sdir = out / "slurm";
  std::error_code ec;
  fs::create_directories(sdir / "logs", ec);
  fs::create_directories(sdir / "status", ec);
  if (ec) {
    std::cerr << "error: " << sdir.string() << ": cannot create: " << ec.message() << "\n";
    return 2;
  }
  // The plan: a re-submit must be the same campaign (it resumes).
  const fs::path plan_path = out / "plan.json";
  if (fs::exists(plan_path, ec)) {
    try {
      if (read_plan_json(plan_path.string()).fingerprint != plan.fingerprint) {
        std::cerr << "error: " << out.string()
                  << " holds another campaign (plan.json differs); give another --out\n";
        return 2;
      }
    } catch (const std::exception& e) {
      std::cerr << "error: " << e.what() << "\n";
      return 2;
    }
  }
  write_whole_file(
      plan_path.string(), [&plan](std::ostream& os) { write_plan_json(os, plan); },
      WholeFile::Partial::kPerWriter);

  // Tasks: about 100 runs each (tens of seconds), never more than the cells.
  unsigned tasks = o.tasks;
  if (tasks == 0) tasks = static_cast<unsigned>(std::max<std::size_t>(1, plan.size() / 100));
  tasks = static_cast<unsigned>(std::min<std::size_t>(tasks, plan.cell_count()));
  const unsigned cpus = o.jobs != 0 ? o.jobs : 1;

  std::string cmd = sh(self_exe()) + " campaign";
  for (const auto& a : campaign_args(o)) cmd += " " + sh(a);
  cmd += " --out " + sh(out.string()) + " --jobs " + std::to_string(cpus) +
         " --shard \"$SLURM_ARRAY_TASK_ID/" + std::to_string(tasks) + "\" --resume --no-progress";
  std::ostringstream script;
  script << "#!/bin/bash\n"
         << "# Written by sftc-sil campaign --slurm: shard K of " << tasks
         << " per array task; every task resumes.\n"
         << "#SBATCH --job-name=sftc-campaign\n"
         << "#SBATCH --array=1-" << tasks << "\n"
         << "#SBATCH --ntasks=1\n"
         << "#SBATCH --cpus-per-task=" << cpus << "\n"
         << "#SBATCH --chdir=" << fs::current_path().string() << "\n"
         << "#SBATCH --output=" << (sdir / "logs").string() << "/task-%a.log\n";
  if (o.partition) script << "#SBATCH --partition=" << *o.partition << "\n";
  if (o.time_limit) script << "#SBATCH --time=" << *o.time_limit << "\n";
  script << cmd << "\nrc=$?\n"
         << "echo \"$rc\" > " << sh((sdir / "status").string())
         << "/task-\"$SLURM_ARRAY_TASK_ID\".rc\nexit \"$rc\"\n";
  const std::string script_path = (sdir / "campaign.sbatch").string();
  const std::string text = script.str();
  write_whole_file(
      script_path, [&text](std::ostream& os) { os << text; }, WholeFile::Partial::kPerWriter);
  fs::permissions(script_path, fs::perms::owner_exec, fs::perm_options::add, ec);
  std::fprintf(stderr, "campaign: %zu runs in %u array tasks; wrote %s\n", plan.size(), tasks,
               script_path.c_str());
  if (o.emit_only) {
    std::printf("sbatch %s\n", script_path.c_str());
    return 0;
  }
  for (unsigned k = 1; k <= tasks; ++k)
    fs::remove(sdir / "status" / ("task-" + std::to_string(k) + ".rc"), ec);

  std::string job;
  if (capture("sbatch --parsable " + sh(script_path), job) != 0 || job.empty()) {
    std::cerr << "error: sbatch failed: " << job << "\n";
    return 2;
  }
  job = job.substr(0, job.find_first_of(";\n"));
  std::fprintf(stderr, "campaign: submitted job array %s; waiting\n", job.c_str());
  std::string wait_out;
  std::string wait = "srun --quiet --ntasks=1 --dependency=afterany:" + job;
  if (o.partition) wait += " --partition=" + sh(*o.partition);
  wait += " true 2>&1";
  if (capture(wait, wait_out) != 0)
    std::cerr << "warning: the wait step said: " << wait_out << "\n";

  // Per task: the exit status it wrote, else what scontrol still knows.
  std::string show;
  capture("scontrol -o show job " + sh(job) + " 2>/dev/null", show);
  std::map<unsigned, std::string> slurm_state;
  std::istringstream lines(show);
  for (std::string line; std::getline(lines, line);) {
    const auto field = [&](const std::string& key) {
      const auto p = line.find(key + "=");
      if (p == std::string::npos) return std::string();
      const auto e = line.find(' ', p);
      return line.substr(p + key.size() + 1, e == std::string::npos ? e : e - p - key.size() - 1);
    };
    const std::string id = field("ArrayTaskId");
    if (!id.empty() && id.find_first_not_of("0123456789") == std::string::npos)
      slurm_state[static_cast<unsigned>(std::stoul(id))] =
          field("JobState") + ", ExitCode " + field("ExitCode");
  }
  std::size_t failed = 0;
  for (unsigned k = 1; k <= tasks; ++k) {
    const fs::path rc = sdir / "status" / ("task-" + std::to_string(k) + ".rc");
    std::ifstream in(rc);
    int code = -1;
    const bool have = static_cast<bool>(in >> code);
    if (have && code == 0) continue;
    ++failed;
    const auto st = slurm_state.find(k);
    std::fprintf(stderr, "campaign: array task %s_%u failed: %s (%s); log %s\n", job.c_str(), k,
                 have ? ("exit " + std::to_string(code)).c_str() : "no exit status (killed?)",
                 st != slurm_state.end() ? st->second.c_str() : "no Slurm record",
                 (sdir / "logs" / ("task-" + std::to_string(k) + ".log")).string().c_str());
  }
  if (failed > 0)
    std::fprintf(stderr,
                 "campaign: %zu of %u array tasks failed; submit the same command again to "
                 "finish the campaign (it resumes)\n",
                 failed, tasks);
  char timing[200];
  std::snprintf(timing, sizeof timing, "Timing: Slurm job array %s, %u tasks of %u CPUs.",
                job.c_str(), tasks, cpus);
  // merge is the report step of campaign.cpp
  CampaignMergeOptions m;
  m.dirs = {out.string()};
  m.out_dir = out.string();
  m.plots = o.plots;
  m.require_plots = o.require_plots;
  const int rc = campaign_merge_command_timed(m, timing);
  return failed > 0 ? 2 : rc;
}

}  // namespace sftc::sil
