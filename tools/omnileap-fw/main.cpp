// omnileap-fw: the robot firmware binary. Wires the buses (SocketCAN, SLCAN
// or the built-in model over in-process buses), the jump program and the
// logs around firmware/app's FirmwareApp, sets up the real-time environment
// (platform/), and runs the 1 kHz loop (firmware/app/run_loop). --timing
// measures every stage of the full pipeline against the built-in model.
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "drivers/can/can_filter.hpp"
#include "drivers/can/inproc_bus.hpp"
#include "drivers/can/socketcan_bus.hpp"
#include "drivers/slcan/slcan_bus.hpp"
#include "firmware/app/firmware_app.hpp"
#include "firmware/app/run_loop.hpp"
#include "hil/emulator/actuator_emulator.hpp"
#include "logger.hpp"
#include "omnileap_config.hpp"
#include "platform/clock.hpp"
#include "platform/realtime.hpp"
#include "platform/rt_throttle.hpp"
#include "platform/tsc.hpp"
#include "timing_report.hpp"

using namespace omnileap;

namespace {

const char* kUsage = R"(usage: omnileap-fw BUSES [--program P] [logging] [real-time options]
       omnileap-fw --timing N [--sim] [--paced] [--stress] [--json FILE] [--program P]

The omnileap robot firmware: a cooperative 1 kHz loop (can_rx, estimate, plan,
control, safety, can_tx, log, monitor; firmware/README.md) that makes the robot jump.

Buses (choose one):
  --sim                   the built-in model (hil/emulator) over in-process CAN buses
  --can IF0,IF1,IF2,IF3[,IMU]  SocketCAN interfaces of buses 0..3 (and the IMU bus 4)
  --slcan DEV[,DEV...]    SLCAN USB-CAN adapters, one per bus, in bus order
Jump program:
  --program P             jumps "direction_deg:distance_m[:yaw_deg],...", e.g. "0:0.15,90:0.1"
                          (0 = forward, 90 = left); each after --dwell S s standing (default 0.5)
  --repeat                start the program over after the last jump
Run length:
  --ticks N               ticks to run (default: --sim until the program is done + 1.5 s,
                          or 3000 without a program; hardware: until Ctrl-C)
  --fast                  (--sim) back to back instead of at the real 1 kHz
  --startup-hold N        ticks of the start-up's zero-torque hold (default: the config's, 5 with
                          --sim); a model that starts standing (omnileap-robot-emu) needs a short one
Logging (written by a non-real-time thread through lock-free rings):
  --log-can FILE          candump -l format log of every frame sent (T) and received (R)
  --log-csv FILE          CSV of the firmware state at 1 kHz
Timing:
  --timing N              run N ticks of the full pipeline with jumps repeated against the
                          built-in model; print per stage budget, min, median, p99, p99.9,
                          max, margin; exit 3 if any stage's max exceeds its budget
  --paced                 at the real 1 kHz (tick jitter) instead of back to back (stage costs)
  --stress                a busy thread pinned to the other core while measuring
                          (progress on stderr every 10 % for runs of 10000 ticks or more)
  --json FILE             write the timing report as JSON
Real-time (each degrades with a one-line warning when not permitted):
  --priority P            SCHED_FIFO priority (default 80; 0 = stay SCHED_OTHER). A back-to-back
                          FIFO timing run pauses 1 ms between ticks often enough to stay under
                          the kernel's RT throttling (sched_rt_runtime_us), outside the measurement.
  --cpu C                 core of the control loop (default 1; logging/stress on the other)
  --no-rt                 no mlockall / SCHED_FIFO / pinning / stack pre-fault
  --tsc                   time stages with the calibrated TSC instead of CLOCK_MONOTONIC
  --help                  this text
Exit status: 0 ok, 1 runtime failure (bus, start-up, safe state), 2 bad usage, 3 over budget.
)";

[[noreturn]] void usageError(const std::string& msg) {
  std::fprintf(stderr, "omnileap-fw: %s (try --help)\n", msg.c_str());
  std::exit(2);
}
[[noreturn]] void fail(const std::string& msg) {
  std::fprintf(stderr, "omnileap-fw: %s\n", msg.c_str());
  std::exit(1);
}

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  size_t p = 0;
  for (;;) {
    const size_t q = s.find(',', p);
    out.push_back(s.substr(p, q == std::string::npos ? std::string::npos : q - p));
    if (q == std::string::npos) break;
    p = q + 1;
  }
  return out;
}

