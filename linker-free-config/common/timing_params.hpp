// Parameters of the timing module (firmware/scheduler, firmware/app): the
// 1 kHz tick, the per-stage budgets and the overrun policy, in namespace
// omnileap::config. Owned by the firmware runtime; see module_params.hpp.
//
// Budgets are worst-case allowances per stage run, not typical costs: the
// stage table (firmware/app/stage_table.hpp) static_asserts that the budgets
// of every stage that can run in one tick sum to at most period - margin, so
// a tick that keeps every stage inside its budget always finishes in time.
#pragma once

#include <cstdint>

#include "common/config_types.hpp"

namespace omnileap::config {

struct TimingParams {
  int64_t period_ns;            // the tick (1 kHz)
  int64_t margin_ns;            // kept free in every tick (model step, OS, logging thread wake-ups)
  // Per-stage budgets (ns). "control" is estimate + plan + VMC/WBC inside
  // JumpController::tick (the 500 Hz landing WBC runs inside it every 2nd tick).
  int64_t can_rx_budget_ns;
  int64_t control_budget_ns;
  int64_t safety_budget_ns;
  int64_t can_tx_budget_ns;
  int64_t log_budget_ns;
  int64_t monitor_budget_ns;
  uint32_t monitor_rate_div;    // monitor stage runs every N-th tick
  // A required stage that overruns this many ticks in a row puts the robot in
  // the safe state (callback fires exactly on the K-th consecutive overrun).
  uint32_t max_consecutive_overruns;
  int rt_priority;              // SCHED_FIFO priority of the control thread
  int control_cpu;              // core the control loop is pinned to
  int nonrt_cpu;                // core of the logger / everything else
  int64_t stack_prefault_bytes; // stack touched at start-up so no page fault hits the loop
};

// Measured on the shared 2-core development machine (Xeon, loaded): control
// median ~10-20 us with the WBC QP, max well under 200 us; CAN encode/decode
// of 12 motors + IMU ~1-3 us. Budgets leave ~5x headroom over the medians and
// the period keeps 50 % free.
inline constexpr TimingParams kTiming{
    1000000,  // period 1 ms
    500000,   // margin: half the tick
    50000,    // can_rx
    350000,   // control
    20000,    // safety
    50000,    // can_tx
    20000,    // log
    10000,    // monitor
    100,      // monitor at 10 Hz
    3,        // K
    80,       // SCHED_FIFO priority: above threaded IRQs (50), below watchdog/migration (99)
    1,        // control on core 1
    0,        // logging on core 0
    256 * 1024,
};

}  // namespace omnileap::config
