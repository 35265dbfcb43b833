// The options both firmware binaries share (omnileap-fw on the robot,
// omnileap-fw-sim on the host): the jump program, the run length, the slower
// wall tick for emulators, the start-up hold, logging and the real-time
// set-up. Each binary's own options unit parses its bus options (and the
// host tool its model and timing options) and hands every other argument
// here. Strings point into argv, which lives as long as the process.
#pragma once

#include "firmware/app/firmware_app.hpp"
#include "firmware/app/jump_program.hpp"
#include "firmware/runtime/cli.hpp"

namespace omnileap::fwrt {

struct RunOptions {
  const char* program_text = nullptr;  // null: no --program
  bool repeat = false;
  double dwell = 0.5;
  long long ticks = -1;
  long long tick_us = 0;  // 0: the real period; else the wall tick (robot time stays 1 ms per tick)
  bool no_overrun_safe = false;  // K consecutive overruns counted, not forcing the safe state
  int startup_hold = -1;  // -1: the config's (the host tool's model: 5)
  const char* log_can = nullptr;
  const char* log_csv = nullptr;
  bool log_lossy_ok = false;  // a log with lost frames or rows is not an error (exit 0, not 4)
  int priority = -1;  // -1 = default for the mode
  int cpu = 1;        // set from config::kTiming.control_cpu by RunOptions::defaults()
  bool no_rt = false;
  bool tsc = false;

  static RunOptions defaults();
  bool logging() const { return log_can || log_csv; }
};

// If argv[i] is one of the shared options, consumes it (and its value,
// advancing i) into o and returns true; false: not a shared option.
bool parseRunOption(const Cli& cli, int& i, RunOptions& o);

// The checks between shared options; `fast` = the host tool's --fast.
void checkRunOptions(const Cli& cli, const RunOptions& o, bool fast);

// The usage sections of the shared options, one string each, for --help.
extern const char* const kUsageProgram;   // --program, --repeat, --dwell
extern const char* const kUsageRunLength;  // --tick-us, --no-overrun-safe, --startup-hold (not --ticks)
extern const char* const kUsageLogging;   // --log-can, --log-csv, --log-lossy-ok
extern const char* const kUsageRealtime;  // --priority, --cpu, --no-rt, --tsc, --help

// --program into `program` (a usage error naming the jump when it does not
// parse), with --repeat and --dwell; an empty program without --program.
void loadProgram(const Cli& cli, const RunOptions& o, fw::JumpProgram& program);

// The application's configuration from the shared options. Announces a
// slowed wall tick and a counted overrun policy on stdout first, so no log of
// such a run is mistaken for the robot's real time. `hold_ticks` > 0: the
// start-up's zero-torque hold when --startup-hold is not given.
fw::AppConfig appConfig(const Cli& cli, const RunOptions& o, const fw::JumpProgram& program, fw::LogRings* rings,
                        int hold_ticks);

}  // namespace omnileap::fwrt
