#include "experiment/scenario_file.hpp"

#include <toml++/toml.h>
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "experiment/controller_config.hpp"
#include "experiment/controller_variant.hpp"

namespace sftc::sil {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Allowed keys per section; "" is the top level.
const std::map<std::string, std::vector<std::string>>& sections() {
  static const std::map<std::string, std::vector<std::string>> s{
      {"",
       {"name", "description", "duration_s", "controller", "road", "uncertainty", "faults", "plant",
        "gains", "sensors"}},
      {"sensors",
       {"preset", "pressure_fr", "pressure_fl", "pressure_rr", "pressure_rl", "heave", "heave_rate",
        "pitch", "pitch_rate", "roll", "roll_rate"}},
      {"road", {"enabled", "omega_scale"}},
      {"uncertainty", {"enabled", "spread", "tyre_spread", "seed"}},
      {"faults", {"fr", "fl", "rr", "rl", "preset"}},
      {"plant", {"step_s", "reverse_flow"}},
  };
  return s;
}

std::string join(const std::vector<std::string>& v, const std::string& prefix = "") {
  std::string s;
  for (const auto& e : v) s += (s.empty() ? "" : ", ") + prefix + e;
  return s;
}

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::table:
      return "a table";
    default:
      return "a date/time";
  }
}

std::string format_number(double v, const char* fmt = "%.17g") {
  char buf[32];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}
