// omnileap-robot-emu: the built-in robot (hil/sim's model behind
// hil/emulator's ActuatorEmulator: 12 motor boards + the IMU) on real buses,
// as a separate process, so the firmware binary can be run unchanged
// against it: on SocketCAN interfaces (vcan in a VM) or on SLCAN adapters
// emulated on pseudo-terminals (one pty per bus; the firmware opens the
// slave side with --slcan). Paced at 1 kHz on CLOCK_MONOTONIC, or in
// lockstep (--lockstep): one model tick per command set the firmware sent,
// replied at once, for machines where it cannot keep 1 kHz (a TCG VM).
#include <poll.h>
#include <signal.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "drivers/can/can_filter.hpp"
#include "drivers/can/socketcan_bus.hpp"
#include "hil/emulator/actuator_emulator.hpp"
#include "hil/emulator/fault_spec.hpp"
#include "hil/emulator/slcan_adapter_emulator.hpp"
#include "omnileap_config.hpp"
#include "platform/clock.hpp"
#include "platform/output_file.hpp"
#include "platform/realtime.hpp"
#include "firmware/runtime/cli.hpp"

using namespace omnileap;

namespace {

const char* kUsage = R"(usage: omnileap-robot-emu --can IF0,IF1,IF2,IF3,IF4 [--lockstep] [--ticks N] [--fault SPEC]... [--quiet]
       omnileap-robot-emu --slcan-pty [--lockstep] [--ticks N] [--fault SPEC]... [--quiet]

The built-in Mini Cheetah model (hil/sim) behind emulated motor boards and
IMU (hil/emulator) on real buses, paced at 1 kHz, for running omnileap-fw
unchanged against it as a second process.

  --can IF0,...,IF4   SocketCAN interfaces of buses 0..3 (motors) and 4 (IMU)
  --slcan-pty         five emulated SLCAN adapters on pseudo-terminals; prints
                      "slcan BUS PATH" for each on stdout, then "ready"; pass the
                      paths to omnileap-fw --slcan P0,P1,P2,P3,P4
  --lockstep          no 1 kHz timer: one 1 ms model tick per command set (a command
                      frame for each of the 12 motors, which omnileap-fw sends every
                      tick), replies and IMU sent at once. Correct however slow this
                      machine is; pair with omnileap-fw --tick-us when the firmware's
                      1 kHz would outrun it (a TCG VM)
  --ticks N           stop after N model ticks (default: until SIGINT/SIGTERM)
  --fault SPEC        inject a fault at its model tick (up to 8); tick 0 = the firmware's
                      first frame (paced) or its first command set (--lockstep)
  --quiet             no summary at the end
  --help              this text
)";

const char* kUsageTail = R"(At exit: a summary (model ticks, frames per bus, motors in motor mode, body
height; each fault and the model tick it started). Exit 0 ok, 1 a bus could not be
opened or standard output could not be written, 2 bad usage.
)";

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }

// The model side of one emulated SLCAN adapter as a CanBus: what the host
// (the firmware) transmitted arrives here, what the model sends goes to it.
class SlcanModelSide final : public can::CanBus {
 public:
  explicit SlcanModelSide(hil::SlcanAdapterEmulator& a, const char* name) : a_(a) {
    std::snprintf(name_, sizeof name_, "%s", name);
  }
  can::Status send(const can::CanFrame& f) override { return a_.canSend(f) ? can::Status::kOk : can::Status::kTxFull; }
  bool receive(can::CanFrame& f) override { return a_.canReceive(f); }
  can::PollResult poll(int64_t, int64_t) override { return can::PollResult::kReady; }
  const char* name() const override { return name_; }

 private:
  hil::SlcanAdapterEmulator& a_;
  char name_[64];
};

// Lockstep: sleep until a SocketCAN bus in `mask` (those still missing a
// command of the set) is readable, at most timeout_ms (to see SIGTERM).
// SLCAN ptys (no sockets) are pumped by the caller: a short sleep instead.
void waitForFrames(const std::vector<std::unique_ptr<can::SocketCanBus>>& sockets, uint32_t mask, int timeout_ms) {
  pollfd fds[hil::kEmuBuses];
  nfds_t nfd = 0;
  for (size_t b = 0; b < sockets.size() && b < size_t(hil::kEmuBuses); ++b)
    if (mask & (1u << b)) fds[nfd++] = pollfd{sockets[b]->fd(), POLLIN, 0};
  if (nfd == 0) {
    platform::sleepUntil(platform::monotonicNs() + 200000);
    return;
  }
  timespec ts{timeout_ms / 1000, long(timeout_ms % 1000) * 1000000L};
  ::ppoll(fds, nfd, &ts, nullptr);
}

}  // namespace

