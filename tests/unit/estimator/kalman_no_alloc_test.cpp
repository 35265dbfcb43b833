// The Kalman estimator never touches the heap: 10,000 updates through stance,
// flight and touchdown (every code path of update()) with the counting
// allocator armed. This file is the one of the binary that defines the
// global allocation functions (tests/counting_allocator/counting_allocator.hpp).
#include <gtest/gtest.h>

#include <vector>

#include "control/estimator/kalman_estimator.hpp"
#include "kalman_synthetic.hpp"
#include "tests/counting_allocator/counting_allocator.hpp"

using namespace omnileap;

TEST(KalmanEstimatorNoHeap, TenThousandUpdatesAllocateNothing) {
  Vec3 feet[4];
  kf_test::standingFeet(feet);
  // 500 distinct sensor samples of a body swaying over fixed feet, with the
  // legs loaded (25 N each) so that touchdowns get confirmed.
  std::vector<SensorData> samples;
  for (int k = 0; k < 500; ++k) {
    const double ph = 2.0 * M_PI * k / 500.0;
    const Vec3 p(0.03 * std::sin(ph), 0.02 * std::cos(ph), 0.27);
    const Vec3 v(0.03 * std::cos(ph), -0.02 * std::sin(ph), 0.0);
    SensorData s = kf_test::sensorsAt(p, v, Quat::Identity(), feet, 0.0);
    for (int leg = 0; leg < 4; ++leg) {
      const Mat3 J = kin::footJacobian(leg, s.joints.q.segment<3>(3 * leg));
      s.joints.tau.segment<3>(3 * leg) = -J.transpose() * Vec3(0, 0, 25.0);
    }
    samples.push_back(s);
  }
  est::KalmanEstimator e;
  e.reset(samples[0]);
  // Transitions the estimator itself reports (rear leg RR): the loop did go
  // through lift-off and confirmed touchdown, not just one path.
  int liftoffs = 0, touchdowns = 0;
  bool was_down = true;
  const long before = g_allocs.load();
  for (int k = 1; k <= 10000; ++k) {
    SensorData s = samples[size_t(k % 500)];
    s.time = k * 0.001;
    // 250 ticks stance, 50 ticks flight; the rear legs touch down 5 ms late.
    const int phase = k % 300;
    const bool air = phase >= 250;
    bool sched[4];
    for (int leg = 0; leg < 4; ++leg) sched[leg] = !air && !(leg >= 2 && phase < 5);
    e.update(s, sched);
    const bool down = e.state().contact[2];
    liftoffs += (was_down && !down);
    touchdowns += (!was_down && down);
    was_down = down;
  }
  const long after = g_allocs.load();
  EXPECT_EQ(after - before, 0);
  EXPECT_GT(liftoffs, 30);
  EXPECT_GT(touchdowns, 30);
  EXPECT_TRUE(e.state().p.allFinite());
}