long long parseCount(const std::string& opt, const char* v, long long lo, long long hi) {
  char* end = nullptr;
  errno = 0;
  const long long n = std::strtoll(v, &end, 10);
  if (!*v || *end || errno || n < lo || n > hi)
    usageError(opt + " takes a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) + ", not '" +
               v + "'");
  return n;
}

double parseReal(const std::string& opt, const char* v, double lo, double hi) {
  char* end = nullptr;
  const double x = std::strtod(v, &end);
  if (!*v || *end || !(x >= lo && x <= hi))
    usageError(opt + " takes a number from " + std::to_string(lo) + " to " + std::to_string(hi));
  return x;
}

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }

struct Options {
  bool sim = false;
  std::vector<std::string> can_ifs, slcan_devs;
  std::string program_text;
  bool repeat = false;
  double dwell = 0.5;
  long long ticks = -1;
  bool fast = false;
  std::string log_can, log_csv, json;
  long long timing = 0;
  bool paced = false, stress = false;
  int priority = -1;  // -1 = default for the mode
  int cpu = config::kTiming.control_cpu;
  bool no_rt = false;
  bool tsc = false;
  int startup_hold = -1;  // -1: config (5 for --sim)
};

Options parseArgs(int argc, char** argv) {
  Options o;
  int bus_choices = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) usageError(a + " needs a value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    } else if (a == "--sim") {
      o.sim = true;
      ++bus_choices;
    } else if (a == "--can") {
      o.can_ifs = splitList(value());
      ++bus_choices;
    } else if (a == "--slcan") {
      o.slcan_devs = splitList(value());
      ++bus_choices;
    } else if (a == "--program") {
      o.program_text = value();
    } else if (a == "--repeat") {
      o.repeat = true;
    } else if (a == "--dwell") {
      o.dwell = parseReal(a, value(), 0.0, 60.0);
    } else if (a == "--ticks") {
      o.ticks = parseCount(a, value(), 1, 1000000000LL);
    } else if (a == "--startup-hold") {
      o.startup_hold = int(parseCount(a, value(), 1, 100000));
    } else if (a == "--fast") {
      o.fast = true;
    } else if (a == "--log-can") {
      o.log_can = value();
    } else if (a == "--log-csv") {
      o.log_csv = value();
    } else if (a == "--json") {
      o.json = value();
    } else if (a == "--timing") {
      o.timing = parseCount(a, value(), 1, 100000000LL);
    } else if (a == "--paced") {
      o.paced = true;
    } else if (a == "--stress") {
      o.stress = true;
    } else if (a == "--priority") {
      o.priority = int(parseCount(a, value(), 0, 99));
    } else if (a == "--cpu") {
      o.cpu = int(parseCount(a, value(), 0, 4095));
    } else if (a == "--no-rt") {
      o.no_rt = true;
    } else if (a == "--tsc") {
      o.tsc = true;
    } else {
      usageError("unknown option '" + a + "'");
    }
  }
  if (o.timing > 0) {
    if (!o.can_ifs.empty() || !o.slcan_devs.empty())
      usageError("--timing runs against the built-in model only (use --sim or no bus option)");
    o.sim = true;
    bus_choices = 1;
  } else if (o.paced || o.stress || !o.json.empty()) {
    usageError("--paced, --stress and --json belong to --timing N");
  }
  if (bus_choices == 0) usageError("choose the buses: --sim, --can IF0,IF1,IF2,IF3[,IMU] or --slcan DEV[,...]");
  if (bus_choices > 1) usageError("choose only one of --sim, --can, --slcan");
  if (o.fast && !o.sim) usageError("--fast only with --sim");
  for (const auto& l : {o.can_ifs, o.slcan_devs}) {
    if (l.size() > size_t(fw::kIoBuses))
      usageError("at most " + std::to_string(fw::kIoBuses) + " buses (4 actuator buses + the IMU bus)");
    for (const auto& n : l)
      if (n.empty()) usageError("empty name in the bus list");
  }
  return o;
}