static_assert(fwrt::NameList::kMax >= hil::kEmuBuses, "--can names one interface per emulated bus");

int main(int argc, char** argv) {
  platform::captureStdoutErrors("omnileap-robot-emu");
  const fwrt::Cli args("omnileap-robot-emu", argc, argv);
  fwrt::NameList ifs;
  bool slcan = false, quiet = false, lockstep = false;
  long long max_ticks = 0;
  static hil::FaultInjector faults;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      std::fputs(hil::kFaultSpecUsage, stdout);
      std::fputs(kUsageTail, stdout);
      return 0;
    } else if (a == "--can") {
      fwrt::splitList(args.value(i), ifs);
    } else if (a == "--slcan-pty") {
      slcan = true;
    } else if (a == "--lockstep") {
      lockstep = true;
    } else if (a == "--ticks") {
      max_ticks = args.count("--ticks", args.value(i), 1, 1000000000LL);
    } else if (a == "--fault") {
      hil::FaultSpec f;
      char err[320];
      if (!hil::parseFaultSpec(args.value(i), f, err, sizeof err)) args.usageError("%s", err);
      if (!faults.add(f)) args.usageError("at most %d --fault options", hil::FaultInjector::kMax);
    } else if (a == "--quiet") {
      quiet = true;
    } else {
      args.usageError("unknown option '%s'", a.c_str());
    }
  }
  if (slcan == !ifs.empty()) args.usageError("choose one of --can IF0,...,IF4 or --slcan-pty");
  if (!ifs.empty() && ifs.size != hil::kEmuBuses)
    args.usageError("--can needs %d interfaces (4 motor buses + the IMU bus)", hil::kEmuBuses);
  for (int b = 0; b < ifs.size; ++b)
    if (!ifs.names[b][0]) args.usageError("empty name in the interface list");
  if (ifs.too_long) args.usageError("an interface name is longer than %zu characters", fwrt::NameList::kNameCap - 1);

  can::CanBus* buses[hil::kEmuBuses] = {};
  std::vector<std::unique_ptr<can::SocketCanBus>> sockets;
  std::vector<std::unique_ptr<hil::SlcanAdapterEmulator>> adapters;
  std::vector<std::unique_ptr<SlcanModelSide>> sides;
  if (!ifs.empty()) {
    for (int b = 0; b < hil::kEmuBuses; ++b) {
      auto s = std::make_unique<can::SocketCanBus>(ifs.names[b], can::FilterList::all());
      if (s->open() != can::Status::kOk) {
        std::fprintf(stderr, "omnileap-robot-emu: cannot open %s (bus %d): %s\n", ifs.names[b], b,
                     s->lastError());
        return 1;
      }
      buses[b] = s.get();
      sockets.push_back(std::move(s));
    }
  } else {
    for (int b = 0; b < hil::kEmuBuses; ++b) {
      auto a = std::make_unique<hil::SlcanAdapterEmulator>();
      if (!a->start()) {
        std::fprintf(stderr, "omnileap-robot-emu: pty for bus %d: %s\n", b, a->error());
        return 1;
      }
      std::printf("slcan %d %s\n", b, a->slavePath());
      sides.push_back(std::make_unique<SlcanModelSide>(*a, a->slavePath()));
      buses[b] = sides.back().get();
      adapters.push_back(std::move(a));
    }
  }
  // Real time like the robot's boards: SCHED_FIFO 70 (below the firmware's
  // 80) on the core the firmware does not use, so a loaded host does not
  // delay the replies past the firmware's watchdogs. Warn and go on otherwise.
  {
    const platform::RtResult p = platform::pinToCpu(config::kTiming.nonrt_cpu);
    if (!p.ok) std::fprintf(stderr, "omnileap-robot-emu: %s\n", p.message);
    const platform::RtResult f = platform::setFifoPriority(70);
    if (!f.ok) std::fprintf(stderr, "omnileap-robot-emu: %s\n", f.message);
  }
  std::printf("ready\n");
  // The pty paths and "ready" are what the firmware's launcher waits for.
  {
    char msg[160];
    if (!platform::checkStdout(msg, sizeof msg)) args.fail("%s", msg);
  }
  signal(SIGINT, onSignal);
  signal(SIGTERM, onSignal);

  static hil::RobotSimulator sim;
  sim.resetStanding();
  const dyn::RobotState standing = sim.truth();
  hil::ActuatorEmulator emu(sim, buses);
  const int64_t t0 = platform::monotonicNs();
  int64_t next = t0;
  long long n = 0;
  bool powered = false;
  uint64_t waits = 0;  // lockstep: times it waited for the rest of a set
  int64_t step_sum_ns = 0, step_max_ns = 0;  // lockstep: model step + replies
  while (!g_stop.load() && (max_ticks == 0 || n < max_ticks)) {
    for (auto& a : adapters) a->pump();  // host bytes -> frames, queued frames -> host
    if (lockstep) {
      // The model does not move until a whole command set is in: no hold
      // needed before the firmware's first frames, and no pace to keep.
      if (emu.receiveCommandSet()) {
        faults.beforeTick(emu);
        const int64_t s0 = platform::monotonicNs();
        emu.step(1e-3);
        const int64_t ds = platform::monotonicNs() - s0;
        step_sum_ns += ds;
        if (ds > step_max_ns) step_max_ns = ds;
        for (auto& a : adapters) a->pump();
        ++n;
        continue;
      }
      ++waits;
      waitForFrames(sockets, emu.incompleteBuses(), adapters.empty() ? 50 : 0);
      continue;
    }
    // Until the firmware's first frame the robot is held as placed (as the
    // in-process --sim model is, which starts with the firmware): the
    // firmware process takes a while to start, and a standing model with its
    // motors off would have collapsed by then.
    if (!powered) {
      for (int j = 0; j < kNumJoints; ++j)
        powered = powered || emu.counters(j).specials > 0 || emu.counters(j).commands > 0;
      if (!powered) sim.reset(standing);
      else faults.setOrigin(emu.ticks());
    }
    // Fault ticks count from power-up (the model's ticks before it are holds).
    if (powered) faults.beforeTick(emu);
    emu.tick(1e-3);
    for (auto& a : adapters) a->pump();
    next += 1000000;
    platform::sleepUntil(next);
    ++n;
  }
  const double wall_s = double(platform::monotonicNs() - t0) * 1e-9;
  if (!quiet) {
    int in_mode = 0;
    uint32_t cmds = 0;
    for (int j = 0; j < kNumJoints; ++j) {
      in_mode += emu.motorMode(j) ? 1 : 0;
      cmds += emu.counters(j).commands;
    }
    std::printf("omnileap-robot-emu: %lld ticks, %d of 12 motors in motor mode, %u command frames, body height %.3f m; "
                "%s, wall %.1f s (model time %.0f %% of wall time)\n",
                n, in_mode, cmds, sim.truth().position.z(),
                lockstep ? "lockstep (one tick per command set)" : "paced at 1 kHz", wall_s,
                wall_s > 0 ? double(n) * 1e-3 / wall_s * 100.0 : 0.0);
    if (lockstep)
      std::printf("omnileap-robot-emu: lockstep waited %llu times for the rest of a command set; model step + "
                  "replies mean %.0f us, max %.0f us\n",
                  (unsigned long long)waits, n > 0 ? double(step_sum_ns) * 1e-3 / double(n) : 0.0,
                  double(step_max_ns) * 1e-3);
    for (int i = 0; i < faults.size(); ++i) {
      char spec[128];
      hil::formatFaultSpec(faults.spec(i), spec, sizeof spec);
      std::printf("omnileap-robot-emu: fault %s: ", spec);
      if (faults.startedTick(i) >= 0) std::printf("started at model tick %lld\n", (long long)faults.startedTick(i));
      else std::printf("never started (the run ended first)\n");
    }
  }
  return platform::finishStdout(args.prog(), 0);
}
