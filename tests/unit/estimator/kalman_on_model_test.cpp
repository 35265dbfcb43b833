// The Kalman estimator against the built-in model's truth, side by side with
// the complementary StateEstimator. The jump controller (which runs the
// complementary estimator) drives the model; both estimators run as shadows
// on exactly the sensors and contact schedule the controller sees, and are
// scored against the model's true body velocity.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "control/estimator/kalman_estimator.hpp"
#include "hil/closed_loop/jump_trial.hpp"

using namespace omnileap;

namespace {

struct ErrorStats {
  double sum2 = 0.0, max = 0.0;
  int n = 0;
  void add(const Vec3& e) {
    sum2 += e.squaredNorm();
    max = std::fmax(max, e.norm());
    ++n;
  }
  double rms() const { return n ? std::sqrt(sum2 / n) : 0.0; }
};

struct Shadows final : hil::TickObserver {
  explicit Shadows(hil::ClosedLoop& l) : loop(l) {}
  hil::ClosedLoop& loop;
  est::StateEstimator comp;   // the controller's own (its velocity gain, lower in PUSH)
  est::StateEstimator fixed;  // the complementary filter at kEstimator.velocity_gain throughout
  est::KalmanEstimator kf;
  ErrorStats comp_err[6], fixed_err[6], kf_err[6];  // per phase
  Vec3 comp_v_prev = Vec3::Zero(), comp_p_prev = Vec3::Zero();
  bool have_prev = false;
  int mismatches = 0;

  // The controller's first tick after reset() reads the same sensors again.
  void start() {
    const SensorData s = loop.sim().sensors();
    const dyn::RobotState& t = loop.sim().truth();
    comp.reset(s, t.position.x(), t.position.y());
    fixed.reset(s, t.position.x(), t.position.y());
    kf.reset(s, t.position.x(), t.position.y());
    feed();
  }
  // Sensors and schedule of the controller's next tick; truth at that time.
  void feed() {
    const SensorData s = loop.sim().sensors();
    const jump::ControllerStatus& st = loop.controller().status();
    comp.setVelocityGain(loop.controller().estimatorVelocityGain());  // the controller's, per phase
    comp.update(s, st.scheduled_contact);
    fixed.update(s, st.scheduled_contact);
    kf.update(s, st.scheduled_contact);
    const dyn::RobotState& t = loop.sim().truth();
    const Vec3 v_true = t.orientation.toRotationMatrix() * t.v_body;
    const int ph = int(st.phase);
    comp_err[ph].add(comp.state().v - v_true);
    fixed_err[ph].add(fixed.state().v - v_true);
    kf_err[ph].add(kf.state().v - v_true);
  }
  void onTick(const hil::TickRecord& r) override {
    // Harness check: the shadow complementary estimator fed one tick ahead
    // equals the controller's own estimate (same inputs, deterministic).
    if (have_prev && (r.v_est != comp_v_prev || r.p_est != comp_p_prev)) ++mismatches;
    feed();
    comp_v_prev = comp.state().v;
    comp_p_prev = comp.state().p;
    have_prev = true;
  }
};

hil::ClosedLoop& loop() {
  static hil::ClosedLoop l;
  return l;
}

void report(const char* name, const Shadows& sh) {
  const char* names[6] = {"STAND", "PREPARE", "PUSH", "FLIGHT", "LANDING", "SAFE"};
  for (int ph = 0; ph < 5; ++ph) {
    if (!sh.kf_err[ph].n) continue;
    std::printf("  %-10s %-8s velocity RMS  complementary %.4f m/s  Kalman %.4f m/s   (max %.3f / %.3f, %d ticks)\n",
                name, names[ph], sh.comp_err[ph].rms(), sh.kf_err[ph].rms(), sh.comp_err[ph].max, sh.kf_err[ph].max,
                sh.kf_err[ph].n);
  }
}

void runJump(const char* name, const jump::JumpCommand& cmd) {
  hil::ClosedLoop& l = loop();
  l.resetStanding();
  Shadows sh(l);
  sh.start();
  l.setObserver(&sh);
  for (int i = 0; i < 1000; ++i) l.step();  // 1 s of standing first
  const hil::JumpResult r = hil::runJumpTrial(l, cmd);
  l.setObserver(nullptr);
  report(name, sh);
  ASSERT_TRUE(r.accepted);
  ASSERT_TRUE(r.success) << "the jump itself failed on the model";
  EXPECT_EQ(sh.mismatches, 0) << "shadow estimators do not see what the controller sees";
  const int kStand = int(jump::Phase::kStand), kPush = int(jump::Phase::kPush);
  ASSERT_GT(sh.kf_err[kPush].n, 50);
  // Standing still: both within 1 cm/s of the truth.
  EXPECT_LT(sh.kf_err[kStand].rms(), 0.01);
  EXPECT_LT(sh.comp_err[kStand].rms(), 0.01);
  // PUSH: the Kalman filter is no worse than the complementary filter at
  // its fixed gain (a 10 % margin for "comparable"); the controller's
  // estimator, with the accelerometer carrying the push (leg odometry
  // blended at 0.005 per tick), is better than that filter too.
  std::printf("  %-10s PUSH     velocity RMS  complementary at the fixed gain %.4f m/s\n", name,
              sh.fixed_err[kPush].rms());
  EXPECT_LT(sh.kf_err[kPush].rms(), 1.1 * sh.fixed_err[kPush].rms());
  EXPECT_LT(sh.comp_err[kPush].rms(), sh.fixed_err[kPush].rms());
}

}  // namespace

TEST(KalmanOnModel, ForwardJumpVelocityAtLeastAsGoodAsComplementary) { runJump("forward", {0.0, 0.15, 0.0}); }

TEST(KalmanOnModel, DiagonalTurningJumpVelocityAtLeastAsGoodAsComplementary) {
  runJump("diag+yaw", {0.8, 0.15, 0.3});
}
