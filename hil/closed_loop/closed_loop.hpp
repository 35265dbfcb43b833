// The controller driving the built-in model at 1 kHz in-process, through the
// same types the firmware puts on CAN: the simulator's SensorData (joint q,
// qd, measured tau; IMU) in, the ActuatorCommand (q_ref, qd_ref, kp, kd,
// tau_ff per joint) out. The controller never sees the model's hidden state;
// only the observer (logs, scoring) does.
//
// This is the one place in hil/ that includes the controller (control/jump)
// rather than only kinematics: it is the harness around both, not part of
// the model.
#pragma once

#include "control/jump/jump_controller.hpp"
#include "hil/sim/robot_simulator.hpp"

namespace omnileap::hil {

// Everything one tick shows, for logs and plots (world frame unless named).
struct TickRecord {
  double t = 0.0;
  jump::Phase phase = jump::Phase::kStand;
  Vec3 p_ref = Vec3::Zero(), v_ref = Vec3::Zero();     // controller's reference
  Vec3 p_true = Vec3::Zero(), v_true = Vec3::Zero();   // model truth
  Vec3 p_est = Vec3::Zero(), v_est = Vec3::Zero();     // controller's estimate
  Vec3 rpy = Vec3::Zero();                             // true roll, pitch, yaw
  Vec3 foot_world[kNumLegs];
  Vec3 grf[kNumLegs];                                  // true ground forces on the feet
  Vec12 q = Vec12::Zero(), qd = Vec12::Zero();
  Vec12 tau = Vec12::Zero();                           // applied joint torque (motor output)
  Vec12 tau_ff = Vec12::Zero();                        // commanded feed-forward
  bool body_contact = false;
};

class TickObserver {
 public:
  virtual void onTick(const TickRecord& r) = 0;

 protected:
  ~TickObserver() = default;
};

// Roll, pitch, yaw (Z-Y-X) of a rotation.
Vec3 rollPitchYaw(const Mat3& R);

class ClosedLoop {
 public:
  // The plant is `robot` with cfg (robot_draw.hpp perturbs both); the
  // controller always runs on the build's config (config::kRobot).
  explicit ClosedLoop(const SimConfig& cfg = SimConfig{}, const config::Robot& robot = config::kRobot);
  // Robot standing and settled at the world origin, controller in STAND.
  void resetStanding(double yaw = 0.0);
  bool command(const jump::JumpCommand& c) { return ctrl_.command(c); }
  // One 1 ms tick: sensors -> controller -> model.
  void step();

  const RobotSimulator& sim() const { return sim_; }
  const jump::JumpController& controller() const { return ctrl_; }
  const ActuatorCommand& lastCommand() const { return cmd_; }
  const TickRecord& lastRecord() const { return rec_; }
  void setObserver(TickObserver* o) { observer_ = o; }
  double time() const { return sim_.time(); }

 private:
  RobotSimulator sim_;
  jump::JumpController ctrl_;
  ActuatorCommand cmd_{};
  TickRecord rec_;
  TickObserver* observer_ = nullptr;
};

}  // namespace omnileap::hil
