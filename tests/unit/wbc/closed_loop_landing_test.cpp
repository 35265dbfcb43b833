// Closed loop: the WBC lands the robot model. The rigid-body model's
// forward dynamics (hil/model ABA) with a penalty ground written here
// (spring-damper normal force, stick-slip tangential anchor with a
// friction limit), the motors' PD run at every simulation step, the WBC at
// 500 Hz. The robot touches down at 1 m/s down and 0.3 m/s forward with a
// small roll; after 1.5 s it must stand at the posture's height, level and
// still, near where it landed.
#include <gtest/gtest.h>

#include <algorithm>

#include "hil/model/articulated_body.hpp"
#include "tests/unit/wbc/wbc_test_util.hpp"

namespace omnileap::wbc::test {
namespace {

struct Ground {
  double k = 5e3, d = 100.0;       // normal, per foot (N/m, N s/m)
  double kt = 5e3, dt = 100.0;     // tangential anchor
  double mu = 0.8;
  bool touching[kNumLegs] = {false, false, false, false};
  Vec3 anchor[kNumLegs];

  // World-frame forces on the feet; contact[i] = foot below the ground plane.
  void forces(const dyn::RobotModel& m, const dyn::RobotState& s, Vec3 f[kNumLegs], bool contact[kNumLegs]) {
    dyn::VecV v;
    v << s.omega_body, s.v_body, s.qd;
    for (int i = 0; i < kNumLegs; ++i) {
      const Vec3 p = m.footPositionWorld(s, i);
      dyn::Mat3V J;
      m.footJacobian(s, i, J);
      const Vec3 vel = J * v;
      f[i].setZero();
      contact[i] = p.z() < 0.0;
      if (!contact[i]) {
        touching[i] = false;
        continue;
      }
      if (!touching[i]) {
        touching[i] = true;
        anchor[i] = Vec3(p.x(), p.y(), 0.0);
      }
      const double fn = std::max(0.0, -k * p.z() - d * vel.z());
      Vec3 ft(-kt * (p.x() - anchor[i].x()) - dt * vel.x(), -kt * (p.y() - anchor[i].y()) - dt * vel.y(), 0.0);
      const double lim = mu * fn;
      if (ft.norm() > lim) {
        // Slip: cap the force and drag the anchor so the spring carries lim.
        ft *= lim / ft.norm();
        anchor[i].x() = p.x() + ft.x() / kt;
        anchor[i].y() = p.y() + ft.y() / kt;
      }
      f[i] = Vec3(ft.x(), ft.y(), fn);
    }
  }
};

TEST(WbcClosedLoop, LandsAndStandsLevel) {
  LandingWbc wbc;
  const dyn::RobotModel& m = wbc.model();
  const double stand_h = -kin::footInBody(0, standPosture().head<3>()).z();
  dyn::RobotState s;
  s.orientation = Quat(Eigen::AngleAxisd(0.05, Vec3::UnitX()));
  s.q = standPosture();
  s.position = Vec3(0.0, 0.0, stand_h + 0.01);
  s.v_body = s.orientation.conjugate() * Vec3(0.3, 0.0, -1.0);

  Ground ground;
  WbcInput in;
  WbcOutput out;
  bool landed = false;
  Vec3 touchdown_p = Vec3::Zero();
  const double dt = 1e-4;
  const int wbc_every = 20;  // 500 Hz
  int bad = 0, fallback = 0;
  for (int k = 0; k < 15000; ++k) {
    Vec3 f[kNumLegs];
    bool contact[kNumLegs];
    ground.forces(m, s, f, contact);
    if (k % wbc_every == 0) {
      in.state = s;
      bool any = false;
      for (int i = 0; i < kNumLegs; ++i) {
        in.contact[i] = contact[i];
        any = any || contact[i];
      }
      if (!landed) {
        // Until touchdown hold the posture; at touchdown fix the reference.
        in.ref.p = s.position;
        in.ref.q_posture = standPosture();
        if (any) {
          in.ref = landingReference(m, s, in.contact);
          touchdown_p = s.position;
          landed = true;
        }
      }
      const WbcStatus st = wbc.compute(in, out);
      bad += st == WbcStatus::kBadInput;
      fallback += st == WbcStatus::kQpFallback;
    }
    Vec12 tau;
    for (int j = 0; j < kNumJoints; ++j) {
      const JointCommand& c = out.cmd.joint[j];
      const double lim = config::kRobot.limits.tau_max[j % 3];
      tau(j) = std::clamp(c.tau_ff + c.kp * (c.q_ref - s.q(j)) + c.kd * (c.qd_ref - s.qd(j)), -lim, lim);
    }
    dyn::VecV vdot;
    hil::forwardDynamics(m, s, tau, f, vdot);
    hil::integrate(s, vdot, dt);
    ASSERT_TRUE(s.position.allFinite() && s.q.allFinite()) << "step " << k;
  }
  EXPECT_TRUE(landed);
  EXPECT_EQ(bad, 0);
  EXPECT_EQ(fallback, 0);
  const Mat3 R = s.orientation.toRotationMatrix();
  const Vec3 z_body = R.col(2);
  // Level: body z within 0.005 rad of the vertical. (With the PD pulling the
  // stance legs to the fixed posture instead of the IK reference the robot
  // stays rolled by 0.021 rad: the PD fights the base task.)
  EXPECT_LT(std::acos(std::min(1.0, z_body.z())), 0.005);
  // Height: the posture's height above the ground, within the penalty
  // ground's static sinking (weight / 4 k = 4.4 mm).
  EXPECT_NEAR(s.position.z(), stand_h, 0.005);
  // Still.
  EXPECT_LT((R * s.v_body).norm(), 0.05);
  EXPECT_LT(s.omega_body.norm(), 0.1);
  EXPECT_LT(s.qd.cwiseAbs().maxCoeff(), 0.2);
  // Near the touchdown point (x, y held by the WBC).
  EXPECT_LT((s.position - touchdown_p).head<2>().norm(), 0.01);
}

}  // namespace
}  // namespace omnileap::wbc::test
