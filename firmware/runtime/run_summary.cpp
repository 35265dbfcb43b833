#include "firmware/runtime/run_summary.hpp"

#include <cstdio>

#include "firmware/runtime/describe.hpp"

namespace omnileap::fwrt {

int reportOutcome(const char* prog, const fw::FirmwareApp& app, bool safe_fails) {
  char why[kDescribeCap];
  int rc = 0;
  const bool failed = app.mode() == fw::AppMode::kFailed;
  const bool safe = app.supervisor().safe();
  // The first cause first; what followed from it is labelled as such.
  const bool safe_first = safe && (!failed || app.supervisor().safeSinceTick() <= app.failedTick());
  if (safe && safe_first) std::fprintf(stderr, "%s: safe state: %s\n", prog, describeSafe(app, why, sizeof why));
  if (failed) {
    std::fprintf(stderr, "%s: %s%s\n", prog, safe_first ? "then: " : "", startupFailure(app, why, sizeof why));
    rc = 1;
  }
  if (safe && !safe_first) std::fprintf(stderr, "%s: then: safe state: %s\n", prog, describeSafe(app, why, sizeof why));
  if (safe && safe_fails) rc = 1;
  return rc;
}

int reportLogs(const char* prog, Logger& logger, const fw::FirmwareApp& app, bool lossy_ok) {
  using ull = unsigned long long;
  // Rows never made: the scheduler skipped the optional log stage after an overrun.
  const int li = app.scheduler().findStage("log");
  if (li >= 0) logger.setRowsSkipped(app.scheduler().stageWork(li).skipped);
  const LogCounts c = logger.counts();
  const uint64_t frames_lost = c.frames_dropped + c.frames_unwritten;
  const uint64_t rows_lost = c.rows_dropped + c.rows_skipped + c.rows_unwritten;
  std::printf("logs: %llu frames, %llu rows written; lost %llu frames (%llu ring full, %llu unwritten), "
              "%llu rows (%llu ring full, %llu log stage skipped, %llu unwritten); %llu frame gaps marked, "
              "%llu row gaps\n",
              ull(c.frames_written), ull(c.rows_written), ull(frames_lost), ull(c.frames_dropped),
              ull(c.frames_unwritten), ull(rows_lost), ull(c.rows_dropped), ull(c.rows_skipped),
              ull(c.rows_unwritten), ull(c.frame_gaps), ull(c.row_gaps));
  std::fflush(stdout);
  int rc = 0;
  for (const char* e : {logger.canError(), logger.csvError()}) {
    if (e[0] == '\0') continue;
    std::fprintf(stderr, "%s: cannot write %s\n", prog, e);
    rc = 1;
  }
  if (c.incomplete()) {
    std::fprintf(stderr, "%s: log incomplete: %llu frames and %llu rows lost%s\n", prog, ull(frames_lost),
                 ull(rows_lost), lossy_ok ? " (accepted: --log-lossy-ok)" : "");
    if (rc == 0 && !lossy_ok) rc = kExitLogIncomplete;
  }
  return rc;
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
