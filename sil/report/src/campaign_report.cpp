#include "report/campaign_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>

#include "experiment/controller_variant.hpp"

namespace sftc::sil {
namespace {

using Run = CampaignRun;

struct Stat {
  double median = std::nan(""), worst = std::nan("");
  bool any = false;
};

/// Order statistics of a stream of n ascending values: keeps only the ones the quantiles `qs` and
/// the largest need (memory independent of n).
class OrderStats {
 public:
  OrderStats(std::size_t n, std::initializer_list<double> qs) {
    for (const double q : qs) {
      if (n == 0) break;
      const double h = q * static_cast<double>(n - 1);
      const auto lo = static_cast<std::size_t>(std::floor(h));
      need_[lo] = std::nan("");
      need_[std::min(lo + 1, n - 1)] = std::nan("");
    }
  }
  void add(double v, const std::string& id) {
    const auto it = need_.find(seen_);
    if (it != need_.end()) it->second = v;
    ++seen_;
    last_ = v;
    last_id_ = id;
  }
  std::size_t size() const { return seen_; }
  double quantile(double q) const {
    return quantile_of(seen_, q, [this](std::size_t i) { return need_.at(i); });
  }
  double last() const { return last_; }
  const std::string& last_id() const { return last_id_; }
  Stat stat() const {
    Stat s;
    if (seen_ == 0) return s;
    s.median = quantile(0.5);
    s.worst = last_;
    s.any = true;
    return s;
  }

 private:
  std::size_t seen_ = 0;
  std::map<std::size_t, double> need_;
  double last_ = std::nan("");
  std::string last_id_;
};

std::string num(double v, const char* fmt = "%.3f") {
  if (std::isinf(v)) return "never";
  if (std::isnan(v)) return "–";
  char b[32];
  std::snprintf(b, sizeof b, fmt, v);
  return b;
}

/// One group: one controller (at one sweep point) on one scenario, every seed.
struct Group {
  CampaignGroup g;
  std::string label() const {
    return controller_variant_label(g.controller) + (g.point.empty() ? "" : " [" + g.point + "]");
  }
};

double rms_ratio(const Run& r, std::size_t axis) {
  const MetricAxis& a = metric_axes()[axis];
  return (r.metrics.*a.member).rms / (r.passive.*a.member).rms;
}
bool peak_z_ok(const Run& r) {
  return r.metrics.heave.peak <= r.passive.heave.peak;
}
bool peak_theta_ok(const Run& r) {
  return r.metrics.pitch.peak <= r.passive.pitch.peak;
}
bool peak_phi_ok(const Run& r) {
  return r.metrics.roll.peak <= r.passive.roll.peak;
}

std::string cell(const Stat& s, bool seeded, const char* fmt = "%.3f") {
  if (!s.any) return "–";
  return seeded ? num(s.median, fmt) + " / " + num(s.worst, fmt) : num(s.median, fmt);
}

const char* const kApidFamily[] = {"apid-smc", "apid-smc-realloc", "apid-smc-nofa"};
bool apid_family(const std::string& c) {
  return std::find(std::begin(kApidFamily), std::end(kApidFamily), c) != std::end(kApidFamily);
}

const std::map<std::string, std::string>& goal_texts() {
  static const std::map<std::string, std::string> t{
      {"finite", "the run stays finite (every run)"},
      {"no_fault_ratios",
       "RMS heave, pitch, roll ≤ 0.2 and RMS accelerations ≤ 0.5 × passive (apid-smc, no fault, "
       "the paper's road)"},
      {"single_fault_ratios",
       "RMS heave ≤ 0.5 and the other five ≤ 1 × passive (APID-SMC variants, one faulted corner)"},
      {"multi_fault_peak_heave",
       "peak heave ≤ the passive car's (APID-SMC variants, more than one faulted corner)"},
  };
  return t;
}
std::string goal_text(const std::string& goal) {
  return goal_texts().at(goal);
}

class Report {
 public:
  Report(std::ostream& os, CampaignRows& rows, const CampaignInfo& info, const PlotOutcome& plots)
      : rows_(rows), info_(info), plots_(plots), os_(os) {
    count_ = rows.count();
    for (CampaignGroup& g : rows.groups()) {
      if (std::find(order_.begin(), order_.end(), g.scenario) == order_.end())
        order_.push_back(g.scenario);
      const std::string scenario = g.scenario;  // read before the move below
      groups_[scenario].push_back(Group{std::move(g)});
    }
    const auto& names = controller_variant_names();
    const auto rank = [&](const std::string& c) {
      return std::find(names.begin(), names.end(), c) - names.begin();
    };
    for (auto& [s, gs] : groups_) {
      // Controllers in variant order; points keep their plan order (stable sort).
      std::stable_sort(gs.begin(), gs.end(), [&](const Group& a, const Group& b) {
        return rank(a.g.controller) < rank(b.g.controller);
      });
    }
    // Scenarios: built-in order, then the others in plan order.
    std::vector<std::string> sorted;
    for (const char* const* n = builtin_scenario_names(); *n != nullptr; ++n)
      if (groups_.count(*n) != 0) sorted.emplace_back(*n);
    for (const char* const* n = builtin_road_scenario_names(); *n != nullptr; ++n)
      if (groups_.count(*n) != 0) sorted.emplace_back(*n);
    for (const std::string& n : order_)
      if (std::find(sorted.begin(), sorted.end(), n) == sorted.end()) sorted.push_back(n);
    order_ = sorted;
  }

