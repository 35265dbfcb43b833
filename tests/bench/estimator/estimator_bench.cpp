// Benchmark of the state estimators, one update() per 1 ms tick, on
// synthetic sensors of a body swaying over four fixed feet (joint angles
// from the leg IK, rates by central difference, loaded legs so touchdowns
// are confirmed):
//   kf_update_stance          KalmanEstimator::update, four feet in contact
//                             (28 scalar measurements), timed per call
//   kf_update_stance_batched  the same, per-call mean over batches of 100
//   kf_update_flight          no foot in contact (predict + re-anchor feet)
//   complementary_update      StateEstimator::update, four feet in contact,
//                             the estimator the Kalman filter would replace
// kf_update_stance and complementary_update are registered for callgrind.
#include <cmath>
#include <cstdio>
#include <vector>

#include "control/estimator/kalman_estimator.hpp"
#include "control/estimator/state_estimator.hpp"
#include "control/kinematics/leg_kinematics.hpp"
#include "tests/bench/harness/bench_harness.hpp"

using namespace omnileap;

namespace {

bool ik(int leg, const Vec3& foot_body, Vec3& q) {
  return kin::inverseKinematics(leg, foot_body, q) == kin::IkStatus::kOk;
}

// Body at p, velocity v, small roll/pitch, over fixed feet.
bool sample(const Vec3& p, const Vec3& v, double roll, double pitch, const Vec3 feet[4], SensorData& s) {
  const Quat o(Eigen::AngleAxisd(pitch, Vec3::UnitY()) * Eigen::AngleAxisd(roll, Vec3::UnitX()));
  const Mat3 R = o.toRotationMatrix();
  const double h = 1e-5;
  for (int leg = 0; leg < 4; ++leg) {
    Vec3 q, qp, qm;
    if (!ik(leg, R.transpose() * (feet[leg] - p), q) || !ik(leg, R.transpose() * (feet[leg] - p - v * h), qp) ||
        !ik(leg, R.transpose() * (feet[leg] - p + v * h), qm))
      return false;
    s.joints.q.segment<3>(3 * leg) = q;
    s.joints.qd.segment<3>(3 * leg) = (qp - qm) / (2.0 * h);
    const Mat3 J = kin::footJacobian(leg, q);
    s.joints.tau.segment<3>(3 * leg) = -J.transpose() * (R.transpose() * Vec3(0, 0, 22.0));
  }
  s.imu.orientation = o;
  s.imu.gyro = Vec3(0.01, -0.02, 0.0);
  s.imu.accel = R.transpose() * Vec3(0, 0, config::kRobot.gravity);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  bench::Runner run("control", argc, argv);
  const size_t n = run.count(100000);
  const size_t distinct = 1000;

  Vec3 feet[4];
  for (int leg = 0; leg < 4; ++leg) {
    feet[leg] = kin::footInBody(leg, Vec3(config::kStandJoint[0], config::kStandJoint[1], config::kStandJoint[2]));
    feet[leg].z() = 0.0;
  }
  std::vector<SensorData> sensors(distinct);
  for (size_t k = 0; k < distinct; ++k) {
    const double ph = 2.0 * M_PI * double(k) / double(distinct);
    const Vec3 p(0.03 * std::sin(ph), 0.02 * std::cos(2 * ph), 0.27 + 0.01 * std::sin(3 * ph));
    const Vec3 v(0.03 * std::cos(ph), -0.04 * std::sin(2 * ph), 0.03 * std::cos(3 * ph));
    if (!sample(p, v, 0.05 * std::sin(ph), 0.05 * std::cos(ph), feet, sensors[k])) {
      std::fprintf(stderr, "synthetic pose %zu out of the legs' reach\n", k);
      return 1;
    }
  }
  const bool stance[4] = {true, true, true, true};
  const bool air[4] = {false, false, false, false};

  est::KalmanEstimator kf;
  est::StateEstimator comp;
  kf.reset(sensors[0]);
  comp.reset(sensors[0]);
  size_t tick = 0;  // shared time base: every update sees dt = 1 ms
  auto next = [&]() -> SensorData {
    SensorData s = sensors[tick % distinct];
    s.time = double(++tick) * 1e-3;
    return s;
  };
  auto kf_stance = [&](size_t) {
    const SensorData s = next();
    kf.update(s, stance);
    bench::doNotOptimize(kf.state().v);
  };
  auto kf_flight = [&](size_t) {
    const SensorData s = next();
    kf.update(s, air);
    bench::doNotOptimize(kf.state().v);
  };
  auto comp_stance = [&](size_t) {
    const SensorData s = next();
    comp.update(s, stance);
    bench::doNotOptimize(comp.state().v);
  };
  run.instrStage("kf_update_stance", kf_stance);
  run.instrStage("complementary_update", comp_stance);
  if (run.handleInstrModes()) return 0;

  run.record("kf_update_stance", bench::timeEach(n, kf_stance));
  int slipping = 0;
  for (int leg = 0; leg < 4; ++leg) slipping += kf.footSlipping(leg);
  run.record("kf_update_stance_batched", bench::timeBatched(n / 100, 100, kf_stance));
  run.record("kf_update_flight", bench::timeEach(n, kf_flight));
  kf.reset(sensors[tick % distinct]);
  run.record("complementary_update", bench::timeEach(n, comp_stance));
  std::printf("  (synthetic stance: %d of 4 feet gated as slipping at the end, 0 expected)\n", slipping);
  return 0;
}
