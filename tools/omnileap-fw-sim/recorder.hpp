// What omnileap-fw-sim does after every firmware tick, outside every stage's
// measurement (fw::LoopHooks::after_tick): for --timing, record each stage's
// cost, the tick, its jitter, the probe and the controller stages by jump
// phase; restart the hand-over after a fall of the model; step the built-in
// model (SimRig: hil/emulator on five in-process links); keep a back-to-back
// FIFO run under the kernel's RT throttling; and stop a --sim run once its
// program is done. Tools may allocate: the sample vectors are reserved
// before the run.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "firmware/app/firmware_app.hpp"
#include "hil/emulator/inproc_robot.hpp"
#include "hil/timing/counting_clock.hpp"
#include "platform/clock.hpp"
#include "platform/rt_throttle.hpp"
#include "drill.hpp"
#include "options.hpp"
#include "timing_report.hpp"

namespace omnileap::fwsim {

// The built-in model on the far ends of five in-process links.
using SimRig = hil::InProcRobot;

// After every tick: record the stage costs of this tick, then step the model.
struct Recorder {
  fw::FirmwareApp* app = nullptr;
  hil::ActuatorEmulator* emu = nullptr;
  platform::Clock* clock = nullptr;
  bool record = false;
  std::vector<int64_t> stage[fw::kNumStages];
  int64_t stage_max[fw::kNumStages] = {};
  int64_t stage_max_tick[fw::kNumStages] = {};  // measured tick (0-based) of each stage's max
  std::vector<int64_t> tick, jitter, model, probe;
  // The machine's floor after every tick, on the control thread (same core,
  // same priority): the lateness of a clock_nanosleep wake-up (cyclictest's
  // figure) next to the fixed-work probe.
  std::vector<int64_t> wake;
  // Every stage run over its budget, with the probe and wake-up of its tick
  // (first kMaxOverrunSamples kept; all counted in overrun_count).
  struct Overrun {
    int stage;
    uint64_t tick;
    int64_t run_ns, live_instructions, probe_ns, wake_ns;
  };
  static constexpr size_t kMaxOverrunSamples = 100000;
  std::vector<Overrun> overruns;
  uint64_t overrun_count = 0;
  // Live instruction counts per stage run (PMU, counting clock), when it counts.
  hil::timing::CountingClock* counting = nullptr;
  int64_t live_max[fw::kNumStages] = {};
  uint64_t live_runs[fw::kNumStages] = {};
  uint64_t live_mismatch = 0;  // ticks whose clock reads did not match the stages run
  int64_t tick_max = 0, tick_max_tick = 0, probe_max = 0, probe_max_tick = 0;
  std::atomic<uint64_t> progress{0};
  // The controller's three stages split by the controller phase they ran in
  // (the phase at the end of the tick), and phase entries over the whole run.
  static constexpr int kCtrlStages = 3;  // estimate, plan, control
  std::vector<int64_t> by_phase[kCtrlStages][6];
  int phase_entries[6] = {0, 0, 0, 0, 0, 0};
  int prev_phase = -1;
  // Normal --sim runs: stop once the program is done and the robot stood this long.
  long long stop_after_done_ticks = -1;
  long long done_ticks = 0;
  int program_size = 0;
  bool restart_on_safe = false;
  platform::RtBreather* breather = nullptr;
  std::atomic<bool>* stop = nullptr;  // set when a normal --sim run is done
  std::vector<std::string> safe_log;  // causes of the safe states that led to a restart (first 20)
  SimRig* rig = nullptr;
  Drill* drill = nullptr;  // --fault: applied before every model tick

  // Wires the recorder for a run of `o` and returns the ticks to run (0:
  // until *stop, which the hook sets once a --sim program is done). --timing
  // records (samples reserved here, before the run) and restarts after a fall.
  uint64_t setUp(const SimOptions& o, const fw::JumpProgram& program, fw::FirmwareApp* a, SimRig* r,
                 platform::Clock* c, std::atomic<bool>* stop_flag);
  void reserve(size_t n);
  // fw::LoopHooks::after_tick (ctx = this Recorder).
  static void hook(void* p);
  // The stage / tick / probe / model / by-phase parts of the --timing report.
  void fillReport(TimingReport& r);
};

}  // namespace omnileap::fwsim
