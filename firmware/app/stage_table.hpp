// THE stage table of the firmware tick: name, rate, budget, optional. The
// scheduler runs the stages in this order; FirmwareApp binds each row to
// its function (firmware_app.cpp, same order, checked by a static_assert).
//
//   can_rx   drain all buses, decode motor replies + IMU into SensorData
//   estimate JumpController::estimateStage: input guard + state estimator.
//            False = the controller is SAFE: plan is skipped this tick.
//   plan     the jump program (next command once standing long enough) +
//            JumpController::planStage: time-scheduled phase transitions,
//            the min-jerk plan solved at PUSH entry
//   control  JumpController::controlStage: landing/stand WBC at 500 Hz
//            (every 2nd tick), VMC (push), joint PD (flight), damping (SAFE)
//   safety   SafetySupervisor: watchdogs, limits, safe state
//   can_tx   encode + send the 12 command frames
//   log      one CSV row into the lock-free ring for the logger thread (optional)
//   monitor  publish a status snapshot for the non-RT side, 10 Hz (optional)
#pragma once

#include "firmware/scheduler/stage.hpp"
#include "omnileap_config.hpp"

namespace omnileap::fw {

enum StageId : int {
  kStageCanRx = 0,
  kStageEstimate,
  kStagePlan,
  kStageControl,
  kStageSafety,
  kStageCanTx,
  kStageLog,
  kStageMonitor,
  kNumStages
};

inline constexpr const config::TimingParams& kT = config::kTiming;

inline constexpr StageDef kStageTable[kNumStages] = {
    {"can_rx", 1, 0, kT.can_rx_budget_ns, false},
    {"estimate", 1, 0, kT.estimate_budget_ns, false},
    {"plan", 1, 0, kT.plan_budget_ns, false},
    {"control", 1, 0, kT.control_budget_ns, false},
    {"safety", 1, 0, kT.safety_budget_ns, false},
    {"can_tx", 1, 0, kT.can_tx_budget_ns, false},
    {"log", 1, 0, kT.log_budget_ns, true},
    {"monitor", kT.monitor_rate_div, kT.monitor_rate_div - 1, kT.monitor_budget_ns, true},
};

inline constexpr uint32_t kTicksPerSecond = uint32_t(1000000000LL / kT.period_ns);
static_assert(1000000000LL % kT.period_ns == 0, "the tick must divide one second");
static_assert(ratesValid(kStageTable, kTicksPerSecond),
              "every rate_div must be >= 1, divide the tick rate, and phase < rate_div");
static_assert(worstTickBudget(kStageTable) <= kT.period_ns - kT.margin_ns,
              "the budgets of one tick exceed the period minus the margin (timing_params.hpp)");
static_assert(kT.max_consecutive_overruns >= 1, "K must be at least 1");

// The StageId enum names the rows: a row moved without its enum entry (or the
// reverse) would time one stage under another's name and budget.
constexpr bool sameName(const char* a, const char* b) {
  while (*a && *a == *b) ++a, ++b;
  return *a == *b;
}
static_assert(sameName(kStageTable[kStageCanRx].name, "can_rx") && sameName(kStageTable[kStageEstimate].name, "estimate") &&
                  sameName(kStageTable[kStagePlan].name, "plan") && sameName(kStageTable[kStageControl].name, "control") &&
                  sameName(kStageTable[kStageSafety].name, "safety") && sameName(kStageTable[kStageCanTx].name, "can_tx") &&
                  sameName(kStageTable[kStageLog].name, "log") && sameName(kStageTable[kStageMonitor].name, "monitor"),
              "kStageTable rows must be in StageId order");
// The controller's three stages and the safety/IO stages may never be
// skipped: an optional control stage would leave last tick's command going out.
static_assert(!kStageTable[kStageCanRx].optional && !kStageTable[kStageEstimate].optional &&
                  !kStageTable[kStagePlan].optional && !kStageTable[kStageControl].optional &&
                  !kStageTable[kStageSafety].optional && !kStageTable[kStageCanTx].optional,
              "can_rx, estimate, plan, control, safety and can_tx must be required stages");
// The controller's stages run every tick: the controller counts ticks itself
// (500 Hz WBC) and its phase schedule assumes one estimate per plan per control.
static_assert(kStageTable[kStageEstimate].rate_div == 1 && kStageTable[kStagePlan].rate_div == 1 &&
                  kStageTable[kStageControl].rate_div == 1,
              "estimate, plan and control run at the full tick rate");

// The table for a slower wall tick (AppConfig::wall_period_ns, omnileap-fw
// --tick-us: an emulator or VM that cannot keep the real 1 kHz). Each tick
// is still one period of robot time; only the wall time per tick grows, so
// every budget is scaled by wall_period / period and keeps the same share of
// the tick (the static_asserts above hold for the scaled table too). A wall
// period below the real one is taken as the real one.
inline int64_t wallPeriodNs(int64_t wall_period_ns) {
  return wall_period_ns > kT.period_ns ? wall_period_ns : kT.period_ns;
}
inline void scaledStageTable(int64_t wall_period_ns, StageDef (&out)[kNumStages]) {
  const int64_t w = wallPeriodNs(wall_period_ns);
  for (int i = 0; i < kNumStages; ++i) {
    out[i] = kStageTable[i];
    out[i].budget_ns = kStageTable[i].budget_ns * w / kT.period_ns;
  }
}

}  // namespace omnileap::fw
