// The firmware's whole tick (all eight stages of firmware/app/stage_table.hpp,
// CAN encoding and decoding included) against the built-in model behind the
// emulated actuator boards and IMU on in-process buses: start-up, then the
// eight directions at 0.15 m, over and over.
//
// Two figures, because this machine is a shared VM whose wall-clock maxima
// are the hypervisor's (see the README's issue-5 section):
//   * wall time per tick (median, p99, max; the model's step is outside the
//     measurement), stage `firmware_tick` in build/bench/firmware.json;
//   * instructions per tick, every tick separately (--per-tick-instr FILE,
//     run under callgrind by tests/bench/run_bench.sh with collection
//     toggled around app.tick() only and one dump per tick). Instruction
//     counts do not depend on preemption, so their maximum over every phase
//     is the code's own worst tick: run_bench.sh writes its median, p99, max
//     and the phase of the max into firmware.json (`tick_instructions`).
#include <valgrind/callgrind.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "tests/bench/harness/bench_harness.hpp"
#include "firmware/app/firmware_app.hpp"
#include "hil/emulator/inproc_robot.hpp"
#include "platform/clock.hpp"

using namespace omnileap;

namespace {

struct Rig {
  hil::InProcRobot robot;  // the model behind the emulated boards, standing
  platform::MonotonicClock clock;
};

fw::AppConfig eightDirections() {
  fw::AppConfig cfg;
  char err[160];
  if (!fw::parseJumpProgram("0:0.15,45:0.15,90:0.15,135:0.15,180:0.15,-135:0.15,-90:0.15,-45:0.15", cfg.program,
                            err, sizeof err)) {
    std::fprintf(stderr, "jump program: %s\n", err);
    std::exit(2);
  }
  cfg.program.repeat = true;
  cfg.program.dwell_s = 0.3;
  // The model starts standing, not folded: a long zero-torque hold would let
  // it collapse (omnileap-fw-sim --sim does the same).
  cfg.startup.hold_ticks = 5;
  return cfg;
}

// What a tick was doing, for the per-tick table: the app's mode before
// start-up hands over, the controller's phase after.
const char* activity(const fw::FirmwareApp& app) {
  if (app.mode() == fw::AppMode::kStartup) return "startup";
  if (app.mode() == fw::AppMode::kFailed) return "failed";
  return jump::toString(app.controller().status().phase);
}

// Under callgrind every stage runs ~50x slower than its budget, so with the
// real clock the scheduler's overrun policy would (rightly) force the safe
// state. This clock moves 50 ns per read instead: every stage "takes" 50 ns,
// the firmware behaves as on a fast machine, and the count per tick loses
// only the vDSO clock_gettime's own instructions (two reads per stage).
class SteppingClock final : public platform::Clock {
 public:
  int64_t now_ns() override { return now_ += 50; }

 private:
  int64_t now_ = 0;
};

// --per-stage-instr: a dump at every clock read. The scheduler reads its
// clock once at the start of a tick and once after every stage that ran, so
// with collection on inside app.tick() only, the dumps of one tick are: the
// app's work before the scheduler ("pre"), each stage that ran (with the
// scheduler's bookkeeping of the stage before it), and the rest of the tick
// ("post", the dump after app.tick()).
class DumpingClock final : public platform::Clock {
 public:
  int64_t now_ns() override {
    CALLGRIND_DUMP_STATS;
    ++reads;
    return now_ += 50;
  }
  long reads = 0;

