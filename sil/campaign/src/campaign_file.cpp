#include "campaign/campaign_file.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "experiment/controller_variant.hpp"
#include "experiment/experiment.hpp"
#include "experiment/run_options.hpp"
#include "experiment/scenario.hpp"
#include "experiment/scenario_file.hpp"
#include "experiment/toml_key_depth.hpp"

namespace sftc::sil {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kTopKeys{"name",  "description", "scenarios", "controllers",
                                        "seeds", "tau_s",       "period_s",  "duration_s",
                                        "sweep", "keep"};
const std::vector<std::string> kKeepKeys{"traces"};
std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& e : v) s += (s.empty() ? "" : ", ") + e;
  return s;
}

/// The shortest decimal that reads back as `v` (0.1, not 0.10000000000000001).
std::string shortest(double v) {
  char buf[40];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  std::string where(const toml::source_region& r) const {
    std::ostringstream os;
    os << file_;
    if (r.begin.line != 0) os << ':' << r.begin.line << ':' << r.begin.column;
    return os.str();
  }
  [[noreturn]] void fail(const toml::source_region& r, const std::string& msg) const {
    throw CampaignFileError(where(r) + ": " + msg);
  }
  [[noreturn]] void fail_at(const std::string& where, const std::string& msg) const {
    throw CampaignFileError(where + ": " + msg);
  }

  void check_keys(const toml::table& t, const std::vector<std::string>& allowed,
                  const std::string& section) const {
    for (const auto& [k, v] : t) {
      const std::string key(k.str());
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        fail(k.source(), "unknown key '" + section + key + "'; expected one of: " + join(allowed));
      }
    }
  }

  std::vector<std::pair<std::string, std::string>> strings(const toml::table& root,
                                                           const std::string& key) const {
    const toml::node* n = root.get(key);
    if (n == nullptr) fail(root.source(), "missing '" + key + "' (a list of names)");
    const toml::array* a = n->as_array();
    if (a == nullptr) fail(n->source(), "'" + key + "' must be a list of strings");
    if (a->empty()) fail(n->source(), "'" + key + "' is empty");
    std::vector<std::pair<std::string, std::string>> out;
    for (const toml::node& e : *a) {
      const auto s = e.value<std::string>();
      if (!s) fail(e.source(), "'" + key + "' must hold strings only");
      for (const auto& o : out)
        if (o.first == *s) fail(e.source(), "'" + key + "' names '" + *s + "' twice");
      out.emplace_back(*s, where(e.source()));
    }
    return out;
  }

  double seconds(const toml::table& root, const std::string& key, double fallback) const {
    const toml::node* n = root.get(key);
    if (n == nullptr) return fallback;
    const auto v = n->value<double>();
    if (!v || !(*v > 0) || !std::isfinite(*v))
      fail(n->source(), "'" + key + "' must be a number of seconds > 0");
    return *v;
  }

 private:
  std::string file_;
};

}  // namespace

std::vector<std::uint64_t> parse_seed_range(const std::string& text) {
  const auto dots = text.find("..");
  const auto number = [&](const std::string& s, std::uint64_t& v) {
    if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || s.size() > 19)
      return false;
    v = std::strtoull(s.c_str(), nullptr, 10);
    return true;
  };
  std::uint64_t a = 0, b = 0;
  if (dots == std::string::npos || !number(text.substr(0, dots), a) ||
      !number(text.substr(dots + 2), b)) {
    throw std::invalid_argument("a seed range is \"A..B\" with integers 0 <= A <= B, got \"" +
                                text + "\"");
  }
  if (a > b) throw std::invalid_argument("the seed range \"" + text + "\" is empty (A > B)");
  if (b - a >= 100000000ULL)
    throw std::invalid_argument("the seed range \"" + text + "\" holds more than 1e8 seeds");
  std::vector<std::uint64_t> seeds;
  for (std::uint64_t s = a;; ++s) {
    seeds.push_back(s);
    if (s == b) break;
  }
  return seeds;
}

