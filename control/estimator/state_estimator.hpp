// First state estimator: body orientation and angular rate from the IMU, CoM
// (body origin) position and velocity from leg kinematics blended with the
// IMU's acceleration, contacts from the phase schedule confirmed by a
// touchdown force estimate. It sees only what the robot's sensors report
// (SensorData), never a simulator's hidden state.
//
// Velocity: each stance foot i rolls on the ground without slipping, so the
// shank's material point at its contact point c_i is still and the body
// velocity it implies is v_i = -R (Jc_i qd_i + omega x c_i) (c_i, Jc_i of
// kin::footContactPoint; c_i = foot point for point feet). The estimate predicts with the IMU (v += (R a_imu + g) dt) and
// blends toward the mean of the v_i with a fixed gain per tick; in flight it
// only predicts. Position: each foot centre's world position is latched
// when it touches down (ground at z = 0, centre at the foot radius) and
// moves with the rolling (omega_shank x r z); in stance the body position
// implied by foot i is anchor_i - R p_i, blended the same way.
#pragma once

#include "interface/robot_io.hpp"

namespace omnileap::est {

struct EstimatedState {
  Mat3 R = Mat3::Identity();    // world <- body
  Quat orientation = Quat::Identity();
  Vec3 omega_body = Vec3::Zero();
  Vec3 p = Vec3::Zero();        // body origin, world
  Vec3 v = Vec3::Zero();        // world
  Vec3 accel_world = Vec3::Zero();  // R a_imu + g: the body's acceleration
  Vec3 foot_body[kNumLegs];     // foot positions in the body frame
  Vec3 foot_world[kNumLegs];    // p + R foot_body
  Vec3 foot_force_world[kNumLegs];  // ground force on each foot estimated from joint torques
  bool contact[kNumLegs] = {false, false, false, false};  // scheduled and confirmed
  double time = 0.0;
};

class StateEstimator {
 public:
  // foot_radius: the foot spheres' radius (0 = point feet).
  explicit StateEstimator(double foot_radius = config::kRobot.leg.foot_radius);
  // Start with all four feet on flat ground at z = 0 under the robot, body
  // at horizontal position xy (the world origin by default).
  void reset(const SensorData& s, double x = 0.0, double y = 0.0);
  // scheduled_contact: the phase machine's contact schedule.
  void update(const SensorData& s, const bool scheduled_contact[kNumLegs]);
  const EstimatedState& state() const { return st_; }
  // Per-tick blend of the leg-odometry velocity into the IMU prediction
  // (0..1; default kEstimator.velocity_gain). 0 = the accelerometer alone.
  // A value outside [0, 1] is clamped, a non-finite one ignored.
  void setVelocityGain(double g);
  double velocityGain() const { return velocity_gain_; }

 private:
  void kinematics(const SensorData& s, Vec3 foot_vel_body[kNumLegs]);
  EstimatedState st_;
  double radius_ = 0.0;
  Vec3 anchor_[kNumLegs];          // world position of each stance foot's sphere centre
  Vec3 contact_body_[kNumLegs];    // lowest point of each foot sphere, body frame
  Vec3 rolling_world_[kNumLegs];   // centre velocity of each foot rolling without slip
  bool anchored_[kNumLegs] = {false, false, false, false};
  double last_time_ = 0.0;
  double velocity_gain_ = config::kEstimator.velocity_gain;
  bool initialised_ = false;
};

}  // namespace omnileap::est
