// The landing posture of the flight phase: feet under the hips shifted
// along the velocity, and the level posture of a pitched/rolled body.
#include <gtest/gtest.h>

#include <cmath>

#include "control/flight/flight_controller.hpp"
#include "control/kinematics/leg_kinematics.hpp"

using namespace omnileap;

namespace {
Mat3 rotY(double a) { return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix(); }
Mat3 rotX(double a) { return Eigen::AngleAxisd(a, Vec3::UnitX()).toRotationMatrix(); }
Mat3 rotZ(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }
}  // namespace

TEST(FlightPosture, FeetLandUnderTheHipsShiftedAlongTheVelocity) {
  const Vec3 v(0.2, -0.1, 0.0);
  const flight::LandingPosture lp = flight::landingPosture(v);
  ASSERT_TRUE(lp.reachable);
  const Vec3 shift = config::kFlight.raibert_gain * Vec3(v.x(), v.y(), 0);
  for (int leg = 0; leg < 4; ++leg) {
    const Vec3 foot = kin::footInBody(leg, lp.q.segment<3>(3 * leg));
    EXPECT_LT((foot - lp.foot_body[leg]).norm(), 1e-9);
    EXPECT_NEAR(foot.z(), -config::kFlight.landing_height, 1e-9);
    const kin::LegParams p = kin::legParams(leg);
    EXPECT_NEAR(foot.x() - p.abad_location.x(), shift.x(), 1e-9);
  }
  // The shift is capped.
  const flight::LandingPosture far = flight::landingPosture(Vec3(10, 0, 0));
  const Vec3 f0 = kin::footInBody(0, far.q.segment<3>(0));
  EXPECT_NEAR(f0.x() - kin::legParams(0).abad_location.x(), config::kFlight.max_placement_shift, 1e-9);
  ActuatorCommand cmd;
  flight::flightCommand(lp, cmd);
  for (int j = 0; j < 12; ++j) {
    EXPECT_EQ(cmd.joint[j].q_ref, lp.q[j]);
    EXPECT_EQ(cmd.joint[j].tau_ff, 0.0);
    EXPECT_GT(cmd.joint[j].kp, 0.0);
  }
}

TEST(LevelLandingPosture, LevelBodyGivesTheBodyFramePosture) {
  // R = I, yaw 0: the same feet as landingPosture() with the same shift.
  const Vec3 v(0.2, -0.1, 0.0);
  const flight::LandingPosture a = flight::landingPosture(v);
  const flight::LandingPosture b = flight::levelLandingPosture(Mat3::Identity(), 0.0, flight::raibertShift(v));
  ASSERT_TRUE(b.reachable);
  for (int leg = 0; leg < 4; ++leg) EXPECT_LT((a.foot_body[leg] - b.foot_body[leg]).norm(), 1e-12);
}

TEST(LevelLandingPosture, PitchedAndRolledBodyStillPutsTheFeetUnderTheHipsInTheWorld) {
  const auto& F = config::kFlight;
  const double yaw = 0.7;
  const Mat3 R = rotZ(yaw) * rotY(-0.13) * rotX(0.08);  // nose up 0.13 rad, rolled 0.08 rad
  const Vec3 shift(0.012, -0.02, 0.0);
  const flight::LandingPosture lp = flight::levelLandingPosture(R, yaw, shift);
  ASSERT_TRUE(lp.reachable);
  for (int leg = 0; leg < 4; ++leg) {
    const kin::LegParams p = kin::legParams(leg);
    // The joints reach the target (IK round trip) ...
    const Vec3 foot_b = kin::footInBody(leg, lp.q.segment<3>(3 * leg));
    EXPECT_LT((foot_b - lp.foot_body[leg]).norm(), 1e-9);
    // ... and, seen in the world, the foot is landing_height below the body
    // origin, under its hip in the heading frame, plus the shift.
    const Vec3 w = R * foot_b;
    EXPECT_NEAR(w.z(), -F.landing_height, 1e-9);
    const Vec3 hip_heading = rotZ(yaw) * Vec3(p.abad_location.x(), p.abad_location.y() + p.side * p.l1, 0.0);
    EXPECT_NEAR(w.x(), hip_heading.x() + shift.x(), 1e-9);
    EXPECT_NEAR(w.y(), hip_heading.y() + shift.y(), 1e-9);
  }
  // A 0.13 rad nose-up pitch with the old body-frame posture would have put
  // the feet 0.27 sin(0.13) = 3.5 cm ahead: the level posture removes that.
  const flight::LandingPosture body_frame = flight::landingPosture(Vec3::Zero());
  const Vec3 w_old = rotY(-0.13) * body_frame.foot_body[0];
  EXPECT_NEAR(w_old.x() - kin::legParams(0).abad_location.x() * std::cos(0.13), F.landing_height * std::sin(0.13),
              1e-9);
}