CampaignSpec parse_campaign_text(const std::string& text, const std::string& source_name,
                                 const std::string& base_dir) {
  const Reader r(source_name);
  toml::table root;
  // The scenario files' guard: toml++ recurses once per dotted part (stack overflow otherwise).
  if (const TomlKeyDepth deep = find_deep_toml_key(text, kMaxTomlKeyParts); deep.parts != 0) {
    toml::source_region where;
    where.begin = {static_cast<toml::source_index>(deep.line),
                   static_cast<toml::source_index>(deep.column)};
    r.fail(where, "a key of more than " + std::to_string(kMaxTomlKeyParts) +
                      " dotted parts (campaign keys have at most two)");
  }
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    r.fail(e.source(), std::string("TOML syntax error: ") + std::string(e.description()));
  }
  r.check_keys(root, kTopKeys, "");
  CampaignSpec spec;
  spec.source = source_name;
  spec.tau_s = r.seconds(root, "tau_s", kDefaultTau);
  spec.period_s = r.seconds(root, "period_s", kDefaultPeriod);
  if (root.get("duration_s") != nullptr) spec.duration_s = r.seconds(root, "duration_s", 0);
  if (spec.duration_s && *spec.duration_s > kMaxKeptTraceDuration_s)  // its runs keep traces
    r.fail(root.get("duration_s")->source(), "'duration_s' exceeds the run limit");

  // Seeds: "A..B" or a list of integers >= 0; default 1..10.
  std::vector<std::uint64_t> seeds = parse_seed_range("1..10");
  spec.seeds_text = "1..10";
  if (const toml::node* n = root.get("seeds")) {
    if (const auto s = n->value<std::string>()) {
      try {
        seeds = parse_seed_range(*s);
      } catch (const std::invalid_argument& e) {
        r.fail(n->source(), std::string("'seeds': ") + e.what());
      }
      spec.seeds_text = *s;
    } else if (const toml::array* a = n->as_array()) {
      if (a->empty()) r.fail(n->source(), "'seeds' is an empty list");
      seeds.clear();
      spec.seeds_text.clear();
      std::set<std::uint64_t> seen;
      for (const toml::node& e : *a) {
        const auto v = e.value<std::int64_t>();
        if (!e.is_integer() || !v || *v < 0) r.fail(e.source(), "'seeds' must hold integers >= 0");
        const auto u = static_cast<std::uint64_t>(*v);
        if (!seen.insert(u).second)
          r.fail(e.source(), "'seeds' lists " + std::to_string(u) + " twice");
        seeds.push_back(u);
        spec.seeds_text += (spec.seeds_text.empty() ? "" : ", ") + std::to_string(u);
      }
    } else {
      r.fail(n->source(), "'seeds' must be \"A..B\" or a list of integers");
    }
  }

  const auto controllers = r.strings(root, "controllers");
  std::vector<std::string> controller_names;
  for (const auto& [c, where] : controllers) {
    if (!controller_variant(c, spec.tau_s))
      r.fail_at(where, "unknown controller '" + c + "'; expected " + controller_variant_list());
    controller_names.push_back(c);
  }
  std::set<std::string> names;
  for (const auto& [s, where] : r.strings(root, "scenarios")) {
    CampaignScenario cs;
    cs.controllers = controller_names;
    cs.seeds = seeds;
    cs.where = where;
    std::string name = s;
    if (builtin_scenario(s)) {
      cs.ref = s;
    } else {
      const fs::path p = fs::path(s).is_absolute() ? fs::path(s) : fs::path(base_dir) / s;
      cs.ref = p.lexically_normal().string();
      std::error_code ec;
      if (!fs::is_regular_file(cs.ref, ec)) {
        r.fail_at(where, "scenario '" + s + "' is neither a built-in scenario nor a file (" +
                             cs.ref + " not found)");
      }
      try {
        const ScenarioFile sf = load_scenario_file(cs.ref);
        name = sf.scenario.name;
        if (sf.controller)
          r.fail_at(where, "scenario file '" + s + "' pins controller = \"" + *sf.controller +
                               "\"; a campaign takes its controllers from 'controllers'");
      } catch (const ScenarioFileError& e) {
        r.fail_at(where, "scenario '" + s + "': " + e.what());
      }
    }
    if (!names.insert(name).second)
      r.fail_at(where, "two scenarios are named '" + name + "' (run ids would collide)");
    spec.scenarios.push_back(cs);
  }

  if (const toml::node* n = root.get("sweep")) {
    const toml::table* t = n->as_table();
    if (t == nullptr) r.fail(n->source(), "'sweep' must be a table of key = [values]");
    spec.where_sweep = r.where(n->source());
    for (const auto& [k, v] : *t) {
      SweepKey sk;
      sk.key = std::string(k.str());
      const toml::array* a = v.as_array();
      if (a == nullptr || a->empty())
        r.fail(k.source(), "'sweep." + sk.key + "' must be a non-empty list of values");
      for (const toml::node& e : *a) {
        std::string value;
        if (const auto d = e.value_exact<double>())
          value = shortest(*d);
        else if (const auto i = e.value_exact<std::int64_t>())
          value = std::to_string(*i);
        else if (const auto b = e.value_exact<bool>())
          value = *b ? "true" : "false";
        else if (const auto s = e.value_exact<std::string>())
          value = *s;
        else
          r.fail(e.source(), "'sweep." + sk.key + "' values must be numbers, booleans or strings");
        if (std::find(sk.values.begin(), sk.values.end(), value) != sk.values.end())
          r.fail(e.source(), "'sweep." + sk.key + "' lists " + value + " twice");
        // Each value alone must be a valid --set (key and value), before any run starts.
        double period = spec.period_s;
        try {
          make_controller_params("apid-smc", spec.tau_s, period, {{sk.key, value}});
        } catch (const std::invalid_argument& err) {
          r.fail(e.source(), "'sweep." + sk.key + "': " + err.what());
        }
        sk.values.push_back(value);
        sk.where.push_back(r.where(e.source()));
      }
      spec.sweep.push_back(sk);
    }
  }
  if (const toml::node* n = root.get("keep")) {
    const toml::table* t = n->as_table();
    if (t == nullptr) r.fail(n->source(), "'keep' must be a table (traces = [run ids])");
    r.check_keys(*t, kKeepKeys, "keep.");
    if (const toml::node* tr = t->get("traces")) {
      const toml::array* a = tr->as_array();
      if (a == nullptr) r.fail(tr->source(), "'keep.traces' must be a list of run ids or globs");
      for (const toml::node& e : *a) {
        const auto s = e.value<std::string>();
        if (!s) r.fail(e.source(), "'keep.traces' must hold strings (run ids or globs)");
        spec.keep_traces.push_back(*s);
      }
    }
  }
  return spec;
}

CampaignSpec load_campaign_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CampaignFileError(path + ": cannot open the campaign file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_campaign_text(text.str(), path, fs::path(path).parent_path().string());
}

std::string campaign_file_keys_help() {
  return "Campaign file (TOML) keys: scenarios = [built-in names or scenario files, relative to "
         "the campaign file], controllers = [names], seeds = \"A..B\" or [integers] (default "
         "\"1..10\"; deterministic scenarios run once), tau_s, period_s, duration_s, name, "
         "description; [sweep] KEY = [values] for any --set key (the grid is their product); "
         "[keep] traces = [run ids or globs] (trace.csv only for these).";
}

}  // namespace sftc::sil
