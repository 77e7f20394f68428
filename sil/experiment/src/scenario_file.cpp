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
#include "experiment/toml_key_depth.hpp"
#include "plant/road_profile_csv.hpp"

namespace sftc::sil {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Allowed keys per section; "" is the top level.
const std::map<std::string, std::vector<std::string>>& sections() {
  static const std::map<std::string, std::vector<std::string>> s{
      {"",
       {"name", "description", "duration_s", "controller", "road", "uncertainty", "faults", "plant",
        "gains", "sensors", "ride"}},
      {"sensors",
       {"preset", "pressure_fr", "pressure_fl", "pressure_rr", "pressure_rl", "heave", "heave_rate",
        "pitch", "pitch_rate", "roll", "roll_rate"}},
      {"road",
       {"enabled", "omega_scale", "type", "speed_mps", "class", "gd_n0", "waviness", "seed", "band",
        "tracks", "fade_in_m", "file", "height_m", "length_m", "start_m", "track"}},
      {"ride", {"seat_x_m", "seat_y_m"}},
      {"uncertainty", {"enabled", "spread", "tyre_spread", "seed"}},
      {"faults", {"fr", "fl", "rr", "rl", "preset"}},
      {"plant",
       {"step_s", "reverse_flow", "bump_stop", "travel_limit_m", "bump_stop_stiffness_n_per_m",
        "tyre_lift_off", "bypass", "bypass_conductance_m3_per_s_pa", "fallback"}},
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
  /// `base_dir`: where a relative road file is looked for (the scenario file's folder).
  Reader(std::string file, std::filesystem::path base_dir)
      : file_(std::move(file)), base_dir_(std::move(base_dir)) {}

  // [road] (README "Scenario files"): type = "paper" | "iso8608" | "bump" | "pothole" | "step" |
  // "speed_bump" | "profile" and the keys of that type.
  void road(const toml::table& t, Scenario& sc, ScenarioFile& sf) const {
    plant::RoadOptions& r = sc.road;
    if (const auto* n = t.get("enabled")) r.enabled = boolean("road.enabled", *n);
    std::string type = "paper";
    const toml::node* type_node = t.get("type");
    if (type_node != nullptr) {
      const std::string expected =
          "\"paper\", \"iso8608\", \"bump\", \"pothole\", \"step\", \"speed_bump\" or "
          "\"profile\"";
      type = string("road.type", *type_node, expected);
      if (type != "paper" && type != "iso8608" && type != "bump" && type != "pothole" &&
          type != "step" && type != "speed_bump" && type != "profile") {
        fail(type_node->source(), "'road.type' must be " + expected + ", got '" + type + "'");
      }
    }
    const bool event =
        type == "bump" || type == "pothole" || type == "step" || type == "speed_bump";
    // Keys that belong to one type only.
    const std::vector<std::pair<std::string, std::vector<std::string>>> owners{
        {"omega_scale", {"paper"}},
        {"class", {"iso8608"}},
        {"gd_n0", {"iso8608"}},
        {"waviness", {"iso8608"}},
        {"seed", {"iso8608"}},
        {"band", {"iso8608"}},
        {"tracks", {"iso8608"}},
        {"fade_in_m", {"iso8608", "profile"}},
        {"file", {"profile"}},
        {"height_m", {"bump", "pothole", "step", "speed_bump"}},
        {"length_m", {"bump", "pothole", "step", "speed_bump"}},
        {"start_m", {"bump", "pothole", "step", "speed_bump"}},
        {"track", {"bump", "pothole", "step", "speed_bump"}},
    };
    for (const auto& [key, types] : owners) {
      const toml::node* n = t.get(key);
      if (n == nullptr || std::find(types.begin(), types.end(), type) != types.end()) continue;
      fail(n->source(), "'road." + key + "' applies to type = " + join(types) +
                            " only, not to type = \"" + type + "\"");
    }
    if (const auto* n = t.get("speed_mps")) {
      r.speed_mps = number("road.speed_mps", *n, 0.0, 200.0, true, "a speed in m/s in (0, 200]");
    }
    if (const auto* n = t.get("fade_in_m")) {
      r.fade_in_m = number("road.fade_in_m", *n, 0.0, 1e6, false, "a distance in m >= 0");
    }
    if (type == "paper") {
      if (const auto* n = t.get("omega_scale")) {
        const std::string expected = "\"pi\", \"one\" or a number > 0";
        if (n->is_string()) {
          const std::string s = *n->value<std::string>();
          if (s == "pi")
            r.omega_scale = kPi;
          else if (s == "one")
            r.omega_scale = 1.0;
          else
            fail(n->source(), "'road.omega_scale' must be " + expected + ", got '" + s + "'");
        } else {
          r.omega_scale = number("road.omega_scale", *n, 0.0, 1e6, true, expected);
        }
      }
    } else if (type == "iso8608") {
      r.type = plant::RoadType::kIso8608;
      sc.road_seeded = true;
      const toml::node* cls = t.get("class");
      const toml::node* gd = t.get("gd_n0");
      if (cls != nullptr && gd != nullptr) {
        fail(gd->source(), "'road.gd_n0' and 'road.class' both give Gd(n0); give one");
      }
      if (cls != nullptr) {
        const std::string c = string("road.class", *cls, "a class \"A\" … \"H\"");
        const auto g = c.size() == 1 ? plant::iso8608_class_gd_n0(c[0]) : std::nullopt;
        if (!g) fail(cls->source(), "'road.class' must be a class \"A\" … \"H\", got '" + c + "'");
        r.iso8608.gd_n0_m3 = *g;
      }
      if (gd != nullptr) {
        r.iso8608.gd_n0_m3 = number("road.gd_n0", *gd, 0.0, 1.0, true, "Gd(n0) in m^3 in (0, 1]");
      }
      if (const auto* n = t.get("waviness")) {
        r.iso8608.waviness = number("road.waviness", *n, 0.0, 10.0, true, "a number in (0, 10]");
      }
      if (const auto* n = t.get("seed")) {
        if (!n->is_integer()) wrong("road.seed", *n, "an integer >= 0");
        if (*n->value<std::int64_t>() < 0) {
          fail(n->source(), "'road.seed' must be an integer >= 0, got " +
                                std::to_string(*n->value<std::int64_t>()));
        }
        sf.seed = static_cast<std::uint64_t>(*n->value<std::int64_t>());
      }
      if (const auto* n = t.get("band")) {
        const std::string expected = "[n_lo, n_hi] in cycle/m with 0 < n_lo < n_hi <= 100";
        const toml::array* a = n->as_array();
        if (a == nullptr || a->size() != 2) wrong("road.band", *n, expected);
        const double lo = number("road.band[0]", *a->get(0), 0.0, 100.0, true, expected);
        const double hi = number("road.band[1]", *a->get(1), 0.0, 100.0, true, expected);
        if (!(lo < hi)) {
          fail(n->source(),
               "'road.band' must be " + expected + ", got [" + show(lo) + ", " + show(hi) + "]");
        }
        r.iso8608.band_low_cpm = lo;
        r.iso8608.band_high_cpm = hi;
      }
      if (const auto* n = t.get("tracks")) {
        const std::string expected = "\"independent\" or \"coherent\"";
        const std::string v = string("road.tracks", *n, expected);
        if (v == "independent")
          r.iso8608.tracks = plant::TrackCoherence::kIndependent;
        else if (v == "coherent")
          r.iso8608.tracks = plant::TrackCoherence::kCoherent;
        else
          fail(n->source(), "'road.tracks' must be " + expected + ", got '" + v + "'");
      }
    } else if (type == "profile") {
      r.type = plant::RoadType::kProfile;
      const toml::node* n = t.get("file");
      if (n == nullptr) {
        fail(type_node->source(),
             "type = \"profile\" needs 'road.file' (a CSV distance_m,left_m,right_m, relative "
             "to the scenario file)");
      }
      const std::string file =
          string("road.file", *n, "a file name (relative to the scenario file)");
      std::filesystem::path path(file);
      if (path.is_relative()) path = base_dir_ / path;
      try {
        r.profile =
            std::make_shared<const plant::TrackTable>(plant::load_road_profile_csv(path.string()));
      } catch (const plant::RoadFileError& err) {
        fail(n->source(), std::string("'road.file': ") + err.what());
      }
    } else if (event) {
      r.type = plant::RoadType::kFlat;
      plant::RoadEvent e;
      e.kind = type == "bump"      ? plant::RoadEventKind::kBump
               : type == "pothole" ? plant::RoadEventKind::kPothole
               : type == "step"    ? plant::RoadEventKind::kStep
                                   : plant::RoadEventKind::kSpeedBump;
      if (type == "speed_bump") {
        e.height_m = 0.08;
        e.length_m = 4.0;
      }
      if (const auto* n = t.get("height_m")) {
        e.height_m = number("road.height_m", *n, 0.0, 1.0, true, "a height in m in (0, 1]");
      }
      if (const auto* n = t.get("length_m")) {
        e.length_m = number("road.length_m", *n, 0.0, 1e3, true, "a length in m in (0, 1000]");
      }
      if (const auto* n = t.get("start_m")) {
        e.start_m = number("road.start_m", *n, 0.0, 1e6, false, "a distance in m >= 0");
      }
      if (const auto* n = t.get("track")) {
        const std::string expected = "\"both\", \"left\" or \"right\"";
        const std::string v = string("road.track", *n, expected);
        if (v == "both")
          e.tracks = plant::RoadTracks::kBoth;
        else if (v == "left")
          e.tracks = plant::RoadTracks::kLeft;
        else if (v == "right")
          e.tracks = plant::RoadTracks::kRight;
        else
          fail(n->source(), "'road.track' must be " + expected + ", got '" + v + "'");
      }
      r.events.push_back(e);
    }
    if (type != "paper") {
      // A real road: the road scenarios' car (bump stops, tyre lift-off) unless [plant] says.
      sc.plant.bump_stop.enabled = true;
      sc.plant.tyre_lift_off = true;
    }
  }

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

  // Recursion over nested [gains] tables; toml++ has already bounded the nesting depth.
  // NOLINTNEXTLINE(misc-no-recursion)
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
    for (const auto& entry : flat) {
      const std::string& key = entry.first;  // a named reference: lambdas may capture it
      const toml::node* node = entry.second;
      const auto it =
          std::find_if(params.begin(), params.end(), [&](const auto& p) { return p.key == key; });
      if (it == params.end()) {
        std::vector<std::string> keys;
        keys.reserve(params.size());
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
    if (const auto* road_table = section(root, "road")) road(*road_table, sc, sf);
    if (const auto* ride = section(root, "ride")) {
      if (const auto* n = ride->get("seat_x_m")) {
        sc.ride.seat_x_m =
            number("ride.seat_x_m", *n, -5.0, 5.0, false, "a lever arm in m in [-5, 5]");
      }
      if (const auto* n = ride->get("seat_y_m")) {
        sc.ride.seat_y_m =
            number("ride.seat_y_m", *n, -5.0, 5.0, false, "a lever arm in m in [-5, 5]");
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
      if (const auto* n = pl->get("bump_stop"))
        sc.plant.bump_stop.enabled = boolean("plant.bump_stop", *n);
      if (const auto* n = pl->get("travel_limit_m")) {
        sc.plant.bump_stop.travel_limit_m =
            number("plant.travel_limit_m", *n, 0.0, 1.0, true, "a travel in m in (0, 1]");
      }
      if (const auto* n = pl->get("bump_stop_stiffness_n_per_m")) {
        sc.plant.bump_stop.stiffness_n_per_m = number("plant.bump_stop_stiffness_n_per_m", *n, 0.0,
                                                      1e8, true, "a stiffness in N/m in (0, 1e8]");
      }
      if (const auto* n = pl->get("tyre_lift_off"))
        sc.plant.tyre_lift_off = boolean("plant.tyre_lift_off", *n);
      if (const auto* n = pl->get("bypass")) sc.plant.bypass.enabled = boolean("plant.bypass", *n);
      if (const auto* n = pl->get("bypass_conductance_m3_per_s_pa")) {
        // The plant integrates the bypass pole α·G_b exactly (plant.hpp BypassOptions), so no
        // step bounds it; 1e-6 (c_b = 0.1 N·s/m) is already the conventional strut.
        const double limit = 1e-6;
        sc.plant.bypass.conductance_m3_per_s_pa =
            number("plant.bypass_conductance_m3_per_s_pa", *n, 0.0, limit, true,
                   "a conductance in m^3/(s*Pa) in (0, " + show(limit) + "] at this step_s");
      }
      if (const auto* n = pl->get("fallback")) {
        const std::string v = string("plant.fallback", *n, "\"open-bypass\" or \"close\"");
        if (v != "open-bypass" && v != "close") {
          fail(n->source(),
               "'plant.fallback' must be \"open-bypass\" or \"close\", got '" + v + "'");
        }
        sc.plant.bypass.open_on_timeout = v == "open-bypass";
      }
    }
    if (const auto* n = root.get("gains")) gains(*n, sf);
    if (const auto* sens = section(root, "sensors")) sensors(*sens, sc.sensors);
    return sf;
  }

 private:
  std::string file_;
  std::filesystem::path base_dir_;
};

ScenarioFile parse_text(const std::string& text, const std::string& source_name,
                        const std::filesystem::path& base_dir) {
  const Reader reader(source_name, base_dir);
  toml::table root;
  // Scenario keys have at most three parts: refuse absurd ones before toml++ recurses into them.
  if (const TomlKeyDepth deep = find_deep_toml_key(text, kMaxTomlKeyParts); deep.parts != 0) {
    toml::source_region where;
    where.begin = {static_cast<toml::source_index>(deep.line),
                   static_cast<toml::source_index>(deep.column)};
    reader.fail(where, "a key of more than " + std::to_string(kMaxTomlKeyParts) +
                           " dotted parts (scenario keys have at most three)");
  }
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    reader.fail(e.source(), std::string("TOML syntax error: ") + std::string(e.description()));
  }
  return reader.read(root, std::filesystem::path(source_name).stem().string());
}

}  // namespace

ScenarioFile parse_scenario_text(const std::string& text, const std::string& source_name) {
  return parse_text(text, source_name, std::filesystem::path(source_name).parent_path());
}

ScenarioFile load_scenario_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioFileError(path + ": cannot open the scenario file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_scenario_text(text.str(), path);
}

void apply_road_spec(const std::string& spec, Scenario& scenario,
                     std::optional<std::uint64_t>& road_seed) {
  // TYPE[:CLASS][,key=value...] → a [road] table, read by the scenario file's own reader.
  std::vector<std::string> parts;
  std::size_t pos = 0;
  while (true) {
    const auto comma = spec.find(',', pos);
    parts.push_back(spec.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos));
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  std::string head = parts.front();
  std::string text = "[road]\n";
  const auto colon = head.find(':');
  if (colon != std::string::npos) {
    text += "class = \"" + head.substr(colon + 1) + "\"\n";
    head = head.substr(0, colon);
  }
  text = "[road]\ntype = \"" + head + "\"\n" + text.substr(7);
  for (std::size_t i = 1; i < parts.size(); ++i) {
    const auto eq = parts[i].find('=');
    if (eq == std::string::npos || eq == 0) {
      throw ScenarioFileError(
          "--road: expected TYPE[:CLASS][,key=value...] (e.g. iso8608:C or "
          "bump,height_m=0.05,track=left), got '" +
          spec + "'");
    }
    const std::string key = parts[i].substr(0, eq), value = parts[i].substr(eq + 1);
    char* end = nullptr;
    std::strtod(value.c_str(), &end);
    const bool literal = (!value.empty() && end == value.c_str() + value.size()) ||
                         value == "true" || value == "false" || value.front() == '[';
    text += key + " = " + (literal ? value : "\"" + value + "\"") + "\n";
  }
  // A relative road file is taken from the working directory.
  const ScenarioFile sf = parse_text(text, "--road " + spec, std::filesystem::path());
  scenario.road = sf.scenario.road;
  scenario.road_seeded = sf.scenario.road_seeded;
  scenario.plant.bump_stop.enabled = sf.scenario.plant.bump_stop.enabled;
  scenario.plant.tyre_lift_off = sf.scenario.plant.tyre_lift_off;
  road_seed = sf.seed;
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
