// Fault drills from the command line: the text form of the faults the
// emulated robot (ActuatorEmulator) can inject, a strict parser for it, and
// the injector that applies parsed faults at their model tick. Used by
// omnileap-robot-emu and omnileap-fw-sim (--fault SPEC), and by tests.
//
// SPEC = KIND[:ITEM[,ITEM...]], ITEM = key=value (imu: one bare mode first):
//   drop:motor=J | drop:bus=B      replies of joint J (0..11) / of every motor on bus B dropped
//   corrupt:bus=B[,rate=R]         replies on bus B go out unparseable (DLC 3), each with
//                                  probability R in (0, 1] (default 1)
//   imu:stop | imu:nan | imu:saturate
//                                  the IMU stops / sends a zero-norm quaternion / full scale
//   busoff:bus=B                   bus B goes bus-off (error frame; nothing passes)
//   delay:motor=J,ms=D             replies of joint J held D ms (1..16) before they go out
//   flood:bus=B,fpt=N | fps=N      N unknown frames (ID 0x7EF) per tick / per second on bus B
//   forge:motor=J,q=RAD            joint J reports position RAD (|RAD| <= 100)
// Every kind also takes at=TIME (start, default 0 = the first model tick)
// and for=TIME (then the fault is cleared; default: until the end). TIME =
// a number with unit s or ms ("2.5s", "300ms"); one model tick = 1 ms.
// Buses: 0..3 the motor buses, 4 the IMU bus. Parsing is strict: an unknown
// kind or key, a missing or repeated key, a value out of range or with
// trailing characters is an error naming it. No heap, no exceptions.
#pragma once

#include <cstddef>
#include <cstdint>

#include "hil/emulator/actuator_emulator.hpp"

namespace omnileap::hil {

// The SPEC grammar above as --help text (both tools print it).
extern const char* const kFaultSpecUsage;

enum class FaultKind : uint8_t { kDrop, kCorrupt, kImu, kBusOff, kDelay, kFlood, kForge };
const char* faultKindName(FaultKind k);

inline constexpr int kMaxReplyDelayTicks = ActuatorEmulator::kMaxReplyDelayTicks;

struct FaultSpec {
  FaultKind kind = FaultKind::kDrop;
  int motor = -1;             // joint 0..11 (drop, delay, forge)
  int bus = -1;               // 0..4 (drop, corrupt, busoff, flood)
  ImuFault imu = ImuFault::kNone;
  int64_t at_tick = 0;        // model tick the fault starts
  int64_t for_ticks = -1;     // ticks it lasts; -1: until the end
  double rate = 1.0;          // corrupt: probability per reply
  int delay_ticks = 0;        // delay
  double frames_per_tick = 0; // flood (fps / 1000 for fps=)
  double q = 0.0;             // forge, rad
};

// Parses one SPEC. False + err ("--fault 'drop:motr=4': unknown key 'motr'
// (drop takes motor, bus, at, for)") on any error.
bool parseFaultSpec(const char* text, FaultSpec& out, char* err, size_t err_cap);

// A canonical text of `f` ("drop:motor=4,at=2500ms"), for summaries.
void formatFaultSpec(const FaultSpec& f, char* out, size_t cap);

// Applies up to kMax faults to an emulator. Call beforeTick() before every
// model tick (ActuatorEmulator::tick or step): it starts and clears each
// fault at its tick (emu.ticks()) and does the per-tick work (corruption
// draws, flood frames). Deterministic: one fixed-seed generator.
class FaultInjector {
 public:
  static constexpr int kMax = 8;
  bool add(const FaultSpec& f);
  int size() const { return n_; }
  const FaultSpec& spec(int i) const { return f_[i]; }
  // Tick (from the origin) the fault started (-1: not yet).
  int64_t startedTick(int i) const { return started_[i]; }
  void beforeTick(ActuatorEmulator& emu);
  // Fault times count from this model tick (default 0): a caller that holds
  // the model before the firmware starts sets it at power-up.
  void setOrigin(int64_t model_tick) { origin_ = model_tick; }
  uint64_t floodFrames() const { return flood_frames_; }

 private:
  void apply(ActuatorEmulator& emu, const FaultSpec& f, bool on);
  double uniform();

  FaultSpec f_[kMax];
  int64_t started_[kMax] = {-1, -1, -1, -1, -1, -1, -1, -1};
  bool cleared_[kMax] = {};
  double flood_acc_[kMax] = {};
  int n_ = 0;
  int64_t origin_ = 0;
  uint64_t rng_ = 0x9E3779B97F4A7C15ull;
  uint64_t flood_frames_ = 0;
};

}  // namespace omnileap::hil
