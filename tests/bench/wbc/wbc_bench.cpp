// Benchmark of the landing WBC: one LandingWbc::compute() (mass matrix, bias
// forces, 4 foot Jacobians and bias accelerations, task accelerations, the
// 12 x 20 force QP, joint torques) on random landing-like states.
//
//   wbc_bench [--out FILE] [--count N]    stages wbc_tick (the default
//                                         controller) and wbc_tick_clamp_only
//                                         (torque_limits_in_qp = false), 100000 calls each
//   wbc_bench --list-instr | --instr STAGE --reps N
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "control/wbc/landing_wbc.hpp"
#include "tests/bench/harness/bench_harness.hpp"

using namespace omnileap;

namespace {

// A fixed pool of inputs (generated before timing): tilted up to 0.3 rad,
// descending up to 3 m/s, spinning up to 3 rad/s, joints +-0.3 rad around
// the stand posture at up to 10 rad/s, each foot in contact with p = 0.8.
std::vector<wbc::WbcInput> makeInputs(size_t n) {
  std::mt19937 rng(20240601);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  wbc::LandingWbc wbc;
  std::vector<wbc::WbcInput> v(n);
  for (auto& in : v) {
    dyn::RobotState& s = in.state;
    s.orientation = Quat(Eigen::AngleAxisd(M_PI * u(rng), Vec3::UnitZ()) *
                         Eigen::AngleAxisd(0.3 * u(rng), Vec3::UnitY()) *
                         Eigen::AngleAxisd(0.3 * u(rng), Vec3::UnitX()));
    s.position = Vec3(u(rng), u(rng), 0.22 + 0.08 * u(rng));
    s.omega_body = 3.0 * Vec3(u(rng), u(rng), u(rng));
    s.v_body = Vec3(1.5 * u(rng), u(rng), -1.5 + 1.5 * u(rng));
    for (int j = 0; j < kNumJoints; ++j) {
      s.q(j) = config::kStandJoint[j % 3] + 0.3 * u(rng);
      s.qd(j) = 10.0 * u(rng);
    }
    for (bool& c : in.contact) c = (rng() % 5) != 0;
    in.ref = wbc::landingReference(wbc.model(), s, in.contact);
  }
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  bench::Runner run("control", argc, argv);
  const size_t n = run.count(100000);
  const std::vector<wbc::WbcInput> inputs = makeInputs(run.instrMode() || run.listing() ? 1024 : std::min<size_t>(n, 8192));
  wbc::LandingWbc wbc;
  wbc::WbcOutput out;
  auto tick = [&](size_t i) {
    wbc.compute(inputs[i % inputs.size()], out);
    bench::doNotOptimize(out);
  };
  // The same without the torque-limit rows (12 x 20 QP, torques clamped after).
  config::WbcParams clamp_params = config::kWbc;
  clamp_params.torque_limits_in_qp = false;
  wbc::LandingWbc wbc_clamp(clamp_params);
  auto tick_clamp = [&](size_t i) {
    wbc_clamp.compute(inputs[i % inputs.size()], out);
    bench::doNotOptimize(out);
  };
  run.instrStage("wbc_tick", tick);
  run.instrStage("wbc_tick_clamp_only", tick_clamp);
  if (run.handleInstrModes()) return 0;

  size_t ok = 0, fallback = 0, saturated = 0;
  for (size_t i = 0; i < inputs.size(); ++i) {
    const wbc::WbcStatus st = wbc.compute(inputs[i], out);
    ok += st == wbc::WbcStatus::kOk;
    fallback += st == wbc::WbcStatus::kQpFallback;
    saturated += out.torque_saturated;
  }
  std::printf("wbc_bench: %zu inputs: %zu ok, %zu fallback, %zu with a clamped torque\n", inputs.size(), ok,
              fallback, saturated);
  size_t torque_rows = 0;
  for (size_t i = 0; i < inputs.size(); ++i) {
    wbc.compute(inputs[i], out);
    torque_rows += out.torque_rows;
  }
  std::printf("wbc_bench: torque-limited QP used on %zu of %zu\n", torque_rows, inputs.size());
  run.record("wbc_tick", bench::timeEach(n, tick));
  run.record("wbc_tick_clamp_only", bench::timeEach(n, tick_clamp));
  run.recordValue("wbc_fallback_fraction", double(fallback) / double(inputs.size()));
  return 0;
}
