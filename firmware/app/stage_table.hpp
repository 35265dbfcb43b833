// THE stage table of the firmware tick, one row per stage, as ArduPilot's
// task table: {name, function, rate divisor, phase, budget, overrun policy}.
// The scheduler runs the stages in this order. The budget of a row is its
// named constant of config::kTiming; the function is AppStages' member of
// the same name (firmware_app.cpp), so moving a row moves all of it.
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
//   log      one CSV row into the lock-free ring for the logger thread (skippable)
//   monitor  publish a status snapshot for the non-RT side, 10 Hz (skippable)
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

// The stage functions of FirmwareApp (a friend; defined in firmware_app.cpp).
// ctx is the FirmwareApp.
struct AppStages {
  static void canRx(void* app);
  static void estimate(void* app);
  static void plan(void* app);
  static void control(void* app);
  static void safety(void* app);
  static void canTx(void* app);
  static void log(void* app);
  static void monitor(void* app);
};

inline constexpr OverrunPolicy kRequired = OverrunPolicy::kRequired;
inline constexpr OverrunPolicy kSkippable = OverrunPolicy::kSkippable;

inline constexpr StageDef kStageTable[kNumStages] = {
    // name       function              rate_div             phase                    budget                 policy
    {"can_rx",   &AppStages::canRx,    1,                   0,                       kT.can_rx_budget_ns,   kRequired},
    {"estimate", &AppStages::estimate, 1,                   0,                       kT.estimate_budget_ns, kRequired},
    {"plan",     &AppStages::plan,     1,                   0,                       kT.plan_budget_ns,     kRequired},
    {"control",  &AppStages::control,  1,                   0,                       kT.control_budget_ns,  kRequired},
    {"safety",   &AppStages::safety,   1,                   0,                       kT.safety_budget_ns,   kRequired},
    {"can_tx",   &AppStages::canTx,    1,                   0,                       kT.can_tx_budget_ns,   kRequired},
    {"log",      &AppStages::log,      1,                   0,                       kT.log_budget_ns,      kSkippable},
    {"monitor",  &AppStages::monitor,  kT.monitor_rate_div, kT.monitor_rate_div - 1, kT.monitor_budget_ns,  kSkippable},
};

inline constexpr uint32_t kTicksPerSecond = uint32_t(1000000000LL / kT.period_ns);
static_assert(1000000000LL % kT.period_ns == 0, "the tick must divide one second");
static_assert(ratesValid(kStageTable, kTicksPerSecond),
              "every rate_div must be >= 1, divide the tick rate, and phase < rate_div");
static_assert(worstTickBudget(kStageTable) <= kT.period_ns - kT.margin_ns,
              "the budgets of one tick exceed the period minus the margin (timing_params.hpp)");
static_assert(kT.max_consecutive_overruns >= 1, "K must be at least 1");

// The StageId enum names the rows: a row moved without its enum entry (or
// the reverse) would time one stage under another's name and budget. Each
// id must find its own name and function (and the function no other row).
constexpr bool sameName(const char* a, const char* b) {
  while (*a && *a == *b) ++a, ++b;
  return *a == *b;
}
struct StageRowKey {
  StageId id;
  const char* name;
  StageFn fn;
};
inline constexpr StageRowKey kStageKeys[kNumStages] = {
    {kStageCanRx, "can_rx", &AppStages::canRx},       {kStageEstimate, "estimate", &AppStages::estimate},
    {kStagePlan, "plan", &AppStages::plan},           {kStageControl, "control", &AppStages::control},
    {kStageSafety, "safety", &AppStages::safety},     {kStageCanTx, "can_tx", &AppStages::canTx},
    {kStageLog, "log", &AppStages::log},              {kStageMonitor, "monitor", &AppStages::monitor},
};
template <int N>
constexpr bool rowsMatchIds(const StageDef (&t)[N], const StageRowKey (&keys)[N]) {
  for (int k = 0; k < N; ++k) {
    const StageDef& row = t[keys[k].id];
    if (!sameName(row.name, keys[k].name) || row.fn != keys[k].fn) return false;
    for (int i = 0; i < N; ++i)
      if (i != keys[k].id && t[i].fn == keys[k].fn) return false;
  }
  return true;
}
static_assert(rowsMatchIds(kStageTable, kStageKeys), "kStageTable rows must be in StageId order, each with its own function");
// Each row carries its own stage's budget (a row given another's constant
// would pass the sum check above and still time the stage wrongly).
static_assert(kStageTable[kStageCanRx].budget_ns == kT.can_rx_budget_ns &&
                  kStageTable[kStageEstimate].budget_ns == kT.estimate_budget_ns &&
                  kStageTable[kStagePlan].budget_ns == kT.plan_budget_ns &&
                  kStageTable[kStageControl].budget_ns == kT.control_budget_ns &&
                  kStageTable[kStageSafety].budget_ns == kT.safety_budget_ns &&
                  kStageTable[kStageCanTx].budget_ns == kT.can_tx_budget_ns &&
                  kStageTable[kStageLog].budget_ns == kT.log_budget_ns &&
                  kStageTable[kStageMonitor].budget_ns == kT.monitor_budget_ns,
              "each stage's budget is its own kTiming constant");
// The controller's three stages and the safety/IO stages may never be
// skipped: a skippable control stage would leave last tick's command going out.
static_assert(kStageTable[kStageCanRx].policy == kRequired && kStageTable[kStageEstimate].policy == kRequired &&
                  kStageTable[kStagePlan].policy == kRequired && kStageTable[kStageControl].policy == kRequired &&
                  kStageTable[kStageSafety].policy == kRequired && kStageTable[kStageCanTx].policy == kRequired,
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