  void write() {
    os_ << "# suspension-ftc SIL campaign\n\n";
    os_ << "τ = " << num(info_.tau_s, "%.6g")
        << " s (plant nominal and controller), control period " << num(info_.period_s, "%.6g")
        << " s, seeds " << info_.seeds << "; " << count_ << " of " << info_.planned
        << " planned runs (" << info_.source << ").\n\n";
    os_ << "**RMS ratio** = the controller's RMS / the passive RMS on the same scenario and seed "
           "(lower is better). **Recovery** = earliest t after which |y − y_nominal| stays within "
           "10 % of the passive run's peak |y| to the end, y_nominal = the same controller's "
           "fault-free nominal run; *never* = still outside at the end (README \"Metrics\"). For "
           "seeded scenarios a cell is *median / worst* over the finite runs; *finite* counts the "
           "runs that stayed finite.\n\n";
    if (!info_.errors.empty()) {
      os_ << "**Errors** (these runs are missing):\n\n";
      for (const auto& e : info_.errors) os_ << "- " << e << "\n";
      os_ << "\n";
    }
    goals();
    run_goal_statistics();
    failing_runs();
    for (const std::string& s : order_) {
      if (groups_.at(s).front().g.first.ride)
        road_table(s);
      else
        scenario_table(s);
    }
    distributions();
    plots();
    os_ << "\n" << info_.timing << "\n";
  }

 private:
  /// The first group of controller `c` on `s` (the one without a sweep point, if any).
  const Group* group(const std::string& s, const std::string& c) const {
    const auto i = groups_.find(s);
    if (i == groups_.end()) return nullptr;
    for (const Group& g : i->second)
      if (g.g.controller == c) return &g;
    return nullptr;
  }

  /// Median and worst of `v` over the finite runs of `g`.
  Stat over_finite(const Group& g, const RunValue& v) {
    OrderStats o(g.g.finite, {0.5});
    rows_.each_sorted(g.g, v, true, [&](double x, const std::string& id) { o.add(x, id); });
    return o.stat();
  }
  Stat over_finite(const Group& g, RunValue::Kind kind, std::size_t axis) {
    RunValue v;
    v.kind = kind;
    v.axis = axis;
    return over_finite(g, v);
  }
  /// The fraction of the runs of `g` that are finite and meet `pred`.
  double fraction(const Group& g, bool (*pred)(const Run&)) {
    std::size_t k = 0;
    rows_.each_run(g.g, [&](const Run& r) { k += (r.finite && pred(r)) ? 1U : 0U; });
    return g.g.runs == 0 ? std::nan("") : static_cast<double>(k) / static_cast<double>(g.g.runs);
  }