std::string show(double v) {
  return format_number(v, "%.10g");
}

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const toml::source_region& where, const std::string& msg) const {
    std::ostringstream os;
    os << file_;
    if (where.begin.line != 0) os << ':' << where.begin.line << ':' << where.begin.column;
    os << ": " << msg;
    throw ScenarioFileError(os.str());
  }
  [[noreturn]] void wrong(const std::string& key, const toml::node& n,
                          const std::string& expected) const {
    fail(n.source(), "'" + key + "' must be " + expected + ", got " + type_name(n));
  }

  void check_keys(const toml::table& t, const std::string& section) const {
    const auto& allowed = sections().at(section);
    const std::string prefix = section.empty() ? "" : section + ".";
    for (const auto& [k, v] : t) {
      const std::string key(k.str());
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        fail(k.source(),
             "unknown key '" + prefix + key + "'; expected one of " + join(allowed, prefix));
      }
    }
  }

  const toml::table* section(const toml::table& root, const std::string& name) const {
    const toml::node* n = root.get(name);
    if (n == nullptr) return nullptr;
    if (!n->is_table()) wrong(name, *n, "a table ([" + name + "])");
    check_keys(*n->as_table(), name);
    return n->as_table();
  }

  double number(const std::string& key, const toml::node& n, double lo, double hi, bool lo_open,
                const std::string& expected) const {
    if (!n.is_number()) wrong(key, n, expected);
    const double v = n.value<double>().value_or(0.0);
    if (!std::isfinite(v) || v > hi || v < lo || (lo_open && v <= lo)) {
      fail(n.source(), "'" + key + "' must be " + expected + ", got " + show(v));
    }
    return v;
  }
  bool boolean(const std::string& key, const toml::node& n) const {
    if (!n.is_boolean()) wrong(key, n, "true or false");
    return n.value<bool>().value_or(false);
  }
  std::string string(const std::string& key, const toml::node& n,
                     const std::string& expected) const {
    if (!n.is_string()) wrong(key, n, expected);
    return n.value<std::string>().value_or("");
  }

  plant::PiecewiseLinear corner_rho(const std::string& key, const toml::node& n) const {
    const std::string expected =
        "\"dead\" or an array of [t, rho] pairs (t in s, non-decreasing; rho in [0, 1])";
    if (n.is_string()) {
      if (n.value<std::string>() != "dead") fail(n.source(), "'" + key + "' must be " + expected);
      return plant::PiecewiseLinear({{0.0, 0.0}});
    }
    if (!n.is_array() || n.as_array()->empty()) wrong(key, n, expected);
    std::vector<std::pair<double, double>> knots;
    std::size_t i = 0;
    for (const toml::node& e : *n.as_array()) {
      const std::string ek = key + "[" + std::to_string(i++) + "]";
      const toml::array* pair = e.as_array();
      if (pair == nullptr || pair->size() != 2) wrong(ek, e, "a [t, rho] pair");
      const double t =
          number(ek + "[0] (t)", *pair->get(0), -1e300, 1e300, false, "a finite number of seconds");
      const double rho =
          number(ek + "[1] (rho)", *pair->get(1), 0.0, 1.0, false, "a number in [0, 1]");
      if (!knots.empty() && t < knots.back().first) {
        fail(e.source(), "'" + ek + "': t = " + show(t) + " is before the previous knot's t = " +
                             show(knots.back().first) + "; t must be non-decreasing");
      }
      knots.emplace_back(t, rho);
    }
    return plant::PiecewiseLinear(std::move(knots));
  }

  // [sensors]: preset = "off" | "datasheet", then per-channel tables override it, e.g.
  // [sensors.pressure_fr] noise_sigma = 2e4, bias = 5e3, delay_samples = 1 (SI units).
  void sensors(const toml::table& t, plant::SensorSpec& spec) const {
    if (const auto* n = t.get("preset")) {
      const std::string p = string("sensors.preset", *n, "\"off\" or \"datasheet\"");
      if (p == "datasheet")
        spec = plant::datasheet_sensors();
      else if (p == "off")
        spec = plant::SensorSpec{};
      else
        fail(n->source(), "'sensors.preset' must be \"off\" or \"datasheet\", got '" + p + "'");
    }
    const auto& names = plant::sensor_channel_names();
    for (std::size_t i = 0; i < names.size(); ++i) {
      const toml::node* n = t.get(names[i]);
      if (n == nullptr) continue;
      const std::string key = std::string("sensors.") + names[i];
      if (!n->is_table()) wrong(key, *n, "a table of noise_sigma, bias, delay_samples");
      plant::SensorChannel& c = spec.channel[i];
      for (const auto& [k, v] : *n->as_table()) {
        const std::string sub(k.str());
        const std::string full = key + "." + sub;
        if (sub == "noise_sigma") {
          c.noise_sigma =
              number(full, v, 0.0, 1e300, false, "a number >= 0 (SI unit of the channel)");
        } else if (sub == "bias") {
          c.bias =
              number(full, v, -1e300, 1e300, false, "a finite number (SI unit of the channel)");
        } else if (sub == "delay_samples") {
          if (!v.is_integer()) wrong(full, v, "an integer number of control samples");
          const std::int64_t d = *v.value<std::int64_t>();
          if (d < 0 || d > plant::kMaxSensorDelaySamples) {
            fail(v.source(), "'" + full + "' must be an integer in [0, " +
                                 std::to_string(plant::kMaxSensorDelaySamples) + "], got " +
                                 std::to_string(d));
          }
          c.delay_samples = static_cast<std::uint32_t>(d);
        } else if (sub == "bandwidth_hz") {
          c.bandwidth_hz = number(full, v, 0.0, 1e12, false, "a number of Hz >= 0 (0: no filter)");
        } else {
          fail(k.source(), "unknown key '" + full + "'; expected one of " + key + ".noise_sigma, " +
                               key + ".bias, " + key + ".delay_samples, " + key + ".bandwidth_hz");
        }
      }
    }
  }

  void flatten_gains(const toml::table& t, const std::string& prefix,
                     std::map<std::string, const toml::node*>& out) const {
    for (const auto& [k, v] : t) {
      const std::string key =
          prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
      if (v.is_table()) {
        flatten_gains(*v.as_table(), key, out);
      } else if (!out.emplace(key, &v).second) {
        fail(k.source(), "'gains." + key + "' is given twice");
      }
    }
  }

  void gains(const toml::node& n, ScenarioFile& sf) const {
    if (!n.is_table()) wrong("gains", n, "a table ([gains])");
    std::map<std::string, const toml::node*> flat;
    flatten_gains(*n.as_table(), "", flat);
    const auto params = controller_param_values(fw::ControllerParams{});
    for (const auto& [key, node] : flat) {
      const auto it =
          std::find_if(params.begin(), params.end(), [&](const auto& p) { return p.key == key; });
      if (it == params.end()) {
        std::vector<std::string> keys;
        for (const auto& p : params) keys.push_back(p.key);
        fail(node->source(),
             "unknown key 'gains." + key + "'; expected one of " + join(keys, "gains."));
      }
      if (it->is_flag) {
        sf.gains.emplace_back(key, boolean("gains." + key, *node) ? "true" : "false");
      } else {
        sf.gains.emplace_back(key, format_number(number("gains." + key, *node, -1e300, 1e300, false,
                                                        "a number [" + it->unit + "]")));
      }
    }
  }

  ScenarioFile read(const toml::table& root, const std::string& stem) const {
    check_keys(root, "");
    ScenarioFile sf;
    Scenario& sc = sf.scenario;
    sc.name = stem;
    if (const auto* n = root.get("name")) {
      sc.name = string("name", *n, "a string");
      const bool ok = !sc.name.empty() && std::all_of(sc.name.begin(), sc.name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.';
      });
      if (!ok)
        fail(n->source(),
             "'name' must be non-empty and use only letters, digits, '-', '_', '.' (it names the "
             "output folder)");
    }
    if (const auto* n = root.get("description")) string("description", *n, "a string");
    if (const auto* n = root.get("duration_s")) {
      sc.duration_s = number("duration_s", *n, 0.0, 1e6, true, "a number of seconds > 0");
    }
    if (const auto* n = root.get("controller")) {
      const std::string c = string("controller", *n, controller_variant_list());
      if (!controller_variant(c, 1.0))
        fail(n->source(),
             "'controller' must be one of " + controller_variant_list() + ", got '" + c + "'");
      sf.controller = c;
    }
    if (const auto* road = section(root, "road")) {
      if (const auto* n = road->get("enabled")) sc.road.enabled = boolean("road.enabled", *n);
      if (const auto* n = road->get("omega_scale")) {
        const std::string expected = "\"pi\", \"one\" or a number > 0";
        if (n->is_string()) {
          const std::string s = *n->value<std::string>();
          if (s == "pi")
            sc.road.omega_scale = kPi;
          else if (s == "one")
            sc.road.omega_scale = 1.0;
          else
            fail(n->source(), "'road.omega_scale' must be " + expected + ", got '" + s + "'");
        } else {
          sc.road.omega_scale = number("road.omega_scale", *n, 0.0, 1e6, true, expected);
        }
      }
    }
    if (const auto* unc = section(root, "uncertainty")) {
      sc.uncertain = true;  // a present [uncertainty] table means enabled unless it says otherwise
      if (const auto* n = unc->get("enabled")) sc.uncertain = boolean("uncertainty.enabled", *n);
      if (const auto* n = unc->get("spread")) {
        sc.uncertainty.spread =
            number("uncertainty.spread", *n, 0.0, 1.0, false, "a number in [0, 1]");
      }
      if (const auto* n = unc->get("tyre_spread")) {
        sc.uncertainty.tyre_spread =
            number("uncertainty.tyre_spread", *n, 0.0, 1.0, false, "a number in [0, 1]");
      }
      if (const auto* n = unc->get("seed")) {
        if (!n->is_integer()) wrong("uncertainty.seed", *n, "an integer >= 0");
        if (*n->value<std::int64_t>() < 0) {
          fail(n->source(), "'uncertainty.seed' must be an integer >= 0, got " +
                                std::to_string(*n->value<std::int64_t>()));
        }
        sf.seed = static_cast<std::uint64_t>(*n->value<std::int64_t>());
      }
    }
    if (const auto* faults = section(root, "faults")) {
      std::array<plant::PiecewiseLinear, 4> rho{};
      bool any_corner = false;
      for (std::size_t i = 0; i < kCorners; ++i) {
        if (const auto* n = faults->get(kCornerNames[i])) {
          rho[i] = corner_rho(std::string("faults.") + kCornerNames[i], *n);
          any_corner = true;
        }
      }
      sc.faults = plant::FaultSchedule(rho);
      if (const auto* n = faults->get("preset")) {
        if (string("faults.preset", *n, "\"synchronous\"") != "synchronous") {
          fail(n->source(),
               "'faults.preset' must be \"synchronous\", got '" + *n->value<std::string>() + "'");
        }
        if (any_corner)
          fail(n->source(), "'faults.preset' cannot be combined with faults.fr/fl/rr/rl");
        sc.faults = plant::FaultSchedule::synchronous();
      }
    }
    if (const auto* pl = section(root, "plant")) {
      if (const auto* n = pl->get("step_s")) {
        const std::string expected =
            "a number of seconds that divides the 1 ms trace period (1e-4, 5e-5, ...)";
        sc.plant.step_s = number("plant.step_s", *n, 0.0, 1e-3, true, expected);
        const double per_ms = std::round(1e-3 / sc.plant.step_s);
        if (std::abs(per_ms * sc.plant.step_s - 1e-3) > 1e-9 * 1e-3) {
          fail(n->source(),
               "'plant.step_s' must be " + expected + ", got " + show(sc.plant.step_s));
        }
      }
      if (const auto* n = pl->get("reverse_flow"))
        sc.plant.reverse_flow = boolean("plant.reverse_flow", *n);
    }
    if (const auto* n = root.get("gains")) gains(*n, sf);
    if (const auto* sens = section(root, "sensors")) sensors(*sens, sc.sensors);
    return sf;
  }

 private:
  std::string file_;
};

}  // namespace

ScenarioFile parse_scenario_text(const std::string& text, const std::string& source_name) {
  const Reader reader(source_name);
  toml::table root;
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    reader.fail(e.source(), std::string("TOML syntax error: ") + std::string(e.description()));
  }
  return reader.read(root, std::filesystem::path(source_name).stem().string());
}

ScenarioFile load_scenario_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioFileError(path + ": cannot open the scenario file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_scenario_text(text.str(), path);
}

std::vector<std::string> scenario_file_keys() {
  std::vector<std::string> keys;
  for (const auto& [section, names] : sections()) {
    for (const auto& n : names) {
      if (section.empty() && (sections().count(n) != 0 || n == "gains")) continue;
      if (section == "sensors" && n != "preset") continue;
      keys.push_back(section.empty() ? n : section + "." + n);
    }
  }
  keys.emplace_back(
      "sensors.<pressure_fr|...|roll_rate>.{noise_sigma,bias,delay_samples,bandwidth_hz}");
  keys.emplace_back("gains.<controller key>");
  return keys;
}

}  // namespace sftc::sil
