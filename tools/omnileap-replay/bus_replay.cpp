#include "bus_replay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "comma_list.hpp"
#include "drivers/can/socketcan_bus.hpp"
#include "drivers/slcan/slcan_bus.hpp"
#include "live_bus.hpp"
#include "platform/clock.hpp"
#include "platform/realtime.hpp"

namespace replay {

using namespace omnileap;

namespace {

constexpr const char* kProg = "omnileap-replay bus";

struct Timed {
  int64_t t = 0;  // recorded time, ns from the first frame played
  RecFrame f;
};

}  // namespace

LatenessSummary summarizeLateness(const std::vector<int64_t>& late) {
  LatenessSummary r;
  if (late.empty()) return r;
  const auto sortedMedian = [](const std::vector<int64_t>& v) {
    const size_t n = v.size();
    return n % 2 ? double(v[n / 2]) : 0.5 * (double(v[n / 2 - 1]) + double(v[n / 2]));
  };
  const auto median = [&](std::vector<int64_t> v) {
    std::sort(v.begin(), v.end());
    return sortedMedian(v);
  };
  std::vector<int64_t> all = late;
  std::sort(all.begin(), all.end());
  r.median_ns = sortedMedian(all);
  r.p99_ns = double(all[std::min(all.size() - 1, size_t(std::ceil(0.99 * double(all.size()))) - 1)]);
  r.window = std::max<size_t>(1, std::min<size_t>(1000, late.size() / 4));
  r.drift_ns = median(std::vector<int64_t>(late.end() - long(r.window), late.end())) -
               median(std::vector<int64_t>(late.begin(), late.begin() + long(r.window)));
  return r;
}

int replayOntoBus(const Recording& rec, const BusReplayOptions& o) {
  const std::vector<std::string> names = splitCommaList(o.can.empty() ? o.slcan : o.can);
  if (names.size() != size_t(kBuses)) {
    std::fprintf(stderr, "%s: %s needs %d names (bus 0..4), not %zu (try --help)\n", kProg,
                 o.can.empty() ? "--slcan" : "--can", kBuses, names.size());
    return 2;
  }
  // The frames to play, in recorded time order. A lockstep log's frames of
  // one tick share a time; within it the robot's frames come first (the
  // firmware read them before it sent).
  std::vector<Timed> play;
  for (size_t k = 0; k < rec.ticks.size(); ++k) {
    for (int s = 0; s < 2; ++s) {
      const bool robot = s == 0;
      if ((robot && o.side == "fw") || (!robot && o.side == "robot")) continue;
      for (const RecFrame& r : robot ? rec.ticks[k].robot : rec.ticks[k].fw) {
        if (!o.buses.empty() && !o.buses.count(r.bus)) continue;
        if (!o.ids.empty() && !o.ids.count(r.frame.id)) continue;
        Timed t;
        t.t = rec.tick_time == "timestamp" ? int64_t(k) * rec.period_ns : r.frame.timestamp_ns;
        t.f = r;
        play.push_back(t);
      }
    }
  }
  std::stable_sort(play.begin(), play.end(), [](const Timed& a, const Timed& b) { return a.t < b.t; });
  if (play.empty()) {
    std::fprintf(stderr, "%s: %s: no frame left after the filters\n", kProg, rec.path.c_str());
    return 1;
  }
  const int64_t first = play.front().t;
  for (Timed& t : play) t.t -= first;

  std::vector<std::unique_ptr<can::SocketCanBus>> sockets;
  std::vector<std::unique_ptr<can::SlcanBus>> slcans;
  std::vector<can::CanBus*> bus(kBuses, nullptr);
  std::set<int> used;
  for (const Timed& t : play) used.insert(t.f.bus);
  for (int b : used) {
    const char* n = names[size_t(b)].c_str();
    if (!o.can.empty()) {
      bus[size_t(b)] = openSocketCan(kProg, names[size_t(b)], b, sockets);
      if (!bus[size_t(b)]) return 1;
    } else {
      auto s = std::make_unique<can::SlcanBus>(n);
      if (s->open() != can::Status::kOk) {
        std::fprintf(stderr, "%s: cannot open SLCAN adapter %s (bus %d): %s\n", kProg, n, b, s->lastError());
        return 1;
      }
      bus[size_t(b)] = s.get();
      slcans.push_back(std::move(s));
    }
  }
  stopOnSignals();
  // SCHED_FIFO 70 when permitted (a warning otherwise), so a loaded host
  // delays the wake-ups less.
  {
    const platform::RtResult f = platform::setFifoPriority(70);
    if (!f.ok) std::fprintf(stderr, "%s: %s\n", kProg, f.message);
  }
  uint64_t sent = 0, failed = 0, late_100 = 0, instants = 0;
  int64_t late_max = 0, late_last = 0;
  double late_sum = 0.0;
  // Every wake-up's lateness of the first pass, for the median, the p99 and
  // the drift: a single late wake-up is the machine's latency; drift is the
  // schedule itself falling behind, i.e. the typical lateness growing over
  // the run, measured as the median of the last wake-ups minus that of the
  // first ones.
  std::vector<int64_t> lateness;
  lateness.reserve(play.size());
  const int64_t span = play.back().t;
  for (long long loop = 0; !stopRequested() && (o.loops == 0 || loop < o.loops); ++loop) {
    const int64_t t0 = platform::monotonicNs() + 10000000;  // 10 ms to start
    int64_t last_deadline = -1;
    for (const Timed& t : play) {
      if (stopRequested()) break;
      const int64_t deadline = t0 + int64_t(double(t.t) / o.speed);
      if (deadline != last_deadline) {
        // One wake-up per recorded instant; its lateness is the timing
        // error (the frames of that instant follow back to back).
        platform::sleepUntil(deadline);
        last_deadline = deadline;
        const int64_t late = platform::monotonicNs() - deadline;
        late_max = std::max(late_max, late);
        late_last = late;
        late_sum += double(late);
        ++instants;
        if (loop == 0) lateness.push_back(late);
        if (late > 100000) ++late_100;
      }
      if (can::accepted(bus[size_t(t.f.bus)]->send(t.f.frame))) ++sent;
      else ++failed;
      // What comes back (the other side's answers) is read and dropped, so
      // no receive buffer fills up.
      can::CanFrame in;
      for (int b : used)
        for (int i = 0; i < 64 && bus[size_t(b)]->receive(in); ++i) {
        }
    }
  }
  for (int b : used) bus[size_t(b)]->poll(platform::monotonicNs(), platform::monotonicNs() + 20000000);
  const LatenessSummary ls = summarizeLateness(lateness);
  std::printf("%s: %llu frames sent (%s side, %zu per pass, %lld pass%s, %.3f s each at speed %g), %llu refused; "
              "lateness of the %llu wake-ups at the absolute deadlines: max %.0f us, mean %.1f us, last %.0f us, "
              "%llu over 100 us; first pass: median %.1f us, p99 %.0f us, drift %+.1f us over %.1f s (median of the "
              "last %zu wake-ups minus the first %zu)%s\n",
              kProg, (unsigned long long)sent, o.side.c_str(), play.size(), o.loops, o.loops == 1 ? "" : "es",
              double(span) * 1e-9 / o.speed, o.speed, (unsigned long long)failed, (unsigned long long)instants,
              double(late_max) * 1e-3, instants ? late_sum / double(instants) * 1e-3 : 0.0, double(late_last) * 1e-3, (unsigned long long)late_100,
              ls.median_ns * 1e-3, ls.p99_ns * 1e-3, ls.drift_ns * 1e-3, double(span) * 1e-9 / o.speed, ls.window,
              ls.window, stopRequested() ? " (stopped)" : "");
  std::fflush(stdout);
  return failed == 0 ? 0 : 1;
}

}  // namespace replay