// Real-time set-up of the calling (control) thread; warnings to stderr.
// *fifo: whether SCHED_FIFO is in force afterwards; *pinned: whether pinned.
std::vector<std::string> setupRealtime(const Options& o, int priority, bool* fifo, bool* pinned) {
  std::vector<std::string> w;
  *fifo = false;
  *pinned = false;
  if (o.no_rt) {
    w.push_back("warning: --no-rt: no mlockall, no SCHED_FIFO, not pinned, stack not pre-faulted");
    std::fprintf(stderr, "omnileap-fw: %s\n", w.back().c_str());
    return w;
  }
  auto add = [&](const platform::RtResult& r) {
    if (!r.ok) w.push_back(r.message);
    return r.ok;
  };
  add(platform::lockMemory());
  add(platform::prefaultStack(size_t(config::kTiming.stack_prefault_bytes)));
  *pinned = add(platform::pinToCpu(o.cpu));
  if (priority > 0)
    *fifo = add(platform::setFifoPriority(priority));
  else
    w.push_back("note: SCHED_OTHER (--priority 0): stage costs are measured without real-time priority");
  for (const auto& s : w) std::fprintf(stderr, "omnileap-fw: %s\n", s.c_str());
  return w;
}

// A fixed piece of arithmetic (~1 us) timed after every tick, outside the
// firmware: it does the same work every time, so its spikes are the
// machine's (VM preemption, interrupts), not the code's. Reported as `probe`.
__attribute__((noinline)) double probeWork(double x) {
  for (int i = 0; i < 400; ++i) x = x * 0.999999 + 1e-9;
  return x;
}
volatile double g_probe_sink = 1.0;

// Involuntary context switches of the calling thread so far.
long involuntarySwitches() {
  rusage ru{};
  if (getrusage(RUSAGE_THREAD, &ru) != 0) return -1;
  return ru.ru_nivcsw;
}

