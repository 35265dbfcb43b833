#include "options.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace omnileap::fwsim {

namespace {

const char* const kUsageHead = R"(usage: omnileap-fw-sim --sim [--program P] [--fast] [run length] [logging] [real-time options]
       omnileap-fw-sim --timing N [--paced] [--stress] [--json FILE] [--program P]

The omnileap robot firmware (the same firmware/ libraries as the robot binary
omnileap-fw: the 1 kHz loop of can_rx, estimate, plan, control, safety,
can_tx, log, monitor) on the host, against the built-in model (hil/emulator)
over in-process CAN buses: a run of the jump program, or a timing
measurement of every stage of the full pipeline.

Model:
  --sim                   the built-in model over in-process CAN buses (implied by --timing)
)";

const char* const kUsageTicks = R"(Run length:
  --ticks N               ticks to run (default: until the program is done + 1.5 s,
                          or 3000 without a program)
  --fast                  back to back instead of at the real 1 kHz
)";

const char* const kUsageRunNote = "  (--tick-us and --no-overrun-safe: not with --timing; --tick-us not with --fast)\n";

const char* const kUsageFaults = R"(Fault drills (--sim; the model's side of the buses, hil/emulator/fault_spec.hpp):
  --fault SPEC            inject a fault into the built-in model (up to 8 --fault options);
                          at the end a line "drill SPEC: fault at tick A; safe state at tick B
                          (cause); first damped frame at tick C; out-of-limit frames N of M"
)";

const char* const kUsageTiming = R"(Timing:
  --timing N              run N ticks of the full pipeline with jumps repeated against the
                          built-in model; print per stage budget, min, median, p99, p99.9,
                          max, margin; exit 3 if any stage's max exceeds its budget
  --paced                 at the real 1 kHz (tick jitter) instead of back to back (stage costs);
                          a back-to-back SCHED_FIFO run pauses 1 ms between ticks often enough to
                          stay under the kernel's RT throttling (sched_rt_runtime_us), outside
                          the measurement
  --stress                a busy thread pinned to the other core while measuring
                          (progress on stderr every 10 % for runs of 10000 ticks or more)
  --json FILE             write the timing report as JSON
  --code-instr FILE       the code's worst case per stage in instructions (callgrind; `make bench`
                          writes build/bench/stage_instructions.txt): with it the report gives
                          the verdict. Each stage's worst case is turned into time at the
                          instruction rate measured in this run, each overrun is attributed to
                          the code or the machine (a fixed-work probe and a clock_nanosleep
                          wake-up are measured after every tick on the same core), and the exit
                          status is 0 code fits and no overrun is the code's, 5 the code fits
                          but the machine does not (every overrun the machine's), 1 the code does
                          not fit (a stage's worst case over its budget, or an overrun the code's)
)";

const char* const kUsageTail = R"(Exit status: 0 ok, 1 runtime failure (start-up, safe state, a log not written), 2 bad usage,
3 over budget (without --code-instr), 4 log incomplete (frames or rows lost; not with --log-lossy-ok);
with --code-instr: 0 code fits, 5 machine limited, 1 code over (or a runtime failure).
)";

bool is(const char* a, const char* b) { return std::strcmp(a, b) == 0; }

}  // namespace

SimOptions parseSimArgs(const fwrt::Cli& cli) {
  SimOptions o;
  o.run = fwrt::RunOptions::defaults();
  for (int i = 1; i < cli.argc(); ++i) {
    const char* a = cli.arg(i);
    if (is(a, "--help") || is(a, "-h")) {
      for (const char* s : {kUsageHead, fwrt::kUsageProgram, kUsageTicks, fwrt::kUsageRunLength, kUsageRunNote,
                            fwrt::kUsageLogging, kUsageFaults, hil::kFaultSpecUsage, kUsageTiming, fwrt::kUsageRealtime, kUsageTail})
        std::fputs(s, stdout);
      std::exit(0);
    } else if (is(a, "--sim")) {
      o.sim = true;
    } else if (is(a, "--fast")) {
      o.fast = true;
    } else if (is(a, "--timing")) {
      o.timing = cli.count(a, cli.value(i), 1, 100000000LL);
    } else if (is(a, "--paced")) {
      o.paced = true;
    } else if (is(a, "--stress")) {
      o.stress = true;
    } else if (is(a, "--json")) {
      o.json = cli.value(i);
    } else if (is(a, "--code-instr")) {
      o.code_instr = cli.value(i);
    } else if (is(a, "--fault")) {
      hil::FaultSpec f;
      char err[320];
      if (!hil::parseFaultSpec(cli.value(i), f, err, sizeof err)) cli.usageError("%s", err);
      if (!o.faults.add(f)) cli.usageError("at most %d --fault options", hil::FaultInjector::kMax);
    } else if (fwrt::parseRunOption(cli, i, o.run)) {
    } else if (is(a, "--can") || is(a, "--slcan")) {
      cli.usageError("%s is the robot binary's (omnileap-fw); this tool runs the built-in model only", a);
    } else {
      cli.usageError("unknown option '%s'", a);
    }
  }
  if (o.timing > 0)
    o.sim = true;
  else if (o.paced || o.stress || !o.json.empty() || !o.code_instr.empty())
    cli.usageError("--paced, --stress, --json and --code-instr belong to --timing N");
  if (!o.sim) cli.usageError("choose the run: --sim, or --timing N (the built-in model)");
  if (o.faults.size() > 0 && o.timing > 0)
    cli.usageError("--fault is for --sim runs (a --timing run restarts the model after every fall)");
  if (o.run.tick_us > 0 && o.timing > 0)
    cli.usageError("--tick-us slows the wall tick for emulators that cannot keep 1 kHz; --timing measures the real 1 kHz");
  if (o.run.no_overrun_safe && o.timing > 0)
    cli.usageError("--no-overrun-safe is for machines whose timing is not the robot's; --timing measures it");
  fwrt::checkRunOptions(cli, o.run, o.fast);
  return o;
}

void loadSimProgram(const fwrt::Cli& cli, const SimOptions& o, fw::JumpProgram& program) {
  fwrt::loadProgram(cli, o.run, program);
  if (o.timing <= 0) return;
  if (!o.run.program_text) {
    // Every phase and the 500 Hz WBC: forward and back, long and short,
    // repeated (the sagittal jumps land on the current model; see README).
    char err[200];
    fw::parseJumpProgram("0:0.15,180:0.15,0:0.08,180:0.08", program, err, sizeof err);
    program.dwell_s = 0.3;
  }
  program.repeat = true;
}

}  // namespace omnileap::fwsim
