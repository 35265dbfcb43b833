// The torque limiter and the push/flight odometry, each against numbers
// worked out by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "control/jump/push_odometry.hpp"
#include "control/jump/torque_limit.hpp"
#include "control/kinematics/leg_kinematics.hpp"

using namespace omnileap;

TEST(TorqueLimit, FeedForwardIsClampedSoThatTheSumStaysInside) {
  ActuatorCommand c{};
  Vec12 q = Vec12::Zero(), qd = Vec12::Zero();
  const double lim_knee = config::kRobot.limits.tau_max[2];
  // Knee of leg 0: kp 40, error 0.1 rad -> PD 4 N m; kd 1, qd_ref - qd = -2 -> -2: PD = 2 N m.
  JointCommand& k = c.joint[2];
  k.kp = 40.0;
  k.kd = 1.0;
  k.q_ref = 0.1;
  k.qd_ref = 0.0;
  qd[2] = 2.0;
  k.tau_ff = 100.0;
  EXPECT_EQ(jump::limitCommandedTorque(c, q, qd, 1.0), 1);
  EXPECT_NEAR(k.tau_ff, lim_knee - 2.0, 1e-12);
  EXPECT_NEAR(jump::commandedTorque(k, q[2], qd[2]), lim_knee, 1e-12);
  // Targets untouched, and a command already inside is left alone.
  EXPECT_EQ(k.q_ref, 0.1);
  JointCommand& a = c.joint[0];
  a.kp = 10;
  a.q_ref = 0.5;
  a.tau_ff = -3;  // 5 - 3 = 2 N m
  EXPECT_EQ(jump::limitCommandedTorque(c, q, qd, 1.0), 0);
  EXPECT_EQ(a.tau_ff, -3.0);
  EXPECT_EQ(a.q_ref, 0.5);
}

TEST(TorqueLimit, PdAloneBeyondTheLimitIsScaledDownKeepingItsSign) {
  ActuatorCommand c{};
  Vec12 q = Vec12::Zero(), qd = Vec12::Zero();
  const double lim_hip = config::kRobot.limits.tau_max[1];
  JointCommand& h = c.joint[4];  // FL hip
  h.kp = 100.0;
  h.kd = 2.0;
  q[4] = 0.3;
  h.q_ref = -0.2;    // kp * -0.5 = -50
  qd[4] = 1.0;
  h.qd_ref = -1.0;   // kd * -2 = -4: PD = -54 N m
  h.tau_ff = 5.0;
  const double margin = 0.9;
  EXPECT_EQ(jump::limitCommandedTorque(c, q, qd, margin), 1);
  EXPECT_EQ(h.tau_ff, 0.0);
  EXPECT_NEAR(jump::commandedTorque(h, q[4], qd[4]), -margin * lim_hip, 1e-12);
  // Both errors shrank by the same factor s = 0.9 * 17 / 54.
  const double s = margin * lim_hip / 54.0;
  EXPECT_NEAR(h.q_ref - q[4], -0.5 * s, 1e-12);
  EXPECT_NEAR(h.qd_ref - qd[4], -2.0 * s, 1e-12);
}

TEST(PushOdometry, InFlightItIsBallistic) {
  // No stance: v += a dt, p += v dt (semi-implicit Euler): after n ticks of
  // free fall p_z = z0 + vz t - g dt^2 n (n + 1) / 2, horizontal speed kept.
  jump::PushOdometry odo;
  const Vec3 p0(0.1, -0.2, 0.32), v0(0.2, 0.1, 1.5);
  odo.reset(p0, v0, 0.0);
  est::EstimatedState e;
  e.accel_world = Vec3(0, 0, -config::kRobot.gravity);
  SensorData s;
  const jump::PushOdometryParams prm{0.15, 0.4, 0.2};
  const int n = 300;
  const double dt = 0.001;
  for (int k = 1; k <= n; ++k) {
    s.time = k * dt;
    odo.update(e, s, false, prm);
  }
  const double g = config::kRobot.gravity, t = n * dt;
  EXPECT_NEAR(odo.v().z(), v0.z() - g * t, 1e-12);
  EXPECT_NEAR(odo.p().x(), p0.x() + v0.x() * t, 1e-12);
  EXPECT_NEAR(odo.p().y(), p0.y() + v0.y() * t, 1e-12);
  EXPECT_NEAR(odo.p().z(), p0.z() + v0.z() * t - g * dt * dt * n * (n + 1) / 2.0, 1e-12);
  EXPECT_EQ(odo.feetUsed(), 0);
}

