// The built-in model on CAN: 12 emulated Mini Cheetah motor controllers
// (Ben Katz motorcontrol firmware) on the 4 actuator buses of
// config::kCanMap, plus an IMU publishing on config::kImuCan.bus, around a
// hil::RobotSimulator. The firmware talks to it through ordinary CanBus
// objects (normally the far ends of InProcLinks), exactly as to the robot.
//
// Board behaviour reproduced (facts §2, motorcontrol can.c / fsm.c):
//  - A board powers up in REST (menu) mode: it answers every frame with its
//    ID but applies no torque (its current loop is off), so the emulated
//    joint gets an all-zero command. 0xFF x7 + 0xFC enters motor mode,
//    ...0xFD exits it, ...0xFE makes the present position the new zero.
//  - In motor mode a command frame sets (p, v, kp, kd, t_ff), which the
//    motor applies until the next one. A board that receives no frame for
//    can_timeout_ticks zeroes its command (kp = kd = t_ff = 0), stays in
//    motor mode and resumes on the next command.
//  - Every received frame with the motor's ID gets exactly one 6-byte reply
//    (ID = master, data: id, p 16 bit, v 12, torque 12), also in REST mode.
//
// One tick(dt): drains every bus, handles each frame in arrival order,
// steps the model dt (1 ms) under the latest commands, then sends the
// replies (with the state at the END of the step, so the firmware's next
// tick reads the effect of the command it just sent) and one IMU sample
// (three frames). No heap, no exceptions, no clock.
//
// Lockstep (an emulator in its own process that cannot keep the real
// 1 kHz, e.g. inside a TCG VM): instead of tick() on a timer, the caller
// repeats receiveCommandSet() as frames arrive and calls step() when it
// returns true: one model tick per command set (one command frame for every
// motor, which the firmware sends every tick from its first start-up tick
// on), so the model advances exactly as with the in-process tick() after
// every firmware tick, however slow the emulator is.
#pragma once

#include <cstdint>

#include "drivers/actuator/actuator_bus_map.hpp"
#include "drivers/can/can_bus.hpp"
#include "drivers/imu/imu_frames.hpp"
#include "hil/sim/robot_simulator.hpp"
#include "omnileap_config.hpp"

namespace omnileap::hil {

// 4 motor buses + (when kImuCan.bus == kNumCanBuses) a separate IMU bus.
inline constexpr int kEmuBuses = config::kNumCanBuses + 1;

enum class ImuFault : uint8_t {
  kNone = 0,
  kStopped,    // publishes nothing
  kNaN,        // the sensor's sample is NaN: the wire carries a zero-norm quaternion (no NaN code exists)
  kSaturated,  // gyro and accel at full scale on every axis (implausible but well-formed)
};

struct EmulatorConfig {
  int can_timeout_ticks = 25;   // CAN_TIMEOUT 1000 loops at 40 kHz = 25 ms
  bool reply_with_vbus = false; // 7-byte replies of the newer STM32 firmware
  double vbus = 24.0;           // V, reported in 7-byte replies
};

struct MotorCounters {
  uint32_t commands = 0;      // command frames received
  uint32_t specials = 0;      // special frames received
  uint32_t replies = 0;       // replies sent
  uint32_t enters = 0;        // times the motor entered motor mode
  uint32_t timeouts = 0;      // times its CAN timeout zeroed the command
};

class ActuatorEmulator {
 public:
  static constexpr int kMaxReplyDelayTicks = 16;

  // buses[b]: the model side of bus b (b < 4 motor buses, index
  // kImuCan.bus for the IMU); unused entries may be null. The simulator is
  // owned by the caller and may be reset between runs.
  ActuatorEmulator(RobotSimulator& sim, can::CanBus* const (&buses)[kEmuBuses],
                   const EmulatorConfig& cfg = EmulatorConfig{});

  // Consume all pending frames, step the model dt, send replies and IMU.
  // Same as draining every bus and then step(dt).
  void tick(double dt = 1e-3);

  // Lockstep, part 1: reads frames until every motor (on a bus that is
  // present and not bus-off) has one command frame since the last step().
  // A bus is read no further once all its motors have theirs, so frames of
  // the sender's next tick stay queued (in order) for the next set; special
  // frames (enter motor mode, ...) on the way are handled as in tick().
  // True when the set is complete: call step() next. Never blocks.
  bool receiveCommandSet();
  // Lockstep, part 2 (and the second half of tick()): CAN timeouts, the
  // model step dt under the latest commands, replies, IMU; a new set begins.
  void step(double dt = 1e-3);
  // Motors with their command of the current set.
  int commandsInSet() const;
  // Bit b set: motor bus b still misses a command of the current set (what
  // a lockstep caller waits on).
  uint32_t incompleteBuses() const;

