// sftc-sil plant: the plant alone, open loop, from a valve-command CSV, so that it can be checked
// against another implementation (tests/plant/reference/plant_reference.py has the same
// conventions).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "experiment/whole_file.hpp"
#include "plant/plant.hpp"

namespace sftc::sil {
namespace {

constexpr const char* kValveColumns[] = {"t", "u_fr", "u_fl", "u_rr", "u_rl"};
constexpr const char* kValveHeader = "t,u_fr,u_fl,u_rr,u_rl";

struct ValveRow {
  double t_s;
  Eigen::Vector4d u_m;
};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  const auto e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) fields.push_back(trim(f));
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

/// Header names the columns (any order, extra columns ignored); rows are numbers, t non-decreasing.
constexpr double kMaxSpool_m = 0.02;  // the VALVE_CMD signals' range (suspension.dbc)

std::vector<ValveRow> read_valves(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the valve CSV");
  std::string line;
  if (!std::getline(in, line)) {
    throw std::runtime_error(path + ":1: empty file; expected the header " +
                             std::string(kValveHeader));
  }
  if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // UTF-8 byte-order mark
  const std::vector<std::string> header = split(line);
  int index[5];
  std::string missing;
  for (int c = 0; c < 5; ++c) {
    index[c] = -1;
    for (std::size_t k = 0; k < header.size(); ++k) {
      if (header[k] != kValveColumns[c]) continue;
      if (index[c] >= 0) {
        throw std::runtime_error(path + ":1: column '" + kValveColumns[c] +
                                 "' appears twice in the header");
      }
      index[c] = static_cast<int>(k);
    }
    if (index[c] < 0) missing += (missing.empty() ? "" : ",") + std::string(kValveColumns[c]);
  }
  if (!missing.empty()) {
    throw std::runtime_error(path + ":1: missing column(s) " + missing + "; expected the header " +
                             kValveHeader + " (spool commands in m)");
  }
  std::vector<ValveRow> rows;
  for (int lineno = 2; std::getline(in, line); ++lineno) {
    if (trim(line).empty()) continue;
    const std::vector<std::string> fields = split(line);
    const std::string where = path + ":" + std::to_string(lineno) + ": ";
    if (fields.size() != header.size()) {
      throw std::runtime_error(where + "expected " + std::to_string(header.size()) +
                               " comma-separated fields as in the header, got " +
                               std::to_string(fields.size()));
    }
    double v[5];
    for (int c = 0; c < 5; ++c) {
      const std::string& f = fields[static_cast<std::size_t>(index[c])];
      char* end = nullptr;
      v[c] = std::strtod(f.c_str(), &end);
      if (f.empty() || *end != '\0' || !std::isfinite(v[c])) {
        throw std::runtime_error(
            where + "column '" + kValveColumns[c] + "': expected a finite number" +
            (c == 0 ? " of seconds" : " (spool command, m)") + ", got '" + f + "'");
      }
    }
    for (int c = 1; c < 5; ++c) {
      if (std::fabs(v[c]) > kMaxSpool_m) {
        throw std::runtime_error(where + "column '" + kValveColumns[c] +
                                 "': a spool command beyond the VALVE_CMD range +-0.02 m, got '" +
                                 fields[static_cast<std::size_t>(index[c])] + "'");
      }
    }
    if (v[0] < 0.0) throw std::runtime_error(where + "column 't': expected t >= 0");
    if (!rows.empty() && v[0] < rows.back().t_s) {
      char prev[32];
      std::snprintf(prev, sizeof prev, "%.17g", rows.back().t_s);
      throw std::runtime_error(where + "column 't': expected t non-decreasing (>= " + prev +
                               " of the previous row), got '" +
                               fields[static_cast<std::size_t>(index[0])] + "'");
    }
    rows.push_back({v[0], Eigen::Vector4d(v[1], v[2], v[3], v[4])});
  }
  return rows;
}

}  // namespace

int plant_command(const PlantCliOptions& o) {
  for (const auto& [name, v] : {std::pair{"--duration", o.duration_s}, std::pair{"--tau", o.tau_s},
                                std::pair{"--step", o.step_s}}) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      std::cerr << "error: " << name << " expects a number of seconds > 0, got " << v << "\n";
      return 2;
    }
  }
  // What the run can hold and the plant can step (limits as for sftc-sil run).
  if (o.duration_s > kMaxDuration_s || o.step_s < kMinPlantStep_s || o.step_s > 1e-2 ||
      o.step_s > o.duration_s || o.tau_s > 10.0) {
    std::cerr << "error: --duration must be <= " << kMaxDuration_s << " s, --step in ["
              << kMinPlantStep_s << ", 0.01] s and <= --duration, --tau <= 10 s\n";
    return 2;
  }
  std::vector<ValveRow> rows;
  if (o.valves) {
    try {
      rows = read_valves(*o.valves);
    } catch (const std::exception& e) {
      std::cerr << "error: " << e.what() << "\n";
      return 2;
    }
  }

  VehicleParams vehicle = kNominalVehicle;
  vehicle.spool_tau_s = o.tau_s;
  plant::RoadOptions road;
  road.enabled = o.road;
  road.set_kinematics(road.speed_mps, vehicle.wheelbase_m());
  plant::PlantOptions options;
  options.step_s = o.step_s;
  plant::Plant plant(vehicle, road, options);

  const std::string path = (std::filesystem::path(o.out_dir) / "trace.csv").string();
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  std::optional<WholeFile> file;
  try {
    if (ec) throw std::runtime_error("cannot write " + path + ": " + ec.message());
    file.emplace(path);
  } catch (const std::runtime_error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  std::ostream& out = file->stream();
  out << "t";
  for (int i = 1; i <= plant::kStates; ++i) out << ",x" << i;
  out << '\n';
  char buf[32];
  const auto write_row = [&](double t) {
    std::snprintf(buf, sizeof buf, "%.17g", t);
    out << buf;
    for (int i = 0; i < plant::kStates; ++i) {
      std::snprintf(buf, sizeof buf, ",%.17g", plant.state()[i]);
      out << buf;
    }
    out << '\n';
  };

  // Zero-order hold: at each step start t_n the last row with t <= t_n + 1e-12, zero before the
  // first.
  std::size_t next = 0;
  Eigen::Vector4d u = Eigen::Vector4d::Zero();
  const std::int64_t n_out = std::llround(o.duration_s * 1000.0);
  write_row(0.0);
  bool finite = true;
  for (std::int64_t j = 1; j <= n_out; ++j) {
    const double t_out = static_cast<double>(j) / 1000.0;
    const std::int64_t n_target = std::llround(t_out / o.step_s);
    while (plant.steps() < n_target) {
      const double t_n = plant.time_s();
      while (next < rows.size() && rows[next].t_s <= t_n + 1e-12) u = rows[next++].u_m;
      plant.step(u);
    }
    write_row(t_out);
    finite = finite && plant.state().allFinite();
  }
  try {
    file->commit();
  } catch (const std::runtime_error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  std::cout << "wrote " << path << " (" << n_out + 1 << " rows"
            << (finite ? "" : ", NON-FINITE state") << ")\n";
  return finite ? 0 : 1;
}

}  // namespace sftc::sil