  void scenario_table(const std::string& s) {
    const auto it = groups_.find(s);
    if (it == groups_.end()) return;
    const Group* any = &it->second.front();
    const Run& first = any->g.first;
    const bool seeded = first.seed.has_value();
    const bool faults = first.recovery.has_value();
    const bool sync = first.fault_corners > 1;
    os_ << "## " << s << "\n\n";
    os_ << (seeded ? "Uncertain parameters, seeds " +
                         num(static_cast<double>(first.seed.value_or(0)), "%.0f") + ".." +
                         num(static_cast<double>(any->g.last_seed), "%.0f")
                   : std::string("Deterministic (nominal parameters)"))
        << (faults ? "; actuator faults." : ".") << "\n\n";
    os_ << "| controller | finite | RMS heave | RMS pitch | RMS roll | RMS acc heave | RMS acc "
           "pitch | RMS acc roll |";
    if (faults) os_ << " recovery heave [s] | recovery pitch [s] | recovery roll [s] |";
    if (sync) os_ << " peak heave ≤ passive | peak pitch ≤ passive | peak roll ≤ passive |";
    os_ << "\n|---|---|---|---|---|---|---|---|";
    if (faults) os_ << "---|---|---|";
    if (sync) os_ << "---|---|---|";
    os_ << "\n";
    for (const Group& g : it->second) {
      const std::size_t nf = g.g.finite;
      os_ << "| " << g.label() << " | " << (nf < g.g.runs ? "**" : "") << nf << "/" << g.g.runs
          << (nf < g.g.runs ? "**" : "") << " |";
      for (std::size_t a = 0; a < 6; ++a)
        os_ << " " << cell(over_finite(g, RunValue::Kind::kRmsRatio, a), seeded) << " |";
      if (faults) {
        for (std::size_t a = 0; a < 3; ++a)
          os_ << " " << cell(over_finite(g, RunValue::Kind::kRecovery, a), seeded, "%.2f") << " |";
      }
      if (sync) {
        for (auto* pred : {&peak_z_ok, &peak_theta_ok, &peak_phi_ok})
          os_ << " " << num(fraction(g, pred), "%.2f") << " |";
      }
      os_ << "\n";
    }
    {
      // The passive reference of every run on this scenario and seed is the same.
      os_ << "\nPassive RMS" << (seeded ? " (median over seeds)" : "") << ":";
      for (std::size_t a = 0; a < metric_axes().size(); ++a) {
        const MetricAxis& ax = metric_axes()[a];
        RunValue v;
        v.kind = RunValue::Kind::kPassiveRms;
        v.axis = a;
        OrderStats o(any->g.runs, {0.5});
        rows_.each_sorted(any->g, v, false, [&](double x, const std::string& id) { o.add(x, id); });
        os_ << (a == 0 ? " " : ", ") << ax.name << " " << num(o.stat().median, "%.3e") << " "
            << ax.unit;
      }
      os_ << ".\n";
    }
    os_ << "\n";
  }