// Steal + irq + softirq time (ms) of one CPU from /proc/stat (-1: unreadable).
// Steal is time the hypervisor ran something else while this vCPU wanted to run.
struct CpuLost {
  double steal_ms = -1, irq_ms = -1;
};
CpuLost cpuLost(int cpu) {
  CpuLost c;
  FILE* f = std::fopen("/proc/stat", "r");
  if (!f) return c;
  char line[512];
  const std::string want = "cpu" + std::to_string(cpu) + " ";
  while (std::fgets(line, sizeof line, f)) {
    if (std::strncmp(line, want.c_str(), want.size()) != 0) continue;
    unsigned long long v[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    if (std::sscanf(line + want.size(), "%llu %llu %llu %llu %llu %llu %llu %llu", &v[0], &v[1], &v[2], &v[3], &v[4],
                    &v[5], &v[6], &v[7]) == 8) {
      const double ms_per_tick = 1000.0 / double(sysconf(_SC_CLK_TCK));
      c.steal_ms = double(v[7]) * ms_per_tick;
      c.irq_ms = double(v[5] + v[6]) * ms_per_tick;
    }
    break;
  }
  std::fclose(f);
  return c;
}

int otherCpu(int cpu) { return cpu == 0 ? 1 : 0; }

// The built-in model on the far ends of five in-process links.
struct SimRig {
  can::InProcLink link[fw::kIoBuses] = {can::InProcLink("sim0"), can::InProcLink("sim1"), can::InProcLink("sim2"),
                                        can::InProcLink("sim3"), can::InProcLink("sim4")};
  can::CanBus* fw_side[fw::kIoBuses];
  can::CanBus* model_side[hil::kEmuBuses];
  hil::RobotSimulator sim;
  std::unique_ptr<hil::ActuatorEmulator> emu;
  SimRig() {
    for (int b = 0; b < fw::kIoBuses; ++b) {
      fw_side[b] = &link[b].a();
      model_side[b] = &link[b].b();
    }
    sim.resetStanding();
    emu = std::make_unique<hil::ActuatorEmulator>(sim, model_side);
  }
};

std::string describeSafe(const fw::FirmwareApp& app);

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
  std::vector<std::string> safe_log;  // causes of the safe states that led to a restart (first 20)
  SimRig* rig = nullptr;

  void reserve(size_t n) {
    for (auto& v : stage) v.reserve(n);
    tick.reserve(n);
    jitter.reserve(n);
    model.reserve(n);
    probe.reserve(n);
  }
  static void hook(void* p) {
    auto* r = static_cast<Recorder*>(p);
    if (r->record) {
      const fw::Scheduler& s = r->app->scheduler();
      const int64_t k = int64_t(r->tick.size());  // this tick's index in the measurement
      for (int i = 0; i < s.stageCount(); ++i)
        if (s.ranLastTick(i)) {
          const int64_t d = s.lastDuration(i);
          r->stage[i].push_back(d);
          if (d > r->stage_max[i]) {
            r->stage_max[i] = d;
            r->stage_max_tick[i] = k;
          }
        }
      const int64_t td = s.tickWork().last_ns;
      r->tick.push_back(td);
      if (td > r->tick_max) {
        r->tick_max = td;
        r->tick_max_tick = k;
      }
      const int ph = int(r->app->controller().status().phase);
      if (r->app->mode() == fw::AppMode::kRun && ph >= 0 && ph < 6) {
        for (int c = 0; c < kCtrlStages; ++c)
          if (s.ranLastTick(fw::kStageEstimate + c))
            r->by_phase[c][ph].push_back(s.lastDuration(fw::kStageEstimate + c));
        if (ph != r->prev_phase) ++r->phase_entries[ph];
        r->prev_phase = ph;
      }
      const int64_t j = s.tickWork().last_jitter_ns;
      r->jitter.push_back(j < 0 ? -j : j);
      const int64_t p0 = r->clock->now_ns();
      g_probe_sink = probeWork(g_probe_sink);
      const int64_t pd = r->clock->now_ns() - p0;
      r->probe.push_back(pd);
      if (pd > r->probe_max) {
        r->probe_max = pd;
        r->probe_max_tick = k;
      }
      r->progress.store(uint64_t(k + 1), std::memory_order_relaxed);
    }
    // --timing: a fall must not end the measurement of the jump phases:
    // put the model back on its feet and hand over again (counted). Before the
    // model step, so the replies the firmware reads next are of the new pose.
    if (r->restart_on_safe && r->app->supervisor().safe() && r->rig) {
      if (r->safe_log.size() < 20) r->safe_log.push_back(describeSafe(*r->app));
      r->rig->sim.resetStanding();
      r->app->restart();
    }
    if (r->emu) {
      const int64_t t0 = r->clock->now_ns();
      r->emu->tick(1e-3);
      if (r->record) r->model.push_back(r->clock->now_ns() - t0);
    }
    // Back to back under SCHED_FIFO the loop would use the CPU 100 % and hit
    // the kernel's RT throttling (sched_rt_runtime_us: 950 ms per 1 s), a
    // ~50 ms stall that is not the firmware's. The breather pauses 1 ms
    // between two ticks often enough to stay well under it (outside every
    // measurement: the next tick's stages are timed from their own start).
    if (r->breather) {
      const int64_t until = r->breather->pauseUntil(platform::monotonicNs());
      if (until) platform::sleepUntil(until);
    }
    if (r->stop_after_done_ticks >= 0) {
      const bool done = r->app->jumpsIssued() >= r->program_size &&
                        r->app->controller().status().phase == jump::Phase::kStand;
      r->done_ticks = done ? r->done_ticks + 1 : 0;
      if (r->done_ticks >= r->stop_after_done_ticks || r->app->mode() == fw::AppMode::kFailed ||
          r->app->supervisor().safe())
        g_stop.store(true);
    }
  }
};

std::string describeSafe(const fw::FirmwareApp& app) {
  const fw::SafetySupervisor& s = app.supervisor();
  std::string c = std::string(fw::faultName(s.firstCause()));
  if (app.controller().status().phase == jump::Phase::kSafe)
    c += std::string(" (controller: ") + jump::toString(app.controller().status().safe_reason) + ")";
  if (s.faultJoint() >= 0) c += std::string(" (joint ") + actuator::jointName(s.faultJoint()) + ")";
  if (s.faultBus() >= 0) c += " (bus " + std::to_string(s.faultBus()) + ")";
  c += " at tick " + std::to_string(s.safeSinceTick());
  return c;
}

