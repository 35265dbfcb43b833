// The closed loop's speed: controller + model per simulated millisecond, and
// the real-time factor (simulated seconds per wall second) over a run of
// jumps in eight directions, on one core.
#include <cmath>

#include "hil/closed_loop/jump_trial.hpp"
#include "tests/bench/harness/bench_harness.hpp"

using namespace omnileap;

int main(int argc, char** argv) {
  bench::Runner run("sim", argc, argv);
  static hil::ClosedLoop loop;
  // The reset (which settles the model for a few hundred steps) happens
  // before the counted calls in every mode, so the instruction count
  // (difference of two runs with 0 and R calls) is the tick's alone; with
  // make bench's R = 200 those ticks are standing ones (WBC every 2nd tick).
  loop.resetStanding();
  run.instrStage("closed_loop_tick", [&](size_t i) {
    if (i % 2500 == 300) loop.command({double(i % 8) * M_PI / 4, 0.12, 0.0});
    loop.step();
  });
  if (run.handleInstrModes()) return 0;

  std::printf("closed loop (controller + model), one core\n");
  const size_t jumps = run.count(16);
  loop.resetStanding();
  // Per-tick cost over repeated jumps.
  size_t tick = 0;
  run.record("closed_loop_tick", bench::timeEach(jumps * 2500, [&](size_t) {
               if (tick % 2500 == 300) loop.command({double((tick / 2500) % 8) * M_PI / 4, 0.12, 0.0});
               loop.step();
               ++tick;
             }));
  // Real-time factor over whole jump trials.
  loop.resetStanding();
  const int64_t t0 = bench::nowNs();
  double simulated = 0.0;
  int ok = 0;
  for (size_t k = 0; k < jumps; ++k) {
    const double before = loop.time();
    const hil::JumpResult r = hil::runJumpTrial(loop, {double(k % 8) * M_PI / 4, 0.12, 0.0});
    simulated += loop.time() - before;
    ok += r.success;
    if (!r.success) {
      simulated += 0.0;
      loop.resetStanding();
    }
  }
  const double wall = double(bench::nowNs() - t0) * 1e-9;
  run.recordValue("closed_loop_real_time_factor", simulated / wall);
  run.recordValue("closed_loop_jumps_succeeded", ok);
  return 0;
}