 private:
  int64_t now_ = 0;
};

// The program of omnileap-fw-sim --timing (tools/omnileap-fw-sim/options.cpp),
// so the profile and the timed run do the same work: every phase, the 500 Hz
// WBC, forward and back, long and short.
fw::AppConfig timingProgram() {
  fw::AppConfig cfg;
  char err[160];
  if (!fw::parseJumpProgram("0:0.15,180:0.15,0:0.08,180:0.08", cfg.program, err, sizeof err)) {
    std::fprintf(stderr, "jump program: %s\n", err);
    std::exit(2);
  }
  cfg.program.repeat = true;
  cfg.program.dwell_s = 0.3;
  cfg.startup.hold_ticks = 5;
  return cfg;
}

int perStageInstr(const char* path, long ticks) {
  static Rig rig;
  static DumpingClock clock;
  rig.robot.sim.resetStanding();
  static fw::FirmwareApp app(rig.robot.fw_side, clock, timingProgram());
  FILE* f = std::fopen(path, "w");
  if (!f) { std::perror(path); return 2; }
  std::fprintf(f, "# tick segment (one line per callgrind dump, same order)\n");
  const fw::Scheduler& s = app.scheduler();
  int64_t ideal = 0;
  for (long i = 0; i < ticks; ++i) {
    const long r0 = clock.reads;
    CALLGRIND_TOGGLE_COLLECT;
    ideal = app.tick(ideal);
    CALLGRIND_DUMP_STATS;
    CALLGRIND_TOGGLE_COLLECT;
    int ran = 0;
    for (int k = 0; k < s.stageCount(); ++k) ran += s.ranLastTick(k) ? 1 : 0;
    if (clock.reads - r0 != ran + 1) {
      std::fprintf(stderr, "tick %ld: %ld clock reads for %d stages: the dumps would not be the stages\n", i,
                   clock.reads - r0, ran);
      return 1;
    }
    std::fprintf(f, "%ld pre\n", i);
    for (int k = 0; k < s.stageCount(); ++k)
      if (s.ranLastTick(k)) std::fprintf(f, "%ld %s\n", i, s.stage(k).name);
    std::fprintf(f, "%ld post\n", i);
    rig.robot.emu.tick(1e-3);
  }
  std::fclose(f);
  if (app.mode() != fw::AppMode::kRun) {
    std::fprintf(stderr, "the run did not reach kRun: the figures would not be a jump run's\n");
    return 1;
  }
  std::printf("%ld ticks, %d jumps issued, %d restarts\n", ticks, app.jumpsIssued(), app.restarts());
  return 0;
}

int perTickInstr(const char* path, long ticks) {
  static Rig rig;
  static SteppingClock clock;
  rig.robot.sim.resetStanding();
  static fw::FirmwareApp app(rig.robot.fw_side, clock, eightDirections());
  FILE* f = std::fopen(path, "w");
  if (!f) { std::perror(path); return 2; }
  std::fprintf(f, "# tick activity (one line per callgrind dump, same order)\n");
  int64_t ideal = clock.now_ns();
  for (long i = 0; i < ticks; ++i) {
    const char* what = activity(app);  // the phase the tick starts in
    CALLGRIND_TOGGLE_COLLECT;
    ideal = app.tick(ideal);
    CALLGRIND_TOGGLE_COLLECT;
    CALLGRIND_DUMP_STATS;
    std::fprintf(f, "%ld %s\n", i, what);
    rig.robot.emu.tick(1e-3);
  }
  std::fclose(f);
  if (app.restarts() != 0 || app.mode() != fw::AppMode::kRun) {
    std::fprintf(stderr, "the run did not stay in kRun (restarts %d): the figures would not be a jump run's\n",
                 app.restarts());
    return 1;
  }
  std::printf("%ld ticks, %d jumps issued\n", ticks, app.jumpsIssued());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // --per-tick-instr FILE [TICKS] is this binary's own mode; everything else
  // is the shared harness's.
  if (argc >= 3 && std::strcmp(argv[1], "--per-tick-instr") == 0)
    return perTickInstr(argv[2], argc >= 4 ? std::atol(argv[3]) : 14000);
  if (argc >= 3 && std::strcmp(argv[1], "--per-stage-instr") == 0)
    return perStageInstr(argv[2], argc >= 4 ? std::atol(argv[3]) : 14000);
  if (argc >= 2 && (std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0)) {
    std::printf(
        "usage: fw_tick [--out FILE] [--count TICKS]   wall time of each firmware tick\n"
        "       fw_tick --per-tick-instr FILE [TICKS]  under callgrind (--collect-atstart=no\n"
        "                                              --combine-dumps=yes): one dump per tick,\n"
        "                                              FILE gets each tick's phase\n"
        "       fw_tick --per-stage-instr FILE [TICKS] under callgrind, the same options: one dump per\n"
        "                                              stage run (the program of omnileap-fw-sim\n"
        "                                              --timing); FILE names each dump's stage\n");
    return 0;
  }
  bench::Runner run("firmware", argc, argv);
  if (run.handleInstrModes()) return 0;
  static Rig rig;
  rig.robot.sim.resetStanding();
  static fw::FirmwareApp app(rig.robot.fw_side, rig.clock, eightDirections());
  const size_t n = run.count(60000);
  std::vector<double> all;
  std::map<std::string, std::vector<double>> by_phase;
  all.reserve(n);
  int64_t ideal = rig.clock.now_ns();
  // Each sample is app.tick() alone; the model's step runs outside it.
  for (size_t i = 0; i < n; ++i) {
    const char* what = activity(app);
    const int64_t a = bench::nowNs();
    ideal = app.tick(ideal);
    const int64_t b = bench::nowNs();
    all.push_back(double(b - a));
    by_phase[what].push_back(double(b - a));
    rig.robot.emu.tick(1e-3);
  }
  run.record("firmware_tick", bench::summarize(all));
  // Per phase, so that the per-tick instruction counts (all phases) can be
  // read as times: the WBC phases cost most.
  for (const auto& kv : by_phase) run.record("firmware_tick_" + kv.first, bench::summarize(kv.second));
  // STAND and LANDING alternate WBC ticks (500 Hz) with cheap ones, so their
  // median is either mode; the 75th percentile is the WBC ticks' median.
  for (const char* ph : {"STAND", "LANDING"}) {
    std::vector<double> v = by_phase[ph];
    if (v.empty()) continue;
    std::sort(v.begin(), v.end());
    run.recordValue(std::string("firmware_tick_") + ph + "_p75_ns", v[(v.size() * 3) / 4]);
  }
  run.recordValue("firmware_jumps_issued", app.jumpsIssued());
  run.recordValue("firmware_restarts", app.restarts());
  if (app.mode() != fw::AppMode::kRun || app.restarts() != 0) {
    std::fprintf(stderr, "fw_tick: the run left kRun (mode %s, restarts %d): not a jump run's figures\n",
                 fw::appModeName(app.mode()), app.restarts());
    return 1;
  }
  return 0;
}
