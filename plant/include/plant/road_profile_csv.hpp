#pragma once
// A measured road: CSV with the header `distance_m,left_m,right_m`, one sample per line, distances
// strictly increasing from ≥ 0. Resampled by linear interpolation onto a uniform grid (the smallest
// distance step of the file, but not below min_spacing_m); before the first sample the first
// height holds, after the last the last one.
#include <istream>
#include <stdexcept>
#include <string>

#include "plant/road_track.hpp"

namespace sftc::plant {

/// A bad road file; what() is "FILE:LINE: what was expected, got what".
class RoadFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr double kProfileMinSpacing_m = 1e-3;

/// Parses `in`; `name` is the FILE in messages.
TrackTable parse_road_profile_csv(std::istream& in, const std::string& name,
                                  double min_spacing_m = kProfileMinSpacing_m);
/// Opens and parses `path` (RoadFileError "PATH:0: cannot open" if unreadable).
TrackTable load_road_profile_csv(const std::string& path,
                                 double min_spacing_m = kProfileMinSpacing_m);

}  // namespace sftc::plant