  // State of one motor (joint index).
  bool motorMode(int joint) const { return motor_[joint].motor_mode; }
  const MotorCounters& counters(int joint) const { return motor_[joint].counters; }
  // Joint-space command the model applied in the last tick.
  const ActuatorCommand& appliedCommand() const { return applied_; }
  // Ticks done; frames that named no motor, malformed command frames.
  int64_t ticks() const { return ticks_; }
  uint32_t unknownFrames() const { return unknown_frames_; }
  uint32_t malformedFrames() const { return malformed_frames_; }
  // Tick (this emulator's count, before the increment) in which each
  // enter-motor-mode frame was received, per joint; -1 before the first.
  int64_t enterTick(int joint) const { return motor_[joint].enter_tick; }

  // Fault injection.
  void setDropReplies(int joint, bool drop) { motor_[joint].drop_replies = drop; }
  // Replies of `joint` go out `ticks` model ticks late (0..kMaxReplyDelayTicks,
  // clamped); the replies held when the delay shrinks are sent at once.
  void setReplyDelay(int joint, int ticks);
  // Replies of `joint` report position q (joint space, rad) instead of the model's.
  void setForgedPosition(int joint, bool on, double q = 0.0) {
    motor_[joint].forge = on;
    motor_[joint].forge_q = q;
  }
  // The next n replies on `bus` go out with DLC 3 (unparseable).
  void corruptNextReplies(int bus, int n) { corrupt_[bus] = n; }
  void setImuFault(ImuFault f) { imu_fault_ = f; }
  // Bus-off on `bus`: an error frame (CAN_ERR_BUSOFF) goes to the firmware
  // and the bus carries nothing either way until clearBusOff(), which sends
  // a CAN_ERR_RESTARTED error frame.
  void setBusOff(int bus);
  void clearBusOff(int bus);
  // Called for every command frame that decodes (any mode), with the
  // command in joint space: what the firmware asked of joint `joint`
  // (fault drills count damped and out-of-limit commands with it).
  using CommandObserver = void (*)(void* ctx, int joint, const JointCommand& joint_cmd);
  void setCommandObserver(CommandObserver fn, void* ctx) {
    observer_ = fn;
    observer_ctx_ = ctx;
  }
  // Put a raw frame on `bus` towards the firmware (malformed-input tests).
  can::Status injectFrame(int bus, const can::CanFrame& f);

  RobotSimulator& sim() { return sim_; }
  const actuator::ActuatorBusMap& busMap() const { return map_; }

 private:
  struct Motor {
    bool motor_mode = false;
    JointCommand cmd;   // motor space, as received
    int idle_ticks = 0;           // ticks without any frame
    double zero = 0.0;            // motor-space reading at the last 0xFE
    int pending_replies = 0;      // frames received this tick
    bool drop_replies = false;
    int64_t enter_tick = -1;
    bool in_set = false;          // has its command frame of the current lockstep set
    bool forge = false;
    double forge_q = 0.0;
    int delay = 0;                // ticks its replies are held
    // Replies held for the delay: frame and count per tick, ring by tick.
    can::CanFrame held[kMaxReplyDelayTicks + 1];
    int held_n[kMaxReplyDelayTicks + 1] = {};
    MotorCounters counters;
  };

  void handleFrame(int bus, const can::CanFrame& f);
  bool required(int joint) const;  // counts for a complete command set
  void sendReplies(const SensorData& s);
  void sendReply(Motor& m, int bus, const can::CanFrame& f, int n);
  void sendImu(const SensorData& s);

  RobotSimulator& sim_;
  can::CanBus* bus_[kEmuBuses];
  EmulatorConfig cfg_;
  actuator::ActuatorBusMap map_;
  Motor motor_[kNumJoints];
  ActuatorCommand applied_;
  int corrupt_[kEmuBuses] = {0, 0, 0, 0, 0};
  bool bus_off_[kEmuBuses] = {false, false, false, false, false};
  ImuFault imu_fault_ = ImuFault::kNone;
  uint32_t imu_seq_ = 0;
  int64_t ticks_ = 0;
  uint32_t unknown_frames_ = 0;
  uint32_t malformed_frames_ = 0;
  CommandObserver observer_ = nullptr;
  void* observer_ctx_ = nullptr;
};

}  // namespace omnileap::hil
