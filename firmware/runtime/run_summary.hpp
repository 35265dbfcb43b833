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

// "logs: N frames, N rows written; dropped N frames, N rows (rings full)".
void printLogCounts(const Logger& logger, const fw::LogRings& rings);

// "<prog>: N ticks, mode ..., phase ..., jumps issued ..." and, when the
// overrun policy was off (--no-overrun-safe), what it would have done.
void printRunSummary(const char* prog, const fw::FirmwareApp& app, uint64_t ran, double wall_s, bool slowed,
                     bool overrun_policy_off);

}  // namespace omnileap::fwrt
