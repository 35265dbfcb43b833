#include "hil/closed_loop/closed_loop.hpp"

#include <cmath>

namespace omnileap::hil {

Vec3 rollPitchYaw(const Mat3& R) {
  const double pitch = std::asin(std::fmax(-1.0, std::fmin(1.0, -R(2, 0))));
  return Vec3(std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0)));
}

ClosedLoop::ClosedLoop(const SimConfig& cfg, const config::Robot& robot) : sim_(cfg, robot) {
  for (int i = 0; i < kNumLegs; ++i) {
    rec_.foot_world[i].setZero();
    rec_.grf[i].setZero();
  }
}

void ClosedLoop::resetStanding(double yaw) {
  sim_.resetStanding(yaw);
  const dyn::RobotState& s = sim_.truth();
  ctrl_.reset(sim_.sensors(), s.position.x(), s.position.y());
}

void ClosedLoop::step() {
  const SensorData sensors = sim_.sensors();
  ctrl_.tick(sensors, cmd_);
  sim_.step(cmd_, 0.001);

  const dyn::RobotState& s = sim_.truth();
  const jump::ControllerStatus& st = ctrl_.status();
  const est::EstimatedState& e = ctrl_.estimate();
  const Mat3 R = s.orientation.toRotationMatrix();
  rec_.t = sim_.time();
  rec_.phase = st.phase;
  rec_.p_ref = st.p_ref;
  rec_.v_ref = st.v_ref;
  rec_.p_true = s.position;
  rec_.v_true = R * s.v_body;
  rec_.p_est = e.p;
  rec_.v_est = e.v;
  rec_.rpy = rollPitchYaw(R);
  // The simulator's closed-form feet on the joint cos/sin it keeps for its
  // next step (the tree kinematics here were ~7 % of a closed-loop tick).
  sim_.footPositionsWorld(rec_.foot_world);
  for (int i = 0; i < kNumLegs; ++i) rec_.grf[i] = sim_.contacts().foot_force_world[i];
  rec_.q = s.q;
  rec_.qd = s.qd;
  rec_.tau = sim_.appliedJointTorque();
  for (int j = 0; j < kNumJoints; ++j) rec_.tau_ff[j] = cmd_.joint[j].tau_ff;
  rec_.body_contact = sim_.contacts().body_contact;
  if (observer_) observer_->onTick(rec_);
}

}  // namespace omnileap::hil
