// The soak: the firmware (FirmwareApp, every stage, the robot binary's
// libraries) against the built-in model on five in-process buses, in
// lockstep (one model millisecond after every firmware tick, on a clock that
// advances 1 ms per tick, so a run is as fast as the host and repeatable per
// seed), jumping a random program without end. Every few seconds a random
// fault of the emulators' fault API is injected for a random time; when it
// ends and the supervisor holds the safe state, the operator's command
// (FirmwareApp::restart: the whole start-up sequence again) brings it back;
// a start-up that refuses (a joint outside its range, the trunk not upright)
// is retried after the model was stood up, and counted by its reason.
//
// Checked on every frame and tick: each command frame on the wire decodes
// inside the limits (CheckedBus). At the end: the counters of RobotIo, of the
// buses and of the emulator account for every frame, the faults and the
// safe-state entries for each other. Everything the loop touches is built
// before the run starts, so the run itself allocates nothing.
#pragma once

#include <cstdint>
#include <random>

#include "firmware/app/firmware_app.hpp"
#include "drivers/can/inproc_bus.hpp"
#include "hil/emulator/actuator_emulator.hpp"
#include "hil/sim/robot_simulator.hpp"
#include "platform/clock.hpp"
#include "checked_bus.hpp"

namespace omnileap::soak {

enum class FaultKind : int {
  kDropMotor = 0,  // one motor's replies dropped
  kDropBus,        // every reply of one leg bus dropped
  kCorrupt,        // replies on one bus sent with DLC 3
  kImuStopped,
  kImuNaN,
  kImuSaturated,
  kBusOff,         // one bus bus-off, restarted at the end
  kForgedReply,    // a reply at q = p_max (+12.5 rad) for one motor, every tick
  kFlood,          // 400 foreign frames per tick on one bus
  kCount
};
inline constexpr int kFaultKinds = int(FaultKind::kCount);
const char* faultKindName(FaultKind k);

struct SoakOptions {
  double sim_seconds = 3600.0;
  uint64_t seed = 1;
  double gap_min_s = 2.0, gap_max_s = 6.0;       // healthy running between faults
  double fault_min_s = 0.02, fault_max_s = 0.5;  // how long a fault lasts
  double settle_s = 0.5;                         // damped, before the recovery command
  double warmup_s = 60.0;                        // resident memory is compared from here (at most a sixth of the run)
};

struct KindFigures {
  uint64_t injected = 0;
  uint64_t safe = 0;       // the supervisor entered the safe state during the fault
  uint64_t tolerated = 0;  // it did not (a fault shorter than the watchdogs)
  int64_t max_reaction_ticks = -1;  // first tick that could see the fault -> safe state
};

struct SoakFigures {
  uint64_t ticks = 0;
  uint64_t jumps_issued = 0, jumps_landed = 0;
  uint64_t faults = 0;
  KindFigures kind[kFaultKinds];
  uint64_t safe_entries = 0;      // safe-state entries seen (any cause)
  uint64_t unprovoked_safe = 0;   // of those, with no fault injected (a failed jump)
  uint64_t recoveries = 0;        // recovery commands (FirmwareApp::restart)
  uint64_t model_resets = 0;      // the model had fallen over and was stood up again
  uint64_t busoff_discarded = 0;
  long long rss_warm = -1;        // resident bytes after the warm-up (every code path run once)  // frames the model read and dropped while its bus was bus-off
  uint64_t failed_startups = 0;   // start-up sequences that refused (any reason)
  uint64_t refused_posture = 0;   // of those: an initial joint angle outside the range
  uint64_t refused_tilt = 0;      // the trunk not upright (on its side or back)
  uint64_t refused_other = 0;     // anything else (not settled, no reply, no IMU)
  uint64_t command_frames = 0, special_frames = 0, out_of_limit = 0, foreign_frames = 0;
  uint64_t frames_sent = 0, frames_at_model = 0;  // accepted by the links / read or queued at the model
  bool counters_ok = true;
  char counters_error[160] = "";
};

// Resident set size of this process in bytes (open/read: no allocation); -1 if unknown.
long long residentBytes();

class SoakRun {
 public:
  explicit SoakRun(const SoakOptions& o);
  SoakRun(const SoakRun&) = delete;
  SoakRun& operator=(const SoakRun&) = delete;

  // Runs o.sim_seconds of firmware ticks; the figures are final afterwards.
  void run();
  const SoakFigures& figures() const { return fig_; }

 private:
  enum class Stage { kStarting, kHealthy, kFaulted, kSettling };
  struct StepClock final : platform::Clock {
    int64_t t = 0;
    int64_t now_ns() override { return t; }
  };

  static void afterTick(void* self);
  void onTick();
  void startFault(int64_t tick);
  void applyFault();
  void endFault();
  void recover();
  int64_t ticksIn(double lo_s, double hi_s);
  bool tippedOver() const;
  void finish();
  void checkCounters();

  SoakOptions o_;
  std::mt19937_64 rng_;
  // Firmware -> checked_[b] -> link_[b] -> model_[b] -> emulator.
  can::InProcLink link_[fw::kIoBuses];
  actuator::ActuatorBusMap map_;
  CheckedBus checked_[fw::kIoBuses];
  CheckedBus model_[hil::kEmuBuses];
  can::CanBus* fw_buses_[fw::kIoBuses];
  can::CanBus* model_buses_[hil::kEmuBuses];
  hil::RobotSimulator sim_;
  hil::ActuatorEmulator emu_;
  StepClock clock_;
  fw::AppConfig cfg_;
  fw::FirmwareApp* app_ = nullptr;
  alignas(fw::FirmwareApp) unsigned char app_storage_[sizeof(fw::FirmwareApp)];

  Stage stage_ = Stage::kStarting;
  int64_t warm_tick_ = 0;
  int64_t next_fault_tick_ = 0, fault_end_tick_ = 0, fault_seen_tick_ = 0, settle_until_ = 0;
  FaultKind fault_ = FaultKind::kDropMotor;
  int fault_bus_ = 0, fault_joint_ = 0;
  bool fault_safe_ = false;
  uint64_t busoff_read0_ = 0;      // model_[fault_bus_].received() when the bus went bus-off
  uint64_t landed_before_ = 0;     // jumps landed by the controller before its last reset
  SoakFigures fig_;
};

}  // namespace omnileap::soak
