#include "options.hpp"

#include <cstdio>
#include <cstdlib>

#include "firmware/io/io_health.hpp"
#include "omnileap_config.hpp"
#include "tools/common/cli_args.hpp"

namespace omnileap::fwtool {

const char* const kUsage = R"(usage: omnileap-fw BUSES [--program P] [logging] [real-time options]
       omnileap-fw --timing N [--sim] [--paced] [--stress] [--json FILE] [--program P]

The omnileap robot firmware: a cooperative 1 kHz loop (can_rx, estimate, plan,
control, safety, can_tx, log, monitor; firmware/README.md) that makes the robot jump.

Buses (choose one):
  --sim                   the built-in model (hil/emulator) over in-process CAN buses
  --can IF0,IF1,IF2,IF3[,IMU]  SocketCAN interfaces of buses 0..3 (and the IMU bus 4)
  --slcan DEV[,DEV...]    SLCAN USB-CAN adapters, one per bus, in bus order
Jump program:
  --program P             jumps "direction_deg:distance_m[:yaw_deg],...", e.g. "0:0.15,90:0.1"
                          (0 = forward, 90 = left); each after --dwell S s standing (default 0.5)
  --repeat                start the program over after the last jump
Run length:
  --ticks N               ticks to run (default: --sim until the program is done + 1.5 s,
                          or 3000 without a program; hardware: until Ctrl-C)
  --fast                  (--sim) back to back instead of at the real 1 kHz
  --tick-us N             wall time per tick, N >= 1000 us (default 1000): for an emulator that
                          cannot keep 1 kHz (a TCG VM; omnileap-robot-emu --lockstep). Every tick
                          is still 1 ms of robot time (controller, watchdogs and start-up count
                          ticks), so the robot runs N/1000 times slower than real time; stage
                          budgets are scaled by N/1000. Says so at start; not with --timing/--fast
  --no-overrun-safe       a required stage over its budget K times in a row is counted and
                          reported, not a safe state: only where timing is not the robot's (a TCG
                          VM translating code on first use). Says so at start; not with --timing
  --startup-hold N        ticks of the start-up's zero-torque hold (default: the config's, 5 with
                          --sim); a model that starts standing (omnileap-robot-emu) needs a short one
Logging (written by a non-real-time thread through lock-free rings):
  --log-can FILE          candump -l format log of every frame sent (T) and received (R)
  --log-csv FILE          CSV of the firmware state at 1 kHz
Timing:
  --timing N              run N ticks of the full pipeline with jumps repeated against the
                          built-in model; print per stage budget, min, median, p99, p99.9,
                          max, margin; exit 3 if any stage's max exceeds its budget
  --paced                 at the real 1 kHz (tick jitter) instead of back to back (stage costs)
  --stress                a busy thread pinned to the other core while measuring
                          (progress on stderr every 10 % for runs of 10000 ticks or more)
  --json FILE             write the timing report as JSON
Real-time (each degrades with a one-line warning when not permitted):
  --priority P            SCHED_FIFO priority (default 80; 0 = stay SCHED_OTHER). A back-to-back
                          FIFO timing run pauses 1 ms between ticks often enough to stay under
                          the kernel's RT throttling (sched_rt_runtime_us), outside the measurement.
  --cpu C                 core of the control loop (default 1; logging/stress on the other)
  --no-rt                 no mlockall / SCHED_FIFO / pinning / stack pre-fault
  --tsc                   time stages with the calibrated TSC instead of CLOCK_MONOTONIC
  --help                  this text
Exit status: 0 ok, 1 runtime failure (bus, start-up, safe state), 2 bad usage, 3 over budget.
)";

Options parseArgs(int argc, char** argv) {
  const cli::Args args("omnileap-fw", argc, argv);
  Options o;
  o.cpu = config::kTiming.control_cpu;
  int bus_choices = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* { return args.value(i); };
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    } else if (a == "--sim") {
      o.sim = true;
      ++bus_choices;
    } else if (a == "--can") {
      o.can_ifs = cli::splitList(value());
      ++bus_choices;
    } else if (a == "--slcan") {
      o.slcan_devs = cli::splitList(value());
      ++bus_choices;
    } else if (a == "--program") {
      o.program_text = value();
    } else if (a == "--repeat") {
      o.repeat = true;
    } else if (a == "--dwell") {
      o.dwell = args.real(a, value(), 0.0, 60.0);
    } else if (a == "--ticks") {
      o.ticks = args.count(a, value(), 1, 1000000000LL);
    } else if (a == "--startup-hold") {
      o.startup_hold = int(args.count(a, value(), 1, 100000));
    } else if (a == "--fast") {
      o.fast = true;
    } else if (a == "--no-overrun-safe") {
      o.no_overrun_safe = true;
    } else if (a == "--tick-us") {
      o.tick_us = args.count(a, value(), 1000, 1000000);
    } else if (a == "--log-can") {
      o.log_can = value();
    } else if (a == "--log-csv") {
      o.log_csv = value();
    } else if (a == "--json") {
      o.json = value();
    } else if (a == "--timing") {
      o.timing = args.count(a, value(), 1, 100000000LL);
    } else if (a == "--paced") {
      o.paced = true;
    } else if (a == "--stress") {
      o.stress = true;
    } else if (a == "--priority") {
      o.priority = int(args.count(a, value(), 0, 99));
    } else if (a == "--cpu") {
      o.cpu = int(args.count(a, value(), 0, 4095));
    } else if (a == "--no-rt") {
      o.no_rt = true;
    } else if (a == "--tsc") {
      o.tsc = true;
    } else {
      args.usageError("unknown option '" + a + "'");
    }
  }
  if (o.timing > 0) {
    if (!o.can_ifs.empty() || !o.slcan_devs.empty())
      args.usageError("--timing runs against the built-in model only (use --sim or no bus option)");
    o.sim = true;
    bus_choices = 1;
  } else if (o.paced || o.stress || !o.json.empty()) {
    args.usageError("--paced, --stress and --json belong to --timing N");
  }
  if (bus_choices == 0) args.usageError("choose the buses: --sim, --can IF0,IF1,IF2,IF3[,IMU] or --slcan DEV[,...]");
  if (bus_choices > 1) args.usageError("choose only one of --sim, --can, --slcan");
  if (o.fast && !o.sim) args.usageError("--fast only with --sim");
  if (o.tick_us > 0 && o.timing > 0)
    args.usageError("--tick-us slows the wall tick for emulators that cannot keep 1 kHz; --timing measures the real 1 kHz");
  if (o.no_overrun_safe && o.timing > 0)
    args.usageError("--no-overrun-safe is for machines whose timing is not the robot's; --timing measures it");
  if (o.tick_us > 0 && o.fast) args.usageError("--tick-us paces the ticks; --fast runs them back to back: not both");
  for (const auto& l : {o.can_ifs, o.slcan_devs}) {
    if (l.size() > size_t(fw::kIoBuses))
      args.usageError("at most " + std::to_string(fw::kIoBuses) + " buses (4 actuator buses + the IMU bus)");
    for (const auto& n : l)
      if (n.empty()) args.usageError("empty name in the bus list");
  }
  return o;
}

}  // namespace omnileap::fwtool
