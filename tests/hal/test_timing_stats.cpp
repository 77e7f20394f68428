// The real-time helpers' timing statistics: fixed bins, percentiles as bin upper edges.
#include <catch2/catch.hpp>

#include "hal/linux/realtime.hpp"

using sftc::hal::rt::TimingStats;

// Property: percentiles are the upper edge of the bin holding the rank, capped at the exact max;
// negative samples count as their magnitude.
TEST_CASE("timing percentiles are bin upper edges capped at the maximum", "[realtime]") {
  TimingStats h(1.0, 1e6);  // 1 us bins up to 1 s, as replay's playback uses
  for (int i = 0; i < 99; ++i) h.add(10.5);
  h.add(-250.0);
  CHECK(h.count() == 100);
  CHECK(h.percentile(50) == 11);
  CHECK(h.percentile(99) == 11);
  CHECK(h.percentile(100) == 250);
  CHECK(h.max() == 250);
}

// Property: samples beyond the range land in the last bin and keep the exact maximum.
TEST_CASE("timing samples beyond the range keep the exact maximum", "[realtime]") {
  TimingStats h(0.1, 10.0);
  h.add(1.0);
  h.add(5000.0);
  CHECK(h.percentile(50) == Approx(1.1));
  CHECK(h.percentile(100) == 5000.0);
  CHECK(TimingStats().percentile(50) == 0.0);
}
