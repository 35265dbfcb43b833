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

#include "linker-free-config/params/config_types.hpp"

namespace omnileap::config {

struct TimingParams {
  int64_t period_ns;            // the tick (1 kHz)
  int64_t margin_ns;            // kept free in every tick (model step, OS, logging thread wake-ups)
  // Per-stage budgets (ns), one per JumpController stage: "estimate" = input
  // guard + StateEstimator (control/estimator/state_estimator.hpp), "plan" =
  // the jump program + phase schedule + the min-jerk solve at PUSH entry,
  // "control" = WBC (500 Hz, every 2nd tick) / VMC / flight PD / damping.
  int64_t can_rx_budget_ns;
  int64_t estimate_budget_ns;
  int64_t plan_budget_ns;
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

// Budgets are allowances for the code's own worst case, with room, not the
// VM's preemption spikes. Measured (omnileap-fw-sim --timing 1000000 --stress,
// SCHED_FIFO 80, pinned, other core loaded, shared VM at load ~11): median /
// p99.9 can_rx 0.39 / 4.9 us, estimate 0.34 / 4.1 us (input guard +
// StateEstimator; the Kalman filter is not in the loop), plan 0.04 / 1.4 us
// (the min-jerk solve at PUSH entry is in its tail), control 1.2 / 31 us
// (5.9 us median on the 500 Hz WBC ticks), safety 0.14 / 0.8 us, can_tx
// 0.47 / 5.1 us, log 0.04 / 0.2 us. Every stage's max on that
// machine (136-611 us) comes from the VM (the same spikes hit a fixed
// 0.5 us probe; firmware/README.md), so the budgets were not raised to
// cover them. They sum to 700 us per tick, 300 us kept free for the model,
// the OS and the logger's wake-ups.
constexpr TimingParams makeTiming() {
  TimingParams p{};
  p.period_ns = 1000000;  // 1 ms
  p.margin_ns = 300000;
  p.can_rx_budget_ns = 100000;
  p.estimate_budget_ns = 100000;
  p.plan_budget_ns = 100000;
  p.control_budget_ns = 200000;
  p.safety_budget_ns = 50000;
  p.can_tx_budget_ns = 100000;
  p.log_budget_ns = 30000;
  p.monitor_budget_ns = 20000;
  p.monitor_rate_div = 100;  // 10 Hz
  p.max_consecutive_overruns = 3;
  p.rt_priority = 80;  // SCHED_FIFO: above threaded IRQs (50), below watchdog/migration (99)
  p.control_cpu = 1;
  p.nonrt_cpu = 0;
  p.stack_prefault_bytes = 256 * 1024;
  return p;
}
inline constexpr TimingParams kTiming = makeTiming();

}  // namespace omnileap::config
