// The jump phase machine: time-scheduled phases
//
//   STAND --command--> PREPARE --prepare_duration--> PUSH --T3 of the plan-->
//   FLIGHT --landing_early * predicted flight time--> LANDING
//   --landing_duration--> STAND            (any phase --bad input--> SAFE)
//
//  PREPARE, LANDING, STAND: whole-body landing QP at 500 Hz + joint PD,
//                           body over the feet, roll = pitch = 0.
//  PUSH:    the minimum-jerk plan (solved once at PUSH entry, from the
//           estimated CoM state to the take-off state of the command),
//           tracked by the VMC every tick (kp = kd = 0 at the motors,
//           tau_ff = VMC torque); the loaded-feet odometry
//           (push_odometry.hpp) runs alongside for the flight phase.
//  FLIGHT:  joint PD to the level landing posture, re-placed every tick so
//           that the stance centre lands on the commanded point.
//  Every command is kept inside the joint torque limit (torque_limit.hpp).
//  SAFE:    damping command; left only by reset().
//
// One instance is statically allocated by its owner; tick() never allocates.
#pragma once

#include "interface/robot_io.hpp"
#include "control/estimator/state_estimator.hpp"
#include "control/flight/flight_controller.hpp"
#include "control/jump/push_odometry.hpp"
#include "control/jump/input_guard.hpp"
#include "control/jump/jump_command.hpp"
#include "control/planner/min_jerk_planner.hpp"
#include "control/vmc/virtual_model_controller.hpp"
#include "control/wbc/landing_wbc.hpp"

namespace omnileap::jump {

enum class Phase : uint8_t { kStand = 0, kPrepare, kPush, kFlight, kLanding, kSafe };
const char* toString(Phase p);

struct ControllerStatus {
  Phase phase = Phase::kStand;
  SafeReason safe_reason = SafeReason::kNone;
  double phase_start = 0.0;        // s, controller time of the current phase's entry
  TakeoffTarget target;            // of the current / last jump
  bool command_clamped = false;
  // Reference the active controller tracks (world frame), for logs and plots.
  Vec3 p_ref = Vec3::Zero();
  Vec3 v_ref = Vec3::Zero();
  Vec12 f_world = Vec12::Zero();   // commanded ground forces (VMC or WBC)
  bool scheduled_contact[kNumLegs] = {true, true, true, true};
  vmc::VmcStatus vmc_status = vmc::VmcStatus::kOk;
  wbc::WbcStatus wbc_status = wbc::WbcStatus::kOk;
  int qp_failures = 0;             // ticks whose QP fell back
  int torque_limited = 0;          // joint-ticks whose command was cut to the torque limit
  // Accelerometer samples beyond kImuLimits.max_accel (clipped to it for the
  // estimator) and the longest run of them; SAFE when a run reaches
  // kImuLimits.accel_over_samples.
  int accel_clipped_samples = 0;
  int accel_over_max_run = 0;
  // Landing point of the current / last jump (world, odometry frame of the
  // push) and the touchdown point predicted in flight.
  Vec3 landing_goal = Vec3::Zero();
  Vec3 touchdown_predicted = Vec3::Zero();
  int jumps_started = 0;
  int jumps_landed = 0;
  // Times of the last jump's phase boundaries (controller time, s).
  double t_push = 0.0, t_flight = 0.0, t_landing = 0.0, t_stand = 0.0;
};

class JumpController {
 public:
  JumpController();
  // Start (or restart after SAFE) standing at the robot's current pose; the
  // estimator puts the body at (x, y) of the world.
  void reset(const SensorData& s, double x = 0.0, double y = 0.0);
  // A new jump; accepted only in STAND and when finite. The take-off state is
  // clamped into Table I's box (reported in status().command_clamped).
  bool command(const JumpCommand& cmd);
  // One 1 kHz tick = estimateStage, planStage (when the estimate is good),
  // controlStage. The firmware calls the three as separate scheduler stages
  // so that each has its own budget and counters; with the same sensors they
  // give exactly what tick() gives.
  void tick(const SensorData& s, ActuatorCommand& out);
  // Input guard + state estimator. False when the controller is SAFE.
  bool estimateStage(const SensorData& s);
  // Time-scheduled phase transitions; solves the min-jerk plan at PUSH entry.
  void planStage(const SensorData& s);
  // The active phase's controller (WBC, VMC, flight PD or damping) -> out,
  // clamped to the joint limits.
  void controlStage(const SensorData& s, ActuatorCommand& out);

  const ControllerStatus& status() const { return status_; }
  const est::EstimatedState& estimate() const { return estimator_.state(); }
  // The estimator's leg-odometry velocity blend for the next tick (lower in PUSH).
  double estimatorVelocityGain() const { return estimator_.velocityGain(); }
  const plan::MinJerkTrajectory& trajectory() const { return traj_; }
  const PushOdometry& odometry() const { return odometry_; }

 private:
  void enter(Phase p, double t);
  void startPush(double t);
  void stanceControl(const SensorData& s, ActuatorCommand& out, bool run_wbc);
  void pushControl(const SensorData& s, ActuatorCommand& out, double t);
  void goSafe(SafeReason r, ActuatorCommand& out);
  void updateLandingPosture();
  PushOdometryParams odometryParams() const;

  est::StateEstimator estimator_;
  PushOdometry odometry_;
  vmc::VirtualModelController vmc_;
  wbc::LandingWbc wbc_;
  dyn::RobotModel model_;  // mass matrix for the legs' angular momentum in PUSH
  dyn::MatV H_ = dyn::MatV::Zero();
  plan::MinJerkTrajectory traj_{};
  flight::LandingPosture landing_posture_;
  ControllerStatus status_;
  JumpCommand pending_;
  bool has_pending_ = false;
  // Push reference frame: start yaw and the yaw profile.
  double yaw0_ = 0.0;
  // PUSH: the roll/pitch the body is asked to turn through so that the robot
  // leaves with no angular momentum about its CoM (the integral of the
  // momentum-compensation rate, body axes; z unused), and the last tick's time.
  Vec3 tilt_ref_ = Vec3::Zero();
  double t_tilt_ = 0.0;
  double stance_yaw_ = 0.0;
  Vec3 stance_xy_ = Vec3::Zero();
  bool stance_latched_ = false;
  ActuatorCommand last_stance_cmd_{};
  long tick_count_ = 0;
  int accel_over_run_ = 0;  // consecutive samples beyond the accelerometer's range
};

}  // namespace omnileap::jump
