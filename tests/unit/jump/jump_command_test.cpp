// The jump command -> take-off state mapping: ballistic arithmetic and
// Table I's box.
#include <gtest/gtest.h>

#include <cmath>

#include "control/jump/jump_command.hpp"

using namespace omnileap;

namespace {
const auto& T = config::kTakeoff;
bool insideBox(const jump::TakeoffTarget& t) {
  const double e = 1e-12;
  return std::abs(t.dp.x()) <= T.p_max.x + e && std::abs(t.dp.y()) <= T.p_max.y + e &&
         std::abs(t.v.x()) <= T.v_max.x + e && std::abs(t.v.y()) <= T.v_max.y + e && t.v.z() >= T.v_min.z &&
         t.v.z() <= T.v_max.z && t.a.z() >= T.a_min.z && t.a.z() <= T.a_max.z && t.dp.z() <= T.p_max.z + e &&
         t.dp.z() >= T.p_min.z - e;
}
}  // namespace

TEST(JumpCommand, BallisticDisplacementAddsUpToTheCommand) {
  // d = |dp_xy| + |v_xy| * (t_f + k_r) with t_f = 2 vz / g and k_r the
  // Raibert gain (the re-centring over feet placed k_r v ahead), along the
  // commanded direction.
  const double kr = config::kFlight.raibert_gain;
  for (double deg = -180; deg < 180; deg += 7.5) {
    const double th = deg * M_PI / 180;
    for (double d : {0.0, 0.05, 0.1, 0.15}) {
      const jump::TakeoffTarget t = jump::mapJumpCommand({th, d, 0.0});
      ASSERT_TRUE(t.valid);
      EXPECT_FALSE(t.clamped) << deg << " " << d;
      EXPECT_NEAR(t.flight_time, 2 * t.v.z() / config::kRobot.gravity, 1e-12);
      const double landed = t.dp.head<2>().norm() + t.v.head<2>().norm() * (t.flight_time + kr);
      EXPECT_NEAR(landed, d, 1e-12);
      EXPECT_NEAR(t.landing.x(), d * std::cos(th), 1e-12);
      EXPECT_NEAR(t.landing.y(), d * std::sin(th), 1e-12);
      // The Raibert shift stays under its cap, so the model holds.
      EXPECT_LE(kr * t.v.head<2>().norm(), config::kFlight.max_placement_shift);
      if (d > 0) {
        // Along the direction, not across it.
        EXPECT_NEAR(std::atan2(t.dp.y(), t.dp.x()), std::atan2(std::sin(th), std::cos(th)), 1e-9);
        EXPECT_NEAR(std::atan2(t.v.y(), t.v.x()), std::atan2(std::sin(th), std::cos(th)), 1e-9);
      }
      EXPECT_TRUE(insideBox(t));
    }
  }
}

TEST(JumpCommand, EightDirectionsAtFifteenCentimetresAreReachable) {
  // Sideways is the tightest: 0.10 m push + 0.16 m/s * (t_f + k_r) must reach 0.15 m.
  for (int k = 0; k < 8; ++k) {
    const double th = k * M_PI / 4;
    EXPECT_GE(jump::reachAlong(th, config::kJump.takeoff_vz), 0.15) << k;
  }
  const double tf = 2 * config::kJump.takeoff_vz / config::kRobot.gravity + config::kFlight.raibert_gain;
  EXPECT_NEAR(jump::reachAlong(M_PI / 2, config::kJump.takeoff_vz), 0.10 + 0.16 * tf, 1e-12);
  EXPECT_NEAR(jump::reachAlong(0, config::kJump.takeoff_vz), 0.15 + 0.30 * tf, 1e-12);
}

TEST(JumpCommand, TooFarIsClampedToTheReachAndFlagged) {
  const jump::TakeoffTarget t = jump::mapJumpCommand({0.3, 5.0, 0.0});
  ASSERT_TRUE(t.valid);
  EXPECT_TRUE(t.clamped);
  EXPECT_TRUE(insideBox(t));
  EXPECT_NEAR(t.dp.head<2>().norm() + t.v.head<2>().norm() * (t.flight_time + config::kFlight.raibert_gain), t.reach_m,
              1e-12);
  EXPECT_NEAR(t.landing.head<2>().norm(), t.reach_m, 1e-12);
  const jump::TakeoffTarget y = jump::mapJumpCommand({0.0, 0.1, 10.0});
  EXPECT_TRUE(y.clamped);
  EXPECT_NEAR(y.push_yaw + y.takeoff_yaw_rate * y.flight_time, y.max_yaw, 1e-12);
}

TEST(JumpCommand, YawSplitsBetweenPushAndFlight) {
  const jump::TakeoffTarget t = jump::mapJumpCommand({0.0, 0.1, 0.3});
  ASSERT_TRUE(t.valid);
  EXPECT_NEAR(t.push_yaw + t.takeoff_yaw_rate * t.flight_time, 0.3, 1e-12);
  EXPECT_LE(std::abs(t.push_yaw), config::kJump.max_push_yaw + 1e-12);
  EXPECT_LE(std::abs(t.takeoff_yaw_rate), config::kJump.max_takeoff_yaw_rate + 1e-12);
}

TEST(JumpCommand, BadCommandsAreInvalid) {
  EXPECT_FALSE(jump::mapJumpCommand({NAN, 0.1, 0}).valid);
  EXPECT_FALSE(jump::mapJumpCommand({0, INFINITY, 0}).valid);
  EXPECT_FALSE(jump::mapJumpCommand({0, -0.1, 0}).valid);
  EXPECT_FALSE(jump::mapJumpCommand({0, 0.1, NAN}).valid);
}