  /// A road scenario: the ride criteria (README "Metrics"), each cell the value and, in
  /// parentheses, the ratio to the conventional car on the same road and seed (medians over seeds).
  void road_table(const std::string& s) {
    const auto it = groups_.find(s);
    if (it == groups_.end()) return;
    const Run& first = it->second.front().g.first;
    if (!first.ride) return;
    const bool seeded = first.seed.has_value();
    os_ << "## " << s << "\n\n"
        << (seeded ? "Road seeds; cells are medians over the finite runs. " : "")
        << "Value (ratio to the conventional car, same road, seed and vehicle; – where the "
           "conventional car's value is 0); DTL and travel: the worst corner; contacts: all four "
           "corners. Every criterion per corner, and the ratios to the locked car, are in each "
           "run's metrics.json (\"ride\").\n\n";
    static const std::vector<std::pair<const char*, const char*>> cols{
        {"wk_rms_cg_mps2", "Wk CG [m/s²]"},
        {"wk_rms_seat_mps2", "Wk seat [m/s²]"},
        {"vdv_seat_m_s175", "VDV seat"},
        {"dtl_rms_max", "DTL rms"},
        {"dtl_peak_max", "DTL peak"},
        {"lift_off_fraction_max", "lift-off"},
        {"travel_rms_max_m", "travel rms [mm]"},
        {"travel_peak_max_m", "travel peak [mm]"},
        {"bump_stop_contacts_total", "contacts"},
        {"power_mean_w", "power mean [kW]"},
        {"power_peak_w", "power peak [kW]"}};
    os_ << "| controller | finite |";
    for (const auto& c : cols) os_ << " " << c.second << " |";
    os_ << "\n|---|---|";
    for (std::size_t i = 0; i < cols.size(); ++i) os_ << "---|";
    os_ << "\n";
    for (const Group& g : it->second) {
      os_ << "| " << g.label() << " | " << g.g.finite << "/" << g.g.runs << " |";
      for (const auto& [key, label] : cols) {
        const std::string k = key;
        const double scale = k.find("travel") == 0 ? 1e3 : k.find("power") == 0 ? 1e-3 : 1.0;
        RunValue value;
        value.kind = RunValue::Kind::kRide;
        value.criterion = k;
        RunValue ratio = value;
        ratio.kind = RunValue::Kind::kRideRatio;
        const Stat v = over_finite(g, value);
        const Stat q = over_finite(g, ratio);
        os_ << " " << num(v.median * scale, "%.3g") << " ("
            << (std::isfinite(q.median) ? num(q.median, "%.2f") : std::string("–")) << ") |";
      }
      os_ << "\n";
    }
    os_ << "\n";
  }

  void check(const std::string& what, bool ok, const std::string& detail) {
    os_ << "| " << what << " | " << (ok ? "pass" : "**FAIL**") << " | " << detail << " |\n";
  }

  /// The measurable goals, checked against this campaign (informative; tests assert them).
  void goals() {
    os_ << "## Goals\n\n| goal | result | measured |\n|---|---|---|\n";
    if (const Group* g = group("nominal", "apid-smc"); g != nullptr && g->g.runs > 0) {
      const Run& r = g->g.first;
      bool disp = true, acc = true;
      std::string d;
      for (std::size_t a = 0; a < 6; ++a) {
        const double v = rms_ratio(r, a);
        bool& flag = a < 3 ? disp : acc;
        flag = flag && r.finite && v <= (a < 3 ? 0.2 : 0.5);
        d += std::string(a ? ", " : "") + metric_axes()[a].name + " " + num(v);
      }
      check("nominal: APID-SMC RMS displacement ≤ 0.20, acceleration ≤ 0.50 × passive", disp && acc,
            d);
      if (const Group* smc = group("nominal", "smc"); smc != nullptr && smc->g.runs > 0) {
        const Run& b = smc->g.first;
        check("nominal: APID-SMC beats SMC on RMS heave and pitch",
              rms_ratio(r, 0) < rms_ratio(b, 0) && rms_ratio(r, 1) < rms_ratio(b, 1),
              "heave " + num(rms_ratio(r, 0)) + " vs " + num(rms_ratio(b, 0)) + ", pitch " +
                  num(rms_ratio(r, 1)) + " vs " + num(rms_ratio(b, 1)));
      }
    }
    for (const char* c : {"apid-smc", "apid-smc-realloc", "apid-smc-nofa"}) {
      const Group* g = group("synchronous-faults", c);
      if (g == nullptr) continue;
      const std::size_t nf = g->g.finite;
      const double peak = fraction(*g, &peak_z_ok);
      Stat rec[3];
      for (std::size_t a = 0; a < 3; ++a) rec[a] = over_finite(*g, RunValue::Kind::kRecovery, a);
      check(std::string("synchronous-faults, ") + c +
                ": all finite, peak heave ≤ passive every seed, median recovery ≤ 4.5 / 5 / 5 s",
            nf == g->g.runs && peak == 1.0 && rec[0].median <= 4.5 && rec[1].median <= 5.0 &&
                rec[2].median <= 5.0,
            std::to_string(nf) + "/" + std::to_string(g->g.runs) + " finite, peak heave ok " +
                num(peak, "%.2f") + ", median recovery " + num(rec[0].median, "%.2f") + " / " +
                num(rec[1].median, "%.2f") + " / " + num(rec[2].median, "%.2f") + " s");
    }
    for (const char* c : {"apid-smc", "apid-smc-realloc", "apid-smc-nofa"}) {
      bool ok = true, seen = false;
      std::string d;
      for (const char* s : {"fault-fr", "fault-fl", "fault-rr", "fault-rl"}) {
        const Group* g = group(s, c);
        if (g == nullptr) continue;
        seen = true;
        const Stat z = over_finite(*g, RunValue::Kind::kRmsRatio, 0);
        double others = 0;
        for (std::size_t a = 1; a < 6; ++a)
          others = std::max(others, over_finite(*g, RunValue::Kind::kRmsRatio, a).worst);
        ok = ok && g->g.finite == g->g.runs && z.worst <= 0.5 && others <= 1.0;
        d += std::string(d.empty() ? "" : "; ") + s + ": heave " + num(z.worst) + ", others ≤ " +
             num(others);
      }
      if (seen)
        check(std::string("fault-xx, ") + c +
                  ": all finite, worst RMS heave ≤ 0.5, the rest ≤ 1 × passive",
              ok, d);
    }
    os_ << "\n";
  }

