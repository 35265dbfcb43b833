// The jump controller on the built-in model, through sensors and actuator
// commands only: phase order, timing, landing, limits, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hil/closed_loop/jump_trial.hpp"

using namespace omnileap;

namespace {
hil::ClosedLoop& freshLoop() {
  static hil::ClosedLoop loop;
  loop.resetStanding();
  for (int i = 0; i < 200; ++i) loop.step();
  return loop;
}

struct PhaseRecorder final : hil::TickObserver {
  std::vector<jump::Phase> order;
  double max_abs_tau_ff_ratio = 0;
  void onTick(const hil::TickRecord& r) override {
    if (order.empty() || order.back() != r.phase) order.push_back(r.phase);
    for (int j = 0; j < 12; ++j)
      max_abs_tau_ff_ratio = std::max(max_abs_tau_ff_ratio, std::abs(r.tau_ff[j]) / config::kRobot.limits.tau_max[j % 3]);
  }
};
}  // namespace

TEST(JumpClosedLoop, StandsStillWithoutACommand) {
  hil::ClosedLoop& loop = freshLoop();
  const Vec3 p0 = loop.sim().truth().position;
  for (int i = 0; i < 1000; ++i) loop.step();
  EXPECT_EQ(loop.controller().status().phase, jump::Phase::kStand);
  EXPECT_LT((loop.sim().truth().position - p0).norm(), 0.01);
  EXPECT_FALSE(loop.sim().contacts().body_contact_since_reset);
  // Feet carry the weight.
  double fz = 0;
  for (const auto& f : loop.sim().contacts().foot_force_world) fz += f.z();
  EXPECT_NEAR(fz, config::kSrb.mass * config::kRobot.gravity, 0.05 * config::kSrb.mass * config::kRobot.gravity);
}

TEST(JumpClosedLoop, ForwardJumpGoesThroughEveryPhaseInOrderAndLands) {
  hil::ClosedLoop& loop = freshLoop();
  PhaseRecorder rec;
  loop.setObserver(&rec);
  const hil::JumpResult r = hil::runJumpTrial(loop, {0.0, 0.15, 0.0});
  loop.setObserver(nullptr);
  ASSERT_TRUE(r.accepted);
  // The command is taken on the first tick, so the observer starts in PREPARE.
  const std::vector<jump::Phase> want = {jump::Phase::kPrepare, jump::Phase::kPush,
                                         jump::Phase::kFlight, jump::Phase::kLanding, jump::Phase::kStand};
  EXPECT_EQ(rec.order, want);
  EXPECT_TRUE(r.lifted_off);
  EXPECT_TRUE(r.touched_down);
  EXPECT_FALSE(r.body_contact);
  EXPECT_LT(r.pushoff_s, 0.5);  // the paper: push under 0.5 s
  EXPECT_GT(r.flight_s, 0.1);
  EXPECT_GT(r.achieved.x(), 0.075);  // it went forward
  EXPECT_LT(std::abs(r.achieved.y()), 0.05);
  EXPECT_LE(rec.max_abs_tau_ff_ratio, 1.0 + 1e-12);  // no feed-forward beyond the limit
  EXPECT_TRUE(r.success) << "roll " << r.max_abs_roll_deg << " pitch " << r.max_abs_pitch_deg << " speed "
                         << r.end_speed;
}

// The pitch after touchdown comes from the angular momentum the robot
// leaves the ground with (it is conserved in flight). With the push's
// attitude reference turning with the momentum-compensation rate and the
// stiff attitude PD, the nominal robot lands 2-4 deg nose-up in these
// directions (with a level attitude reference it landed 11-13.4 deg
// nose-up; with no compensation 10.3-11.4 deg). Sideways the legs swing back in
// flight and the body lands rolled 9.9 deg: the roll bound is 12 deg, short
// of the 15 deg failure limit.
TEST(JumpClosedLoop, NominalJumpsLandWithinTenDegreesOfPitch) {
  const double dirs[] = {0.0, M_PI, 0.75 * M_PI, 0.5 * M_PI};  // front, back, rear-left, left
  for (double d : dirs) {
    hil::ClosedLoop& loop = freshLoop();
    const hil::JumpResult r = hil::runJumpTrial(loop, {d, 0.15, 0.0});
    ASSERT_TRUE(r.accepted);
    EXPECT_TRUE(r.success) << "direction " << d;
    EXPECT_LT(r.max_abs_pitch_deg, 10.0) << "direction " << d;
    EXPECT_LT(r.max_abs_roll_deg, 12.0) << "direction " << d;
  }
}

TEST(JumpClosedLoop, CommandsAreRefusedOutsideStand) {
  hil::ClosedLoop& loop = freshLoop();
  ASSERT_TRUE(loop.command({0.0, 0.1, 0.0}));
  EXPECT_FALSE(loop.command({0.0, 0.1, 0.0}));  // one pending already
  for (int i = 0; i < 300; ++i) loop.step();
  EXPECT_NE(loop.controller().status().phase, jump::Phase::kStand);
  EXPECT_FALSE(loop.command({1.0, 0.1, 0.0}));
}

