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

struct Stat {
  double median = std::nan(""), worst = std::nan("");
  bool any = false;
};

Stat stat(std::vector<double> v) {
  Stat s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  s.median = n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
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

/// One group: one controller on one scenario, every seed.
struct Group {
  std::vector<const RunRecord*> runs;
  std::vector<const RunRecord*> finite() const {
    std::vector<const RunRecord*> f;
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
  double fraction(bool (*pred)(const RunRecord&)) const {
    std::size_t k = 0;
    for (const auto* r : runs) k += (r->finite && pred(*r)) ? 1U : 0U;
    return runs.empty() ? std::nan("") : static_cast<double>(k) / static_cast<double>(runs.size());
  }
};

double rms_ratio(const RunRecord& r, std::size_t axis) {
  const MetricAxis& a = metric_axes()[axis];
  return (r.metrics.*a.member).rms / (r.passive.*a.member).rms;
}
double recovery(const RunRecord& r, int axis) {
  if (!r.recovery) return std::nan("");
  const std::optional<double>& v = axis == 0   ? r.recovery->heave
                                   : axis == 1 ? r.recovery->pitch
                                               : r.recovery->roll;
  return v.value_or(kNever);
}
bool peak_z_ok(const RunRecord& r) {
  return r.metrics.heave.peak <= r.passive.heave.peak;
}
bool peak_theta_ok(const RunRecord& r) {
  return r.metrics.pitch.peak <= r.passive.pitch.peak;
}
bool peak_phi_ok(const RunRecord& r) {
  return r.metrics.roll.peak <= r.passive.roll.peak;
}

std::string cell(const Stat& s, bool seeded, const char* fmt = "%.3f") {
  if (!s.any) return "–";
  return seeded ? num(s.median, fmt) + " / " + num(s.worst, fmt) : num(s.median, fmt);
}

class Report {
 public:
  Report(const std::vector<RunRecord>& records, const CampaignInfo& info, const PlotOutcome& plots)
      : info_(info), plots_(plots) {
    for (const RunRecord& r : records) groups_[r.scenario][r.controller].runs.push_back(&r);
    for (auto& [s, by_c] : groups_) {
      for (auto& [c, g] : by_c) {
        std::sort(g.runs.begin(), g.runs.end(), [](const auto* a, const auto* b) {
          return a->seed.value_or(0) < b->seed.value_or(0);
        });
      }
    }
  }

  std::string str() {
    os_ << "# suspension-ftc SIL campaign\n\n";
    os_ << "τ = " << num(info_.tau_s, "%.6g")
        << " s (plant nominal and controller), control period " << num(info_.period_s, "%.6g")
        << " s, seeds " << info_.seeds << ", " << info_.jobs << " threads, "
        << num(info_.elapsed_s, "%.1f") << " s.\n\n";
    os_ << "**RMS ratio** = the controller's RMS / the passive RMS on the same scenario and seed "
           "(lower is "
           "better). **Recovery** = earliest t after which |y − y_nominal| stays within 10 % of "
           "the passive "
           "run's peak |y| to the end, y_nominal = the same controller's fault-free nominal run; "
           "*never* = still outside at the end (README \"Metrics\"). For seeded scenarios a cell "
           "is "
           "*median / worst* over the finite runs; *finite* counts the runs that stayed "
           "finite.\n\n";
    if (!info_.errors.empty()) {
      os_ << "**Errors** (these runs are missing):\n\n";
      for (const auto& e : info_.errors) os_ << "- " << e << "\n";
      os_ << "\n";
    }
    goals();
    for (const char* const* n = builtin_scenario_names(); *n != nullptr; ++n) scenario_table(*n);
    for (const char* const* n = builtin_road_scenario_names(); *n != nullptr; ++n) road_table(*n);
    plots();
    return os_.str();
  }

 private:
  const Group* group(const std::string& s, const std::string& c) const {
    const auto i = groups_.find(s);
    if (i == groups_.end()) return nullptr;
    const auto j = i->second.find(c);
    return j == i->second.end() ? nullptr : &j->second;
  }

  void scenario_table(const std::string& s) {
    const auto it = groups_.find(s);
    if (it == groups_.end()) return;
    const Group* any = &it->second.begin()->second;
    const bool seeded = any->runs.front()->seed.has_value();
    const bool faults = any->runs.front()->recovery.has_value();
    const bool sync = s == "synchronous-faults";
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
    for (const std::string& c : controller_variant_names()) {
      const Group* g = group(s, c);
      if (g == nullptr) continue;
      const std::size_t nf = g->finite().size();
      os_ << "| " << controller_variant_label(c) << " | " << (nf < g->runs.size() ? "**" : "") << nf
          << "/" << g->runs.size() << (nf < g->runs.size() ? "**" : "") << " |";
      for (std::size_t a = 0; a < 6; ++a) {
        os_ << " "
            << cell(g->over_finite([a](const RunRecord& r) { return rms_ratio(r, a); }), seeded)
            << " |";
      }
      if (faults) {
        for (int a = 0; a < 3; ++a) {
          os_ << " "
              << cell(g->over_finite([a](const RunRecord& r) { return recovery(r, a); }), seeded,
                      "%.2f")
              << " |";
        }
      }
      if (sync) {
        for (auto* pred : {&peak_z_ok, &peak_theta_ok, &peak_phi_ok})
          os_ << " " << num(g->fraction(pred), "%.2f") << " |";
      }
      os_ << "\n";
    }
    if (const Group* p = group(s, "passive")) {
      os_ << "\nPassive RMS" << (seeded ? " (median over seeds)" : "") << ":";
      for (const MetricAxis& a : metric_axes()) {
        const Stat st =
            p->over_finite([&a](const RunRecord& r) { return (r.metrics.*a.member).rms; });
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
    const RunRecord& first = *it->second.begin()->second.runs.front();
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
    for (const std::string& c : controller_variant_names()) {
      const Group* g = group(s, c);
      if (g == nullptr) continue;
      const std::size_t nf = g->finite().size();
      os_ << "| " << controller_variant_label(c) << " | " << nf << "/" << g->runs.size() << " |";
      for (const auto& [key, label] : cols) {
        const std::string k = key;
        const double scale = k.find("travel") == 0 ? 1e3 : k.find("power") == 0 ? 1e-3 : 1.0;
        const Stat v = g->over_finite([&](const RunRecord& r) { return ride_value(*r.ride, k); });
        const Stat q = g->over_finite([&](const RunRecord& r) {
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

  static double ride_value(const RideResults& r, const std::string& key) {
    for (const auto& [name, value] : flatten(r))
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
      const RunRecord& r = *g->runs.front();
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
        const RunRecord& b = *smc->runs.front();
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
        rec[a] = g->over_finite([a](const RunRecord& r) { return recovery(r, a); });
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
        const Stat z = g->over_finite([](const RunRecord& r) { return rms_ratio(r, 0); });
        double others = 0;
        for (std::size_t a = 1; a < 6; ++a) {
          others = std::max(
              others, g->over_finite([a](const RunRecord& r) { return rms_ratio(r, a); }).worst);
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

  void plots() {
    os_ << "## Figures\n\n";
    if (!plots_.ok) {
      os_ << "No figures: " << plots_.message << "\n";
      return;
    }
    if (plots_.figures.empty()) os_ << "The plot tool listed no figures.\n";
    for (const auto& f : plots_.figures) os_ << "![" << f << "](" << f << ")\n\n";
  }

  const CampaignInfo& info_;
  const PlotOutcome& plots_;
  std::map<std::string, std::map<std::string, Group>> groups_;
  std::ostringstream os_;
};

}  // namespace

std::string campaign_report_markdown(const std::vector<RunRecord>& records,
                                     const CampaignInfo& info, const PlotOutcome& plots) {
  return Report(records, info, plots).str();
}

}  // namespace sftc::sil