  static std::string code(const std::string& s) { return "`" + s + "`"; }

  /// Per goal, per scenario and controller: how many runs meet it, the 95 % Wilson lower bound on
  /// the rate, the worst runs.
  void run_goal_statistics() {
    os_ << "## Per-run goals\n\n"
           "Each run is checked against the goals that apply to it (README \"Campaigns\"). "
           "*Wilson 95 %* is the lower bound of the 95 % Wilson score interval of the pass rate; "
           "*worst* are the runs that miss by most (excess over the limit).\n\n";
    for (const std::string& goal : run_goal_names())
      os_ << "- `" << goal << "`: " << goal_text(goal) << "\n";
    os_ << "\n| goal | scenario | controller | runs | pass | rate | Wilson 95 % | worst |\n"
           "|---|---|---|---|---|---|---|---|\n";
    // Per group and goal: runs, passes and the three largest misses (ties in group order), from
    // one pass over each group's runs.
    struct Tally {
      std::size_t n = 0, k = 0;
      std::vector<std::pair<double, std::string>> worst;  ///< at most three, largest first
    };
    const auto& names = run_goal_names();
    std::map<const Group*, std::vector<Tally>> tallies;
    for (const std::string& s : order_) {
      for (const Group& g : groups_.at(s)) {
        std::vector<Tally>& t = tallies[&g];
        t.resize(names.size());
        rows_.each_run(g.g, [&](const Run& r) {
          for (const GoalCheck& c : run_goals(r)) {
            Tally& y = t[static_cast<std::size_t>(std::find(names.begin(), names.end(), c.goal) -
                                                  names.begin())];
            ++y.n;
            if (c.pass) {
              ++y.k;
              continue;
            }
            // Insert after every miss at least as large: a stable order by excess.
            auto at = std::find_if(y.worst.begin(), y.worst.end(),
                                   [&](const auto& w) { return w.first < c.excess; });
            y.worst.insert(at, {c.excess, r.id});
            if (y.worst.size() > 3) y.worst.pop_back();
          }
        });
      }
    }
    for (std::size_t gi = 0; gi < names.size(); ++gi) {
      const std::string& goal = names[gi];
      std::size_t all_n = 0, all_k = 0;
      for (const std::string& s : order_) {
        for (const Group& g : groups_.at(s)) {
          const Tally& t = tallies.at(&g)[gi];
          if (t.n == 0) continue;
          all_n += t.n;
          all_k += t.k;
          std::string worst;
          for (std::size_t i = 0; i < t.worst.size(); ++i) {
            worst += (i ? ", " : "") + code(t.worst[i].second) + " (+" +
                     num(t.worst[i].first, "%.3g") + ")";
          }
          os_ << "| " << goal << " | " << s << " | " << g.label() << " | " << t.n << " | " << t.k
              << " | " << num(static_cast<double>(t.k) / static_cast<double>(t.n)) << " | "
              << num(wilson_lower_bound(t.k, t.n)) << " | " << (worst.empty() ? "–" : worst)
              << " |\n";
        }
      }
      if (all_n > 0) {
        os_ << "| **" << goal << "** | all | all | " << all_n << " | " << all_k << " | "
            << num(static_cast<double>(all_k) / static_cast<double>(all_n)) << " | "
            << num(wilson_lower_bound(all_k, all_n)) << " | |\n";
      }
    }
    os_ << "\n";
  }

