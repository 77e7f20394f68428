#include "plant/road_samples.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sftc::plant {

RoadSamples::RoadSamples() : road_(RoadOptions{}) {}

RoadSamples::RoadSamples(const RoadOptions& options, double step_s, std::int64_t steps)
    : RoadSamples() {
  assign(options, step_s, steps);
}

void RoadSamples::assign(const RoadOptions& options, double step_s, std::int64_t steps) {
  if (!(step_s > 0.0 && std::isfinite(step_s))) {
    throw std::invalid_argument("road samples: the step must be > 0 s");
  }
  road_ = Road(options);  // may throw: then these samples stay as they were
  step_s_ = step_s;
  const std::int64_t n_max = std::clamp<std::int64_t>(steps, 0, kMaxSteps);
  samples_.resize(static_cast<std::size_t>(n_max));
  for (std::int64_t n = 0; n < n_max; ++n) {
    // Plant::step's expressions, t = n·h then t + 0.5·h and t + h: the same doubles.
    const double t = static_cast<double>(n) * step_s_;
    Step& s = samples_[static_cast<std::size_t>(n)];
    s.half = road_.heights(t + 0.5 * step_s_);
    s.end = road_.heights(t + step_s_);
  }
}

}  // namespace sftc::plant
