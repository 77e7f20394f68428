#include "campaign/plan.hpp"

#include <fnmatch.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "experiment/scenario.hpp"
#include "experiment/scenario_file.hpp"

namespace sftc::sil {
namespace {

std::string quoted(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                        "0123456789_-./=,:+") == std::string::npos)
    return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string exact(double v) {
  char buf[40];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

std::uint64_t fnv1a(std::uint64_t h, const std::string& s) {
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h ^ 0xff;
}

/// The grid of sweep points: each a list of (key, value) and its label.
std::vector<std::vector<std::pair<std::string, std::string>>> grid(const CampaignSpec& spec) {
  std::vector<std::vector<std::pair<std::string, std::string>>> points{{}};
  for (const SweepKey& k : spec.sweep) {
    std::vector<std::vector<std::pair<std::string, std::string>>> next;
    for (const auto& p : points) {
      for (const std::string& v : k.values) {
        auto q = p;
        q.emplace_back(k.key, v);
        next.push_back(q);
      }
    }
    points = next;
  }
  return points;
}

}  // namespace

bool in_shard(std::size_t cell, unsigned shard_k, unsigned shard_n) {
  return shard_n <= 1 || cell % shard_n == shard_k - 1;
}

Plan make_plan(const CampaignSpec& spec) {
  Plan plan;
  plan.source = spec.source;
  plan.seeds_text = spec.seeds_text;
  plan.tau_s = spec.tau_s;
  plan.period_s = spec.period_s;
  // Whether each scenario is seeded (files were checked by the campaign file reader).
  for (const CampaignScenario& s : spec.scenarios) {
    Scenario sc;
    if (const auto b = builtin_scenario(s.ref)) {
      sc = *b;
    } else {
      try {
        sc = load_scenario_file(s.ref).scenario;
      } catch (const ScenarioFileError& e) {
        throw CampaignFileError(s.where + ": " + e.what());
      }
    }
    plan.seeded_.push_back(is_seeded(sc));
    plan.names_.push_back(sc.name);
  }
  plan.spec_ = spec;
  plan.points_ = grid(spec);
  for (std::size_t pi = 0; pi < plan.points_.size(); ++pi) {
    const auto& point = plan.points_[pi];
    std::string label;
    for (const auto& [k, v] : point) label += (label.empty() ? "" : ",") + k + "=" + v;
    plan.labels_.push_back(label);
    for (std::size_t si = 0; si < spec.scenarios.size(); ++si) {
      const CampaignScenario& s = spec.scenarios[si];
      // Every controller at this point resolves here, before any run starts.
      for (const std::string& c : s.controllers) {
        RunOptions o;
        o.scenario = s.ref;
        o.controller = c;
        o.tau_s = spec.tau_s;
        o.period_s = spec.period_s;
        o.duration_s = spec.duration_s;
        for (const auto& [k, v] : point) o.sets.push_back(k + "=" + v);
        try {
          resolve_experiment(o);
        } catch (const std::exception& e) {
          throw CampaignFileError(s.where + ": " + c + (label.empty() ? "" : " at " + label) +
                                  ": " + e.what());
        }
      }
      if (s.controllers.empty()) continue;
      Plan::Block b;
      b.first_run = plan.runs_;
      b.first_cell = plan.cells_;
      b.point = pi;
      b.scenario = si;
      plan.blocks_.push_back(b);
      const std::size_t seeds = plan.seeds_of(si);
      plan.runs_ += seeds * s.controllers.size();
      plan.cells_ += seeds;
    }
  }
  std::uint64_t h = 14695981039346656037ULL;
  h = fnv1a(h, plan.source + "|" + plan.seeds_text + "|" + exact(plan.tau_s) + "|" +
                   exact(plan.period_s));
  for (std::size_t i = 0; i < plan.size(); ++i) {
    const PlannedRun r = plan.run(i);
    h = fnv1a(fnv1a(h, r.id), r.reproduce);
  }
  char hex[20];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  plan.fingerprint = hex;
  return plan;
}

std::size_t Plan::seeds_of(std::size_t scenario) const {
  return seeded_[scenario] ? spec_.scenarios[scenario].seeds.size() : 1;
}

const Plan::Block& Plan::block_of_run(std::size_t i) const {
  const auto it = std::upper_bound(blocks_.begin(), blocks_.end(), i,
                                   [](std::size_t v, const Block& b) { return v < b.first_run; });
  return *(it - 1);
}

std::pair<std::size_t, std::size_t> Plan::cell(std::size_t c) const {
  const auto it = std::upper_bound(blocks_.begin(), blocks_.end(), c,
                                   [](std::size_t v, const Block& b) { return v < b.first_cell; });
  const Block& b = *(it - 1);
  const std::size_t n = spec_.scenarios[b.scenario].controllers.size();
  return {b.first_run + (c - b.first_cell) * n, n};
}

PlannedRun Plan::run(std::size_t i) const {
  const Block& b = block_of_run(i);
  const CampaignScenario& s = spec_.scenarios[b.scenario];
  const std::size_t local = i - b.first_run, n = s.controllers.size();
  const bool seeded = seeded_[b.scenario];
  const std::uint64_t seed = seeded ? s.seeds[local / n] : 0;
  const std::string& c = s.controllers[local % n];
  const std::string& label = labels_[b.point];
  PlannedRun r;
  r.point = label;
  r.id = c + "/" + names_[b.scenario] + "/seed-" + std::to_string(seed) +
         (label.empty() ? "" : "/" + label);
  r.options.scenario = s.ref;
  r.options.controller = c;
  if (seeded) r.options.seed = seed;
  r.options.tau_s = spec_.tau_s;
  r.options.period_s = spec_.period_s;
  r.options.duration_s = spec_.duration_s;
  std::string line = "sftc-sil run --scenario " + quoted(s.ref) + " --controller " + c;
  if (seeded) line += " --seed " + std::to_string(seed);
  if (spec_.duration_s) line += " --duration " + exact(*spec_.duration_s);
  if (spec_.tau_s != kDefaultTau) line += " --tau " + exact(spec_.tau_s);
  if (spec_.period_s != kDefaultPeriod) line += " --period " + exact(spec_.period_s);
  for (const auto& [k, v] : points_[b.point]) {
    r.options.sets.push_back(k + "=" + v);
    line += " --set " + quoted(k + "=" + v);
  }
  r.reproduce = line;
  for (const std::string& pattern : spec_.keep_traces)
    r.keep_trace = r.keep_trace || fnmatch(pattern.c_str(), r.id.c_str(), 0) == 0;
  r.cell = b.first_cell + local / n;
  return r;
}

void write_plan_json(std::ostream& os, const Plan& plan) {
  // One run per line, so that reading it back holds one run's document at a time.
  nlohmann::ordered_json head;
  head["fingerprint"] = plan.fingerprint;
  head["source"] = plan.source;
  head["seeds"] = plan.seeds_text;
  head["tau_s"] = plan.tau_s;
  head["period_s"] = plan.period_s;
  std::string text = head.dump();
  text.pop_back();  // the closing brace
  os << text << ",\"runs\":[\n";
  for (std::size_t i = 0; i < plan.size(); ++i) {
    const PlannedRun r = plan.run(i);
    const nlohmann::ordered_json j{
        {"id", r.id}, {"point", r.point}, {"reproduce", r.reproduce}, {"cell", r.cell}};
    os << j.dump() << (i + 1 < plan.size() ? ",\n" : "\n");
  }
  os << "]}\n";
}

Plan read_plan_json(const std::string& path, const std::function<void(const PlannedRun&)>& each) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open (not a campaign folder?)");
  Plan plan;
  std::size_t line_no = 1;
  try {
    std::string line;
    std::getline(in, line);
    const auto head = nlohmann::json::parse(line + "]}");
    plan.fingerprint = head.at("fingerprint").get<std::string>();
    plan.source = head.at("source").get<std::string>();
    plan.seeds_text = head.at("seeds").get<std::string>();
    plan.tau_s = head.at("tau_s").get<double>();
    plan.period_s = head.at("period_s").get<double>();
    bool closed = false;
    while (std::getline(in, line)) {
      ++line_no;
      if (line == "]}") {
        closed = true;
        break;
      }
      if (!line.empty() && line.back() == ',') line.pop_back();
      const auto r = nlohmann::json::parse(line);
      PlannedRun p;
      p.id = r.at("id").get<std::string>();
      p.point = r.at("point").get<std::string>();
      p.reproduce = r.at("reproduce").get<std::string>();
      p.cell = r.at("cell").get<std::size_t>();
      if (each) each(p);
    }
    if (!closed) throw std::runtime_error(path + ": cut short (no closing line)");
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ":" + std::to_string(line_no) +
                             ": not a plan.json line: " + e.what());
  }
  return plan;
}

}  // namespace sftc::sil