  static std::string missed(const Run& r) {
    std::string failed;
    for (const GoalCheck& c : run_goals(r)) {
      if (!c.pass)
        failed += (failed.empty() ? "" : ", ") + c.goal + " (+" + num(c.excess, "%.3g") + ")";
    }
    return failed;
  }

  /// Every run that misses a goal, with the one command that reproduces it (two passes: the count
  /// comes first, and the rows go straight to the output).
  void failing_runs() {
    os_ << "## Failing runs\n\n";
    std::size_t count = 0;
    rows_.each_run([&](const Run& r) { count += missed(r).empty() ? 0U : 1U; });
    if (count == 0) {
      os_ << "None: every run meets every goal that applies to it.\n\n";
      return;
    }
    os_ << count << " of " << count_
        << " runs miss a goal; each line reproduces its run alone.\n\n"
           "| run | goals missed (excess) | reproduce |\n|---|---|---|\n";
    rows_.each_run([&](const Run& r) {
      const std::string failed = missed(r);
      if (!failed.empty())
        os_ << "| " << code(r.id) << " | " << failed << " | " << code(r.reproduce) << " |\n";
    });
    os_ << "\n";
  }

  /// Per scenario, controller and metric over the seeds: median, 5th and 95th percentile, worst.
  void distributions() {
    std::ostringstream rows;
    for (const std::string& s : order_) {
      for (const Group& g : groups_.at(s)) {
        if (g.g.runs < 2 || g.g.controller == "passive") continue;  // passive: ratios of 1
        const auto row = [&](const std::string& metric, RunValue::Kind kind, std::size_t axis) {
          RunValue v;
          v.kind = kind;
          v.axis = axis;
          OrderStats o(g.g.finite, {0.5, 0.05, 0.95});
          rows_.each_sorted(g.g, v, true, [&](double x, const std::string& id) { o.add(x, id); });
          if (o.size() == 0) return;
          rows << "| " << s << " | " << g.label() << " | " << metric << " | " << o.size() << " | "
               << num(o.quantile(0.5)) << " | " << num(o.quantile(0.05)) << " | "
               << num(o.quantile(0.95)) << " | " << num(o.last()) << " " << code(o.last_id())
               << " |\n";
        };
        for (std::size_t a = 0; a < metric_axes().size(); ++a)
          row(std::string("RMS ratio ") + metric_axes()[a].name, RunValue::Kind::kRmsRatio, a);
        if (g.g.first.recovery) {
          const char* names[3] = {"recovery heave [s]", "recovery pitch [s]", "recovery roll [s]"};
          for (std::size_t a = 0; a < 3; ++a) row(names[a], RunValue::Kind::kRecovery, a);
        }
      }
    }
    if (rows.str().empty()) return;
    os_ << "## Distributions over seeds\n\n"
           "Finite runs of each seeded group; percentiles interpolate linearly between order "
           "statistics (numpy's default); *worst* is the largest value and its run.\n\n"
           "| scenario | controller | metric | runs | median | p5 | p95 | worst |\n"
           "|---|---|---|---|---|---|---|---|\n"
        << rows.str() << "\n";
  }

  void plots() {
    os_ << "## Figures\n\n";
    if (!plots_.ok) {
      os_ << "No figures: " << plots_.message << "\n";
      return;
    }
    if (plots_.figures.empty()) os_ << "The plot tool listed no figures.\n";
    for (const auto& f : plots_.figures) os_ << "![" << f << "](" << f << ")\n\n";
  }

