// Start-up of the Mini Cheetah actuators, as a state machine with one
// tick() per firmware tick (no threads, no clock: the tick is in IoHealth).
//
//   kEnterMotorMode  per bus, the motors in the order of config::kCanMap
//                    get their 0xFC frame one at a time, enter_spacing_ticks
//                    apart (buses in parallel: at most one motor per bus per
//                    spacing interval, against the kicks users report when
//                    two motors of one bus start together). Each motor must
//                    reply within reply_timeout_ticks of its frame.
//   kHold            zero torque (kp = kd = tau = 0) for hold_ticks while
//                    the joint angles are read; the last reading is the
//                    initial posture (must lie inside the joint limits,
//                    widened by 0.05 rad), an IMU sample no older
//                    than lost_timeout_ticks must have arrived, and the
//                    trunk must be upright (tilt within the
//                    controller's max_tilt).
//   kStandUp         joint PD (standup_kp, standup_kd) towards two minimum-
//                    jerk interpolations over standup_ticks in all: the
//                    initial posture -> the folded posture fold_joint
//                    (fold_ticks), then the fold -> config::kStandJoint.
//   kSettle          PD at the standing posture for settle_ticks, then
//                    every joint must be within done_max_error of it and
//                    slower than done_max_speed, and the trunk upright.
//   kDone            keeps sending the standing PD; hand over to the
//                    controller (controller.reset(), supervisor.arm()).
//   kFault           damped command; faultText() names the motor/joint.
// From kEnterMotorMode on, every tick sends a command to all 12 motors
// (zero torque until kStandUp), so every motor answers every tick; a motor
// that has answered once and then stays silent for longer than
// lost_timeout_ticks is a fault.
//
// Caller, per tick (after io.receive(tick, t)):
//   const StartupOutput& o = seq.tick(io.health(), io.sensors());
//   for (int i = 0; i < o.n_enter; ++i) io.sendSpecial(o.enter_joint[i], kEnterMotorMode);
//   if (o.send_command) io.send(supervisor.filter(o.command));
#pragma once

#include <cstdint>

#include "linker-free-config/params/safety_params.hpp"
#include "firmware/io/io_health.hpp"
#include "omnileap_config.hpp"

namespace omnileap::fw {

enum class StartupState : uint8_t { kIdle = 0, kEnterMotorMode, kHold, kStandUp, kSettle, kDone, kFault };
const char* toString(StartupState s);

enum class StartupFault : uint8_t {
  kNone = 0,
  kNoReply,             // a motor did not answer (its enter frame, or later)
  kPostureOutOfRange,   // an initial joint angle outside the configured limits
  kNotSettled,          // not at the standing posture / still moving after the settle time
  kNoImu,               // no fresh IMU sample at the end of the hold (the controller needs it)
  kNotUpright,          // the trunk tilted beyond kJump.max_tilt (on its side or back): cannot stand up
};

struct StartupOutput {
  int n_enter = 0;                        // enter-motor-mode frames to send this tick
  int enter_joint[config::kNumCanBuses];  // their joints (at most one per bus)
  bool send_command = false;
  ActuatorCommand command;
};

class StartupSequence {
 public:
  explicit StartupSequence(const config::StartupParams& p = config::kStartup,
                           const config::JointLimits& lim = config::kRobot.limits);

  // Begins with the first enter frames at the next tick() (any state).
  void start();
  const StartupOutput& tick(const IoHealth& h, const SensorData& s);

  StartupState state() const { return state_; }
  bool done() const { return state_ == StartupState::kDone; }
  bool failed() const { return state_ == StartupState::kFault; }
  StartupFault fault() const { return fault_; }
  int faultJoint() const { return fault_joint_; }
  const char* faultText() const { return fault_text_; }
  int64_t enterTick(int joint) const { return enter_tick_[joint]; }  // -1 before its 0xFC
  const Vec12& initialPosture() const { return q0_; }
  int64_t stateSinceTick() const { return state_tick_; }

 private:
  void enter(StartupState s, int64_t tick);
  void fail(StartupFault f, int joint, int64_t tick, const char* what);  // joint -1: not a motor
  bool checkReplies(const IoHealth& h);
  bool checkUpright(const SensorData& s, int64_t tick);  // false: failed with kNotUpright
  void zeroCommand();
  void pdCommand(const Vec12& q_ref, const Vec12& qd_ref);
  void standUpCommand(int64_t t);

  config::StartupParams p_;
  config::JointLimits lim_;
  StartupState state_ = StartupState::kIdle;
  int64_t state_tick_ = 0;
  bool first_tick_ = false;
  StartupFault fault_ = StartupFault::kNone;
  int fault_joint_ = -1;
  char fault_text_[160];
  // Per bus: its joints in kCanMap order and the next one to enter.
  int bus_joint_[config::kNumCanBuses][kNumJoints];
  int bus_count_[config::kNumCanBuses];
  int bus_next_[config::kNumCanBuses];
  int64_t bus_next_tick_[config::kNumCanBuses];
  int64_t enter_tick_[kNumJoints];
  Vec12 q0_ = Vec12::Zero();
  Vec12 q_stand_ = Vec12::Zero();
  Vec12 q_fold_ = Vec12::Zero();
  StartupOutput out_;
};

}  // namespace omnileap::fw
