#include "plant/road_profile_csv.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <vector>

namespace sftc::plant {
namespace {

constexpr const char* kHeader = "distance_m,left_m,right_m";
constexpr std::size_t kMaxSamples = std::size_t{1} << 24;

[[noreturn]] void fail(const std::string& name, std::size_t line, const std::string& what) {
  throw RoadFileError(name + ":" + std::to_string(line) + ": " + what);
}

std::string trimmed(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

double parse_number(const std::string& field, const std::string& name, std::size_t line,
                    const char* column) {
  const std::string f = trimmed(field);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(f.c_str(), &end);
  if (f.empty() || end != f.c_str() + f.size() || errno == ERANGE || !std::isfinite(v)) {
    fail(name, line, std::string("expected a finite number for ") + column + ", got '" + f + "'");
  }
  return v;
}

struct Samples {
  std::vector<double> x, left, right;
};

double interpolate(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  if (x <= xs.front()) return ys.front();
  if (x >= xs.back()) return ys.back();
  const auto hi = static_cast<std::size_t>(std::upper_bound(xs.begin(), xs.end(), x) - xs.begin());
  const std::size_t lo = hi - 1;
  return ys[lo] + (x - xs[lo]) / (xs[hi] - xs[lo]) * (ys[hi] - ys[lo]);
}

}  // namespace

TrackTable parse_road_profile_csv(std::istream& in, const std::string& name, double min_spacing_m) {
  std::string text;
  std::size_t line = 0;
  if (!std::getline(in, text))
    fail(name, 1, std::string("expected the header '") + kHeader + "', got an empty file");
  ++line;
  if (trimmed(text) != kHeader) {
    fail(name, line,
         std::string("expected the header '") + kHeader + "', got '" + trimmed(text) + "'");
  }
  Samples s;
  double min_step_m = std::numeric_limits<double>::infinity();
  while (std::getline(in, text)) {
    ++line;
    if (trimmed(text).empty()) continue;
    std::vector<std::string> fields;
    std::size_t from = 0;
    for (std::size_t comma; (comma = text.find(',', from)) != std::string::npos; from = comma + 1) {
      fields.push_back(text.substr(from, comma - from));
    }
    fields.push_back(text.substr(from));
    if (fields.size() != 3) {
      fail(name, line,
           "expected 3 fields 'distance_m,left_m,right_m', got " + std::to_string(fields.size()));
    }
    const double x = parse_number(fields[0], name, line, "distance_m");
    const double left = parse_number(fields[1], name, line, "left_m");
    const double right = parse_number(fields[2], name, line, "right_m");
    if (s.x.empty() && x < 0.0)
      fail(name, line, "expected distance_m >= 0, got " + trimmed(fields[0]));
    if (!s.x.empty()) {
      if (!(x > s.x.back())) {
        fail(name, line,
             "expected distance_m greater than the previous line's, got " + trimmed(fields[0]));
      }
      min_step_m = std::min(min_step_m, x - s.x.back());
    }
    if (std::abs(left) > 1.0 || std::abs(right) > 1.0) {
      fail(name, line, "expected heights within +-1 m");
    }
    s.x.push_back(x);
    s.left.push_back(left);
    s.right.push_back(right);
  }
  if (s.x.size() < 2) fail(name, line, "expected at least two samples after the header");
  TrackTable table;
  table.spacing_m = std::max(min_step_m, min_spacing_m);
  const double span = s.x.back() / table.spacing_m;
  if (span + 2.0 > static_cast<double>(kMaxSamples))
    fail(name, line, "expected at most 2^24 resampled points");
  const auto count = static_cast<std::size_t>(std::ceil(span)) + 1;
  table.left_m.resize(count);
  table.right_m.resize(count);
  for (std::size_t k = 0; k < count; ++k) {
    const double x = static_cast<double>(k) * table.spacing_m;
    table.left_m[k] = interpolate(s.x, s.left, x);
    table.right_m[k] = interpolate(s.x, s.right, x);
  }
  return table;
}

TrackTable load_road_profile_csv(const std::string& path, double min_spacing_m) {
  std::ifstream in(path);
  if (!in) throw RoadFileError(path + ":0: expected a readable road profile file");
  return parse_road_profile_csv(in, path, min_spacing_m);
}

}  // namespace sftc::plant
