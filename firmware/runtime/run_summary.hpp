// What the firmware binaries print when the loop has stopped: why it
// failed (start-up failure, safe state) on stderr with the exit status it
// implies, the log counts, and the one-line run summary (ticks, mode, phase,
// jumps, wall time, missed ticks, worst tick, reply gaps) the tests and the
// VM checks read.
#pragma once

#include <cstdint>

#include "firmware/app/firmware_app.hpp"
#include "firmware/runtime/logger.hpp"

namespace omnileap::fwrt {

// Start-up failure and safe state on stderr. Returns 1 if the start-up
// failed, or if the safe state was entered and safe_fails; else 0.
int reportOutcome(const char* prog, const fw::FirmwareApp& app, bool safe_fails);

// "logs: N frames, N rows written; lost N frames (...), N rows (...)" on
// stdout, each write error on stderr ("<prog>: cannot write <path>: <OS
// error>"), and "<prog>: log incomplete: ..." on stderr when anything was
// lost. Returns 1 when a file could not be written, kExitLogIncomplete when
// something was lost and !lossy_ok, else 0. Call after logger.stop().
int reportLogs(const char* prog, Logger& logger, const fw::FirmwareApp& app, bool lossy_ok);

// The exit status of a run from the outcome's and the logs': a write error
// (1) wins, then the outcome's own, then an incomplete log.
inline int combineExit(int outcome_rc, int log_rc) {
  if (log_rc == 1) return 1;
  return outcome_rc != 0 ? outcome_rc : log_rc;
}

// "<prog>: N ticks, mode ..., phase ..., jumps issued ..." and, when the
// overrun policy was off (--no-overrun-safe), what it would have done.
void printRunSummary(const char* prog, const fw::FirmwareApp& app, uint64_t ran, double wall_s, bool slowed,
                     bool overrun_policy_off);

}  // namespace omnileap::fwrt
