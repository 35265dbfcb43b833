#include "robot_replay.hpp"

#include <poll.h>

#include <cstdio>
#include <memory>
#include <vector>

#include "comma_list.hpp"
#include "hil/emulator/slcan_adapter_emulator.hpp"
#include "live_bus.hpp"
#include "platform/clock.hpp"
#include "platform/realtime.hpp"

namespace replay {

using namespace omnileap;

namespace {

constexpr const char* kProg = "omnileap-replay robot";

// The robot's side of one emulated SLCAN adapter as a CanBus.
class SlcanRobotSide final : public can::CanBus {
 public:
  explicit SlcanRobotSide(hil::SlcanAdapterEmulator& a) : a_(a) { setState(can::BusState::kActive); }
  ~SlcanRobotSide() = default;
  can::Status send(const can::CanFrame& f) override { return a_.canSend(f) ? can::Status::kOk : can::Status::kTxFull; }
  bool receive(can::CanFrame& f) override { return a_.canReceive(f); }
  can::PollResult poll(int64_t, int64_t) override { return can::PollResult::kReady; }
  const char* name() const override { return a_.slavePath(); }

 private:
  hil::SlcanAdapterEmulator& a_;
};

}  // namespace

int replayAsRobot(const Recording& rec, const RobotReplayOptions& o) {
  std::vector<can::CanBus*> buses(kBuses, nullptr);
  std::vector<std::unique_ptr<can::SocketCanBus>> sockets;
  std::vector<std::unique_ptr<hil::SlcanAdapterEmulator>> adapters;
  std::vector<std::unique_ptr<SlcanRobotSide>> sides;
  if (!o.can.empty()) {
    const std::vector<std::string> names = splitCommaList(o.can);
    if (names.size() != size_t(kBuses)) {
      std::fprintf(stderr, "%s: --can needs %d interfaces (4 motor buses + the IMU bus), not %zu (try --help)\n", kProg,
                   kBuses, names.size());
      return 2;
    }
    for (int b = 0; b < kBuses; ++b) {
      buses[size_t(b)] = openSocketCan(kProg, names[size_t(b)], b, sockets);
      if (!buses[size_t(b)]) return 1;
    }
  } else {
    for (int b = 0; b < kBuses; ++b) {
      auto a = std::make_unique<hil::SlcanAdapterEmulator>();
      if (!a->start()) {
        std::fprintf(stderr, "%s: pty for bus %d: %s\n", kProg, b, a->error());
        return 1;
      }
      std::printf("slcan %d %s\n", b, a->slavePath());
      sides.push_back(std::make_unique<SlcanRobotSide>(*a));
      buses[size_t(b)] = sides.back().get();
      adapters.push_back(std::move(a));
    }
  }
  // As omnileap-robot-emu: SCHED_FIFO 70 when permitted (below the
  // firmware's 80), so a loaded host delays the answers less.
  {
    const platform::RtResult f = platform::setFifoPriority(70);
    if (!f.ok) std::fprintf(stderr, "%s: %s\n", kProg, f.message);
  }
  std::printf("ready\n");
  std::fflush(stdout);
  stopOnSignals();

  const int64_t n_ticks = rec.lost_at_tick >= 0 ? rec.lost_at_tick : int64_t(rec.ticks.size());
  uint64_t sent_fw = 0, differed = 0, extra = 0, tx_dropped = 0;
  // The robot side of tick 0 (frames read before any command) goes out first.
  if (n_ticks > 0)
    for (const RecFrame& r : rec.ticks[0].robot)
      if (!can::accepted(buses[size_t(r.bus)]->send(r.frame))) ++tx_dropped;
  int64_t k = 0;
  std::vector<size_t> got(kBuses, 0);  // frames of set k received per bus
  int64_t first_diff = -1;
  std::vector<std::vector<RecFrame>> want(kBuses);
  auto loadSet = [&]() {
    for (auto& w : want) w.clear();
    if (k < n_ticks)
      for (const RecFrame& r : rec.ticks[size_t(k)].fw) want[size_t(r.bus)].push_back(r);
    std::fill(got.begin(), got.end(), 0);
  };
  loadSet();
  const int64_t t0 = platform::monotonicNs();
  while (!stopRequested() && k < n_ticks) {
    for (auto& a : adapters) a->pump();
    bool any = false;
    for (int b = 0; b < kBuses; ++b) {
      can::CanFrame f;
      while (got[size_t(b)] < want[size_t(b)].size() && buses[size_t(b)]->receive(f)) {
        any = true;
        ++sent_fw;
        if (f.error) continue;  // not the firmware's
        if (!f.sameContent(want[size_t(b)][got[size_t(b)]].frame)) {
          ++differed;
          if (first_diff < 0) first_diff = k;
        }
        ++got[size_t(b)];
      }
    }
    bool complete = true;
    for (int b = 0; b < kBuses; ++b) complete = complete && got[size_t(b)] >= want[size_t(b)].size();
    if (complete) {
      ++k;
      if (k < n_ticks)
        for (const RecFrame& r : rec.ticks[size_t(k)].robot)
          if (!can::accepted(buses[size_t(r.bus)]->send(r.frame))) ++tx_dropped;
      for (auto& a : adapters) a->pump();
      loadSet();
      continue;
    }
    if (!any) {
      // Wait for the rest of the set: on SocketCAN in ppoll, on the ptys
      // (pumped here) a short sleep.
      pollfd fds[kBuses];
      nfds_t nfd = 0;
      for (size_t b = 0; b < sockets.size(); ++b)
        if (got[b] < want[b].size()) fds[nfd++] = pollfd{sockets[b]->fd(), POLLIN, 0};
      if (nfd > 0) {
        timespec ts{0, 50000000L};
        ::ppoll(fds, nfd, &ts, nullptr);
      } else {
        platform::sleepUntil(platform::monotonicNs() + 100000);
      }
    }
  }
  // Frames beyond the recording's sets are not compared.
  for (int b = 0; b < kBuses; ++b) {
    can::CanFrame f;
    for (auto& a : adapters) a->pump();
    while (buses[size_t(b)]->receive(f)) ++extra;
  }
  const double wall = double(platform::monotonicNs() - t0) * 1e-9;
  std::printf("%s: %lld of %lld recorded ticks answered (%s), wall %.1f s; %llu frames from the firmware, %llu differed "
              "from the recording",
              kProg, (long long)k, (long long)n_ticks, stopRequested() ? "stopped" : "to the end", wall,
              (unsigned long long)sent_fw, (unsigned long long)differed);
  if (first_diff >= 0) std::printf(" (the first in tick %lld)", (long long)first_diff);
  std::printf("; %llu after the last set; %llu replies not sent (bus full)\n", (unsigned long long)extra,
              (unsigned long long)tx_dropped);
  std::fflush(stdout);
  return differed == 0 && tx_dropped == 0 ? 0 : 1;
}

}  // namespace replay