TEST(PushOdometry, ASlidingOrUnloadedFootIsNotUsed) {
  // Standing still: every foot implies v = 0 (qd = 0, omega = 0). Feet 0 and
  // 1 carry the body; foot 2 slides (|f_t| = 0.6 f_z), foot 3 is nearly
  // unloaded: only 0 and 1 are used, and the estimate decays towards 0.
  jump::PushOdometry odo;
  odo.reset(Vec3::Zero(), Vec3(0.5, 0, 0), 0.0);
  est::EstimatedState e;
  e.accel_world.setZero();
  for (int i = 0; i < 4; ++i) e.foot_body[i] = kin::footInBody(i, Vec3(config::kStandJoint[0], config::kStandJoint[1], config::kStandJoint[2]));
  e.foot_force_world[0] = Vec3(1, 0, 40);
  e.foot_force_world[1] = Vec3(0, 2, 40);
  e.foot_force_world[2] = Vec3(0, 12, 20);
  e.foot_force_world[3] = Vec3(0, 0, 3);
  SensorData s;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) s.joints.q[3 * i + j] = config::kStandJoint[j];
  s.time = 0.001;
  const jump::PushOdometryParams prm{0.15, 0.4, 0.2};
  odo.update(e, s, true, prm);
  EXPECT_EQ(odo.feetUsed(), 2);
  EXPECT_NEAR(odo.v().x(), 0.5 * (1 - 0.2), 1e-12);
}

// With a look-ahead T the limit also holds at q + qd T: a knee moving at
// qd = 10 rad/s under kp 40 loses kp qd T = 40 * 10 * 0.003 = 1.2 N m of PD
// torque over 3 ms, so the feed-forward that met the limit at the measured
// state exactly is cut by 1.2 N m when qd raises the torque ahead
// (negative qd, q falling away from q_ref), and left alone the other way.
TEST(TorqueLimit, LookAheadKeepsTheLimitAtTheStateTheMotorWillHave) {
  const double lim = config::kRobot.limits.tau_max[2];
  const double T = 0.003;
  for (double rate : {-10.0, 10.0}) {
    ActuatorCommand c{};
    Vec12 q = Vec12::Zero(), qd = Vec12::Zero();
    JointCommand& k = c.joint[2];
    k.kp = 40.0;
    k.q_ref = 0.1;  // PD 4 N m at q = 0
    qd[2] = rate;
    k.qd_ref = rate;  // no damping term
    k.tau_ff = lim - 4.0;  // exactly at the limit at the measured state
    const int n = jump::limitCommandedTorque(c, q, qd, 1.0, T);
    const double ahead = jump::commandedTorque(k, q[2] + qd[2] * T, qd[2]);
    const double now = jump::commandedTorque(k, q[2], qd[2]);
    EXPECT_LE(std::abs(now), lim + 1e-12) << rate;
    EXPECT_LE(std::abs(ahead), lim + 1e-12) << rate;
    if (rate < 0) {
      EXPECT_EQ(n, 1);
      EXPECT_NEAR(k.tau_ff, lim - 4.0 - 1.2, 1e-12);
      EXPECT_NEAR(ahead, lim, 1e-12);
    } else {
      EXPECT_EQ(n, 0);
      EXPECT_EQ(k.tau_ff, lim - 4.0);
    }
  }
}

// The PD alone beyond the limit ahead: its offsets are scaled so that the
// PD torque sits on the limit at the worse of the two states; a drift beyond
// twice the limit leaves nothing but the measured state (s = 0).
TEST(TorqueLimit, LookAheadScalesThePdToTheWorseOfTheTwoStates) {
  const double lim = config::kRobot.limits.tau_max[1];
  const double T = 0.003;
  ActuatorCommand c{};
  Vec12 q = Vec12::Zero(), qd = Vec12::Zero();
  JointCommand& h = c.joint[1];
  h.kp = 100.0;
  h.q_ref = 0.15;  // PD 15 N m now
  qd[1] = -10.0;   // ahead: 15 + 100 * 10 * 0.003 = 18 N m > 17
  h.qd_ref = -10.0;
  EXPECT_EQ(jump::limitCommandedTorque(c, q, qd, 1.0, T), 1);
  EXPECT_EQ(h.tau_ff, 0.0);
  EXPECT_NEAR(jump::commandedTorque(h, q[1] + qd[1] * T, qd[1]), lim, 1e-12);
  EXPECT_NEAR(h.q_ref, (lim - 3.0) / 100.0, 1e-12);
  // kp qd T = 500 * 30 * 0.003 = 45 N m > 2 * 17: only s = 0 is left.
  ActuatorCommand d{};
  JointCommand& g = d.joint[1];
  g.kp = 500.0;
  g.q_ref = 0.01;
  qd[1] = 30.0;
  g.qd_ref = 30.0;
  EXPECT_EQ(jump::limitCommandedTorque(d, q, qd, 1.0, T), 1);
  EXPECT_EQ(g.q_ref, q[1]);
  EXPECT_EQ(g.qd_ref, qd[1]);
}
