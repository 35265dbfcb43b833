#include "firmware/runtime/run_options.hpp"

#include <cstdio>
#include <cstring>

#include "omnileap_config.hpp"

namespace omnileap::fwrt {

const char* const kUsageProgram = R"(Jump program:
  --program P             jumps "direction_deg:distance_m[:yaw_deg],...", e.g. "0:0.15,90:0.1"
                          (0 = forward, 90 = left); each after --dwell S s standing (default 0.5)
  --repeat                start the program over after the last jump
)";

const char* const kUsageRunLength = R"(  --tick-us N             wall time per tick, N >= 1000 us (default 1000): for an emulator that
                          cannot keep 1 kHz (a TCG VM; omnileap-robot-emu --lockstep). Every tick
                          is still 1 ms of robot time (controller, watchdogs and start-up count
                          ticks), so the robot runs N/1000 times slower than real time; stage
                          budgets are scaled by N/1000. Says so at start
  --no-overrun-safe       a required stage over its budget K times in a row is counted and
                          reported, not a safe state: only where timing is not the robot's (a TCG
                          VM translating code on first use). Says so at start
  --startup-hold N        ticks of the start-up's zero-torque hold (default: the config's, 5 on
                          the built-in model); a model that starts standing (omnileap-robot-emu)
                          needs a short one
)";

const char* const kUsageLogging = R"(Logging (written by a non-real-time thread through lock-free rings; the loop
never waits for the disk or a reader):
  --log-can FILE          candump -l format log of every frame sent (T) and received (R); a
                          comment line "# lost N frames here ..." marks each gap (canplayer and
                          canlog skip comment lines)
  --log-csv FILE          CSV of the firmware state at 1 kHz; column tick, and lost_before =
                          ticks without a row just before this one
  --log-lossy-ok          lost frames or rows are counted and reported, but exit 0 (not 4)
  A file that cannot be created or written is refused before the run (exit 1); a write,
  flush or close that fails later is reported with the path and exits 1. On Ctrl-C /
  SIGTERM the logger writes for at most 0.5 s more, then says what it did not write.
)";

const char* const kUsageRealtime = R"(Real-time (each degrades with a one-line warning when not permitted):
  --priority P            SCHED_FIFO priority (default 80; 0 = stay SCHED_OTHER)
  --cpu C                 core of the control loop (default 1; the logger on the other)
  --no-rt                 no mlockall / SCHED_FIFO / pinning / stack pre-fault
  --tsc                   time stages with the calibrated TSC instead of CLOCK_MONOTONIC
  --help                  this text
)";

RunOptions RunOptions::defaults() {
  RunOptions o;
  o.cpu = config::kTiming.control_cpu;
  return o;
}

namespace {
// An empty value ("--log-can ''") means the option is off, as no option would.
const char* nonEmpty(const char* v) { return *v ? v : nullptr; }
}  // namespace

bool parseRunOption(const Cli& cli, int& i, RunOptions& o) {
  const char* a = cli.arg(i);
  auto is = [&](const char* name) { return std::strcmp(a, name) == 0; };
  if (is("--program")) {
    o.program_text = cli.value(i);  // "" is refused by loadProgram: an empty program is a mistake
  } else if (is("--repeat")) {
    o.repeat = true;
  } else if (is("--dwell")) {
    o.dwell = cli.real(a, cli.value(i), 0.0, 60.0);
  } else if (is("--ticks")) {
    o.ticks = cli.count(a, cli.value(i), 1, 1000000000LL);
  } else if (is("--startup-hold")) {
    o.startup_hold = int(cli.count(a, cli.value(i), 1, 100000));
  } else if (is("--no-overrun-safe")) {
    o.no_overrun_safe = true;
  } else if (is("--tick-us")) {
    o.tick_us = cli.count(a, cli.value(i), 1000, 1000000);
  } else if (is("--log-can")) {
    o.log_can = nonEmpty(cli.value(i));
  } else if (is("--log-csv")) {
    o.log_csv = nonEmpty(cli.value(i));
  } else if (is("--log-lossy-ok")) {
    o.log_lossy_ok = true;
  } else if (is("--priority")) {
    o.priority = int(cli.count(a, cli.value(i), 0, 99));
  } else if (is("--cpu")) {
    o.cpu = int(cli.count(a, cli.value(i), 0, 4095));
  } else if (is("--no-rt")) {
    o.no_rt = true;
  } else if (is("--tsc")) {
    o.tsc = true;
  } else {
    return false;
  }
  return true;
}

void checkRunOptions(const Cli& cli, const RunOptions& o, bool fast) {
  if (o.tick_us > 0 && fast) cli.usageError("--tick-us paces the ticks; --fast runs them back to back: not both");
}

void loadProgram(const Cli& cli, const RunOptions& o, fw::JumpProgram& program) {
  program = fw::JumpProgram{};
  if (o.program_text) {
    char err[320];
    if (!fw::parseJumpProgram(o.program_text, program, err, sizeof err)) cli.usageError("--program: %s", err);
  }
  program.repeat = o.repeat;
  program.dwell_s = o.dwell;
}

fw::AppConfig appConfig(const Cli& cli, const RunOptions& o, const fw::JumpProgram& program, fw::LogRings* rings,
                        int hold_ticks) {
  fw::AppConfig cfg;
  cfg.program = program;
  cfg.rings = o.logging() ? rings : nullptr;
  if (hold_ticks > 0) cfg.startup.hold_ticks = hold_ticks;
  if (o.startup_hold > 0) cfg.startup.hold_ticks = o.startup_hold;
  const double period = double(config::kTiming.period_ns);
  if (o.tick_us > 0) {
    cfg.wall_period_ns = o.tick_us * 1000;
    std::printf("%s: wall tick %lld us: every tick is still %lld us of robot time (controller, watchdogs "
                "and start-up count ticks), so the robot runs %.1fx slower than real time; stage budgets scaled "
                "x%.1f. Not the robot's timing: for emulators that cannot keep 1 kHz\n",
                cli.prog(), o.tick_us, (long long)(config::kTiming.period_ns / 1000),
                double(cfg.wall_period_ns) / period, double(cfg.wall_period_ns) / period);
    std::fflush(stdout);
  }
  if (o.no_overrun_safe) {
    cfg.overrun_safe = false;
    std::printf("%s: --no-overrun-safe: a required stage over its budget %u ticks in a row is counted, "
                "not a safe state (timing here is not the robot's); all other safe-state causes unchanged\n",
                cli.prog(), unsigned(config::kTiming.max_consecutive_overruns));
    std::fflush(stdout);
  }
  cfg.log_frames = o.log_can != nullptr;
  cfg.log_rows = o.log_csv != nullptr;
  return cfg;
}

}  // namespace omnileap::fwrt
