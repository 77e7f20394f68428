#include "plant/road_track.hpp"

#include <cmath>

namespace sftc::plant {

double TrackTable::height(const std::vector<double>& track, double x_m) const {
  const double pos = x_m / spacing_m;
  const double base = std::floor(pos);
  const double frac = pos - base;
  const std::size_t n = track.size();
  auto k = static_cast<std::size_t>(base);
  if (periodic) {
    k %= n;
    return track[k] + frac * (track[(k + 1) % n] - track[k]);
  }
  if (k + 1 >= n) return track[n - 1];
  return track[k] + frac * (track[k + 1] - track[k]);
}

}  // namespace sftc::plant
