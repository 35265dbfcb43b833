// omnileap-fw: the robot firmware binary. Wires the buses (SocketCAN, SLCAN
// or the built-in model over in-process buses), the jump program and the
// logs around firmware/app's FirmwareApp, sets up the real-time environment
// (platform/, rt_env), and runs the 1 kHz loop (firmware/app/run_loop).
// --timing measures every stage of the full pipeline against the built-in
// model (recorder, timing_report). Options: options.cpp.
#include <sched.h>
#include <signal.h>

#include <atomic>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "describe.hpp"
#include "drivers/can/can_filter.hpp"
#include "drivers/can/socketcan_bus.hpp"
#include "drivers/slcan/slcan_bus.hpp"
#include "firmware/app/firmware_app.hpp"
#include "firmware/app/run_loop.hpp"
#include "logger.hpp"
#include "omnileap_config.hpp"
#include "options.hpp"
#include "platform/clock.hpp"
#include "platform/realtime.hpp"
#include "platform/rt_throttle.hpp"
#include "platform/tsc.hpp"
#include "recorder.hpp"
#include "rt_env.hpp"
#include "timing_report.hpp"
#include "tools/common/cli_args.hpp"

using namespace omnileap;
using namespace omnileap::fwtool;

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }

}  // namespace

int main(int argc, char** argv) {
  const Options o = parseArgs(argc, argv);
  const cli::Args args("omnileap-fw", argc, argv);

  fw::JumpProgram program;
  if (!o.program_text.empty()) {
    char err[200];
    if (!fw::parseJumpProgram(o.program_text.c_str(), program, err, sizeof err)) args.usageError(std::string("--program: ") + err);
  } else if (o.timing > 0) {
    // Every phase and the 500 Hz WBC: forward and back, long and short,
    // repeated (the sagittal jumps land on the current model; see README).
    char err[200];
    fw::parseJumpProgram("0:0.15,180:0.15,0:0.08,180:0.08", program, err, sizeof err);
  }
  program.repeat = o.repeat || o.timing > 0;
  program.dwell_s = o.timing > 0 && o.program_text.empty() ? 0.3 : o.dwell;

  // ---- buses
  std::unique_ptr<SimRig> rig;
  std::vector<std::unique_ptr<can::SocketCanBus>> sockets;
  std::vector<std::unique_ptr<can::SlcanBus>> slcans;
  can::CanBus* buses[fw::kIoBuses] = {nullptr, nullptr, nullptr, nullptr, nullptr};
  std::string bus_names[fw::kLogBusNames];
  if (o.sim) {
    rig = std::make_unique<SimRig>();
    for (int b = 0; b < fw::kIoBuses; ++b) {
      buses[b] = rig->fw_side[b];
      bus_names[b] = "sim" + std::to_string(b);
    }
  } else if (!o.can_ifs.empty()) {
    for (size_t b = 0; b < o.can_ifs.size(); ++b) {
      can::FilterList filters;
      can::buildBusFilters(int(b), filters);
      auto bus = std::make_unique<can::SocketCanBus>(o.can_ifs[b].c_str(), filters);
      if (bus->open() != can::Status::kOk)
        args.fail("cannot open CAN interface " + o.can_ifs[b] + " (bus " + std::to_string(b) + "): " + bus->lastError());
      buses[b] = bus.get();
      bus_names[b] = o.can_ifs[b];
      sockets.push_back(std::move(bus));
    }
  } else {
    for (size_t b = 0; b < o.slcan_devs.size(); ++b) {
      auto bus = std::make_unique<can::SlcanBus>(o.slcan_devs[b].c_str());
      if (bus->open() != can::Status::kOk)
        args.fail("cannot open SLCAN adapter " + o.slcan_devs[b] + " (bus " + std::to_string(b) + "): " + bus->lastError());
      buses[b] = bus.get();
      bus_names[b] = "slcan" + std::to_string(b);
      slcans.push_back(std::move(bus));
    }
  }
  if (!o.sim)
    for (int b = 0; b < fw::kIoBuses; ++b)
      if (!buses[b])
        std::fprintf(stderr, "omnileap-fw: warning: no interface for bus %d (%s): its %s will not answer\n", b,
                     b < config::kNumCanBuses ? "actuators" : "IMU", b < config::kNumCanBuses ? "motors" : "IMU");

  // ---- clock
  platform::MonotonicClock mono;
  std::unique_ptr<platform::TscClock> tsc;
  platform::Clock* clock = &mono;
  std::string clock_name = "CLOCK_MONOTONIC";
  if (o.tsc) {
    const platform::TscCalibration cal = platform::calibrateTsc();
    if (!cal.ok) {
      std::fprintf(stderr, "omnileap-fw: warning: TSC not usable: timing with CLOCK_MONOTONIC\n");
    } else {
      if (!platform::tscInvariant())
        std::fprintf(stderr, "omnileap-fw: warning: CPU reports no invariant TSC: stage times may drift\n");
      tsc = std::make_unique<platform::TscClock>(cal);
      clock = tsc.get();
      clock_name = "TSC (" + std::to_string(1.0 / cal.ns_per_tick) + " GHz)";
    }
  }

  // ---- logging
  static fw::LogRings rings;  // ~1.5 MB, static: never on the heap of the loop
  const bool logging = !o.log_can.empty() || !o.log_csv.empty();
  fw::AppConfig cfg;
  cfg.program = program;
  cfg.rings = logging ? &rings : nullptr;
  if (o.sim) {
    // The built-in model starts standing (settled on its feet), not lying
    // folded like the real robot: the full 200 ms zero-torque hold would let
    // it collapse until the knees pass their 2.8 rad limit and the start-up
    // refuses the posture. A 5-tick hold still reads the posture; the
    // stand-up and settle run as on the robot.
    cfg.startup.hold_ticks = 5;
  }
  if (o.startup_hold > 0) cfg.startup.hold_ticks = o.startup_hold;
  if (o.tick_us > 0) {
    cfg.wall_period_ns = o.tick_us * 1000;
    // Said at the start, so no log of such a run is mistaken for real time.
    std::printf("omnileap-fw: wall tick %lld us: every tick is still %lld us of robot time (controller, watchdogs "
                "and start-up count ticks), so the robot runs %.1fx slower than real time; stage budgets scaled "
                "x%.1f. Not the robot's timing: for emulators that cannot keep 1 kHz\n",
                o.tick_us, (long long)(config::kTiming.period_ns / 1000),
                double(cfg.wall_period_ns) / double(config::kTiming.period_ns),
                double(cfg.wall_period_ns) / double(config::kTiming.period_ns));
    std::fflush(stdout);
  }
  if (o.no_overrun_safe) {
    cfg.overrun_safe = false;
    std::printf("omnileap-fw: --no-overrun-safe: a required stage over its budget %u ticks in a row is counted, "
                "not a safe state (timing here is not the robot's); all other safe-state causes unchanged\n",
                unsigned(config::kTiming.max_consecutive_overruns));
    std::fflush(stdout);
  }
  cfg.log_frames = !o.log_can.empty();
  cfg.log_rows = !o.log_csv.empty();
  Logger logger(rings, bus_names);
  if (logging) {
    std::string err;
    if (!logger.open(o.log_can, o.log_csv, err)) args.fail(err);
    const std::string w = logger.start(o.no_rt ? -1 : otherCpu(o.cpu));
    if (!w.empty()) std::fprintf(stderr, "omnileap-fw: %s\n", w.c_str());
  }

  auto app = std::make_unique<fw::FirmwareApp>(buses, *clock, cfg);

  // ---- run
  const bool timing = o.timing > 0;
  const bool paced = timing ? o.paced : !(o.sim && o.fast);
  int priority = o.priority;
  if (priority < 0) priority = config::kTiming.rt_priority;
  signal(SIGINT, onSignal);
  signal(SIGTERM, onSignal);

  Recorder rec;
  rec.app = app.get();
  rec.emu = rig ? &rig->emu : nullptr;
  rec.clock = clock;
  rec.program_size = program.size;
  rec.stop = &g_stop;
  uint64_t ticks = 0;
  if (timing) {
    rec.record = true;
    rec.restart_on_safe = true;
    rec.rig = rig.get();
    rec.reserve(size_t(o.timing));
    ticks = uint64_t(o.timing);
  } else if (o.ticks > 0) {
    ticks = uint64_t(o.ticks);
  } else if (o.sim) {
    if (program.size > 0 && !program.repeat) rec.stop_after_done_ticks = 1500;
    else if (program.size == 0) ticks = 3000;
  }

  std::vector<std::string> warnings;
  std::atomic<bool> stress_stop{false};
  std::atomic<int> stress_cpu{-1};
  std::atomic<bool> loop_done{false};
  std::thread stress;
  uint64_t ran = 0;
  bool fifo = false, pinned = false;
  int control_cpu_seen = -1;
  long nivcsw = 0;
  const platform::RtBandwidth bw = platform::rtBandwidth();
  // Pause 1 ms after every run of this length: 90 % of the RT bandwidth
  // (5.9 ms of loop per 1 ms pause with the default 950/1000 ms).
  const int64_t kPauseNs = 1000000;
  platform::RtBreather breather(platform::breatheRunNs(bw, kPauseNs, 0.9), kPauseNs);
  std::string throttle_note;
  const CpuLost lost0 = cpuLost(o.cpu);
  int64_t t_run0 = 0;
  // The stress load is started from this (unpinned, SCHED_OTHER) thread: a
  // thread spawned by the pinned control thread would inherit its one-CPU
  // affinity and could not be moved to the other core.
  if (o.stress) stress = std::thread(busyLoop, &stress_stop, otherCpu(o.cpu), &stress_cpu);
  {
    // The control loop runs on its own thread so the process's main thread
    // (and its default policy) is left alone.
    t_run0 = platform::monotonicNs();
    std::thread control([&] {
      warnings = setupRealtime(o.no_rt, o.cpu, priority, &fifo, &pinned);
      if (!paced && fifo && breather.runNs() != 0) {
        rec.breather = &breather;
        breather.start(platform::monotonicNs());
      }
      fw::LoopHooks hooks;
      hooks.after_tick = &Recorder::hook;
      hooks.ctx = &rec;
      hooks.stop = &g_stop;
      const long cs0 = involuntarySwitches();
      ran = fw::runLoop(*app, *clock, ticks, paced, hooks);
      nivcsw = involuntarySwitches() - cs0;
      control_cpu_seen = sched_getcpu();
      loop_done.store(true);
    });
    // Progress of long timing runs, from this (non-RT) thread on the other core.
    if (timing && !o.no_rt) platform::pinToCpu(otherCpu(o.cpu));
    if (timing && ticks >= 10000) {
      uint64_t next = ticks / 10;
      const int64_t t_start = platform::monotonicNs();
      while (!loop_done.load()) {
        platform::sleepUntil(platform::monotonicNs() + 100000000);
        const uint64_t p = rec.progress.load(std::memory_order_relaxed);
        if (p >= next && !loop_done.load()) {
          std::fprintf(stderr, "omnileap-fw: --timing %3llu %% (%llu of %llu ticks, %.0f s)\n",
                       (unsigned long long)(p * 100 / ticks), (unsigned long long)p, (unsigned long long)ticks,
                       double(platform::monotonicNs() - t_start) * 1e-9);
          while (next <= p) next += ticks / 10;
        }
      }
    }
    control.join();
  }
  const double wall_s = double(platform::monotonicNs() - t_run0) * 1e-9;
  const CpuLost lost1 = cpuLost(o.cpu);
  if (!paced && timing) {
    if (fifo && rec.breather)
      throttle_note = "RT throttling avoided: SCHED_FIFO, 1 ms pause after every " +
                      std::to_string(breather.runNs() / 1000) + " us of loop (" + std::to_string(breather.pauses()) +
                      " pauses, between ticks, outside the measurement; limit " +
                      (bw.known ? std::to_string(bw.runtime_us) + " of " + std::to_string(bw.period_us) + " us"
                                : std::string("unknown, kernel default assumed")) +
                      ")";
    else if (fifo)
      throttle_note = "RT throttling: none on this kernel (sched_rt_runtime_us = -1), no pauses";
    else
      throttle_note = "RT throttling: not applicable, SCHED_OTHER (no FIFO: see warnings), no pauses";
  } else if (timing) {
    throttle_note = std::string("RT throttling: not reached, the paced loop sleeps between ticks (") +
                    (fifo ? "SCHED_FIFO" : "SCHED_OTHER") + ")";
  }
  if (stress.joinable()) {
    stress_stop.store(true);
    stress.join();
  }
  if (logging) logger.stop();

  const fw::FirmwareApp& a = *app;
  const jump::ControllerStatus& st = a.controller().status();
  int rc = 0;
  if (a.mode() == fw::AppMode::kFailed) {
    std::fprintf(stderr, "omnileap-fw: %s\n", startupFailure(a).c_str());
    rc = 1;
  }
  if (a.supervisor().safe()) {
    std::fprintf(stderr, "omnileap-fw: safe state: %s\n", describeSafe(a).c_str());
    if (!timing) rc = 1;
  }
  if (logging) {
    std::printf("logs: %llu frames, %llu rows written; dropped %llu frames, %llu rows (rings full)\n",
                (unsigned long long)logger.framesWritten(), (unsigned long long)logger.rowsWritten(),
                (unsigned long long)rings.frames_dropped.load(), (unsigned long long)rings.rows_dropped.load());
  }
  if (!timing) {
    fw::TickStats ts;
    a.scheduler().readTick(ts);
    std::printf("omnileap-fw: %llu ticks, mode %s, phase %s, jumps issued %d, started %d, landed %d; safe state %s; "
                "wall %.1f s, tick %lld us%s, missed ticks %llu, tick max %.0f us, reply gaps %lld\n",
                (unsigned long long)ran, fw::appModeName(a.mode()), jump::toString(st.phase), a.jumpsIssued(),
                st.jumps_started, st.jumps_landed, a.supervisor().safe() ? "ENTERED" : "never", wall_s,
                (long long)(a.scheduler().periodNs() / 1000), o.tick_us > 0 ? " (slowed, --tick-us)" : "",
                (unsigned long long)ts.missed, double(ts.max_ns) * 1e-3, (long long)a.replyGapTicks());
    if (o.no_overrun_safe) {
      std::printf("omnileap-fw: overrun policy off: it would have forced the safe state %lld times; overruns:",
                  (long long)a.overrunSafeSuppressed());
      for (int i = 0; i < a.scheduler().stageCount(); ++i)
        std::printf(" %s %llu", a.scheduler().stage(i).name,
                    (unsigned long long)a.scheduler().stageWork(i).overruns);
      std::printf("\n");
    }
    return rc;
  }

  TimingReport r;
  r.config = config::kConfigName;
  r.mode = paced ? "paced at 1 kHz" : "back to back";
  r.clock = clock_name;
  r.stress = o.stress;
  r.paced = paced;
  r.ticks = ran;
  r.throttle = throttle_note;
  r.placement = "control thread on CPU " + std::to_string(control_cpu_seen) +
                (pinned ? " (pinned to " + std::to_string(o.cpu) + ")" : " (NOT pinned)") + ", " +
                (fifo ? "SCHED_FIFO " + std::to_string(priority) : std::string("SCHED_OTHER")) +
                (o.stress ? "; --stress busy thread on CPU " + std::to_string(stress_cpu.load()) : std::string("")) +
                (o.stress && stress_cpu.load() == control_cpu_seen ? " (SAME CORE: not what --stress means)" : "");
  r.involuntary_switches = nivcsw;
  if (lost0.steal_ms >= 0 && lost1.steal_ms >= 0) {
    r.steal_ms = lost1.steal_ms - lost0.steal_ms;
    r.irq_ms = lost1.irq_ms - lost0.irq_ms;
  }
  r.jumps_issued = a.jumpsIssued();
  r.restarts = a.restarts();
  rec.fillReport(r);  // stages, tick, probe, jitter, model, landings (phase entries), by phase
  r.safe = a.supervisor().safe();
  if (r.safe) r.safe_cause = describeSafe(a);
  r.warnings = warnings;
  printReport(r);
  if (!o.json.empty()) {
    std::string err;
    if (!writeJson(r, o.json, err)) args.fail(err);
  }
  // A run shorter than the start-up sequence (~2.3 s on the model) is not a
  // failure, but the controller stages were never measured doing work.
  if (a.mode() == fw::AppMode::kStartup)
    std::printf("note: still in start-up after %llu ticks: estimate/plan/control never ran their controllers\n",
                (unsigned long long)ran);
  if (a.mode() == fw::AppMode::kFailed) return 1;
  const auto over = overBudget(r);
  if (!over.empty()) {
    std::string names;
    for (const auto& n : over) names += (names.empty() ? "" : ", ") + n;
    std::fprintf(stderr, "omnileap-fw: over budget: %s\n", names.c_str());
    return 3;
  }
  return rc;
}
