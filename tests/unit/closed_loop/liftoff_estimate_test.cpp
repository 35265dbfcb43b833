// The velocity the push is closed on, at lift-off, on plants whose feet the
// controller has wrong: point-like feet (the controller assumes 0.0202 m
// spheres, so its rolling odometry is off by 2 cm x the shank rate, like a
// foot slipping ~9 mm through a forward push) on ground of friction 0.4
// (the far feet of a diagonal push slide). The estimate refers to the time
// stamp of its sensor sample, so it is compared with the model's truth at
// that time (JumpResult::liftoff_v_true_at_sample). With the leg odometry
// blended in at 0.005 per tick in the push, the randomised sweeps read
// feet under 8 mm 0.025 m/s wrong (median); the accelerometer carrying the
// push (kEstimator.push_velocity_gain) keeps it within 0.02 m/s.
#include <gtest/gtest.h>

#include <cmath>

#include "hil/closed_loop/draw_trial.hpp"

using namespace omnileap;

namespace {
hil::JumpResult jumpOnPointFeet(double deg, double dist, double mu) {
  hil::RobotDraw d = hil::nominalDraw(deg * M_PI / 180.0, dist);
  d.foot_radius = 0.0;
  d.mu = mu;
  hil::ClosedLoop loop(hil::plantSimConfig(d), hil::plantRobot(d));
  return hil::runDrawTrial(loop, d);
}
}  // namespace

TEST(LiftoffEstimate, WithinTwoCentimetresPerSecondOnFeetTheControllerHasWrong) {
  struct Case {
    double deg, dist, mu;
  };
  const Case cases[] = {{0, 0.15, 0.6}, {180, 0.2, 0.6}, {45, 0.15, 0.4}, {-135, 0.15, 0.4}, {90, 0.12, 0.4}};
  for (const Case& c : cases) {
    const hil::JumpResult r = jumpOnPointFeet(c.deg, c.dist, c.mu);
    ASSERT_TRUE(r.lifted_off) << c.deg;
    const double err = (r.liftoff_v_est - r.liftoff_v_true_at_sample).norm();
    EXPECT_LT(err, 0.02) << c.deg << " deg " << c.dist << " m, mu " << c.mu;
    // The truth at the sample is a different instant from the truth at the
    // end of the tick: they differ by the body's acceleration over one tick
    // at least (~g at lift-off), so the test is not comparing a value with
    // itself.
    EXPECT_GT((r.liftoff_v_true - r.liftoff_v_true_at_sample).norm(), 0.005) << c.deg;
    std::printf("%6.0f deg %.2f m mu %.1f: |v_est - v_true(sample)| %.4f m/s, |v_est - v_true(tick end)| %.4f m/s\n", c.deg,
                c.dist, c.mu, err, (r.liftoff_v_est - r.liftoff_v_true).norm());
  }
}
