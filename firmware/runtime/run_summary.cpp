#include "firmware/runtime/run_summary.hpp"

#include <cstdio>

#include "firmware/runtime/describe.hpp"

namespace omnileap::fwrt {

int reportOutcome(const char* prog, const fw::FirmwareApp& app, bool safe_fails) {
  char why[kDescribeCap];
  int rc = 0;
  if (app.mode() == fw::AppMode::kFailed) {
    std::fprintf(stderr, "%s: %s\n", prog, startupFailure(app, why, sizeof why));
    rc = 1;
  }
  if (app.supervisor().safe()) {
    std::fprintf(stderr, "%s: safe state: %s\n", prog, describeSafe(app, why, sizeof why));
    if (safe_fails) rc = 1;
  }
  return rc;
}

void printLogCounts(const Logger& logger, const fw::LogRings& rings) {
  std::printf("logs: %llu frames, %llu rows written; dropped %llu frames, %llu rows (rings full)\n",
              (unsigned long long)logger.framesWritten(), (unsigned long long)logger.rowsWritten(),
              (unsigned long long)rings.frames_dropped.load(), (unsigned long long)rings.rows_dropped.load());
}

void printRunSummary(const char* prog, const fw::FirmwareApp& app, uint64_t ran, double wall_s, bool slowed,
                     bool overrun_policy_off) {
  const jump::ControllerStatus& st = app.controller().status();
  fw::TickStats ts;
  app.scheduler().readTick(ts);
  // landed: FirmwareApp::jumpsLanded (estimator and phase, no safe state), not the controller's schedule.
  std::printf("%s: %llu ticks, mode %s, phase %s, jumps issued %d, started %d, landed %d; safe state %s; "
              "wall %.1f s, tick %lld us%s, missed ticks %llu, tick max %.0f us, reply gaps %lld\n",
              prog, (unsigned long long)ran, fw::appModeName(app.mode()), jump::toString(st.phase),
              app.jumpsIssued(), st.jumps_started, app.jumpsLanded(), app.supervisor().safe() ? "ENTERED" : "never",
              wall_s, (long long)(app.scheduler().periodNs() / 1000), slowed ? " (slowed, --tick-us)" : "",
              (unsigned long long)ts.missed, double(ts.max_ns) * 1e-3, (long long)app.replyGapTicks());
  if (overrun_policy_off) {
    std::printf("%s: overrun policy off: it would have forced the safe state %lld times; overruns:", prog,
                (long long)app.overrunSafeSuppressed());
    for (int i = 0; i < app.scheduler().stageCount(); ++i)
      std::printf(" %s %llu", app.scheduler().stage(i).name,
                  (unsigned long long)app.scheduler().stageWork(i).overruns);
    std::printf("\n");
  }
}

}  // namespace omnileap::fwrt
