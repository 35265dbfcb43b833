// The host-only parts of an omnileap-fw-sim run around the firmware's
// control thread (firmware/runtime/control_thread.hpp): the --stress load on
// the other core, the RT-throttling breather of a back-to-back SCHED_FIFO
// run, the --timing progress on stderr, and the timing report with its exit
// status (0, 1 start-up failed, 3 over budget; with a --code-instr profile
// the verdict's: 0 code fits, 5 machine limited, 1 code over).
#pragma once

#include <atomic>
#include <string>
#include <thread>

#include "firmware/runtime/control_thread.hpp"
#include "code_profile.hpp"
#include "hil/timing/pmu.hpp"
#include "host_load.hpp"
#include "options.hpp"
#include "platform/output_file.hpp"
#include "platform/rt_throttle.hpp"
#include "recorder.hpp"

namespace omnileap::fwsim {

class HostRun {
 public:
  // prof: the --code-instr profile (null: no verdict); pmu: what probePmu() found.
  HostRun(const SimOptions& o, Recorder& rec, bool paced, const CodeProfile* prof = nullptr,
          const hil::timing::PmuStatus* pmu = nullptr);
  // --json: the file created (under a temporary name, platform::OutputFile)
  // before the run, so an unwritable path costs no measurement. false: err.
  bool openOutputs(std::string& err);
  // Before the control thread: the machine's lost time so far, the --stress
  // thread (from this unpinned, SCHED_OTHER thread: one spawned by the pinned
  // control thread would inherit its one-CPU affinity), and the breather
  // hook of `run`.
  void start(fwrt::ControlRun& run);
  // While the control thread runs (--timing): this thread on the other core,
  // progress every 10 % of runs of 10000 ticks or more.
  void watch(const fwrt::ControlRun& run, uint64_t ticks);
  // After the control thread: the machine's lost time, the throttling note,
  // the stress thread stopped.
  void finish(const fwrt::ControlRun& run);
  // The --timing report (stdout, --json) and the exit status.
  int report(const fw::FirmwareApp& app, const fwrt::ControlRun& run, const char* clock_name, int rc);

 private:
  static void onControlStart(void* self, bool fifo);

  const SimOptions& o_;
  Recorder& rec_;
  const CodeProfile* prof_;
  hil::timing::PmuStatus pmu_;
  bool paced_;
  platform::RtBandwidth bw_;
  platform::RtBreather breather_;
  CpuLost lost0_, lost1_;
  std::thread stress_;
  std::atomic<bool> stress_stop_{false};
  std::atomic<int> stress_cpu_{-1};
  std::string throttle_note_;
  platform::OutputFile json_;
};

}  // namespace omnileap::fwsim
