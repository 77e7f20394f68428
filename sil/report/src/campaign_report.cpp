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

constexpr double kNever = std::numeric_limits<double>::infinity();
using Run = CampaignRun;

struct Stat {
  double median = std::nan(""), worst = std::nan("");
  bool any = false;
};

Stat stat(std::vector<double> v) {
  Stat s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.median = quantile_sorted(v, 0.5);
  s.worst = v.back();
  s.any = true;
  return s;
}

std::string num(double v, const char* fmt = "%.3f") {
  if (std::isinf(v)) return "never";
  if (std::isnan(v)) return "–";
  char b[32];
  std::snprintf(b, sizeof b, fmt, v);
  return b;
}

/// One group: one controller (at one sweep point) on one scenario, every seed.
struct Group {
  std::string controller, point;
  std::vector<const Run*> runs;
  std::string label() const {
    return controller_variant_label(controller) + (point.empty() ? "" : " [" + point + "]");
  }
  std::vector<const Run*> finite() const {
    std::vector<const Run*> f;
    for (const auto* r : runs)
      if (r->finite) f.push_back(r);
    return f;
  }
  template <typename Get>
  Stat over_finite(Get get) const {
    std::vector<double> v;
    for (const auto* r : finite()) v.push_back(get(*r));
    return stat(v);
  }
  double fraction(bool (*pred)(const Run&)) const {
    std::size_t k = 0;
    for (const auto* r : runs) k += (r->finite && pred(*r)) ? 1U : 0U;
    return runs.empty() ? std::nan("") : static_cast<double>(k) / static_cast<double>(runs.size());
  }
};

