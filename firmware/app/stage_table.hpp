// THE stage table of the firmware tick: name, rate, budget, optional. The
// scheduler runs the stages in this order; FirmwareApp binds each row to
// its function (firmware_app.cpp, same order, checked by a static_assert).
//
//   can_rx   drain all buses, decode motor replies + IMU into SensorData
//   control  JumpController::tick = estimate + plan + VMC (push) / landing
//            WBC at 500 Hz inside (every 2nd tick) / joint PD (flight). The
//            controller's own estimate/plan split is not exposed, so they
//            are timed together here (see firmware/README.md).
//   safety   SafetySupervisor: watchdogs, limits, safe state
//   can_tx   encode + send the 12 command frames
//   log      one CSV row into the lock-free ring for the logger thread (optional)
//   monitor  publish a status snapshot for the non-RT side, 10 Hz (optional)
#pragma once

#include "firmware/scheduler/stage.hpp"
#include "omnileap_config.hpp"

namespace omnileap::fw {

enum StageId : int { kStageCanRx = 0, kStageControl, kStageSafety, kStageCanTx, kStageLog, kStageMonitor, kNumStages };

inline constexpr const config::TimingParams& kT = config::kTiming;

inline constexpr StageDef kStageTable[kNumStages] = {
    {"can_rx", 1, 0, kT.can_rx_budget_ns, false},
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

}  // namespace omnileap::fw
