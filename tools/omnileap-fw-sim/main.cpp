// omnileap-fw-sim: the robot firmware (the firmware/ libraries of the robot
// binary omnileap-fw) on the host against the built-in model (hil/emulator
// over five in-process CAN links), for runs of a jump program (--sim) and
// for --timing, which measures every stage of the full pipeline (recorder,
// timing_report). The model is stepped after every tick, outside the
// firmware's stages (Recorder::hook). Options: options.cpp.
#include <signal.h>

#include <atomic>
#include <memory>

#include "firmware/app/firmware_app.hpp"
#include "firmware/runtime/clock_choice.hpp"
#include "firmware/runtime/control_thread.hpp"
#include "firmware/runtime/log_header.hpp"
#include "omnileap_config.hpp"
#include "firmware/runtime/logger.hpp"
#include "firmware/runtime/run_summary.hpp"
#include "platform/output_file.hpp"
#include "code_profile.hpp"
#include "drill.hpp"
#include "hil/timing/counting_clock.hpp"
#include "hil/timing/pmu.hpp"
#include "options.hpp"
#include "recorder.hpp"
#include "timing_run.hpp"

using namespace omnileap;
using namespace omnileap::fwsim;

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }

const char* const kSimNames[fw::kLogBusNames] = {"sim0", "sim1", "sim2", "sim3", "sim4"};

}  // namespace

int main(int argc, char** argv) {
  platform::captureStdoutErrors("omnileap-fw-sim");
  const fwrt::Cli cli("omnileap-fw-sim", argc, argv);
  // First: a Ctrl-C / SIGTERM during the set-up also ends the run cleanly (the loop
  // sees the flag before its first tick) instead of killing the process.
  signal(SIGINT, onSignal);
  signal(SIGTERM, onSignal);
  const SimOptions o = parseSimArgs(cli);
  const fwrt::RunOptions& ro = o.run;
  const bool timing = o.timing > 0;

  fw::JumpProgram program;
  loadSimProgram(cli, o, program);
  auto rig = std::make_unique<SimRig>();
  can::CanBus* buses[fw::kIoBuses];
  for (int b = 0; b < fw::kIoBuses; ++b) buses[b] = rig->fw_side[b];
  fwrt::ClockChoice clocks;
  clocks.choose(ro.tsc, cli.prog());
  // --timing: the verdict's inputs, read before the run (a bad profile costs
  // no measurement); where the PMU counts, the firmware's clock also reads
  // the instruction counter at every stage boundary.
  CodeProfile profile;
  if (!o.code_instr.empty()) {
    std::string err;
    if (!readCodeProfile(o.code_instr, profile, err)) cli.fail("--code-instr: %s", err.c_str());
  }
  const hil::timing::PmuStatus pmu = timing ? hil::timing::probePmu() : hil::timing::PmuStatus{};
  static hil::timing::CountingClock fw_clock(clocks.clock(), pmu.available);

  static fw::LogRings rings;  // ~1.5 MB, static: never on the heap of the loop
  // The built-in model starts standing (settled on its feet), not lying
  // folded like the real robot: the full 200 ms zero-torque hold would let
  // it collapse until the knees pass their 2.8 rad limit and the start-up
  // refuses the posture. A 5-tick hold still reads the posture; the
  // stand-up and settle run as on the robot.
  const fw::AppConfig cfg = fwrt::appConfig(cli, ro, program, &rings, 5);
  fwrt::Logger logger(rings, kSimNames);
  // Lockstep with the model: every frame is stamped tick x 1 ms, so the
  // traffic log is the same file every time the same command runs.
  static char header[fwrt::kLogHeaderCap];
  fwrt::formatLogHeader(cli, ro, true, 5, header, sizeof header);
  logger.setHeader(header);
  logger.setTickStamps(config::kTiming.period_ns);
  if (ro.logging()) fwrt::startLogging(cli, logger, ro.log_can, ro.log_csv, ro.no_rt ? -1 : fwrt::otherCpu(ro.cpu));
  auto app = std::make_unique<fw::FirmwareApp>(buses, fw_clock, cfg);

  const bool paced = timing ? o.paced : !o.fast;
  Recorder rec;
  const uint64_t ticks = rec.setUp(o, program, app.get(), rig.get(), &clocks.clock(), &g_stop);
  rec.counting = &fw_clock;
  auto drill = std::make_unique<Drill>();
  if (o.faults.size() > 0) {
    drill->faults = o.faults;
    rig->emu.setCommandObserver(&Drill::onCommand, drill.get());
    rec.drill = drill.get();
  }
  auto run = std::make_unique<fwrt::ControlRun>();
  fwrt::configureControl(*run, cli.prog(), ro, *app, clocks.clock(), ticks, paced, &g_stop);
  run->hooks.after_tick = &Recorder::hook;
  run->hooks.ctx = &rec;
  HostRun host(o, rec, paced, o.code_instr.empty() ? nullptr : &profile, &pmu);
  {
    std::string err;
    if (!host.openOutputs(err)) cli.fail("%s", err.c_str());
  }
  host.start(*run);
  const int64_t t0 = platform::monotonicNs();
  pthread_t control;
  if (!fwrt::startControl(*run, &control)) cli.fail("cannot start the control thread");
  host.watch(*run, ticks);
  fwrt::joinControl(control);
  const double wall_s = double(platform::monotonicNs() - t0) * 1e-9;
  host.finish(*run);
  if (ro.logging()) logger.stop();

  const int rc = fwrt::reportOutcome(cli.prog(), *app, !timing);
  const int log_rc = ro.logging() ? fwrt::reportLogs(cli.prog(), logger, *app, ro.log_lossy_ok) : 0;
  if (!timing) {
    if (drill->active()) drill->report(cli.prog(), *app);
    fwrt::printRunSummary(cli.prog(), *app, run->ran, wall_s, ro.tick_us > 0, ro.no_overrun_safe);
    return platform::finishStdout(cli.prog(), fwrt::combineExit(rc, log_rc));
  }
  return platform::finishStdout(cli.prog(), fwrt::combineExit(host.report(*app, *run, clocks.name(), rc), log_rc));
}
