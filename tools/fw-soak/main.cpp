// fw-soak: a long run of the firmware against the built-in model with random
// jumps and random faults (soak_run.hpp), then its figures and checks: zero
// out-of-limit command frames, zero heap allocations after start, counters
// that account for each other, resident memory flat from start to end.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <memory>

#include "firmware/runtime/cli.hpp"
#include "soak_run.hpp"

#include "tests/counting_allocator/counting_allocator.hpp"

using namespace omnileap;

namespace {

const char* kUsage = R"(usage: fw-soak [--seconds S] [--seed N] [--gap MIN:MAX] [--quiet]

The firmware (every stage of the robot binary's tick) against the built-in
model on five in-process CAN buses, in lockstep and as fast as the host runs,
jumping a random program of 64 jumps (any direction, 0-0.2 m, +-30 deg yaw)
without end. Every MIN..MAX seconds (simulated) one random fault of the
emulators' fault API is injected for 0.02-0.5 s: a motor's or a bus's replies
dropped, corrupt replies, IMU stopped / NaN / saturated, bus-off, a forged
reply at q = +12.5 rad, a flood of 400 frames per tick. When the fault ends
and the supervisor holds the safe state, the recovery command (the whole
start-up sequence again) brings the robot back; a model that fell over is
stood up first, and a start-up that refuses (a joint outside its range, the
trunk not upright) is retried after the model was stood up; both counted.

  --seconds S    simulated time, 1..36000 s (default 3600: one hour)
  --seed N       random seed of the program and the faults, 0..2^32-1 (default 1)
  --gap MIN:MAX  healthy seconds between faults, 0.1 <= MIN <= MAX <= 600 (default 2:6)
  --quiet        print only the verdict line
  --help         this text

Checks: every command frame on the wire inside the limits; no heap allocation
after start; the counters of RobotIo, the links and the emulator account for
every frame, the faults and safe-state entries for each other; resident
memory at the end within 64 KiB of the start.
Exit status: 0 every check held, 1 a check failed, 2 bad usage.
)";

double wallSeconds() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return double(ts.tv_sec) + double(ts.tv_nsec) * 1e-9;
}

}  // namespace

int main(int argc, char** argv) {
  const fwrt::Cli cli("fw-soak", argc, argv);
  soak::SoakOptions o;
  bool quiet = false;
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    if (!std::strcmp(a, "--help")) {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (!std::strcmp(a, "--seconds")) {
      o.sim_seconds = cli.real(a, cli.value(i), 1.0, 36000.0);
    } else if (!std::strcmp(a, "--seed")) {
      o.seed = uint64_t(cli.count(a, cli.value(i), 0, 4294967295LL));
    } else if (!std::strcmp(a, "--gap")) {
      const char* v = cli.value(i);
      const char* colon = std::strchr(v, ':');
      if (!colon) cli.usageError("--gap %s: expected MIN:MAX in seconds", v);
      char lo[64];
      const size_t n = size_t(colon - v);
      if (n >= sizeof lo) cli.usageError("--gap %s: MIN too long", v);
      std::memcpy(lo, v, n);
      lo[n] = '\0';
      o.gap_min_s = cli.real("--gap MIN", lo, 0.1, 600.0);
      o.gap_max_s = cli.real("--gap MAX", colon + 1, o.gap_min_s, 600.0);
    } else if (!std::strcmp(a, "--quiet")) {
      quiet = true;
    } else {
      cli.usageError("unknown option %s", a);
    }
  }

  auto run = std::make_unique<soak::SoakRun>(o);  // everything the loop touches, built now
  const long long rss0 = soak::residentBytes();
  const double t0 = wallSeconds();
  g_allocs = 0;
  g_counting = true;
  run->run();
  g_counting = false;
  const long allocs = g_allocs.load();
  const double wall = wallSeconds() - t0;
  const long long rss1 = soak::residentBytes();

  const soak::SoakFigures& f = run->figures();
  // Flat: no growth from the end of the warm-up (the first pass through
  // every code path faults in its pages) to the end.
  const long long rss_growth = rss1 - f.rss_warm;
  const bool rss_flat = f.rss_warm > 0 && rss1 > 0 && rss_growth <= 64 * 1024;
  const bool ok = f.out_of_limit == 0 && allocs == 0 && f.counters_ok && rss_flat && f.command_frames > 0;
  if (!quiet) {
    std::printf("simulated %.1f s (%llu ticks) in %.1f s wall, seed %llu\n", double(f.ticks) * 1e-3,
                (unsigned long long)f.ticks, wall, (unsigned long long)o.seed);
    std::printf("jumps: %llu issued, %llu landed\n", (unsigned long long)f.jumps_issued,
                (unsigned long long)f.jumps_landed);
    std::printf("faults: %llu injected; safe-state entries %llu (%llu with no fault); recoveries %llu; "
                "model stood up again %llu\n",
                (unsigned long long)f.faults, (unsigned long long)f.safe_entries,
                (unsigned long long)f.unprovoked_safe, (unsigned long long)f.recoveries,
                (unsigned long long)f.model_resets);
    std::printf("start-ups refused: %llu (%llu a joint outside its range, %llu trunk not upright, %llu other)\n",
                (unsigned long long)f.failed_startups, (unsigned long long)f.refused_posture,
                (unsigned long long)f.refused_tilt, (unsigned long long)f.refused_other);
    std::printf("  %-22s %8s %8s %9s %14s\n", "fault", "injected", "safe", "tolerated", "max reaction");
    for (int k = 0; k < soak::kFaultKinds; ++k) {
      const soak::KindFigures& kf = f.kind[k];
      char reaction[32] = "-";
      if (kf.max_reaction_ticks >= 0) std::snprintf(reaction, sizeof reaction, "%lld ticks", (long long)kf.max_reaction_ticks);
      std::printf("  %-22s %8llu %8llu %9llu %14s\n", soak::faultKindName(soak::FaultKind(k)),
                  (unsigned long long)kf.injected, (unsigned long long)kf.safe, (unsigned long long)kf.tolerated,
                  reaction);
    }
    std::printf("command frames: %llu checked, %llu out of limits; %llu special frames; %llu to no motor\n",
                (unsigned long long)f.command_frames, (unsigned long long)f.out_of_limit,
                (unsigned long long)f.special_frames, (unsigned long long)f.foreign_frames);
    std::printf("frames: %llu accepted by the links, %llu at the model; counters %s%s\n",
                (unsigned long long)f.frames_sent, (unsigned long long)f.frames_at_model,
                f.counters_ok ? "consistent" : "INCONSISTENT: ", f.counters_error);
    std::printf("heap allocations after start: %ld\n", allocs);
    std::printf("resident memory: %lld KiB at start, %lld KiB after the warm-up, %lld KiB at end (%+lld KiB)\n",
                rss0 / 1024, f.rss_warm / 1024, rss1 / 1024, rss_growth / 1024);
  }
  std::printf("soak %s\n", ok ? "passed" : "FAILED");
  return ok ? 0 : 1;
}
