// Body position and velocity from the push start to touchdown, measured on
// the loaded feet only; the flight phase predicts the touchdown point from it.
//
// Why: during a sideways or diagonal push the feet on the far side of the
// jump carry only a few newtons at the end of the push and slide along the
// ground at the friction limit (5 cm on the built-in model for a 0.15 m
// sideways jump). The state estimator's leg odometry assumes every scheduled
// foot is fixed, so it under-reports the take-off speed by a factor of ~2.5
// (0.16 instead of 0.41 m/s), and a landing placement predicted from it
// would be wrong by ~8 cm. Here a foot is used only while its estimated
// vertical ground force is at least `load_share` of the total and its force
// stays inside the friction cone (a sliding foot sits on the cone's edge).
// The VMC still tracks the estimator (the paper's loop): fed this odometry
// it tracks the true speed, overshoots it with Table I's lightly damped CoM
// gains, and 6 of 8 directions fell over on the built-in model.
//
// Velocity: IMU prediction v += a_world dt, blended per tick towards the mean
// of -R (J qd + omega x p_foot) over the loaded feet; in flight it only
// predicts (ballistic). The configured blend is small (0.001,
// kJump.odometry_velocity_gain): the IMU carries the push and the loaded
// feet only bound its drift, because a rolling foot's odometry depends on a
// foot radius the controller may not know (jump_params.hpp). Position:
// integrated from that velocity, starting at the estimator's position at the
// push start.
#pragma once

#include "control/estimator/state_estimator.hpp"

namespace omnileap::jump {

struct PushOdometryParams {
  double load_share;      // min share of the total vertical foot force (0..1)
  double friction_ratio;  // max |f_t| / f_z of a foot that is used
  double velocity_gain;   // per-tick blend towards the leg velocity (0..1)
};

class PushOdometry {
 public:
  void reset(const Vec3& p, const Vec3& v, double t);
  // e: this tick's estimate (attitude, rates, feet, forces, acceleration);
  // s: this tick's sensors (joint q, qd, time); in_stance: false in flight
  // (prediction only).
  void update(const est::EstimatedState& e, const SensorData& s, bool in_stance, const PushOdometryParams& prm);
  const Vec3& p() const { return p_; }
  const Vec3& v() const { return v_; }
  int feetUsed() const { return used_; }

 private:
  Vec3 p_ = Vec3::Zero();
  Vec3 v_ = Vec3::Zero();
  double t_ = 0.0;
  int used_ = 0;
};

}  // namespace omnileap::jump
