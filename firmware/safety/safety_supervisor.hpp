// The firmware's safety supervisor: watchdogs over the links and the
// controller, and the gate every command passes on its way to the motors.
//
// Per tick (after RobotIo::receive, before RobotIo::send):
//   const ActuatorCommand& out = sup.step(io.health(), controller_is_safe, controller_cmd);
//   io.send(out);
// step() = update() (fault detection, latches SAFE) + filter() (damped
// command in SAFE, else the controller's command clamped into the limits
// with NaN joints replaced by the damped joint command).
//
// Faults (any one latches SAFE; all bits present are recorded):
//   motor timeout  tick - last_reply_tick(j) > motor_reply_timeout_ticks
//                  (ages count from arm() for a motor that never replied)
//   IMU stale      tick - last_imu_tick > imu_timeout_ticks
//   IMU implausible  sample non-finite, | |q| - 1 | > max, |gyro| > max, or
//                  |accel| > max on imu.accel_over_samples consecutive
//                  samples (the accelerometer's saturation; one impact
//                  sample is not a fault)
//   bus-off        health.bus_off[b] on a bus in use
//   adapter lost   health.bus_lost[b] on a bus in use (device vanished / hung up)
//   controller SAFE  the flag passed in (or forceSafe: an operator stop)
//   bad command    a non-finite field in the controller's command
//   stage overrun  forceSafe(tick, kFaultOverrun): the scheduler's K-overrun policy
// The first cause is kept: the bits of the tick that entered SAFE (with
// the joint or bus they concern) stay until clearSafe(); later faults only
// add to safeCauses(). faultName() names the most specific bit of a set
// (adapter lost before the motor timeouts it causes).
// Detection latency: a fault seen in tick k makes the command of tick k
// damped; a watchdog therefore fires at the latest threshold + 1 ticks
// after the last good frame was received, the others in the same tick.
// SAFE is left only by clearSafe(), which refuses while any fault is
// present. Before arm() the watchdogs are off (start-up owns the links),
// the limits are always on. No heap, no clock.
#pragma once

#include <cstdint>

#include "firmware/io/io_health.hpp"
#include "firmware/safety/command_limiter.hpp"

namespace omnileap::fw {

enum FaultBits : uint32_t {
  kFaultNone = 0,
  kFaultMotorTimeout = 1u << 0,
  kFaultImuStale = 1u << 1,
  kFaultImuImplausible = 1u << 2,
  kFaultBusOff = 1u << 3,
  kFaultControllerSafe = 1u << 4,
  kFaultBadCommand = 1u << 5,
  kFaultAdapterLost = 1u << 6,
  kFaultOverrun = 1u << 7,
};
// Name of the most specific set bit ("none" for 0): adapter lost, bus-off,
// stage overrun, motor reply timeout, IMU stale, IMU implausible,
// non-finite command, controller SAFE.
const char* faultName(uint32_t bits);

class SafetySupervisor {
 public:
  explicit SafetySupervisor(const config::SafetyParams& p = config::kSafety,
                            const config::JointLimits& lim = config::kRobot.limits);

  // Turns the watchdogs on from `tick` (the hand-over from start-up).
  void arm(int64_t tick);
  bool armed() const { return armed_; }

  // Faults present now (does not latch; the accelerometer's run counts the
  // current sample once, as update() will).
  uint32_t faults(const IoHealth& h, bool controller_safe) const;
  // Evaluates the faults and latches SAFE; returns the faults of this tick.
  // cmd may be null (no controller command this tick).
  uint32_t update(const IoHealth& h, bool controller_safe, const ActuatorCommand* cmd = nullptr);
  // The command to send: damped in SAFE, else `in` limited.
  const ActuatorCommand& filter(const ActuatorCommand& in);
  const ActuatorCommand& step(const IoHealth& h, bool controller_safe, const ActuatorCommand& in) {
    update(h, controller_safe, &in);
    return filter(in);
  }

  // Leaves SAFE if no fault is present now; false (still SAFE) otherwise.
  bool clearSafe(const IoHealth& h, bool controller_safe);
  // Enter SAFE on request: an operator stop (kFaultControllerSafe) or the
  // scheduler's overrun policy (kFaultOverrun).
  void forceSafe(int64_t tick, uint32_t cause = kFaultControllerSafe) { latch(cause, tick, -1); }

  bool safe() const { return safe_; }
  uint32_t safeCauses() const { return causes_; }       // every fault bit seen since entering SAFE
  uint32_t firstCause() const { return first_cause_; }  // the bits of the tick that entered SAFE
  int64_t safeSinceTick() const { return safe_tick_; }
  int faultJoint() const { return fault_joint_; }       // first timed-out motor, -1 if none
  int faultBus() const { return fault_bus_; }           // first bus-off or lost bus, -1 if none
  const LimitReport& lastLimitReport() const { return limit_; }
  const config::SafetyParams& params() const { return p_; }

 private:
  void latch(uint32_t bits, int64_t tick, int joint);
  uint32_t faultsAndWhere(const IoHealth& h, bool controller_safe, int& joint, int& bus) const;
  // Consecutive IMU samples with |accel| > max, the current one included.
  int accelOverRun(const IoHealth& h) const;

  config::SafetyParams p_;
  CommandBounds bounds_;  // safetyBounds(p_, the joint limits), computed once
  bool armed_ = false;
  int64_t arm_tick_ = 0;
  bool safe_ = false;
  uint32_t causes_ = 0;
  uint32_t first_cause_ = 0;
  int64_t safe_tick_ = -1;
  int fault_joint_ = -1;
  int fault_bus_ = -1;
  int64_t accel_sample_tick_ = -1;  // last IMU sample counted in accel_over_run_
  int accel_over_run_ = 0;
  LimitReport limit_;
  ActuatorCommand out_;
};

}  // namespace omnileap::fw