TEST(JumpClosedLoop, NanSensorGoesSafeAndStaysThereUntilReset) {
  hil::ClosedLoop& loop = freshLoop();
  jump::JumpController ctrl;
  SensorData s = loop.sim().sensors();
  ctrl.reset(s);
  ActuatorCommand out;
  s.imu.gyro.x() = NAN;
  ctrl.tick(s, out);
  EXPECT_EQ(ctrl.status().phase, jump::Phase::kSafe);
  EXPECT_EQ(ctrl.status().safe_reason, jump::SafeReason::kNonFiniteSensor);
  for (const auto& j : out.joint) {
    EXPECT_EQ(j.kp, 0.0);
    EXPECT_EQ(j.tau_ff, 0.0);
    EXPECT_TRUE(std::isfinite(j.kd));
  }
  // Good data again does not leave SAFE by itself.
  s = loop.sim().sensors();
  for (int k = 0; k < 10; ++k) ctrl.tick(s, out);
  EXPECT_EQ(ctrl.status().phase, jump::Phase::kSafe);
  EXPECT_FALSE(ctrl.command({0, 0.1, 0}));
  ctrl.reset(s);
  EXPECT_EQ(ctrl.status().phase, jump::Phase::kStand);
}

TEST(JumpClosedLoop, GarbageSensorsNeverProduceANonFiniteCommand) {
  hil::ClosedLoop& loop = freshLoop();
  jump::JumpController ctrl;
  ctrl.reset(loop.sim().sensors());
  ActuatorCommand out;
  const double bad[] = {NAN, INFINITY, -INFINITY, 1e300, -1e300};
  for (double b : bad) {
    for (int field = 0; field < 40; ++field) {
      SensorData s = loop.sim().sensors();
      if (field < 12) s.joints.q[field] = b;
      else if (field < 24) s.joints.qd[field - 12] = b;
      else if (field < 36) s.joints.tau[field - 24] = b;
      else if (field == 36) s.imu.orientation.w() = b;
      else if (field == 37) s.imu.accel.z() = b;
      else if (field == 38) s.imu.gyro.y() = b;
      else s.time = b;
      ctrl.reset(loop.sim().sensors());
      ctrl.tick(s, out);
      for (const auto& j : out.joint) {
        ASSERT_TRUE(std::isfinite(j.q_ref) && std::isfinite(j.qd_ref) && std::isfinite(j.kp) &&
                    std::isfinite(j.kd) && std::isfinite(j.tau_ff));
      }
    }
  }
}

// The firmware runs the controller as three scheduler stages (estimate, plan,
// control). A shadow controller driven by the stages in the firmware's order,
// fed the same sensors as the loop's own (which uses tick()), must command
// bit-identical outputs on every tick of a whole jump: the split changes
// nothing but where the work is timed. Two more shadows, one that never runs
// plan and one that runs control before estimate, must differ from tick():
// the comparison is fine enough to see a stage skipped or moved, so the
// equality above is not vacuous.
TEST(JumpClosedLoop, StagesInSequenceEqualTick) {
  hil::ClosedLoop& loop = freshLoop();
  // All controllers start from the same reset on the same sensors.
  loop.resetStanding();
  static jump::JumpController shadow, no_plan, control_first;
  for (jump::JumpController* c : {&shadow, &no_plan, &control_first})
    c->reset(loop.sim().sensors(), loop.sim().truth().position.x(), loop.sim().truth().position.y());
  const jump::JumpCommand cmd{M_PI / 4, 0.15, 0.0};  // front-left
  ASSERT_TRUE(loop.command(cmd));
  for (jump::JumpController* c : {&shadow, &no_plan, &control_first}) ASSERT_TRUE(c->command(cmd));
  auto differs = [](const ActuatorCommand& x, const ActuatorCommand& y) {
    int n = 0;
    for (int j = 0; j < kNumJoints; ++j) {
      const JointCommand &a = x.joint[j], &b = y.joint[j];
      n += a.q_ref != b.q_ref || a.qd_ref != b.qd_ref || a.kp != b.kp || a.kd != b.kd || a.tau_ff != b.tau_ff;
    }
    return n;
  };
  int mismatches = 0, no_plan_diff = 0, control_first_diff = 0;
  std::vector<jump::Phase> seen;
  for (int k = 0; k < 2500; ++k) {
    const SensorData s = loop.sim().sensors();
    ActuatorCommand out{}, out_np{}, out_cf{};
    if (shadow.estimateStage(s)) shadow.planStage(s);
    shadow.controlStage(s, out);
    no_plan.estimateStage(s);
    no_plan.controlStage(s, out_np);
    control_first.controlStage(s, out_cf);
    if (control_first.estimateStage(s)) control_first.planStage(s);
    loop.step();
    const ActuatorCommand& ref = loop.lastCommand();
    mismatches += differs(out, ref);
    no_plan_diff += differs(out_np, ref);
    control_first_diff += differs(out_cf, ref);
    if (seen.empty() || seen.back() != shadow.status().phase) seen.push_back(shadow.status().phase);
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(no_plan_diff, 0) << "skipping plan went unnoticed";
  EXPECT_GT(control_first_diff, 0) << "control before estimate went unnoticed";
  // The run went through the whole jump, so every stage path was compared.
  EXPECT_GE(seen.size(), 5u);
  EXPECT_EQ(shadow.status().jumps_landed, 1);
}