std::string startupFailure(const fw::FirmwareApp& app) {
  std::string m = "start-up failed at tick " + std::to_string(app.tickIndex()) + ": " + app.startup().faultText();
  if (app.io().lastImuTick() < 0) m += "; no IMU sample ever arrived on bus " + std::to_string(config::kImuCan.bus);
  return m;
}

// The --stress load: SCHED_OTHER (it is spawned by the control thread and
// would inherit SCHED_FIFO; an RT busy loop would also eat the RT bandwidth
// the kernel shares between cores and throttle the control thread).
void busyLoop(std::atomic<bool>* stop, int cpu, std::atomic<int>* ran_on) {
  sched_param sp{};
  sp.sched_priority = 0;
  pthread_setschedparam(pthread_self(), SCHED_OTHER, &sp);
  const platform::RtResult r = platform::pinToCpu(cpu);
  if (!r.ok) std::fprintf(stderr, "omnileap-fw: --stress: %s\n", r.message);
  ran_on->store(sched_getcpu());
  volatile uint64_t x = 0;
  while (!stop->load(std::memory_order_relaxed)) x = x + 1;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parseArgs(argc, argv);

  fw::JumpProgram program;
  if (!o.program_text.empty()) {
    char err[200];
    if (!fw::parseJumpProgram(o.program_text.c_str(), program, err, sizeof err)) usageError(std::string("--program: ") + err);
  } else if (o.timing > 0) {
    // Every phase and the 500 Hz WBC: forward and back, long and short,
    // repeated (the sagittal jumps land on the current model; see README).
    char err[200];
    fw::parseJumpProgram("0:0.15,180:0.15,0:0.08,180:0.08", program, err, sizeof err);
  }
  program.repeat = o.repeat || o.timing > 0;
  program.dwell_s = o.timing > 0 && o.program_text.empty() ? 0.3 : o.dwell;

  // ---- buses
  std::unique_ptr<SimRig> rig;
  std::vector<std::unique_ptr<can::SocketCanBus>> sockets;
  std::vector<std::unique_ptr<can::SlcanBus>> slcans;
  can::CanBus* buses[fw::kIoBuses] = {nullptr, nullptr, nullptr, nullptr, nullptr};
  std::string bus_names[fw::kLogBusNames];
  if (o.sim) {
    rig = std::make_unique<SimRig>();
    for (int b = 0; b < fw::kIoBuses; ++b) {
      buses[b] = rig->fw_side[b];
      bus_names[b] = "sim" + std::to_string(b);
    }
  } else if (!o.can_ifs.empty()) {
    for (size_t b = 0; b < o.can_ifs.size(); ++b) {
      can::FilterList filters;
      can::buildBusFilters(int(b), filters);
      auto bus = std::make_unique<can::SocketCanBus>(o.can_ifs[b].c_str(), filters);
      if (bus->open() != can::Status::kOk)
        fail("cannot open CAN interface " + o.can_ifs[b] + " (bus " + std::to_string(b) + "): " + bus->lastError());
      buses[b] = bus.get();
      bus_names[b] = o.can_ifs[b];
      sockets.push_back(std::move(bus));
    }
  } else {
    for (size_t b = 0; b < o.slcan_devs.size(); ++b) {
      auto bus = std::make_unique<can::SlcanBus>(o.slcan_devs[b].c_str());
      if (bus->open() != can::Status::kOk)
        fail("cannot open SLCAN adapter " + o.slcan_devs[b] + " (bus " + std::to_string(b) + "): " + bus->lastError());
      buses[b] = bus.get();
      bus_names[b] = "slcan" + std::to_string(b);
      slcans.push_back(std::move(bus));
    }
  }
  if (!o.sim)
    for (int b = 0; b < fw::kIoBuses; ++b)
      if (!buses[b])
        std::fprintf(stderr, "omnileap-fw: warning: no interface for bus %d (%s): its %s will not answer\n", b,
                     b < config::kNumCanBuses ? "actuators" : "IMU", b < config::kNumCanBuses ? "motors" : "IMU");

  // ---- clock
  platform::MonotonicClock mono;
  std::unique_ptr<platform::TscClock> tsc;
  platform::Clock* clock = &mono;
  std::string clock_name = "CLOCK_MONOTONIC";
  if (o.tsc) {
    const platform::TscCalibration cal = platform::calibrateTsc();
    if (!cal.ok) {
      std::fprintf(stderr, "omnileap-fw: warning: TSC not usable: timing with CLOCK_MONOTONIC\n");
    } else {
      if (!platform::tscInvariant())
        std::fprintf(stderr, "omnileap-fw: warning: CPU reports no invariant TSC: stage times may drift\n");
      tsc = std::make_unique<platform::TscClock>(cal);
      clock = tsc.get();
      clock_name = "TSC (" + std::to_string(1.0 / cal.ns_per_tick) + " GHz)";
    }
  }

  // ---- logging
  static fw::LogRings rings;  // ~1.5 MB, static: never on the heap of the loop
  const bool logging = !o.log_can.empty() || !o.log_csv.empty();
  fw::AppConfig cfg;
  cfg.program = program;
  cfg.rings = logging ? &rings : nullptr;
  if (o.sim) {
    // The built-in model starts standing (settled on its feet), not lying
    // folded like the real robot: the full 200 ms zero-torque hold would let
    // it collapse until the knees pass their 2.8 rad limit and the start-up
    // refuses the posture. A 5-tick hold still reads the posture; the
    // stand-up and settle run as on the robot.
    cfg.startup.hold_ticks = 5;
  }
  if (o.startup_hold > 0) cfg.startup.hold_ticks = o.startup_hold;
  cfg.log_frames = !o.log_can.empty();
  cfg.log_rows = !o.log_csv.empty();
  fwtool::Logger logger(rings, bus_names);
  if (logging) {
    std::string err;
    if (!logger.open(o.log_can, o.log_csv, err)) fail(err);
    const std::string w = logger.start(o.no_rt ? -1 : otherCpu(o.cpu));
    if (!w.empty()) std::fprintf(stderr, "omnileap-fw: %s\n", w.c_str());
  }

  auto app = std::make_unique<fw::FirmwareApp>(buses, *clock, cfg);

  // ---- run
  const bool timing = o.timing > 0;
  const bool paced = timing ? o.paced : !(o.sim && o.fast);
  int priority = o.priority;
  if (priority < 0) priority = config::kTiming.rt_priority;
  signal(SIGINT, onSignal);
  signal(SIGTERM, onSignal);

  Recorder rec;
  rec.app = app.get();
  rec.emu = rig ? rig->emu.get() : nullptr;
  rec.clock = clock;
  rec.program_size = program.size;
  uint64_t ticks = 0;
  if (timing) {
    rec.record = true;
    rec.restart_on_safe = true;
    rec.rig = rig.get();
    rec.reserve(size_t(o.timing));
    ticks = uint64_t(o.timing);
  } else if (o.ticks > 0) {
    ticks = uint64_t(o.ticks);
  } else if (o.sim) {
    if (program.size > 0 && !program.repeat) rec.stop_after_done_ticks = 1500;
    else if (program.size == 0) ticks = 3000;
  }

  std::vector<std::string> warnings;
  std::atomic<bool> stress_stop{false};
  std::atomic<int> stress_cpu{-1};
  std::atomic<bool> loop_done{false};
  std::thread stress;
  uint64_t ran = 0;
  bool fifo = false, pinned = false;
  int control_cpu_seen = -1;
  long nivcsw = 0;
  const platform::RtBandwidth bw = platform::rtBandwidth();
  // Pause 1 ms after every run of this length: 90 % of the RT bandwidth
  // (5.9 ms of loop per 1 ms pause with the default 950/1000 ms).
  const int64_t kPauseNs = 1000000;
  platform::RtBreather breather(platform::breatheRunNs(bw, kPauseNs, 0.9), kPauseNs);
  std::string throttle_note;
  const CpuLost lost0 = cpuLost(o.cpu);
  // The stress load is started from this (unpinned, SCHED_OTHER) thread: a
  // thread spawned by the pinned control thread would inherit its one-CPU
  // affinity and could not be moved to the other core.
  if (o.stress) stress = std::thread(busyLoop, &stress_stop, otherCpu(o.cpu), &stress_cpu);
  {
    // The control loop runs on its own thread so the process's main thread
    // (and its default policy) is left alone.
    std::thread control([&] {
      warnings = setupRealtime(o, priority, &fifo, &pinned);
      if (!paced && fifo && breather.runNs() != 0) {
        rec.breather = &breather;
        breather.start(platform::monotonicNs());
      }
      fw::LoopHooks hooks;
      hooks.after_tick = &Recorder::hook;
      hooks.ctx = &rec;
      hooks.stop = &g_stop;
      const long cs0 = involuntarySwitches();
      ran = fw::runLoop(*app, *clock, ticks, paced, hooks);
      nivcsw = involuntarySwitches() - cs0;
      control_cpu_seen = sched_getcpu();
      loop_done.store(true);
    });
    // Progress of long timing runs, from this (non-RT) thread on the other core.
    if (timing && !o.no_rt) platform::pinToCpu(otherCpu(o.cpu));
    if (timing && ticks >= 10000) {
      uint64_t next = ticks / 10;
      const int64_t t_start = platform::monotonicNs();
      while (!loop_done.load()) {
        platform::sleepUntil(platform::monotonicNs() + 100000000);
        const uint64_t p = rec.progress.load(std::memory_order_relaxed);
        if (p >= next && !loop_done.load()) {
          std::fprintf(stderr, "omnileap-fw: --timing %3llu %% (%llu of %llu ticks, %.0f s)\n",
                       (unsigned long long)(p * 100 / ticks), (unsigned long long)p, (unsigned long long)ticks,
                       double(platform::monotonicNs() - t_start) * 1e-9);
          while (next <= p) next += ticks / 10;
        }
      }
    }
    control.join();
  }
  const CpuLost lost1 = cpuLost(o.cpu);
  if (!paced && timing) {
    if (fifo && rec.breather)
      throttle_note = "RT throttling avoided: SCHED_FIFO, 1 ms pause after every " +
                      std::to_string(breather.runNs() / 1000) + " us of loop (" + std::to_string(breather.pauses()) +
                      " pauses, between ticks, outside the measurement; limit " +
                      (bw.known ? std::to_string(bw.runtime_us) + " of " + std::to_string(bw.period_us) + " us"
                                : std::string("unknown, kernel default assumed")) +
                      ")";
    else if (fifo)
      throttle_note = "RT throttling: none on this kernel (sched_rt_runtime_us = -1), no pauses";
    else
      throttle_note = "RT throttling: not applicable, SCHED_OTHER (no FIFO: see warnings), no pauses";
  } else if (timing) {
    throttle_note = std::string("RT throttling: not reached, the paced loop sleeps between ticks (") +
                    (fifo ? "SCHED_FIFO" : "SCHED_OTHER") + ")";
  }
  if (stress.joinable()) {
    stress_stop.store(true);
    stress.join();
  }
  if (logging) logger.stop();

  const fw::FirmwareApp& a = *app;
  const jump::ControllerStatus& st = a.controller().status();
  int rc = 0;
  if (a.mode() == fw::AppMode::kFailed) {
    std::fprintf(stderr, "omnileap-fw: %s\n", startupFailure(a).c_str());
    rc = 1;
  }
  if (a.supervisor().safe()) {
    std::fprintf(stderr, "omnileap-fw: safe state: %s\n", describeSafe(a).c_str());
    if (!timing) rc = 1;
  }
  if (logging) {
    std::printf("logs: %llu frames, %llu rows written; dropped %llu frames, %llu rows (rings full)\n",
                (unsigned long long)logger.framesWritten(), (unsigned long long)logger.rowsWritten(),
                (unsigned long long)rings.frames_dropped.load(), (unsigned long long)rings.rows_dropped.load());
  }
  if (!timing) {
    std::printf("omnileap-fw: %llu ticks, mode %s, phase %s, jumps issued %d, started %d, landed %d\n",
                (unsigned long long)ran, fw::appModeName(a.mode()), jump::toString(st.phase), a.jumpsIssued(),
                st.jumps_started, st.jumps_landed);
    return rc;
  }

  fwtool::TimingReport r;
  r.config = config::kConfigName;
  r.mode = paced ? "paced at 1 kHz" : "back to back";
  r.clock = clock_name;
  r.stress = o.stress;
  r.paced = paced;
  r.ticks = ran;
  const fw::Scheduler& s = a.scheduler();
  for (int i = 0; i < s.stageCount(); ++i) {
    fwtool::StageReport sr;
    sr.name = s.stage(i).name;
    sr.budget_ns = s.stage(i).budget_ns;
    sr.optional = s.stage(i).optional;
    fw::StageStats ss;
    s.readStage(i, ss);
    sr.overruns = ss.overruns;
    sr.skipped = ss.skipped;
    sr.max_tick = rec.stage_max_tick[i];
    sr.s = fwtool::summarize(rec.stage[i], &sr.hist);
    r.stages.push_back(sr);
  }
  r.tick = fwtool::summarize(rec.tick, &r.tick_hist);
  r.tick_max_tick = rec.tick_max_tick;
  r.probe = fwtool::summarize(rec.probe, &r.probe_hist);
  r.probe_max_tick = rec.probe_max_tick;
  r.throttle = throttle_note;
  r.placement = "control thread on CPU " + std::to_string(control_cpu_seen) +
                (pinned ? " (pinned to " + std::to_string(o.cpu) + ")" : " (NOT pinned)") + ", " +
                (fifo ? "SCHED_FIFO " + std::to_string(priority) : std::string("SCHED_OTHER")) +
                (o.stress ? "; --stress busy thread on CPU " + std::to_string(stress_cpu.load()) : std::string("")) +
                (o.stress && stress_cpu.load() == control_cpu_seen ? " (SAME CORE: not what --stress means)" : "");
  r.involuntary_switches = nivcsw;
  if (lost0.steal_ms >= 0 && lost1.steal_ms >= 0) {
    r.steal_ms = lost1.steal_ms - lost0.steal_ms;
    r.irq_ms = lost1.irq_ms - lost0.irq_ms;
  }
  fw::TickStats ts;
  s.readTick(ts);
  r.missed = ts.missed;
  if (paced) {
    r.jitter = fwtool::summarize(rec.jitter);
    r.jitter_max_ns = r.jitter.max;
  }
  r.model = fwtool::summarize(rec.model);
  r.jumps_issued = a.jumpsIssued();
  r.jumps_landed = st.jumps_landed;
  r.restarts = a.restarts();
  r.safe_log = rec.safe_log;
  r.jumps_landed = rec.phase_entries[int(jump::Phase::kLanding)];
  for (int ph = 0; ph < 6; ++ph) {
    fwtool::PhaseReport pr;
    pr.name = jump::toString(jump::Phase(ph));
    pr.entries = rec.phase_entries[ph];
    for (int c = 0; c < Recorder::kCtrlStages; ++c) pr.s[c] = fwtool::summarize(rec.by_phase[c][ph]);
    r.control_phases.push_back(pr);
  }
  r.safe = a.supervisor().safe();
  if (r.safe) r.safe_cause = describeSafe(a);
  r.warnings = warnings;
  fwtool::printReport(r);
  if (!o.json.empty()) {
    std::string err;
    if (!fwtool::writeJson(r, o.json, err)) fail(err);
  }
  // A run shorter than the start-up sequence (~2.3 s on the model) is not a
  // failure, but the controller stages were never measured doing work.
  if (a.mode() == fw::AppMode::kStartup)
    std::printf("note: still in start-up after %llu ticks: estimate/plan/control never ran their controllers\n",
                (unsigned long long)ran);
  if (a.mode() == fw::AppMode::kFailed) return 1;
  const auto over = fwtool::overBudget(r);
  if (!over.empty()) {
    std::string names;
    for (const auto& n : over) names += (names.empty() ? "" : ", ") + n;
    std::fprintf(stderr, "omnileap-fw: over budget: %s\n", names.c_str());
    return 3;
  }
  return rc;
}
