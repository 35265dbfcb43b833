// omnileap-replay bus: puts the recorded frames of one side of a log onto
// SocketCAN interfaces or SLCAN adapters at the recorded timing, like
// canplayer: every frame at an absolute deadline (t0 + its recorded time /
// speed, clock_nanosleep TIMER_ABSTIME), never a catch-up burst, and how
// late each frame went out measured and reported (max, mean, median, p99;
// and the drift: whether the typical lateness grew over the run). Frames of
// one recorded instant go out together.
#pragma once

#include <set>
#include <string>
#include <vector>

#include "recording.hpp"

namespace replay {

struct BusReplayOptions {
  std::string can, slcan;  // --can IF0,...,IF4 | --slcan DEV0,...,DEV4 (bus b -> the b-th name)
  std::string side = "fw";  // fw (what the firmware sent), robot (what it received), all
  std::set<int> buses;      // --bus (empty: all)
  std::set<uint32_t> ids;   // --id (empty: all)
  double speed = 1.0;
  long long loops = 1;
};

// The wake-up lateness of one pass, in order. drift_ns is the median of the
// last `window` wake-ups (1000, or a quarter of the pass if shorter) minus
// the median of the first `window`: a schedule at absolute deadlines keeps
// it at the machine's noise, one that adds each wake-up's delay to the next
// deadline grows it by the run's summed delay.
struct LatenessSummary {
  double median_ns = 0.0, p99_ns = 0.0, drift_ns = 0.0;
  size_t window = 0;
};
LatenessSummary summarizeLateness(const std::vector<int64_t>& lateness_ns);

// Exit 0 when every frame was sent, 1 when a bus could not be opened or a
// send failed, 2 bad usage.
int replayOntoBus(const Recording& rec, const BusReplayOptions& o);

}  // namespace replay
