#pragma once
// Two road tracks (left, right) sampled on a uniform distance grid, linearly interpolated: a
// generated or measured road costs two loads and a lerp per wheel, whatever made it.
#include <cstddef>
#include <vector>

namespace sftc::plant {

struct TrackTable {
  double spacing_m = 0.0;  ///< distance between samples
  bool periodic = false;   ///< true: wraps after size()·spacing_m; false: holds the last sample
  std::vector<double> left_m;   ///< heights of the left track at x = k·spacing_m
  std::vector<double> right_m;  ///< heights of the right track

  std::size_t size() const { return left_m.size(); }
  /// Height of one track at distance x_m ≥ 0.
  double height(const std::vector<double>& track, double x_m) const;
};

}  // namespace sftc::plant