double rms_ratio(const Run& r, std::size_t axis) {
  const MetricAxis& a = metric_axes()[axis];
  return (r.metrics.*a.member).rms / (r.passive.*a.member).rms;
}
double recovery(const Run& r, int axis) {
  if (!r.recovery) return std::nan("");
  const std::optional<double>& v = axis == 0   ? r.recovery->heave
                                   : axis == 1 ? r.recovery->pitch
                                               : r.recovery->roll;
  return v.value_or(kNever);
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
  Report(const std::vector<Run>& runs, const CampaignInfo& info, const PlotOutcome& plots)
      : runs_(runs), info_(info), plots_(plots) {
    for (const Run& r : runs) {
      if (std::find(order_.begin(), order_.end(), r.scenario) == order_.end())
        order_.push_back(r.scenario);
      auto& gs = groups_[r.scenario];
      auto it = std::find_if(gs.begin(), gs.end(), [&](const Group& g) {
        return g.controller == r.controller && g.point == r.point;
      });
      if (it == gs.end()) {
        gs.push_back(Group{r.controller, r.point, {}});
        it = gs.end() - 1;
      }
      it->runs.push_back(&r);
    }
    const auto& names = controller_variant_names();
    const auto rank = [&](const std::string& c) {
      return std::find(names.begin(), names.end(), c) - names.begin();
    };
    for (auto& [s, gs] : groups_) {
      // Controllers in variant order; points keep their plan order (stable sort).
      std::stable_sort(gs.begin(), gs.end(), [&](const Group& a, const Group& b) {
        return rank(a.controller) < rank(b.controller);
      });
      for (Group& g : gs) {
        std::stable_sort(g.runs.begin(), g.runs.end(), [](const auto* a, const auto* b) {
          return a->seed.value_or(0) < b->seed.value_or(0);
        });
      }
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

  std::string str() {
    os_ << "# suspension-ftc SIL campaign\n\n";
    os_ << "τ = " << num(info_.tau_s, "%.6g")
        << " s (plant nominal and controller), control period " << num(info_.period_s, "%.6g")
        << " s, seeds " << info_.seeds << "; " << runs_.size() << " of " << info_.planned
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
      const Run& first = *groups_.at(s).front().runs.front();
      if (first.ride)
        road_table(s);
      else
        scenario_table(s);
    }
    distributions();
    plots();
    os_ << "\n" << info_.timing << "\n";
    return os_.str();
  }

 private:
  /// The first group of controller `c` on `s` (the one without a sweep point, if any).
  const Group* group(const std::string& s, const std::string& c) const {
    const auto i = groups_.find(s);
    if (i == groups_.end()) return nullptr;
    for (const Group& g : i->second)
      if (g.controller == c) return &g;
    return nullptr;
  }

  void scenario_table(const std::string& s) {
    const auto it = groups_.find(s);
    if (it == groups_.end()) return;
    const Group* any = &it->second.front();
    const bool seeded = any->runs.front()->seed.has_value();
    const bool faults = any->runs.front()->recovery.has_value();
    const bool sync = any->runs.front()->fault_corners > 1;
    os_ << "## " << s << "\n\n";
    os_ << (seeded ? "Uncertain parameters, seeds " +
                         num(static_cast<double>(any->runs.front()->seed.value_or(0)), "%.0f") +
                         ".." + num(static_cast<double>(any->runs.back()->seed.value_or(0)), "%.0f")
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
    for (const Group& gr : it->second) {
      const Group* g = &gr;
      const std::size_t nf = g->finite().size();
      os_ << "| " << g->label() << " | " << (nf < g->runs.size() ? "**" : "") << nf << "/"
          << g->runs.size() << (nf < g->runs.size() ? "**" : "") << " |";
      for (std::size_t a = 0; a < 6; ++a) {
        os_ << " " << cell(g->over_finite([a](const Run& r) { return rms_ratio(r, a); }), seeded)
            << " |";
      }
      if (faults) {
        for (int a = 0; a < 3; ++a) {
          os_ << " "
              << cell(g->over_finite([a](const Run& r) { return recovery(r, a); }), seeded, "%.2f")
              << " |";
        }
      }
      if (sync) {
        for (auto* pred : {&peak_z_ok, &peak_theta_ok, &peak_phi_ok})
          os_ << " " << num(g->fraction(pred), "%.2f") << " |";
      }
      os_ << "\n";
    }
    {
      // The passive reference of every run on this scenario and seed is the same.
      os_ << "\nPassive RMS" << (seeded ? " (median over seeds)" : "") << ":";
      for (const MetricAxis& a : metric_axes()) {
        std::vector<double> v;
        for (const Run* r : any->runs) v.push_back((r->passive.*a.member).rms);
        const Stat st = stat(v);
        os_ << (&a == &metric_axes().front() ? " " : ", ") << a.name << " "
            << num(st.median, "%.3e") << " " << a.unit;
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
    const Run& first = *it->second.front().runs.front();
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
    for (const Group& gr : it->second) {
      const Group* g = &gr;
      const std::size_t nf = g->finite().size();
      os_ << "| " << g->label() << " | " << nf << "/" << g->runs.size() << " |";
      for (const auto& [key, label] : cols) {
        const std::string k = key;
        const double scale = k.find("travel") == 0 ? 1e3 : k.find("power") == 0 ? 1e-3 : 1.0;
        const Stat v = g->over_finite([&](const Run& r) { return ride_value(*r.ride, k); });
        const Stat q = g->over_finite([&](const Run& r) {
          return r.ride_conventional ? ride_value(*r.ride, k) / ride_value(*r.ride_conventional, k)
                                     : std::nan("");
        });
        os_ << " " << num(v.median * scale, "%.3g") << " ("
            << (std::isfinite(q.median) ? num(q.median, "%.2f") : std::string("–")) << ") |";
      }
      os_ << "\n";
    }
    os_ << "\n";
  }

  static double ride_value(const FlatCriteria& r, const std::string& key) {
    for (const auto& [name, value] : r)
      if (name == key) return value;
    return std::nan("");
  }

  void check(const std::string& what, bool ok, const std::string& detail) {
    os_ << "| " << what << " | " << (ok ? "pass" : "**FAIL**") << " | " << detail << " |\n";
  }

  /// The measurable goals, checked against this campaign (informative; tests assert them).
  void goals() {
    os_ << "## Goals\n\n| goal | result | measured |\n|---|---|---|\n";
    if (const Group* g = group("nominal", "apid-smc"); g != nullptr && !g->runs.empty()) {
      const Run& r = *g->runs.front();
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
      if (const Group* smc = group("nominal", "smc"); smc != nullptr && !smc->runs.empty()) {
        const Run& b = *smc->runs.front();
        check("nominal: APID-SMC beats SMC on RMS heave and pitch",
              rms_ratio(r, 0) < rms_ratio(b, 0) && rms_ratio(r, 1) < rms_ratio(b, 1),
              "heave " + num(rms_ratio(r, 0)) + " vs " + num(rms_ratio(b, 0)) + ", pitch " +
                  num(rms_ratio(r, 1)) + " vs " + num(rms_ratio(b, 1)));
      }
    }
    for (const char* c : {"apid-smc", "apid-smc-realloc", "apid-smc-nofa"}) {
      const Group* g = group("synchronous-faults", c);
      if (g == nullptr) continue;
      const std::size_t nf = g->finite().size();
      const double peak = g->fraction(&peak_z_ok);
      Stat rec[3];
      for (int a = 0; a < 3; ++a)
        rec[a] = g->over_finite([a](const Run& r) { return recovery(r, a); });
      check(std::string("synchronous-faults, ") + c +
                ": all finite, peak heave ≤ passive every seed, median recovery ≤ 4.5 / 5 / 5 s",
            nf == g->runs.size() && peak == 1.0 && rec[0].median <= 4.5 && rec[1].median <= 5.0 &&
                rec[2].median <= 5.0,
            std::to_string(nf) + "/" + std::to_string(g->runs.size()) + " finite, peak heave ok " +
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
        const Stat z = g->over_finite([](const Run& r) { return rms_ratio(r, 0); });
        double others = 0;
        for (std::size_t a = 1; a < 6; ++a) {
          others =
              std::max(others, g->over_finite([a](const Run& r) { return rms_ratio(r, a); }).worst);
        }
        ok = ok && g->finite().size() == g->runs.size() && z.worst <= 0.5 && others <= 1.0;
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
    for (const std::string& goal : run_goal_names()) {
      std::size_t all_n = 0, all_k = 0;
      for (const std::string& s : order_) {
        for (const Group& g : groups_.at(s)) {
          std::size_t n = 0, k = 0;
          std::vector<std::pair<double, const Run*>> misses;
          for (const Run* r : g.runs) {
            for (const GoalCheck& c : run_goals(*r)) {
              if (c.goal != goal) continue;
              ++n;
              if (c.pass)
                ++k;
              else
                misses.emplace_back(c.excess, r);
            }
          }
          if (n == 0) continue;
          all_n += n;
          all_k += k;
          std::stable_sort(misses.begin(), misses.end(),
                           [](const auto& a, const auto& b) { return a.first > b.first; });
          std::string worst;
          for (std::size_t i = 0; i < misses.size() && i < 3; ++i) {
            worst += (i ? ", " : "") + code(misses[i].second->id) + " (+" +
                     num(misses[i].first, "%.3g") + ")";
          }
          os_ << "| " << goal << " | " << s << " | " << g.label() << " | " << n << " | " << k
              << " | " << num(static_cast<double>(k) / static_cast<double>(n)) << " | "
              << num(wilson_lower_bound(k, n)) << " | " << (worst.empty() ? "–" : worst) << " |\n";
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

  /// Every run that misses a goal, with the one command that reproduces it.
  void failing_runs() {
    os_ << "## Failing runs\n\n";
    std::size_t count = 0;
    std::ostringstream rows;
    for (const Run& r : runs_) {
      std::string failed;
      for (const GoalCheck& c : run_goals(r)) {
        if (!c.pass)
          failed += (failed.empty() ? "" : ", ") + c.goal + " (+" + num(c.excess, "%.3g") + ")";
      }
      if (failed.empty()) continue;
      ++count;
      rows << "| " << code(r.id) << " | " << failed << " | " << code(r.reproduce) << " |\n";
    }
    if (count == 0) {
      os_ << "None: every run meets every goal that applies to it.\n\n";
      return;
    }
    os_ << count << " of " << runs_.size()
        << " runs miss a goal; each line reproduces its run alone.\n\n"
           "| run | goals missed (excess) | reproduce |\n|---|---|---|\n"
        << rows.str() << "\n";
  }

  /// Per scenario, controller and metric over the seeds: median, 5th and 95th percentile, worst.
  void distributions() {
    std::ostringstream rows;
    for (const std::string& s : order_) {
      for (const Group& g : groups_.at(s)) {
        if (g.runs.size() < 2 || g.controller == "passive") continue;  // passive: ratios of 1
        const auto row = [&](const std::string& metric, auto get) {
          std::vector<std::pair<double, const Run*>> v;
          for (const Run* r : g.finite()) v.emplace_back(get(*r), r);
          if (v.empty()) return;
          std::stable_sort(v.begin(), v.end(),
                           [](const auto& a, const auto& b) { return a.first < b.first; });
          std::vector<double> x;
          x.reserve(v.size());
          for (const auto& e : v) x.push_back(e.first);
          rows << "| " << s << " | " << g.label() << " | " << metric << " | " << x.size() << " | "
               << num(quantile_sorted(x, 0.5)) << " | " << num(quantile_sorted(x, 0.05)) << " | "
               << num(quantile_sorted(x, 0.95)) << " | " << num(x.back()) << " "
               << code(v.back().second->id) << " |\n";
        };
        for (std::size_t a = 0; a < metric_axes().size(); ++a)
          row(std::string("RMS ratio ") + metric_axes()[a].name,
              [a](const Run& r) { return rms_ratio(r, a); });
        if (g.runs.front()->recovery) {
          const char* names[3] = {"recovery heave [s]", "recovery pitch [s]", "recovery roll [s]"};
          for (int a = 0; a < 3; ++a) row(names[a], [a](const Run& r) { return recovery(r, a); });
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

  const std::vector<Run>& runs_;
  const CampaignInfo& info_;
  const PlotOutcome& plots_;
  std::map<std::string, std::vector<Group>> groups_;
  std::vector<std::string> order_;  ///< scenarios in report order
  std::ostringstream os_;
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

double quantile_sorted(const std::vector<double>& v, double q) {
  if (v.empty()) return std::nan("");
  const double h = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  const double frac = h - static_cast<double>(lo);
  if (frac == 0.0 || v[lo] == v[hi]) return v[lo];  // also inf == inf ("never")
  return v[lo] + frac * (v[hi] - v[lo]);
}

CampaignRun campaign_run(const RunRecord& rec, const Trace& trace, std::string id,
                         std::string point, std::string reproduce) {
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
  for (std::size_t j = 0; j < 4; ++j) {
    const bool faulted = std::any_of(trace.begin(), trace.end(),
                                     [j](const TraceRow& row) { return row.rho[j] < 1.0; });
    r.fault_corners += faulted ? 1 : 0;
  }
  r.metrics = rec.metrics;
  r.passive = rec.passive;
  r.recovery = rec.recovery;
  if (rec.ride) r.ride = flatten(*rec.ride);
  if (rec.ride_conventional) r.ride_conventional = flatten(*rec.ride_conventional);
  if (rec.ride_locked) r.ride_locked = flatten(*rec.ride_locked);
  return r;
}

std::string campaign_report_markdown(const std::vector<CampaignRun>& runs, const CampaignInfo& info,
                                     const PlotOutcome& plots) {
  return Report(runs, info, plots).str();
}

}  // namespace sftc::sil
