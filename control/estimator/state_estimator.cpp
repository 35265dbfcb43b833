#include "control/estimator/state_estimator.hpp"

#include <Eigen/LU>
#include <cmath>

#include "control/estimator/leg_measurements.hpp"
#include "control/kinematics/leg_kinematics.hpp"

namespace omnileap::est {

namespace {
const Vec3 kGravity(0.0, 0.0, -config::kRobot.gravity);
}

StateEstimator::StateEstimator(double foot_radius) : radius_(foot_radius) {
  for (int i = 0; i < kNumLegs; ++i) {
    st_.foot_body[i].setZero();
    st_.foot_world[i].setZero();
    st_.foot_force_world[i].setZero();
    anchor_[i].setZero();
    contact_body_[i].setZero();
    rolling_world_[i].setZero();
  }
}

void StateEstimator::kinematics(const SensorData& s, Vec3 foot_vel_body[kNumLegs]) {
  st_.orientation = s.imu.orientation.normalized();
  st_.R = st_.orientation.toRotationMatrix();
  st_.omega_body = s.imu.gyro;
  LegMeasurement m[kNumLegs];
  measureLegs(s, st_.R, radius_, m);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    st_.foot_body[leg] = m[leg].foot_body;
    contact_body_[leg] = m[leg].contact_body;
    // The contact's material point is still: this is the body velocity
    // seen from it, -R (Jc qd + omega x c).
    foot_vel_body[leg] = m[leg].contact_vel_body;
    // World velocity of the centre of a foot rolling without slipping.
    rolling_world_[leg] = st_.R * (m[leg].rolling_rate_body + st_.omega_body.cross(m[leg].foot_body - m[leg].contact_body));
    st_.foot_force_world[leg] = st_.R * m[leg].force_body;
  }
}

void StateEstimator::reset(const SensorData& s, double x, double y) {
  Vec3 vel[kNumLegs];
  kinematics(s, vel);
  // Foot centres at the sphere radius above the ground z = 0.
  const double r = radius_;
  double z = 0.0;
  for (int leg = 0; leg < kNumLegs; ++leg) z += -(st_.R * st_.foot_body[leg]).z();
  st_.p = Vec3(x, y, z / kNumLegs + r);
  st_.v.setZero();
  st_.accel_world.setZero();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    anchor_[leg] = st_.p + st_.R * st_.foot_body[leg];
    anchor_[leg].z() = r;
    anchored_[leg] = true;
    st_.contact[leg] = true;
    st_.foot_world[leg] = anchor_[leg];
  }
  st_.time = s.time;
  last_time_ = s.time;
  initialised_ = true;
}

void StateEstimator::setVelocityGain(double g) {
  if (std::isfinite(g)) velocity_gain_ = std::fmin(std::fmax(g, 0.0), 1.0);
}

void StateEstimator::update(const SensorData& s, const bool scheduled[kNumLegs]) {
  if (!initialised_) {
    reset(s);
    return;
  }
  const auto& P = config::kEstimator;
  double dt = s.time - last_time_;
  if (!(dt > 0.0 && dt < 0.05)) dt = P.nominal_dt;
  last_time_ = s.time;
  st_.time = s.time;

  Vec3 foot_vel[kNumLegs];
  kinematics(s, foot_vel);

  // Predict with the IMU.
  st_.accel_world = st_.R * s.imu.accel + kGravity;
  st_.p += st_.v * dt + 0.5 * st_.accel_world * dt * dt;
  st_.v += st_.accel_world * dt;

  // Contacts: scheduled, and confirmed by the force estimate once (then held
  // until the schedule ends it), so a foot still in the air at the start of
  // LANDING does not count as standing.
  Vec3 v_sum = Vec3::Zero(), p_sum = Vec3::Zero();
  int n = 0;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (!scheduled[leg]) {
      st_.contact[leg] = false;
      anchored_[leg] = false;
      continue;
    }
    if (!anchored_[leg] && st_.foot_force_world[leg].z() > P.touchdown_force) {
      anchor_[leg] = st_.p + st_.R * st_.foot_body[leg];
      anchor_[leg].z() = radius_;
      anchored_[leg] = true;
    } else if (anchored_[leg]) {
      // A rolling foot's centre travels with omega_shank x (r z).
      anchor_[leg].head<2>() += dt * rolling_world_[leg].head<2>();
    }
    st_.contact[leg] = anchored_[leg];
    if (!anchored_[leg]) continue;
    v_sum += -st_.R * (foot_vel[leg] + st_.omega_body.cross(contact_body_[leg]));
    p_sum += anchor_[leg] - st_.R * st_.foot_body[leg];
    ++n;
  }
  if (n > 0) {
    st_.v += velocity_gain_ * (v_sum / n - st_.v);
    st_.p += P.position_gain * (p_sum / n - st_.p);
  }
  for (int leg = 0; leg < kNumLegs; ++leg) st_.foot_world[leg] = st_.p + st_.R * st_.foot_body[leg];
}

}  // namespace omnileap::est