  CampaignRows& rows_;
  const CampaignInfo& info_;
  const PlotOutcome& plots_;
  std::ostream& os_;
  std::size_t count_ = 0;
  std::map<std::string, std::vector<Group>> groups_;
  std::vector<std::string> order_;  ///< scenarios in report order
};

}  // namespace

const std::vector<std::string>& run_goal_names() {
  static const std::vector<std::string> names{"finite", "no_fault_ratios", "single_fault_ratios",
                                              "multi_fault_peak_heave"};
  return names;
}

std::vector<GoalCheck> run_goals(const CampaignRun& r) {
  std::vector<GoalCheck> checks;
  const double inf = std::numeric_limits<double>::infinity();
  checks.push_back({"finite", r.finite, r.finite ? 0.0 : inf});
  const auto limits = [&](const std::string& goal, const double(&limit)[6]) {
    double excess = -inf;
    for (std::size_t a = 0; a < 6; ++a) excess = std::max(excess, rms_ratio(r, a) - limit[a]);
    if (!r.finite || std::isnan(excess)) excess = inf;
    checks.push_back({goal, excess <= 0.0, excess});
  };
  if (r.controller == "apid-smc" && r.fault_corners == 0 && !r.ride) {
    const double limit[6] = {0.2, 0.2, 0.2, 0.5, 0.5, 0.5};
    limits("no_fault_ratios", limit);
  }
  if (apid_family(r.controller) && r.fault_corners == 1) {
    const double limit[6] = {0.5, 1.0, 1.0, 1.0, 1.0, 1.0};
    limits("single_fault_ratios", limit);
  }
  if (apid_family(r.controller) && r.fault_corners > 1) {
    double excess = r.metrics.heave.peak / r.passive.heave.peak - 1.0;
    if (!r.finite || std::isnan(excess)) excess = inf;
    checks.push_back({"multi_fault_peak_heave", excess <= 0.0, excess});
  }
  return checks;
}

double wilson_lower_bound(std::size_t k, std::size_t n) {
  if (n == 0) return 0.0;
  const double z = 1.96, nn = static_cast<double>(n), p = static_cast<double>(k) / nn;
  const double centre = p + z * z / (2 * nn);
  const double spread = z * std::sqrt(p * (1 - p) / nn + z * z / (4 * nn * nn));
  return std::max(0.0, (centre - spread) / (1 + z * z / nn));
}

double quantile_of(std::size_t n, double q, const std::function<double(std::size_t)>& at) {
  if (n == 0) return std::nan("");
  const double h = q * static_cast<double>(n - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, n - 1);
  const double frac = h - static_cast<double>(lo);
  const double a = at(lo), b = at(hi);
  if (frac == 0.0 || a == b) return a;  // also inf == inf ("never")
  return a + frac * (b - a);
}

double quantile_sorted(const std::vector<double>& v, double q) {
  return quantile_of(v.size(), q, [&v](std::size_t i) { return v[i]; });
}

CampaignRun campaign_run(const RunRecord& rec, int fault_corners, std::string id, std::string point,
                         std::string reproduce) {
  CampaignRun r;
  r.id = std::move(id);
  r.point = std::move(point);
  r.reproduce = std::move(reproduce);
  r.scenario = rec.scenario;
  r.controller = rec.controller;
  r.seed = rec.seed;
  r.tau_s = rec.tau_s;
  r.period_s = rec.period_s;
  r.duration_s = rec.duration_s;
  r.finite = rec.finite;
  r.fault_corners = fault_corners;
  r.metrics = rec.metrics;
  r.passive = rec.passive;
  r.recovery = rec.recovery;
  if (rec.ride) r.ride = flatten(*rec.ride);
  if (rec.ride_conventional) r.ride_conventional = flatten(*rec.ride_conventional);
  if (rec.ride_locked) r.ride_locked = flatten(*rec.ride_locked);
  return r;
}

void write_campaign_report(std::ostream& os, CampaignRows& rows, const CampaignInfo& info,
                           const PlotOutcome& plots) {
  Report(os, rows, info, plots).write();
}

}  // namespace sftc::sil
